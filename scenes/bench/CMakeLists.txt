# graspsim::scene_bench: the benchmark library behind `graspsim bench` (README.md): the combined
# tick timed per stage, the benchmark scenes shared with bench/, the sweeps and their plots.
add_library(graspsim_scene_bench STATIC
  bench.cpp
  bench_scenes.cpp
  bench_sweep.cpp)
add_library(graspsim::scene_bench ALIAS graspsim_scene_bench)
target_include_directories(graspsim_scene_bench PUBLIC ${GRASPSIM_INCLUDE_ROOT})
target_link_libraries(graspsim_scene_bench
  PUBLIC graspsim::session graspsim::render nlohmann_json::nlohmann_json)
