// Loads each glTF mesh or scene file (.json) given and prints "ok" or its error, one line each:
// the program that gltf_trace_opens.sh runs under strace to see every file the readers open.
#include <cstdio>
#include <string_view>

#include "scenes/format/gltf_mesh.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/format/scene_loader.hpp"

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view name(argv[i]);
    try {
      if (name.size() > 5 && name.substr(name.size() - 5) == ".json") {
        graspsim::scenes::load_scene(argv[i]);
      } else {
        graspsim::scenes::load_gltf_mesh(argv[i]);
      }
      std::printf("ok %s\n", argv[i]);
    } catch (const graspsim::scenes::SceneError& e) {
      std::printf("refused %s\n", e.what());
    }
  }
  return 0;
}
