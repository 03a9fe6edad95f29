# Unit tests live beside their module as src/<module>/*_test.cpp (pbrt-v4 style); each module's
# tests form one executable ps1x_<module>_test, discovered by CTest with a "<module>." prefix.
# Tests that need more than one module, or the CLI, live in tests/<area>/ with their own CMakeLists.
function(ps1x_module_tests name)
  file(GLOB _tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*_test.cpp)
  if(_tests)
    add_executable(ps1x_${name}_test ${_tests})
    target_link_libraries(ps1x_${name}_test PRIVATE ps1x_${name} ${ARGN} GTest::gtest_main ps1x_warnings)
    gtest_discover_tests(ps1x_${name}_test TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "PS1X_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endif()
endfunction()

foreach(m common asm profile validate reference power image run gl codegen engine scene bench golden cli)
  if(TARGET ps1x_${m})
    ps1x_module_tests(${m})
  endif()
endforeach()

file(GLOB _areas LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(a ${_areas})
  if(IS_DIRECTORY ${a} AND EXISTS ${a}/CMakeLists.txt)
    add_subdirectory(${a})
  endif()
endforeach()
