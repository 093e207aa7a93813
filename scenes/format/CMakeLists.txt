# graspsim::scene_format: the scene file format (README.md): the description types, the JSON
# reader, the loader and its validation, glTF meshes, and the built-in paper demo.
find_package(TinyGLTF CONFIG REQUIRED)

# The built-in default scene, the paper's demo, is compiled in from its scene files.
set(examples ${PROJECT_SOURCE_DIR}/scenes/examples)
file(READ ${examples}/paper_demo_left.json GRASPSIM_DEMO_LEFT)
file(READ ${examples}/paper_demo_right.json GRASPSIM_DEMO_RIGHT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${examples}/paper_demo_left.json ${examples}/paper_demo_right.json)
configure_file(default_scene.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp @ONLY)

add_library(graspsim_scene_format STATIC
  json_reader.cpp
  gltf_mesh.cpp
  gltf_json.cpp
  gltf_files.cpp
  folder_paths.cpp
  gltf_nodes.cpp
  scene_loader.cpp
  scene_loader_objects.cpp
  scene_loader_fingers.cpp
  scene_loader_wrist.cpp
  scene_loader_check.cpp
  scene_loader_simulation.cpp
  expect_hash.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp)
add_library(graspsim::scene_format ALIAS graspsim_scene_format)
target_include_directories(graspsim_scene_format PUBLIC ${GRASPSIM_INCLUDE_ROOT})
target_link_libraries(graspsim_scene_format
  PUBLIC graspsim::sim graspsim::contact graspsim::haptics nlohmann_json::nlohmann_json glm::glm
  PRIVATE TinyGLTF::TinyGLTF)
