# libFuzzer targets for every parser of untrusted input: shaders (Parse + Validate + MakePlan +
# Print), scene JSON, profile JSON, golden case files and images through OpenImageIO. Built only with
# -DPS1X_FUZZ=ON and clang; scripts/fuzz.sh configures such a build directory (it also passes
# -fsanitize=fuzzer-no-link,address,undefined for the libraries under test) and runs it.
if(NOT PS1X_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PS1X_FUZZ=ON needs clang (libFuzzer); configure with CMAKE_CXX_COMPILER=clang++ "
                      "or run scripts/fuzz.sh")
endif()
set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_executable(ps1x_fuzz_check fuzz_check.cpp)
target_link_libraries(ps1x_fuzz_check PRIVATE ps1x_validate ps1x_profile ps1x_asm ps1x_common ps1x_warnings)
target_compile_options(ps1x_fuzz_check PRIVATE ${_fuzz_flags})
target_link_options(ps1x_fuzz_check PRIVATE ${_fuzz_flags})

# One target per parser of untrusted input; scripts/fuzz.sh runs each for a share of the time.
foreach(_t scene:ps1x_scene profile:ps1x_profile golden_case:ps1x_golden image:ps1x_image)
  string(REPLACE ":" ";" _pair ${_t})
  list(GET _pair 0 _name)
  list(GET _pair 1 _lib)
  add_executable(ps1x_fuzz_${_name} fuzz_${_name}.cpp)
  target_link_libraries(ps1x_fuzz_${_name} PRIVATE ${_lib} ps1x_common ps1x_warnings)
  target_compile_options(ps1x_fuzz_${_name} PRIVATE ${_fuzz_flags})
  target_link_options(ps1x_fuzz_${_name} PRIVATE ${_fuzz_flags})
endforeach()
