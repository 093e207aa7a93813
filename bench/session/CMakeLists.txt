# The combined tick's benchmarks: each stage on the pinch, the whole tick on larger scenes.
graspsim_add_bench(NAME bench_session SOURCES stage_bench.cpp LIBS graspsim::scene_bench graspsim::program_registry)
target_include_directories(bench_session PRIVATE ${GRASPSIM_INCLUDE_ROOT})
# not a Google Benchmark: a fixed run for bench/session/count_instructions.sh
add_executable(session_ticks session_ticks.cpp)
target_include_directories(session_ticks PRIVATE ${GRASPSIM_INCLUDE_ROOT})
target_link_libraries(session_ticks PRIVATE graspsim::scene_bench graspsim::program_registry)
target_compile_definitions(session_ticks PRIVATE GRASPSIM_DATA_DIR="${GRASPSIM_DATA_DIR}")
