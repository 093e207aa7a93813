# render benchmarks: a frame of the paper's demo, its encodings, and the tick's tail with the
# renderer's thread on and off side by side.
graspsim_add_bench(NAME bench_render SOURCES bench_render.cpp LIBS graspsim::render graspsim::scene_bench)
target_include_directories(bench_render PRIVATE ${GRASPSIM_INCLUDE_ROOT})
