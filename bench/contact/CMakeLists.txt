graspsim_add_bench(NAME bench_contact SOURCES proxy_update_bench.cpp LIBS graspsim::contact)
# not a Google Benchmark: a fixed run for bench/contact/count_instructions.sh
add_executable(proxy_ticks proxy_ticks.cpp)
target_link_libraries(proxy_ticks PRIVATE graspsim::contact)
graspsim_add_bench(NAME bench_grasp_quality SOURCES grasp_quality_bench.cpp LIBS graspsim::grasp_quality)
