cmake_minimum_required(VERSION 3.22)
project(ps1x VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(PS1X_FUZZ "Build the libFuzzer target (needs clang)" OFF)
option(PS1X_BENCH "Build the Google Benchmark harness" ON)

find_package(PkgConfig REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(glm REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(GTest REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)

# Warnings are on for project code only.
add_library(ps1x_warnings INTERFACE)
target_compile_options(ps1x_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wswitch)

# ps1x_module(NAME DEPS...): one static library per folder of src/, sources globbed,
# headers included by path from src/ (house rule 1).
function(ps1x_module name)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  list(FILTER _src EXCLUDE REGEX "_test\\.cpp$")
  add_library(ps1x_${name} STATIC ${_src})
  target_include_directories(ps1x_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_BINARY_DIR}/generated)
  target_link_libraries(ps1x_${name} PUBLIC ${ARGN} PRIVATE ps1x_warnings)
  target_compile_definitions(ps1x_${name} PUBLIC PS1X_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PS1X_VERSION="${PROJECT_VERSION}")
endfunction()

set(PS1X_GLSL_DIR ${PROJECT_SOURCE_DIR}/glsl)

# Modules in data-flow order. Each folder's CMakeLists.txt calls ps1x_module.
foreach(m common asm profile validate reference power image run gl codegen engine scene bench golden cli)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${m}/CMakeLists.txt)
    add_subdirectory(src/${m})
  endif()
endforeach()

enable_testing()
include(GoogleTest)
add_subdirectory(tests)

if(PS1X_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
