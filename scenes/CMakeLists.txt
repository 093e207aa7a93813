# graspsim::scenes joins the modules: scene files, the session of the combined tick, and the
# graspsim executable (its command line).
find_package(TinyGLTF CONFIG REQUIRED)

# The built-in default scene, the paper's demo, is compiled in from its scene files.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/examples/paper_demo_left.json GRASPSIM_DEMO_LEFT)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/examples/paper_demo_right.json GRASPSIM_DEMO_RIGHT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/examples/paper_demo_left.json ${CMAKE_CURRENT_SOURCE_DIR}/examples/paper_demo_right.json)
configure_file(default_scene.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp @ONLY)

add_library(graspsim_scenes STATIC
  json_reader.cpp
  gltf_mesh.cpp gltf_json.cpp gltf_files.cpp gltf_nodes.cpp
  scene_loader.cpp
  scene_loader_objects.cpp
  scene_loader_fingers.cpp
  scene_loader_check.cpp
  recording.cpp
  session_compile.cpp
  session_stages.cpp
  session_tick.cpp
  devices.cpp
  run.cpp
  check.cpp
  outputs.cpp
  program_registry.cpp
  process.cpp
  bench.cpp
  bench_scenes.cpp
  bench_sweep.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp)
add_library(graspsim::scenes ALIAS graspsim_scenes)
target_include_directories(graspsim_scenes PUBLIC ${GRASPSIM_INCLUDE_ROOT})
target_link_libraries(graspsim_scenes
  PUBLIC graspsim::sim graspsim::contact graspsim::avatar graspsim::haptics nlohmann_json::nlohmann_json glm::glm
  PRIVATE TinyGLTF::TinyGLTF)

# What a run shows (frames, video, plots, glTF, the live view) reads the session's snapshots.
add_subdirectory(render)

add_executable(graspsim main.cpp cli_hand.cpp cli_devices.cpp cli_run.cpp cli_bench.cpp
  # its operator new counts every call: graspsim bench reports the allocations per tick
  ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp)
target_link_libraries(graspsim PRIVATE graspsim::scenes graspsim::render CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(graspsim PRIVATE GRASPSIM_DATA_DIR="${GRASPSIM_DATA_DIR}")
# The program, not the haptics core, registers the hardware backends (program_registry.cpp).
if(TARGET graspsim::haptics_hw)
  target_link_libraries(graspsim_scenes PUBLIC graspsim::haptics_hw)
  set_source_files_properties(program_registry.cpp PROPERTIES COMPILE_DEFINITIONS GRASPSIM_HAVE_HW)
  target_compile_definitions(graspsim PRIVATE GRASPSIM_HAVE_HW)
endif()
