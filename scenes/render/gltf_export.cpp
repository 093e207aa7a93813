// Writing the animated glTF: one binary buffer, one accessor per array, nodes, a skin, samplers.
#include "scenes/render/gltf_export.hpp"

#include <cmath>
#include <cstring>

#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "scenes/render/geometry.hpp"
#include "scenes/render/renderer.hpp"

namespace graspsim::render {
namespace {

using Json = nlohmann::ordered_json;

// glTF's component types and targets
constexpr int kUnsignedByte = 5121, kUnsignedInt = 5125, kFloat = 5126;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

// sRGB to linear, as glTF's base colours are linear (IEC 61966-2-1)
double linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

class Builder {
 public:
  Json doc = {{"asset", {{"version", "2.0"}, {"generator", "graspsim"}}}};

  // floats, count elements of `type` (SCALAR, VEC3, VEC4, MAT4); min and max when asked
  int floats(const std::vector<float>& v, const char* type, int per, int target, bool bounds) {
    Json a = accessor(view(v.data(), v.size() * sizeof(float), target), kFloat, v.size() / static_cast<std::size_t>(per), type);
    if (bounds) {
      Json lo = Json::array(), hi = Json::array();
      for (int c = 0; c < per; ++c) {
        float mn = v[static_cast<std::size_t>(c)], mx = mn;
        for (std::size_t i = static_cast<std::size_t>(c); i < v.size(); i += static_cast<std::size_t>(per)) mn = std::min(mn, v[i]), mx = std::max(mx, v[i]);
        lo.push_back(mn);
        hi.push_back(mx);
      }
      a["min"] = lo;
      a["max"] = hi;
    }
    return add("accessors", a);
  }
  int indices(const std::vector<std::uint32_t>& v) {
    return add("accessors", accessor(view(v.data(), v.size() * 4, kElementArrayBuffer), kUnsignedInt, v.size(), "SCALAR"));
  }
  int bytes4(const std::vector<std::uint8_t>& v) {
    return add("accessors", accessor(view(v.data(), v.size(), kArrayBuffer), kUnsignedByte, v.size() / 4, "VEC4"));
  }
  int add(const char* array, Json item) {
    Json& a = doc[array];
    if (a.is_null()) a = Json::array();
    a.push_back(std::move(item));
    return static_cast<int>(a.size()) - 1;
  }
  std::string bin;

 private:
  int view(const void* data, std::size_t size, int target) {
    while (bin.size() % 4 != 0) bin.push_back('\0');
    Json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", size}};
    if (target != 0) v["target"] = target;
    bin.append(static_cast<const char*>(data), size);
    return add("bufferViews", v);
  }
  static Json accessor(int view, int component, std::size_t count, const char* type) {
    return {{"bufferView", view}, {"componentType", component}, {"count", count}, {"type", type}};
  }
};

void push3(std::vector<float>& out, const glm::dvec3& v) {
  out.push_back(static_cast<float>(v.x));
  out.push_back(static_cast<float>(v.y));
  out.push_back(static_cast<float>(v.z));
}

// glTF quaternions are (x, y, z, w); a track keeps one hemisphere so that interpolation takes the short way
void push_quat(std::vector<float>& out, glm::dquat q, glm::dquat& previous, bool first) {
  if (!first && glm::dot(q, previous) < 0.0) q = -q;
  previous = q;
  for (const double c : {q.x, q.y, q.z, q.w}) out.push_back(static_cast<float>(c));
}

Json trs(const glm::dvec3& t, const glm::dquat& q) {
  return {{"translation", {t.x, t.y, t.z}}, {"rotation", {q.x, q.y, q.z, q.w}}};
}

Json primitive(const Json& attributes, int indices, int material) {
  return Json::array({Json{{"attributes", attributes}, {"indices", indices}, {"material", material}}});
}

int add_mesh(Builder& b, const std::string& name, const DrawMesh& m, const std::array<double, 3>& srgb) {
  std::vector<float> p, n;
  for (const glm::vec3& v : m.positions) p.insert(p.end(), {v.x, v.y, v.z});
  for (const glm::vec3& v : m.normals) n.insert(n.end(), {v.x, v.y, v.z});
  const int material = b.add("materials", {{"name", name},
                                           {"pbrMetallicRoughness",
                                            {{"baseColorFactor", {linear(srgb[0]), linear(srgb[1]), linear(srgb[2]), 1.0}},
                                             {"metallicFactor", 0.0},
                                             {"roughnessFactor", 0.6}}}});
  Json attributes = {{"POSITION", b.floats(p, "VEC3", 3, kArrayBuffer, true)}, {"NORMAL", b.floats(n, "VEC3", 3, kArrayBuffer, false)}};
  const int index = b.indices(m.indices);
  return b.add("meshes", {{"name", name}, {"primitives", primitive(attributes, index, material)}});
}

// a node's rotation and translation tracks, one keyframe per sample
struct Track {
  int node = 0;
  std::vector<float> translation, rotation;
  glm::dquat previous{1.0, 0.0, 0.0, 0.0};
  void add(const glm::dvec3& t, const glm::dquat& q) {
    push3(translation, t);
    push_quat(rotation, q, previous, rotation.empty());
  }
};

// the pose of frame b relative to frame a: a^-1 b
avatar::Pose relative(const avatar::Pose& a, const avatar::Pose& b) {
  const glm::dquat inv = glm::conjugate(a.orientation);
  return {inv * (b.position_m - a.position_m), glm::normalize(inv * b.orientation)};
}

// each slot's parent in the joint tree: a finger's first bone hangs from the palm, each next bone from the one before
int parent_slot(int slot) { return slot % avatar::kBonesPerFinger == 0 ? avatar::kPalmSlot : slot - 1; }

std::string joint_name(int slot) {
  static constexpr const char* kBones[] = {"metacarpal", "proximal", "intermediate", "distal"};
  if (slot == avatar::kPalmSlot) return "palm";
  return std::string(scenes::kFingerNames[static_cast<std::size_t>(slot / avatar::kBonesPerFinger)]) + "_" + kBones[slot % avatar::kBonesPerFinger];
}


}  // namespace

std::string gltf_document(const scenes::SessionModel& model, const std::vector<scenes::Snapshot>& all, bool binary) {
  std::vector<const scenes::Snapshot*> samples;
  for (const scenes::Snapshot& s : all)
    if (samples.empty() || s.time_s > samples.back()->time_s) samples.push_back(&s);
  if (samples.empty()) throw RenderError("--gltf: the run showed no frame to animate");

  Builder b;
  Json scene_nodes = Json::array();
  std::vector<Track> tracks;
  std::vector<float> times;
  for (const scenes::Snapshot* s : samples) times.push_back(static_cast<float>(s->time_s));

  // the objects
  for (std::size_t i = 0; i < model.scene.objects.size(); ++i) {
    const scenes::SceneObject& o = model.scene.objects[i];
    const int mesh = add_mesh(b, o.name, object_mesh(o, model.sim.body(static_cast<sim::BodyId>(i))), o.colour);
    Json node = trs(samples.front()->object_position_m[i], samples.front()->object_orientation[i]);
    node["name"] = o.name;
    node["mesh"] = mesh;
    const int id = b.add("nodes", node);
    scene_nodes.push_back(id);
    if (o.motion == scenes::Motion::static_body) continue;
    Track t{id, {}, {}, {}};
    for (const scenes::Snapshot* s : samples) t.add(s->object_position_m[i], s->object_orientation[i]);
    tracks.push_back(std::move(t));
  }

  // the hand: joints per slot, the skinned mesh, the skin
  if (model.hand_mesh && samples.front()->has_hand) {
    const avatar::HandMesh& h = *model.hand_mesh;
    std::vector<avatar::BonePoses> poses(samples.size());
    for (std::size_t k = 0; k < samples.size(); ++k) {
      avatar::JointVector q;
      for (int j = 0; j < avatar::kJointCount; ++j) q[j] = samples[k]->joint_angles_rad[static_cast<std::size_t>(j)];
      avatar::bone_poses(h.skeleton, q, poses[k]);
    }
    const auto local = [&](std::size_t k, int slot) -> avatar::Pose {
      if (slot == avatar::kPalmSlot) return samples[k]->wrist;
      const avatar::Pose& own = poses[k][static_cast<std::size_t>(slot)];
      const int parent = parent_slot(slot);
      return parent == avatar::kPalmSlot ? own : relative(poses[k][static_cast<std::size_t>(parent)], own);
    };
    const int first_joint = static_cast<int>(b.doc["nodes"].size());
    for (int slot = 0; slot < avatar::kSkinSlots; ++slot) {
      const avatar::Pose p = local(0, slot);
      Json node = trs(p.position_m, p.orientation);
      node["name"] = joint_name(slot);
      b.add("nodes", node);
      Track t{first_joint + slot, {}, {}, {}};
      for (std::size_t k = 0; k < samples.size(); ++k) {
        const avatar::Pose lk = local(k, slot);
        t.add(lk.position_m, lk.orientation);
      }
      tracks.push_back(std::move(t));
    }
    for (int slot = 0; slot < avatar::kPalmSlot; ++slot) {
      Json& parent = b.doc["nodes"][static_cast<std::size_t>(first_joint + parent_slot(slot))];
      if (!parent.contains("children")) parent["children"] = Json::array();
      parent["children"].push_back(first_joint + slot);
    }
    scene_nodes.push_back(first_joint + avatar::kPalmSlot);

    std::vector<float> p, n, w, ibm;
    std::vector<std::uint8_t> j;
    for (const glm::dvec3& v : h.rest_positions_m) push3(p, v);
    for (const glm::dvec3& v : h.rest_normals) push3(n, v);
    for (std::size_t v = 0; v < h.vertex_slots.size(); ++v)
      for (std::size_t c = 0; c < 4; ++c) {
        j.push_back(h.vertex_weights[v][c] != 0.0 ? h.vertex_slots[v][c] : 0);
        w.push_back(static_cast<float>(h.vertex_weights[v][c]));
      }
    for (const glm::dmat4& m : h.rest_inverse)
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) ibm.push_back(static_cast<float>(m[c][r]));
    Json joints = Json::array();
    for (int slot = 0; slot < avatar::kSkinSlots; ++slot) joints.push_back(first_joint + slot);
    const int skin = b.add("skins", {{"name", "hand"},
                                     {"inverseBindMatrices", b.floats(ibm, "MAT4", 16, 0, false)},
                                     {"skeleton", first_joint + avatar::kPalmSlot},
                                     {"joints", joints}});
    const int material = b.add("materials", {{"name", "skin"},
                                             {"pbrMetallicRoughness",
                                              {{"baseColorFactor", {linear(0.88), linear(0.66), linear(0.54), 1.0}},
                                               {"metallicFactor", 0.0},
                                               {"roughnessFactor", 0.7}}}});
    Json attributes = {{"POSITION", b.floats(p, "VEC3", 3, kArrayBuffer, true)},
                       {"NORMAL", b.floats(n, "VEC3", 3, kArrayBuffer, false)},
                       {"JOINTS_0", b.bytes4(j)},
                       {"WEIGHTS_0", b.floats(w, "VEC4", 4, kArrayBuffer, false)}};
    const int index = b.indices(h.triangles);
    const int mesh = b.add("meshes", {{"name", "hand"}, {"primitives", primitive(attributes, index, material)}});
    scene_nodes.push_back(b.add("nodes", {{"name", "hand"}, {"mesh", mesh}, {"skin", skin}}));
  }

  // the animation: every track shares the one time line
  const int input = b.floats(times, "SCALAR", 1, 0, true);
  Json samplers = Json::array(), channels = Json::array();
  for (const Track& t : tracks) {
    const std::pair<const char*, const std::vector<float>*> paths[] = {{"translation", &t.translation}, {"rotation", &t.rotation}};
    for (const auto& [path, values] : paths) {
      const bool vec3 = std::strcmp(path, "translation") == 0;
      samplers.push_back({{"input", input}, {"interpolation", "LINEAR"}, {"output", b.floats(*values, vec3 ? "VEC3" : "VEC4", vec3 ? 3 : 4, 0, false)}});
      channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", t.node}, {"path", path}}}});
    }
  }
  if (!tracks.empty()) b.add("animations", {{"name", model.scene.name.empty() ? "run" : model.scene.name}, {"samplers", samplers}, {"channels", channels}});
  b.add("scenes", {{"name", model.scene.name}, {"nodes", scene_nodes}});
  b.doc["scene"] = 0;
  while (b.bin.size() % 4 != 0) b.bin.push_back('\0');

  if (!binary) {
    static constexpr char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string uri = "data:application/octet-stream;base64,";
    const auto* u = reinterpret_cast<const unsigned char*>(b.bin.data());
    for (std::size_t i = 0; i < b.bin.size(); i += 3) {
      const std::uint32_t v = (u[i] << 16) | (i + 1 < b.bin.size() ? u[i + 1] << 8 : 0) | (i + 2 < b.bin.size() ? u[i + 2] : 0);
      uri += kBase64[(v >> 18) & 63];
      uri += kBase64[(v >> 12) & 63];
      uri += i + 1 < b.bin.size() ? kBase64[(v >> 6) & 63] : '=';
      uri += i + 2 < b.bin.size() ? kBase64[v & 63] : '=';
    }
    b.add("buffers", {{"byteLength", b.bin.size()}, {"uri", uri}});
    return b.doc.dump(1) + "\n";
  }
  b.add("buffers", {{"byteLength", b.bin.size()}});
  std::string json = b.doc.dump();
  while (json.size() % 4 != 0) json.push_back(' ');
  // GLB: a 12-byte header, the JSON chunk, the BIN chunk, little-endian
  std::string out;
  const auto u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  };
  out += "glTF";
  u32(2);
  u32(static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + b.bin.size()));
  u32(static_cast<std::uint32_t>(json.size()));
  out += "JSON";
  out += json;
  u32(static_cast<std::uint32_t>(b.bin.size()));
  out.append("BIN\0", 4);
  out += b.bin;
  return out;
}

}  // namespace graspsim::render
