graspsim_add_bench(NAME bench_contact SOURCES proxy_update_bench.cpp LIBS graspsim::contact)
