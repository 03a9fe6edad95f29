# The speed-versus-error benchmark: method generators, error and banding measures,
# timing over the engines, and the JSON/CSV/table/chart reports behind `ps1x bench`.
set(_bench_deps ps1x_engine ps1x_power ps1x_validate ps1x_reference ps1x_asm ps1x_profile
  ps1x_common fmt::fmt nlohmann_json::nlohmann_json glm::glm)
if(TARGET ps1x_gl)
  list(APPEND _bench_deps ps1x_gl)
endif()
ps1x_module(bench ${_bench_deps})
if(TARGET ps1x_gl)
  target_compile_definitions(ps1x_bench PUBLIC PS1X_BENCH_HAS_GL=1)
endif()

# CI smoke test: the quick run completes and its JSON has the documented structure. Modules are
# added before the top level's enable_testing(), so enable it here for this folder's test.
enable_testing()
add_test(NAME bench.quick_smoke
  COMMAND ${CMAKE_COMMAND} -DPS1X=$<TARGET_FILE:ps1x> -P ${CMAKE_CURRENT_SOURCE_DIR}/quick_smoke.cmake)
set_tests_properties(bench.quick_smoke PROPERTIES TIMEOUT 180)
