# Google Benchmark harness for engine internals: built with PS1X_BENCH=ON so
# that it compiles in CI; not run there (timings are reported, never asserted).
add_executable(ps1x_engine_bench engine_bench.cpp phong_bench.cpp)
target_link_libraries(ps1x_engine_bench PRIVATE ps1x_bench ps1x_codegen ps1x_gl ps1x_engine
  benchmark::benchmark ps1x_warnings)

# The scene benchmark (Figure 12 on every engine against a native-float render of the same scene,
# time by phase): a plain program that prints medians and ratios measured in one run.
add_executable(ps1x_scene_bench scene_bench.cpp)
target_link_libraries(ps1x_scene_bench PRIVATE ps1x_scene ps1x_engine ps1x_gl CLI11::CLI11
  nlohmann_json::nlohmann_json fmt::fmt ps1x_warnings)
target_compile_definitions(ps1x_scene_bench PRIVATE PS1X_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
