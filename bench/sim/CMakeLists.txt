# sim benchmarks: step times of resting objects and of a falling pile (step_bench.cpp).
graspsim_add_bench(NAME bench_sim SOURCES step_bench.cpp LIBS graspsim::sim)
target_include_directories(bench_sim PRIVATE ${GRASPSIM_INCLUDE_ROOT})
# not a Google Benchmark: a fixed run for bench/sim/count_instructions.sh
add_executable(step_ticks step_ticks.cpp)
target_link_libraries(step_ticks PRIVATE graspsim::sim)
target_include_directories(step_ticks PRIVATE ${GRASPSIM_INCLUDE_ROOT})
