# Google Benchmark harness for engine internals (issue 7, item 4): built with PS1X_BENCH=ON so
# that it compiles in CI; not run there (timings are reported, never asserted).
add_executable(ps1x_engine_bench engine_bench.cpp phong_bench.cpp)
target_link_libraries(ps1x_engine_bench PRIVATE ps1x_bench ps1x_codegen ps1x_gl ps1x_engine
  benchmark::benchmark ps1x_warnings)
