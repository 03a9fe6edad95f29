# Hostile input and faulty environments (full disk, devices, FIFOs, symbolic links, signals,
# closed stdout): each case of hostile.sh drives the built ps1x binary in a fresh temporary folder
# and checks the exit code, a one-line message, that no file was created or changed and that no
# temporary file was left. One CTest test per case, named hostile.<case>.
if(NOT TARGET ps1x)
  return()
endif()
set(_hostile_cases
  png_write_full_disk plot_no_shell plot_extension output_fifo output_symlink output_char_device
  output_directory_and_loop json_depth image_dimensions unbounded_inputs dump_all_or_nothing
  dump_race signal_cleanup stdout_errors keep_mode pow_n_limits scene_degenerate messages
  golden_corrupt_index one_line_errors)
foreach(_case ${_hostile_cases})
  add_test(NAME hostile.${_case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile.sh $<TARGET_FILE:ps1x> ${PROJECT_SOURCE_DIR} ${_case})
  set_tests_properties(hostile.${_case} PROPERTIES LABELS hostile TIMEOUT 120)
endforeach()
