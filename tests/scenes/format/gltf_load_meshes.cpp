// Loads each glTF mesh given and prints "ok" or its error, one line each: the program that
// gltf_trace_opens.sh runs under strace to see every file the reader opens.
#include <cstdio>

#include "scenes/format/gltf_mesh.hpp"
#include "scenes/format/json_reader.hpp"

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    try {
      graspsim::scenes::load_gltf_mesh(argv[i]);
      std::printf("ok %s\n", argv[i]);
    } catch (const graspsim::scenes::SceneError& e) {
      std::printf("refused %s\n", e.what());
    }
  }
  return 0;
}
