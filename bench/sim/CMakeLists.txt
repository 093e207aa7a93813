# sim benchmarks: step time of resting boxes on a table and of a falling pile.
graspsim_add_bench(NAME bench_sim SOURCES step_bench.cpp LIBS graspsim::sim)
target_include_directories(bench_sim PRIVATE ${GRASPSIM_INCLUDE_ROOT})
