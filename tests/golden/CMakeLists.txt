# Golden-image cases: one CTest test per fixtures/golden/<case>/case.json, named
# golden.<case>, so `ctest -R golden` runs them (on OSMesa for the GL engines).
#
# PS1X_GOLDEN_ENGINE overrides every case's engine; empty (the default) runs each case's own,
# multipass unless the case says otherwise. The references are made by the CPU reference engine,
# so each golden.<case> is also a differential test of the GL engine against the oracle. A case
# whose engine cannot run FAILS (no silent fallback); set "reference" to test the runner on a
# machine without a usable GL stack.
set(PS1X_GOLDEN_ENGINE "" CACHE STRING
  "Engine for the golden.* tests: reference | multipass | fused | empty (each case's own)")
set(PS1X_GOLDEN_BACKEND "osmesa" CACHE STRING "GL backend for the golden.* tests: osmesa | egl")

set(_golden_root ${PROJECT_SOURCE_DIR}/fixtures/golden)
file(GLOB _golden_cases CONFIGURE_DEPENDS ${_golden_root}/*/case.json)
set(_golden_engine_args)
if(PS1X_GOLDEN_ENGINE)
  set(_golden_engine_args --engine ${PS1X_GOLDEN_ENGINE})
endif()
foreach(_case_json ${_golden_cases})
  get_filename_component(_case_dir ${_case_json} DIRECTORY)
  get_filename_component(_case ${_case_dir} NAME)
  add_test(NAME golden.${_case}
    COMMAND ps1x golden check ${_case} --strict --root ${_golden_root} ${_golden_engine_args}
      --backend ${PS1X_GOLDEN_BACKEND}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(golden.${_case} PROPERTIES LABELS golden TIMEOUT 120)
endforeach()

# The command on copies of stored cases (each script's header says what it checks):
#   exit_codes       0 pass, 1 fail or changed, 2 input error;
#   strict           `check --strict`: a change visible only in a stage register fails;
#   report_and_temp  `--report` over an existing folder needs --force; no temporary folders left;
#   provenance       update's engine (reference by default, --change-engine), the recorded
#                    command, commit and input hashes (against sha1sum), stale inputs.
foreach(_script exit_codes strict report_and_temp provenance)
  set(_file ${_script})
  if(_script STREQUAL "exit_codes")
    set(_file cli_exit_codes)
  endif()
  add_test(NAME golden_cli.${_script}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/${_file}.sh $<TARGET_FILE:ps1x> ${PROJECT_SOURCE_DIR})
  set_tests_properties(golden_cli.${_script} PROPERTIES LABELS golden TIMEOUT 120)
endforeach()
