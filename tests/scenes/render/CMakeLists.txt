# render tests: the fingertip on the object's surface, frames identical across runs, the glTF
# read back by tinygltf, the plots' scripts, the live view in headless Chromium (skipped without it).
find_package(TinyGLTF CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
graspsim_add_test(NAME render_tests LABEL scenes
  SOURCES
    fingertip_surface_test.cpp
    frames_test.cpp
    gltf_test.cpp
    plots_test.cpp
    live_view_test.cpp
    behind_test.cpp
  LIBS graspsim::render graspsim::scene_bench TinyGLTF::TinyGLTF PkgConfig::HTTPLIB)
target_compile_definitions(render_tests PRIVATE GRASPSIM_EXE="$<TARGET_FILE:graspsim>")
add_dependencies(render_tests graspsim)
