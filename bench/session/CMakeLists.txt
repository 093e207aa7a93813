# The combined tick's benchmarks: each stage on the pinch, the whole tick on larger scenes.
graspsim_add_bench(NAME bench_session SOURCES stage_bench.cpp LIBS graspsim::scenes)
target_include_directories(bench_session PRIVATE ${GRASPSIM_INCLUDE_ROOT})
