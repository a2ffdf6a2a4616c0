# Google Benchmark suite. Run: build/bench/grotto_bench (figures in docs/benchmarks.md).
add_executable(grotto_bench bench_batch.cpp bench_boolean.cpp bench_looping.cpp bench_navigation.cpp bench_overlap.cpp bench_pipeline.cpp bench_render.cpp
                            bench_scatter.cpp)
target_link_libraries(grotto_bench PRIVATE grotto_cli_core grotto_nodes benchmark::benchmark grotto_warnings)
target_compile_definitions(grotto_bench PRIVATE GROTTO_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
