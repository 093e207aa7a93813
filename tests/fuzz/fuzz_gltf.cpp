// libFuzzer harness: the glTF mesh reader of scene objects (parse_gltf_mesh) and the solid check.
#include <cstddef>
#include <cstdint>
#include <span>

#include "scenes/format/gltf_mesh.hpp"
#include "scenes/format/json_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace graspsim::scenes;
  try {
    const LoadedMesh mesh = parse_gltf_mesh(std::span<const unsigned char>(data, size), "fuzz.glb", "");
    for (const auto& t : mesh.triangles) {
      for (const std::uint32_t v : t) {
        if (v >= mesh.vertices_m.size()) __builtin_trap();  // every index the reader gives is in range
      }
    }
    require_solid_mesh(mesh, "fuzz.glb");
  } catch (const SceneError&) {
  }
  return 0;
}
