# `ps1x run` input contract: flag parsing (the run library) and procedural textures as unit
# tests, and end-to-end runs of the built ps1x binary.
if(TARGET ps1x_run)
  add_executable(ps1x_cli_options_test run_options_test.cpp procedural_test.cpp)
  target_link_libraries(ps1x_cli_options_test PRIVATE ps1x_run ps1x_image ps1x_common fmt::fmt
    GTest::gtest_main ps1x_warnings)
  gtest_discover_tests(ps1x_cli_options_test TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "PS1X_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

if(TARGET ps1x AND EXISTS ${PROJECT_SOURCE_DIR}/src/cli/cmd_run.cpp)
  add_executable(ps1x_cli_run_test run_cli_test.cpp)
  target_link_libraries(ps1x_cli_run_test PRIVATE ps1x_image ps1x_common nlohmann_json::nlohmann_json
    fmt::fmt GTest::gtest_main ps1x_warnings)
  target_compile_definitions(ps1x_cli_run_test PRIVATE PS1X_BINARY="$<TARGET_FILE:ps1x>")
  add_dependencies(ps1x_cli_run_test ps1x)
  gtest_discover_tests(ps1x_cli_run_test TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "PS1X_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
