# render tests: the fingertip on the object's surface, frames identical across runs, the glTF
# read back by tinygltf, the live view in headless Chromium (skipped without it).
graspsim_add_test(NAME render_tests LABEL scenes
  SOURCES
    fingertip_surface_test.cpp
  LIBS graspsim::render graspsim::scenes)
