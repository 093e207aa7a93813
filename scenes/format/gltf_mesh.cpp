// glTF 2.0 triangle meshes for scene objects (tinygltf), and the solid check.
#include "scenes/format/gltf_mesh.hpp"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>

#include "contact/mesh.hpp"
#include "haptics/file_io.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/format/scene_loader.hpp"
#include "scenes/format/scene_loader_parts.hpp"
#include "scenes/format/gltf_files.hpp"
#include "scenes/format/gltf_json.hpp"
#include "scenes/format/gltf_nodes.hpp"

namespace graspsim::scenes {
namespace {

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw SceneError(file + ": " + what);
}

// tinygltf is given no buffers and no images (gltf_json.hpp): it must never touch the disk.
bool no_file(const std::string&, void*) { return false; }
std::string same_path(const std::string& path, void*) { return path; }
bool refuse_read(std::vector<unsigned char>*, std::string* err, const std::string&, void*) {
  *err = "files are read by graspsim, not tinygltf";
  return false;
}
bool refuse_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  *err = "writing is not supported";
  return false;
}
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

// The geometry of a parsed file, its buffers' bytes beside it.
struct Geometry {
  const tinygltf::Model& m;
  const std::vector<std::span<const unsigned char>>& buffers;
  const std::vector<bool>& sparse;
  const std::string& file;

  // The accessor `index`, of element `type` and one of `components`, if every element lies inside
  // its buffer view and the view inside its buffer. Each term is checked against what is left of
  // the buffer before the next is added, so no sum or product of the file's numbers can wrap.
  const tinygltf::Accessor& accessor(int index, const std::string& what, int type, std::initializer_list<int> components) const {
    if (index < 0 || static_cast<std::size_t>(index) >= m.accessors.size()) fail(file, what + " names an accessor that does not exist");
    const std::string place = "/accessors/" + std::to_string(index);
    const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(index)];
    if (a.type != type || sparse[static_cast<std::size_t>(index)] || a.bufferView < 0 ||
        std::find(components.begin(), components.end(), a.componentType) == components.end()) {
      fail(file, place + ": " + what + " has a layout this reader does not take (sparse, without a buffer view, or another type)");
    }
    if (static_cast<std::size_t>(a.bufferView) >= m.bufferViews.size()) fail(file, place + "/bufferView: names a buffer view that does not exist");
    const std::string view_place = "/bufferViews/" + std::to_string(a.bufferView);
    const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
    if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= buffers.size()) fail(file, view_place + "/buffer: names a buffer that does not exist");
    const std::uint64_t buffer_size = buffers[static_cast<std::size_t>(v.buffer)].size();
    if (v.byteOffset > buffer_size || v.byteLength > buffer_size - v.byteOffset) {
      fail(file, view_place + ": bytes " + std::to_string(v.byteOffset) + " + " + std::to_string(v.byteLength) + " run past the end of buffer " +
                     std::to_string(v.buffer) + " (" + std::to_string(buffer_size) + " bytes; a truncated file?)");
    }
    const std::uint64_t element = static_cast<std::uint64_t>(tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType))) *
                                  static_cast<std::uint64_t>(tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)));
    const std::uint64_t stride = v.byteStride == 0 ? element : v.byteStride;
    if (stride < element) fail(file, view_place + "/byteStride: " + std::to_string(stride) + " bytes, less than one element (" + std::to_string(element) + ")");
    if (a.count == 0) fail(file, place + "/count: 0 (a glTF accessor holds at least one element)");
    if (a.byteOffset > v.byteLength || element > v.byteLength - a.byteOffset ||
        a.count - 1 > (v.byteLength - a.byteOffset - element) / stride) {
      fail(file, place + ": " + std::to_string(a.count) + " elements of " + std::to_string(element) + " bytes every " + std::to_string(stride) +
                     " from byte " + std::to_string(a.byteOffset) + " run past the end of its buffer view (" + std::to_string(v.byteLength) +
                     " bytes; a truncated file?)");
    }
    return a;
  }

  // Component c of element i of an accessor checked above, as a double.
  double component(const tinygltf::Accessor& a, std::size_t i, int c) const {
    const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
    const std::size_t size = static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType)));
    const std::size_t stride = v.byteStride == 0 ? size * static_cast<std::size_t>(tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)))
                                                 : v.byteStride;
    const unsigned char* p = buffers[static_cast<std::size_t>(v.buffer)].data() + v.byteOffset + a.byteOffset + i * stride +
                             static_cast<std::size_t>(c) * size;
    switch (a.componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float f;
        std::memcpy(&f, p, 4);
        return f;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return *p;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        std::uint16_t s;
        std::memcpy(&s, p, 2);
        return s;
      }
      default: {
        std::uint32_t u;
        std::memcpy(&u, p, 4);
        return u;
      }
    }
  }

  // The POSITION and index accessors of a triangle primitive, checked (indices null: none).
  std::pair<const tinygltf::Accessor*, const tinygltf::Accessor*> triangle_accessors(const tinygltf::Primitive& p,
                                                                                     const std::string& place) const {
    const auto position = p.attributes.find("POSITION");
    if (position == p.attributes.end()) fail(file, place + ": a triangle primitive has no POSITION attribute");
    const tinygltf::Accessor* positions =
        &accessor(position->second, place + "/attributes/POSITION", TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT});
    if (p.indices < 0) return {positions, nullptr};
    return {positions, &accessor(p.indices, place + "/indices", TINYGLTF_TYPE_SCALAR,
                                 {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                  TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT})};
  }

  static std::uint64_t saturated_sum(std::uint64_t a, std::uint64_t b) { return b > UINT64_MAX - a ? UINT64_MAX : a + b; }

  // Refuses a file whose instances would add up to more than the reader's limits, from the
  // counts of their (checked) accessors, before a vertex is read.
  void require_within_limits(const std::vector<gltf::Instance>& instances) const {
    constexpr std::uint64_t kUnknown = UINT64_MAX;
    std::vector<std::pair<std::uint64_t, std::uint64_t>> per_mesh(m.meshes.size(), {kUnknown, kUnknown});
    std::uint64_t vertices = 0, triangles = 0;
    for (const gltf::Instance& i : instances) {
      auto& counts = per_mesh[static_cast<std::size_t>(i.mesh)];
      if (counts.first == kUnknown) {
        counts = {0, 0};
        const auto& primitives = m.meshes[static_cast<std::size_t>(i.mesh)].primitives;
        for (std::size_t k = 0; k < primitives.size(); ++k) {
          if (primitives[k].mode != TINYGLTF_MODE_TRIANGLES) continue;
          const auto [positions, indices] = triangle_accessors(primitives[k], primitive_place(i.mesh, k));
          counts.first = saturated_sum(counts.first, positions->count);
          counts.second = saturated_sum(counts.second, (indices ? indices->count : positions->count) / 3);
        }
      }
      vertices = saturated_sum(vertices, counts.first);
      triangles = saturated_sum(triangles, counts.second);
    }
    if (triangles > kMaxGltfTriangles || vertices > 3 * kMaxGltfTriangles) {
      fail(file, "the default scene's " + std::to_string(instances.size()) + " mesh instances add up to " + std::to_string(triangles) +
                     " triangles and " + std::to_string(vertices) + " vertices; at most " + std::to_string(kMaxGltfTriangles) +
                     " triangles and " + std::to_string(3 * kMaxGltfTriangles) + " vertices are read (simplify the mesh)");
    }
  }

  static std::string primitive_place(int mesh, std::size_t k) {
    return "/meshes/" + std::to_string(mesh) + "/primitives/" + std::to_string(k);
  }

  void append(const tinygltf::Primitive& p, const glm::dmat4& to_root, const std::string& place, LoadedMesh& out) const {
    if (p.mode != TINYGLTF_MODE_TRIANGLES) return;  // points and lines have no surface
    const auto [positions, indices] = triangle_accessors(p, place);
    const tinygltf::Accessor& pa = *positions;
    const auto first = static_cast<std::uint32_t>(out.vertices_m.size());
    for (std::size_t i = 0; i < pa.count; ++i) {
      const glm::dvec4 x(component(pa, i, 0), component(pa, i, 1), component(pa, i, 2), 1.0);
      out.vertices_m.push_back(glm::dvec3(to_root * x));
    }
    std::vector<std::uint32_t> index;
    if (indices) {
      for (std::size_t i = 0; i < indices->count; ++i) index.push_back(static_cast<std::uint32_t>(component(*indices, i, 0)));
    } else {
      for (std::size_t i = 0; i < pa.count; ++i) index.push_back(static_cast<std::uint32_t>(i));
    }
    if (index.size() % 3 != 0) fail(file, place + ": a triangle primitive's index count is not a multiple of 3");
    // a mirroring node transform turns the winding inside out
    const bool mirrored = glm::determinant(glm::dmat3(to_root)) < 0.0;
    for (std::size_t t = 0; t < index.size(); t += 3) {
      for (std::size_t k = 0; k < 3; ++k) {
        if (index[t + k] >= pa.count) fail(file, place + ": triangle " + std::to_string(t / 3) + " indexes past the vertices");
      }
      const std::uint32_t a = first + index[t], b = first + index[t + 1], c = first + index[t + 2];
      out.triangles.push_back(mirrored ? std::array<std::uint32_t, 3>{a, c, b} : std::array<std::uint32_t, 3>{a, b, c});
    }
  }
};

}  // namespace

LoadedMesh parse_gltf_mesh(std::span<const unsigned char> bytes, const std::string& file, const std::string& base_dir,
                           const GltfReadOptions& options) {
  if (bytes.empty()) fail(file, "the mesh file is empty: expected a glTF 2.0 .glb or .gltf");
  const gltf::Container container = gltf::split_container(bytes, file);
  const gltf::Reduced reduced = gltf::reduce_document(gltf::parse_gltf_json(container.json, file), container.binary, file);
  tinygltf::TinyGLTF gltf;
  gltf.SetFsCallbacks({&no_file, &same_path, &refuse_read, &refuse_write, nullptr});
  gltf.SetImageLoader(&skip_image, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  if (!gltf.LoadASCIIFromString(&model, &err, &warn, reduced.json_text.data(), static_cast<unsigned>(reduced.json_text.size()), "")) {
    std::replace(err.begin(), err.end(), '\n', ' ');
    while (!err.empty() && err.back() == ' ') err.pop_back();
    fail(file, "not a readable glTF 2.0 file (" + (err.empty() ? std::string("no detail") : gltf::excerpt(err, 200)) + ")");
  }
  gltf::BufferStore store(base_dir, file, options.on_open);
  const std::vector<std::span<const unsigned char>> buffers = store.load(reduced.buffers, container.bin);
  const Geometry g{model, buffers, reduced.sparse, file};
  const std::vector<gltf::Instance> instances = gltf::scene_instances(model, file);
  g.require_within_limits(instances);
  LoadedMesh out;
  for (const gltf::Instance& i : instances) {
    const auto& primitives = model.meshes[static_cast<std::size_t>(i.mesh)].primitives;
    for (std::size_t k = 0; k < primitives.size(); ++k) {
      g.append(primitives[k], i.to_root, Geometry::primitive_place(i.mesh, k), out);
    }
  }
  if (out.triangles.empty()) fail(file, "the file holds no triangles (a mesh of TRIANGLES primitives is needed)");
  return out;
}

LoadedMesh load_gltf_mesh(const std::string& path, const GltfReadOptions& options) {
  if (options.on_open) options.on_open(std::filesystem::path(path));
  const std::string bytes = loader::read_named_file(path, kMaxMeshFileBytes, "mesh file");
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  // a mesh named without a folder is in the current one: its files are found there, not anywhere
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  return parse_gltf_mesh({data, bytes.size()}, path, dir.empty() ? std::string(".") : dir.string(), options);
}

double enclosed_volume_m3(const LoadedMesh& mesh) {
  double six_v = 0.0;
  for (const auto& t : mesh.triangles) {
    six_v += glm::dot(mesh.vertices_m[t[0]], glm::cross(mesh.vertices_m[t[1]], mesh.vertices_m[t[2]]));
  }
  return six_v / 6.0;
}

void require_solid_mesh(const LoadedMesh& mesh, const std::string& file, double min_volume_m3) {
  contact::TriangleMesh m{mesh.vertices_m, mesh.triangles};
  try {
    contact::validate_mesh(m, file);
  } catch (const std::invalid_argument& e) {
    throw SceneError(e.what());
  }
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const glm::dvec3& x : mesh.vertices_m) {
    lo = glm::min(lo, x);
    hi = glm::max(hi, x);
  }
  const glm::dvec3 extent = hi - lo;
  const double largest = std::max({extent.x, extent.y, extent.z});
  if (!(largest >= kMinMeshExtentM && largest <= kMaxMeshExtentM)) {
    char size[32];
    std::snprintf(size, sizeof size, "%.6g", largest);
    fail(file, std::string("the mesh is ") + size + " m across once scaled, outside the 1e-5 to 10 m of a shape's size "
               "(a mesh in millimetres needs \"scale\": 0.001)");
  }
  if (!contact::closed_surface(m)) {
    fail(file, "the mesh is not a closed surface (an edge is not shared by exactly two triangles wound opposite ways): "
               "close its holes and make the normals consistent in a modeller");
  }
  const double v = enclosed_volume_m3(mesh);
  if (v < 0.0) fail(file, "the mesh is wound inside out (its volume is negative): flip its normals");
  if (!(v > min_volume_m3)) fail(file, "the mesh encloses no volume (" + std::to_string(v) + " m^3): it is flat or degenerate");
}

}  // namespace graspsim::scenes
