// Compiling a scene once (MuJoCo's mj_compile): sim's bodies with their hulls, contact's meshes
// and BVHs, the hand model, the device maps and paths the tick reads, the recording's columns;
// once, before the first tick.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "avatar/hand_model.hpp"
#include "avatar/synergies.hpp"
#include "contact/contact_model.hpp"
#include "haptics/file_io.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/format/quantities.hpp"
#include "scenes/session/session.hpp"
#include "scenes/session/grasp_columns.hpp"
#include "scenes/session/session_stages.hpp"

namespace graspsim::scenes {
namespace {

constexpr std::size_t kMaxSynergyFileBytes = 1 << 20;
constexpr std::size_t kMaxHandMeshBytes = std::size_t{64} << 20;

sim::Material sim_material(const SceneMaterial& m) {
  sim::Material out;
  out.static_friction = m.static_friction;
  out.dynamic_friction = m.dynamic_friction;
  out.restitution = m.restitution;
  out.rolling_friction_m = m.rolling_friction_m;
  out.torsional_friction_m = m.torsional_friction_m;
  return out;
}

struct ShapeToSim {
  sim::ShapeSettings operator()(const SphereShape& s) const { return s; }
  sim::ShapeSettings operator()(const BoxShape& s) const { return s; }
  sim::ShapeSettings operator()(const CapsuleShape& s) const { return s; }
  sim::ShapeSettings operator()(const HullShape& s) const { return s; }
  sim::ShapeSettings operator()(const PlaneShape& s) const { return sim::HalfSpaceSettings{s.half_size_m}; }
  // a mesh's dynamics: its convex parts when the scene gives them, else its hull
  sim::ShapeSettings operator()(const MeshShape& s) const {
    if (s.convex_parts_m.empty()) return sim::ConvexHullSettings{s.vertices_m};
    sim::CompoundSettings c;
    for (const auto& part : s.convex_parts_m) c.parts.push_back(sim::ConvexHullSettings{part});
    return c;
  }
};

std::string object_where(const SceneDescription& scene, std::size_t i) {
  return scene.file + ": /objects/" + std::to_string(i) + " (\"" + scene.objects[i].name + "\")";
}

sim::Model build_bodies(const SceneDescription& scene) {
  sim::WorldSettings world;
  world.gravity_m_per_s2 = scene.gravity_m_per_s2;
  world.dt_s = scene.time_step_s;
  const SimulationSettings& settings = scene.simulation;
  world.contact_solver = settings.contact_solver;
  world.velocity_iterations = settings.velocity_iterations;
  world.position_iterations = settings.position_iterations;
  world.substeps = settings.substeps;
  world.soft_iterations = settings.soft_iterations;
  world.relax_iterations = settings.relax_iterations;
  world.static_friction_speed_m_per_s = settings.static_friction_speed_m_per_s;
  sim::ModelBuilder builder(world);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    sim::BodySettings b;
    b.name = o.name;
    b.shape = std::visit(ShapeToSim{}, o.shape);
    b.motion = o.motion == Motion::dynamic     ? sim::MotionType::dynamic
               : o.motion == Motion::kinematic ? sim::MotionType::kinematic
                                               : sim::MotionType::static_body;
    b.pose = o.pose;
    b.linear_velocity_m_per_s = o.velocity_m_per_s;
    b.angular_velocity_rad_per_s = o.angular_velocity_rad_per_s;
    b.density_kg_per_m3 = o.density_kg_per_m3;
    b.mass_kg = o.mass_kg;
    b.material = sim_material(scene.materials[o.material]);
    try {
      builder.add_body(b);
    } catch (const std::invalid_argument& e) {
      throw SceneError(object_where(scene, i) + ": " + e.what());
    }
  }
  return builder.build();
}

contact::FingerSettings contact_finger(const SceneDescription& scene, const FingerDescription& f, std::uint32_t material) {
  contact::FingerSettings out;
  out.radius_m = f.radius_m;
  out.stiffness_n_per_m = f.stiffness_n_per_m;
  out.damping_ns_per_m = f.damping_ns_per_m;
  out.hysteresis = f.hysteresis;
  out.material = material;
  const TorsionPatch& patch = scene.materials[f.material].patch;
  out.soft.pressure = patch.pressure == TorsionPatch::Pressure::hertz ? contact::PatchPressure::hertz : contact::PatchPressure::uniform;
  out.soft.patch_coefficient = patch.coefficient;
  out.soft.patch_exponent = patch.exponent;
  out.soft.torsional_stiffness_n_m_per_rad = f.torsional_stiffness_n_m_per_rad;
  out.soft.torsional_damping_n_m_s_per_rad = f.torsional_damping_n_m_s_per_rad;
  out.soft.limit_curve = f.limit_curve;
  return out;
}

std::unique_ptr<contact::ContactModel> build_contact(const SceneDescription& scene, const sim::Model& sim) {
  std::vector<contact::FingerSettings> fingers;
  std::vector<contact::Material> finger_materials;
  for (std::size_t i = 0; i < scene.fingers.size(); ++i) {
    const FingerDescription& f = scene.fingers[i];
    fingers.push_back(contact_finger(scene, f, static_cast<std::uint32_t>(i)));
    const SceneMaterial& m = scene.materials[f.material];
    finger_materials.push_back({m.static_friction, m.dynamic_friction});
  }
  contact::ContactModelSettings settings = contact::contact_settings_from_sim(sim, fingers, finger_materials);
  // a glTF object is touched on its own triangles, concave or not, carried into sim's body frame
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const auto* mesh = std::get_if<MeshShape>(&scene.objects[i].shape);
    if (mesh == nullptr) continue;
    const sim::Pose& in_body = sim.body(static_cast<sim::BodyId>(i)).shape_in_body;
    contact::TriangleMesh touched{mesh->vertices_m, mesh->triangles};
    for (glm::dvec3& v : touched.vertices_m) v = in_body.position_m + in_body.orientation * v;
    settings.meshes[settings.body_mesh[i]] = std::move(touched);
  }
  try {
    return std::make_unique<contact::ContactModel>(std::move(settings));
  } catch (const std::invalid_argument& e) {
    throw SceneError(scene.file + ": " + e.what());
  }
}

avatar::HandModel build_hand(const HandDescription& h, const CompileOptions& options, const std::string& file) {
  avatar::SynergyData data;
  try {
    const std::string path = options.data_dir + "/hand/santello_synergies.csv";
    data = avatar::parse_synergy_csv(haptics::read_regular_file(path, kMaxSynergyFileBytes, "synergy file"), path);
  } catch (const std::invalid_argument& e) {
    throw SceneError(std::string(e.what()) + " (the hand data of " + file + ")");
  }
  avatar::HandSize size;
  size.scale = h.scale;
  size.thumb_distal_m = h.thumb_distal_m;
  size.index_distal_m = h.index_distal_m;
  avatar::HandModel m = avatar::build_hand_model(h.side == HandDescription::Side::left ? avatar::Side::left : avatar::Side::right,
                                                 h.synergies, data, size);
  avatar::ControllerGains& g = m.gains;
  if (h.spring_n_per_m) g.spring_n_per_m = *h.spring_n_per_m;
  if (h.synergy_gain_rad_per_n_m) g.synergy_gain_rad_per_n_m = *h.synergy_gain_rad_per_n_m;
  if (h.damping_m2_per_rad2) g.damping_m2_per_rad2 = *h.damping_m2_per_rad2;
  if (h.posture_stiffness_n_m_per_rad) g.posture_stiffness_n_m_per_rad = *h.posture_stiffness_n_m_per_rad;
  if (h.wrist_gain_m_per_n) g.wrist_gain_m_per_n = *h.wrist_gain_m_per_n;
  if (h.max_stretch_m) g.max_stretch_m = *h.max_stretch_m;
  if (h.wrist_rotation_gain_rad_per_n_m) g.wrist_rotation_gain_rad_per_n_m = *h.wrist_rotation_gain_rad_per_n_m;
  if (h.wrist_rotation_stiffness_n_m_per_rad) g.wrist_rotation_stiffness_n_m_per_rad = *h.wrist_rotation_stiffness_n_m_per_rad;
  constexpr double rad = std::numbers::pi / 180.0;
  if (h.wrist_flexion_deg) g.wrist_range.flexion_rad = *h.wrist_flexion_deg * rad;
  if (h.wrist_deviation_deg) g.wrist_range.deviation_rad = *h.wrist_deviation_deg * rad;
  if (h.wrist_twist_min_deg) g.wrist_range.twist_min_rad = *h.wrist_twist_min_deg * rad;
  if (h.wrist_twist_max_deg) g.wrist_range.twist_max_rad = *h.wrist_twist_max_deg * rad;
  m.palm_orientation = h.wrist.orientation;
  return m;
}

// The WebXR hand of the model's side, fitted to it; each haptic finger tracks its pad less the
// proxy radius, so that the drawn fingertip rests on what the proxy touches.
avatar::HandMesh build_hand_mesh(const SceneDescription& scene, avatar::HandModel& hand, const CompileOptions& options) {
  const std::string path = options.data_dir + "/hand/webxr-generic-hand/" + (hand.side == avatar::Side::left ? "left" : "right") + ".glb";
  avatar::HandMesh mesh;
  try {
    mesh = avatar::load_hand_mesh(haptics::read_regular_file(path, kMaxHandMeshBytes, "hand mesh"), path, hand);
  } catch (const std::invalid_argument& e) {
    throw SceneError(std::string(e.what()) + " (the hand of " + scene.file + ")");
  }
  for (const FingerDescription& f : scene.fingers) {
    // a recorded tracked hand's joint is a bone's end (its tip the distal phalanx's), as the
    // chain's tip is, not a proxy resting on the pad: it keeps the chain's tip
    if (f.device.backend == "tracked_hand") continue;
    const avatar::FingerPad& pad = mesh.pads[static_cast<std::size_t>(f.finger)];
    hand.tracked_point_m[static_cast<std::size_t>(f.finger)] = pad.point_m - f.radius_m * pad.normal;
  }
  return mesh;
}

// the wrist in the palm frame and the synergy coordinates the scene starts from; a start z whose
// posture leaves a joint's range is refused: the first tick would clamp it and the hand jump
avatar::HandState start_posture(const HandDescription& h, const avatar::HandModel& hand, const std::string& file) {
  avatar::HandState state = avatar::mean_state(hand, h.wrist.position_m);
  if (!h.start_z.empty()) {
    for (int k = 0; k < hand.synergy_count; ++k) state.z[k] = h.start_z[static_cast<std::size_t>(k)];
    state.q = avatar::synergy_posture(hand, state.z);
    constexpr double kSlackRad = 1e-9;  // the rounding of q_m + S z, not a posture
    for (int j = 0; j < avatar::kJointCount; ++j) {
      const double q = state.q[j], lo = hand.limits.lower_rad[j], hi = hand.limits.upper_rad[j];
      if (q >= lo - kSlackRad && q <= hi + kSlackRad) continue;
      constexpr double kDeg = 180.0 / std::numbers::pi;
      char where[200];
      std::snprintf(where, sizeof where, "%.2f deg, outside its range %.2f to %.2f deg", q * kDeg, lo * kDeg, hi * kDeg);
      throw SceneError(file + ": /hand/start/z puts joint " + std::string(avatar::joint_name(j)) + " at " + where +
                       "; choose z inside the ranges (graspsim hand pose --z=... prints the posture and its clamped joints)");
    }
  }
  return state;
}

std::vector<std::string> columns_of(const SceneDescription& scene, std::size_t& object_columns, std::size_t& contact_columns,
                                    std::size_t& segment_columns) {
  std::vector<std::string> out{"t_s"};
  for (const FingerDescription& f : scene.fingers) {
    for (const QuantityInfo& q : kFingerQuantities) out.push_back(std::string(kFingerNames[static_cast<std::size_t>(f.finger)]) + "." + std::string(q.name));
  }
  object_columns = out.size();
  for (const SceneObject& o : scene.objects) {
    for (const QuantityInfo& q : kObjectQuantities) out.push_back(o.name + "." + std::string(q.name));
  }
  contact_columns = out.size();
  for (const RecordedContact& p : scene.outputs.contacts) {
    const std::string pair = scene.objects[p.a].name + "/" + scene.objects[p.b].name;
    for (const QuantityInfo& q : kContactQuantities) out.push_back(pair + "." + std::string(q.name));
  }
  append_grasp_columns(scene, out);
  segment_columns = out.size();
  if (scene.hand && scene.hand->whole_hand_contact) {
    for (int s = 0; s < avatar::kSkinSlots; ++s) {
      if (!recorded_segment(s)) continue;
      for (const QuantityInfo& q : kSegmentQuantities) out.push_back("hand." + avatar::segment_name(s) + "." + std::string(q.name));
    }
    for (const SceneObject& o : scene.objects)
      for (const QuantityInfo& q : kHandObjectQuantities) out.push_back(o.name + "." + std::string(q.name));
  }
  return out;
}

// The whole hand's segments and soft-synergy settings; the haptic fingers' distal segments are
// their proxies'.
WholeHandModel build_whole_hand(const SceneDescription& scene, const avatar::HandMesh& mesh) {
  std::vector<avatar::Finger> haptic;
  for (const FingerDescription& f : scene.fingers) haptic.push_back(static_cast<avatar::Finger>(f.finger));
  avatar::SoftHandSettings soft;
  soft.joint_stiffness_n_m_per_rad = scene.hand->joint_stiffness_n_m_per_rad;
  soft.max_force_n = scene.hand->segment_force_limit_n;
  soft.synergy_reaction_gain_per_n_m = scene.hand->synergy_reaction_gain;
  try {
    WholeHandModel m = compile_whole_hand(mesh, haptic, soft);
    m.segment_friction = scene.hand->segment_friction;
    return m;
  } catch (const std::invalid_argument& e) {
    throw SceneError(scene.file + ": /hand/contact: " + e.what());
  }
}

// The ramp's keyframes as linear segments, each with its slope, so that the tick only evaluates
// one line; a single key is a constant (a segment of zero length, holding its scale).
WrenchDrive compile_wrench(ScheduledWrench w) {
  WrenchDrive d;
  const std::vector<RampKey>& k = w.ramp;
  if (k.size() == 1) d.segments.push_back({k[0].t_s, k[0].t_s, k[0].scale, 0.0});
  for (std::size_t i = 1; i < k.size(); ++i) {
    d.segments.push_back({k[i - 1].t_s, k[i].t_s, k[i - 1].scale, (k[i].scale - k[i - 1].scale) / (k[i].t_s - k[i - 1].t_s)});
  }
  w.ramp.clear();
  d.wrench = std::move(w);
  return d;
}

}  // namespace

double WrenchDrive::scale_at(double t_s) const {
  if (segments.empty()) return 1.0;
  const RampSegment& first = segments.front();
  const RampSegment& last = segments.back();
  if (t_s <= first.start_s) return first.scale;
  if (t_s >= last.end_s) return last.scale + last.slope * (last.end_s - last.start_s);
  // the last segment starting at or before t (binary search: a ramp may have many keys)
  std::size_t lo = 0, hi = segments.size() - 1;
  while (lo < hi) {
    const std::size_t mid = hi - (hi - lo) / 2;
    if (segments[mid].start_s <= t_s) lo = mid; else hi = mid - 1;
  }
  return segments[lo].scale + segments[lo].slope * (t_s - segments[lo].start_s);
}

std::unique_ptr<SessionModel> compile_session(SceneDescription scene, const CompileOptions& options) {
  check_scene_cost(scene);
  auto m = std::make_unique<SessionModel>();
  m->sim = build_bodies(scene);
  m->contact = build_contact(scene, m->sim);
  if (scene.hand) {
    m->hand = build_hand(*scene.hand, options, scene.file);
    m->hand_mesh = build_hand_mesh(scene, *m->hand, options);
    m->hand_start = start_posture(*scene.hand, *m->hand, scene.file);
    if (scene.hand->wrist_from) {
      // the palm follows the recording from its first frame; eq. 5 and the turn must not move it
      m->hand->gains.wrist_gain_m_per_n = 0.0;
      m->hand->gains.wrist_rotation_gain_rad_per_n_m = 0.0;
      const WristFromDescription& from = *scene.hand->wrist_from;
      if (from.device) {
        // until the first tick reads it, the palm is where the device at its origin puts it
        m->wrist_device = WristDevice{from.device->map, scene.hand->wrist.orientation};
        avatar::set_wrist_pose(*m->hand, palm_of_wrist_sample(*m->wrist_device, from.device->map.offset_m, glm::dvec3(0.0)), m->hand_start);
      } else {
        m->wrist_track = compile_wrist_track(from);
        place_tracked_wrist(*m->wrist_track, *m->hand, 0.0, m->hand_start);
      }
    }
    if (scene.hand->whole_hand_contact) m->whole_hand = build_whole_hand(scene, *m->hand_mesh);
  }
  for (const FingerDescription& f : scene.fingers) {
    // a glove's tips are in the palm's frame: with a wrist device they move with the palm, whose
    // pose replaces the map's offset and turn (a map giving them would be ignored)
    const bool in_palm = m->wrist_device && f.device.backend == "glove";
    const DeviceMap& map = f.device.map;
    if (in_palm && (map.offset_m != glm::dvec3(0.0) || map.orientation != glm::dquat(1.0, 0.0, 0.0, 0.0)))
      throw SceneError(f.device.where + "/map: the wrist device (\"wrist_from\": {\"device\"}) places the glove's fingertips by "
                       "the palm each tick: remove \"offset_m\" and \"orientation\" (\"scale\" stays)");
    m->fingers.push_back({static_cast<avatar::Finger>(f.finger), map, in_palm});
  }
  for (std::size_t b = 0; b < scene.objects.size(); ++b) {
    if (scene.objects[b].motion == Motion::kinematic) m->kinematic.push_back({static_cast<sim::BodyId>(b), scene.objects[b].path});
  }
  for (const ScheduledWrench& w : scene.wrenches) m->wrenches.push_back(compile_wrench(w));
  m->object_count = scene.objects.size();
  m->dt_s = scene.time_step_s;
  m->ticks = static_cast<std::uint64_t>(std::llround(scene.duration_s / scene.time_step_s));
  m->column_names = columns_of(scene, m->object_columns, m->contact_columns, m->segment_columns);
  // sim keeps a pair's manifolds under (lower id, higher id): the tick looks them up by that key
  for (const RecordedContact& p : scene.outputs.contacts) {
    m->recorded_contacts.push_back({std::min(p.a, p.b), std::max(p.a, p.b)});
  }
  m->grasp = compile_grasp_objects(scene, m->sim, m->contact_columns + scene.outputs.contacts.size() * kContactQuantities.size());
  // a scene may start an object fast (a throw): only what it reaches beyond twice that diverges
  for (sim::BodyId b = 0; b < m->sim.body_count(); ++b) {
    const sim::Body& body = m->sim.body(b);
    if (body.motion != sim::MotionType::dynamic) continue;
    const double start = stages::fastest_point_speed(body, body.initial_linear_velocity_m_per_s, body.initial_angular_velocity_rad_per_s);
    m->diverged_speed_m_per_s = std::max(m->diverged_speed_m_per_s, kDivergedSpeed + 2.0 * start);
  }
  m->scene = std::move(scene);
  return m;
}

Recording make_recording(const SessionModel& model) {
  return Recording(model.column_names, static_cast<std::size_t>(model.ticks) + 1);
}

void size_snapshots(const SessionModel& model, SnapshotBuffer& snapshots) {
  Snapshot shape;
  shape.object_position_m.resize(model.object_count);
  shape.object_orientation.resize(model.object_count);
  shape.fingers.resize(model.fingers.size());
  shape.has_hand = model.hand.has_value();
  snapshots.resize_like(shape);
}

}  // namespace graspsim::scenes
