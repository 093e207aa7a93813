// glTF 2.0 triangle meshes for scene objects (tinygltf), and the solid check.
#include "scenes/format/gltf_mesh.hpp"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>

#include "contact/mesh.hpp"
#include "haptics/file_io.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/format/scene_loader.hpp"
#include "scenes/format/scene_loader_parts.hpp"

namespace graspsim::scenes {
namespace {

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw SceneError(file + ": " + what);
}

// External buffers go through the project's reader: regular files under the mesh limit only.
bool read_buffer(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
  try {
    const std::string bytes = haptics::read_regular_file(path, kMaxMeshFileBytes, "glTF buffer");
    out->assign(bytes.begin(), bytes.end());
    return true;
  } catch (const std::exception& e) {
    *err = e.what();
    return false;
  }
}
bool file_exists(const std::string& path, void*) { return std::filesystem::is_regular_file(path); }
std::string expand_path(const std::string& path, void*) { return path; }
bool refuse_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  *err = "writing is not supported";
  return false;
}
// Images are not decoded: objects are drawn in their scene colour.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

// The accessor `index` if it holds `count_per_element` numbers per element of an allowed
// component type and lies inside its buffer.
const tinygltf::Accessor& checked_accessor(const tinygltf::Model& m, int index, const std::string& file,
                                           const char* what, int type, std::initializer_list<int> components) {
  if (index < 0 || static_cast<std::size_t>(index) >= m.accessors.size()) fail(file, std::string("missing ") + what);
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(index)];
  if (a.type != type || a.sparse.isSparse || a.bufferView < 0 ||
      static_cast<std::size_t>(a.bufferView) >= m.bufferViews.size() ||
      std::find(components.begin(), components.end(), a.componentType) == components.end()) {
    fail(file, std::string(what) + " has a layout this reader does not take (sparse, or another component type)");
  }
  const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const int stride = a.ByteStride(v);
  if (stride <= 0 || v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= m.buffers.size()) {
    fail(file, std::string(what) + " has a bad buffer view");
  }
  const std::size_t element = static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType))) *
                              static_cast<std::size_t>(tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)));
  const std::size_t end = v.byteOffset + a.byteOffset +
                          (a.count == 0 ? 0 : (a.count - 1) * static_cast<std::size_t>(stride) + element);
  if (end > v.byteOffset + v.byteLength || end > m.buffers[static_cast<std::size_t>(v.buffer)].data.size()) {
    fail(file, std::string(what) + " runs past the end of its buffer (a truncated file?)");
  }
  return a;
}

// Component c of element i of an accessor checked above, as a double.
double component(const tinygltf::Model& m, const tinygltf::Accessor& a, std::size_t i, int c) {
  const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const std::size_t size = static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType)));
  const unsigned char* p = m.buffers[static_cast<std::size_t>(v.buffer)].data.data() + v.byteOffset + a.byteOffset +
                           i * static_cast<std::size_t>(a.ByteStride(v)) + static_cast<std::size_t>(c) * size;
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

glm::dmat4 node_matrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    glm::dmat4 t(1.0);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) t[c][r] = n.matrix[static_cast<std::size_t>(c * 4 + r)];
    return t;
  }
  glm::dmat4 t(1.0);
  if (n.translation.size() == 3) t[3] = glm::dvec4(n.translation[0], n.translation[1], n.translation[2], 1.0);
  glm::dmat4 r(1.0);
  if (n.rotation.size() == 4) {
    r = glm::mat4_cast(glm::normalize(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2])));
  }
  glm::dmat4 s(1.0);
  if (n.scale.size() == 3) s = glm::dmat4(glm::dvec4(n.scale[0], 0, 0, 0), glm::dvec4(0, n.scale[1], 0, 0), glm::dvec4(0, 0, n.scale[2], 0), glm::dvec4(0, 0, 0, 1));
  return t * r * s;
}

void append_primitive(const tinygltf::Model& m, const tinygltf::Primitive& p, const glm::dmat4& to_root,
                      const std::string& file, LoadedMesh& out) {
  if (p.mode != TINYGLTF_MODE_TRIANGLES) return;  // points and lines have no surface
  const auto position = p.attributes.find("POSITION");
  if (position == p.attributes.end()) fail(file, "a triangle primitive has no POSITION attribute");
  const tinygltf::Accessor& pa =
      checked_accessor(m, position->second, file, "the POSITION accessor", TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT});
  const auto first = static_cast<std::uint32_t>(out.vertices_m.size());
  if (pa.count > (std::size_t{1} << 28)) fail(file, "a primitive has more than 2^28 vertices");
  for (std::size_t i = 0; i < pa.count; ++i) {
    const glm::dvec4 x(component(m, pa, i, 0), component(m, pa, i, 1), component(m, pa, i, 2), 1.0);
    out.vertices_m.push_back(glm::dvec3(to_root * x));
  }
  std::vector<std::uint32_t> index;
  if (p.indices >= 0) {
    const tinygltf::Accessor& ia = checked_accessor(m, p.indices, file, "an index accessor", TINYGLTF_TYPE_SCALAR,
                                                    {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                                     TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
    for (std::size_t i = 0; i < ia.count; ++i) index.push_back(static_cast<std::uint32_t>(component(m, ia, i, 0)));
  } else {
    for (std::size_t i = 0; i < pa.count; ++i) index.push_back(static_cast<std::uint32_t>(i));
  }
  if (index.size() % 3 != 0) fail(file, "a triangle primitive's index count is not a multiple of 3");
  // a mirroring node transform turns the winding inside out
  const bool mirrored = glm::determinant(glm::dmat3(to_root)) < 0.0;
  for (std::size_t t = 0; t < index.size(); t += 3) {
    for (int k = 0; k < 3; ++k) {
      if (index[t + k] >= pa.count) fail(file, "triangle " + std::to_string(t / 3) + " indexes past the vertices");
    }
    const std::uint32_t a = first + index[t], b = first + index[t + 1], c = first + index[t + 2];
    out.triangles.push_back(mirrored ? std::array<std::uint32_t, 3>{a, c, b} : std::array<std::uint32_t, 3>{a, b, c});
  }
}

void append_node(const tinygltf::Model& m, int node, const glm::dmat4& parent, const std::string& file, LoadedMesh& out,
                 int depth) {
  if (node < 0 || static_cast<std::size_t>(node) >= m.nodes.size()) fail(file, "a scene names a node that does not exist");
  if (depth > 64) fail(file, "the node hierarchy is deeper than 64 levels (a cycle?)");
  const tinygltf::Node& n = m.nodes[static_cast<std::size_t>(node)];
  const glm::dmat4 to_root = parent * node_matrix(n);
  if (n.mesh >= 0) {
    if (static_cast<std::size_t>(n.mesh) >= m.meshes.size()) fail(file, "a node names a mesh that does not exist");
    for (const tinygltf::Primitive& p : m.meshes[static_cast<std::size_t>(n.mesh)].primitives) {
      append_primitive(m, p, to_root, file, out);
    }
  }
  for (const int child : n.children) append_node(m, child, to_root, file, out, depth + 1);
}

}  // namespace

LoadedMesh parse_gltf_mesh(std::span<const unsigned char> bytes, const std::string& file, const std::string& base_dir) {
  tinygltf::TinyGLTF gltf;
  gltf.SetFsCallbacks({&file_exists, &expand_path, &read_buffer, &refuse_write, nullptr});
  gltf.SetImageLoader(&skip_image, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  if (bytes.empty()) fail(file, "the mesh file is empty: expected a glTF 2.0 .glb or .gltf");
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  const bool ok = binary ? gltf.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()), base_dir)
                         : gltf.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                                    static_cast<unsigned>(bytes.size()), base_dir);
  if (!ok) {
    std::replace(err.begin(), err.end(), '\n', ' ');
    while (!err.empty() && err.back() == ' ') err.pop_back();
    fail(file, "not a readable glTF 2.0 file (" + (err.empty() ? std::string("no detail") : err) + ")");
  }
  LoadedMesh out;
  const int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
  if (!model.scenes.empty()) {
    if (static_cast<std::size_t>(scene) >= model.scenes.size()) fail(file, "the default scene does not exist");
    for (const int node : model.scenes[static_cast<std::size_t>(scene)].nodes) append_node(model, node, glm::dmat4(1.0), file, out, 0);
  } else {
    // no scene graph: every mesh as it is
    for (const tinygltf::Mesh& mesh : model.meshes)
      for (const tinygltf::Primitive& p : mesh.primitives) append_primitive(model, p, glm::dmat4(1.0), file, out);
  }
  if (out.triangles.empty()) fail(file, "the file holds no triangles (a mesh of TRIANGLES primitives is needed)");
  return out;
}

LoadedMesh load_gltf_mesh(const std::string& path) {
  const std::string bytes = loader::read_named_file(path, kMaxMeshFileBytes, "mesh file");
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  return parse_gltf_mesh({data, bytes.size()}, path, std::filesystem::path(path).parent_path().string());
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
  if (!contact::closed_surface(m)) {
    fail(file, "the mesh is not a closed surface (an edge is not shared by exactly two triangles wound opposite ways): "
               "close its holes and make the normals consistent in a modeller");
  }
  const double v = enclosed_volume_m3(mesh);
  if (v < 0.0) fail(file, "the mesh is wound inside out (its volume is negative): flip its normals");
  if (!(v > min_volume_m3)) fail(file, "the mesh encloses no volume (" + std::to_string(v) + " m^3): it is flat or degenerate");
}

}  // namespace graspsim::scenes
