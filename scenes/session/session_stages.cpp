// The stages of the combined tick (session_stages.hpp says what each reads and writes).
#include "scenes/session/session_stages.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "avatar/synergy_reaction.hpp"
#include "avatar/wrist_yield.hpp"
#include "scenes/format/quantities.hpp"

namespace graspsim::scenes::stages {
namespace {

// the touched body's mu_s: the bound |F_t| <= mu_s F_n that the friction cone keeps
double friction_limit_n(const SessionModel& model, std::size_t finger, const contact::ProxyRecord& r) {
  if (!r.in_contact) return 0.0;
  return model.contact->friction(finger, r.body).static_friction * r.normal_force_n;
}

// how far the avatar's fingertip is from the proxy it follows (world)
double hand_error_m(const SessionModel& model, const SessionState& state, std::size_t finger) {
  if (!model.hand) return 0.0;
  const glm::dvec3 world = avatar::world_tracked_point(*model.hand, state.hand, model.fingers[finger].finger);
  return glm::length(world - state.contact.proxies[finger].record.proxy_point_m);
}

// What sim's contacts between a recorded pair did over the last step: their normal and friction
// impulses summed over the pair's manifolds (a compound has one per touching part) divided by dt,
// and whether a point that pushed slides faster than the static-friction speed (sim's own test
// for mu_d, on the velocities the step ended with). The manifolds are sorted by pair: a binary
// search, no allocation.
void contact_between(const SessionModel& model, const SessionState& state, const RecordedContact& pair, double* out) {
  const std::span<const sim::ContactManifold> all = state.sim.contacts();
  const std::uint64_t key = (std::uint64_t{pair.a} << 32) | pair.b;
  auto it = std::lower_bound(all.begin(), all.end(), key, [](const sim::ContactManifold& m, std::uint64_t k) { return m.key() < k; });
  double normal_impulse = 0.0;
  glm::dvec3 friction_impulse(0.0);
  bool slipping = false;
  const double slow = model.sim.settings.static_friction_speed_m_per_s;
  for (; it != all.end() && it->key() == key; ++it) {
    for (std::uint32_t k = 0; k < it->point_count; ++k) {
      const sim::ContactPoint& p = it->points[k];
      normal_impulse += p.normal_impulse_n_s;
      friction_impulse += p.tangent_impulse_n_s;
      if (!(p.normal_impulse_n_s > 0.0)) continue;
      const glm::dvec3 v = state.sim.point_velocity(pair.b, p.position_m) - state.sim.point_velocity(pair.a, p.position_m);
      const glm::dvec3 across = v - it->normal * glm::dot(v, it->normal);
      slipping = slipping || glm::length(across) > slow;
    }
  }
  out[contact_q::normal_force] = normal_impulse / model.dt_s;
  out[contact_q::tangential_force] = glm::length(friction_impulse) / model.dt_s;
  out[contact_q::slipping] = slipping ? 1.0 : 0.0;
}

// Each recorded segment's block: its contacts' forces summed (the normal ones, and the length of
// the friction ones' sum), its deepest contact after the tick's posture (the gap linearised about
// where the contacts were found, as the solve saw it), the object of its strongest contact, and
// its contacts on that object as one (the force-weighted normal and centre of pressure: what the
// grasp quality's writer reads, grasp_columns.hpp); then each object's share of its weight the
// segments carry and the deepest segment in it. Returns the columns written.
std::size_t segments_into(const SessionModel& model, const WholeHandState& w, double* out) {
  std::size_t c = 0;
  for (int s = 0; s < avatar::kSkinSlots; ++s) {
    if (!recorded_segment(s)) continue;
    double force = 0.0, depth = 0.0, strongest = 0.0;
    double object = -1.0;
    glm::dvec3 friction(0.0);
    for (int i = 0; i < w.contact_count; ++i) {
      if (w.contacts[static_cast<std::size_t>(i)].slot != s) continue;
      const double f = w.result.force_n[static_cast<std::size_t>(i)];
      force += f;
      friction += w.friction_n[static_cast<std::size_t>(i)];
      depth = std::max(depth, -w.result.gap_m[static_cast<std::size_t>(i)]);
      if (f > strongest) strongest = f, object = static_cast<double>(w.bodies[static_cast<std::size_t>(i)]);
    }
    glm::dvec3 normal(0.0), point(0.0);
    double on_object = 0.0;
    for (int i = 0; i < w.contact_count && object >= 0.0; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double f = w.result.force_n[k];
      if (w.contacts[k].slot != s || !(f > 0.0) || static_cast<double>(w.bodies[k]) != object) continue;
      normal += f * w.contacts[k].normal;
      point += f * w.contacts[k].point_m;
      on_object += f;
    }
    // (opposite normals that cancel, a thin plate pinched by one segment, give no single contact: 0)
    const double length = glm::length(normal);
    if (on_object > 0.0 && length > 1e-9 * on_object) {
      normal /= length;
      point /= on_object;
    } else {
      normal = point = glm::dvec3(0.0);
    }
    out[c + segment_q::normal_force] = force;
    out[c + segment_q::depth] = depth;
    out[c + segment_q::object] = object;
    out[c + segment_q::tangential_force] = glm::length(friction);
    for (std::size_t a = 0; a < 3; ++a) {
      out[c + segment_q::normal_x + a] = normal[static_cast<glm::length_t>(a)];
      out[c + segment_q::contact_x + a] = point[static_cast<glm::length_t>(a)];
    }
    c += segment_q::count;
  }
  const glm::dvec3 g = model.sim.settings.gravity_m_per_s2;
  const double g_n = glm::length(g);
  for (sim::BodyId b = 0; b < model.sim.body_count(); ++b) {
    const sim::Body& body = model.sim.body(b);
    double up = 0.0, depth = 0.0;
    for (int i = 0; i < w.contact_count; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (w.bodies[k] != b) continue;
      depth = std::max(depth, -w.result.gap_m[k]);
      // the force touch_with_hand gave the body, along -g
      if (w.result.force_n[k] > 0.0) up -= glm::dot(-w.result.force_n[k] * w.contacts[k].normal + w.friction_n[k], g) / g_n;
    }
    const double weight = body.mass_kg * g_n;
    out[c + hand_object_q::weight_share] = body.motion == sim::MotionType::dynamic && weight > 0.0 ? up / weight : 0.0;
    out[c + hand_object_q::depth] = depth;
    c += hand_object_q::count;
  }
  return c;
}

// A device's mapped point with its clutch: while the button is held the point stays where it was,
// and the offset gathered stays after release (the workspace re-centred).
glm::dvec3 clutched(const DeviceMap& map, const glm::dvec3& mapped, const haptics::DeviceSample& sample, Clutch& c) {
  const bool held = map.clutch_button >= 0 && ((sample.buttons >> map.clutch_button) & 1u) != 0;
  if (held && !c.held) c.frozen_m = mapped + c.offset_m;  // the point stays where it was
  if (held) c.offset_m = c.frozen_m - mapped;
  c.held = held;
  return mapped + c.offset_m;
}

}  // namespace

double fastest_point_speed(const sim::Body& body, const glm::dvec3& v, const glm::dvec3& w) {
  const double reach = glm::length(body.local_bounds_center_m) + glm::length(body.local_bounds_half_m);
  return glm::length(v) + glm::length(w) * reach;
}

bool read_inputs(const SessionModel& model, std::span<const haptics::DeviceSample> samples, SessionState& state) {
  // the wrist device first: a glove's fingertips are in the palm it gives
  bool wrist_ok = true;
  if (model.wrist_device) {
    const std::size_t w = model.fingers.size();
    const DeviceMap& map = model.wrist_device->map;
    const haptics::DeviceSample& s = samples[w];
    const auto finite3 = [](const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
    wrist_ok = finite3(s.position_m) && finite3(s.rotation_rad);
    if (wrist_ok) {
      const glm::dvec3 origin = clutched(map, map.offset_m + map.scale * (map.orientation * s.position_m), s, state.clutches[w]);
      state.wrist_palm = palm_of_wrist_sample(*model.wrist_device, origin, s.rotation_rad);
    }
  }
  for (std::size_t i = 0; i < model.fingers.size(); ++i) {
    const DeviceMap& map = model.fingers[i].map;
    const glm::dvec3 mapped = model.fingers[i].in_palm ? point_in_palm(state.wrist_palm, map.scale, samples[i].position_m)
                                                       : map.offset_m + map.scale * (map.orientation * samples[i].position_m);
    state.device_points_m[i] = clutched(map, mapped, samples[i], state.clutches[i]);
  }
  for (std::size_t b = 0; b < state.body_poses.size(); ++b) state.body_poses[b] = state.sim.pose(static_cast<sim::BodyId>(b));
  return wrist_ok;
}

bool drive_objects(const SessionModel& model, SessionState& state) {
  const double t = static_cast<double>(state.tick) * model.dt_s;
  bool moved = true;
  for (const KinematicDrive& k : model.kinematic) {
    // where the path puts it at the end of this tick's step
    const sim::Pose target = pose_on_path(k.path, t + model.dt_s);
    const sim::MoveStatus s = sim::move_kinematic(model.sim, state.sim, k.body, target);
    if (s != sim::MoveStatus::ok && moved) state.refusal = {.move = s, .body = k.body, .pose = target};
    moved = s == sim::MoveStatus::ok && moved;
  }
  for (const WrenchDrive& d : model.wrenches) {
    const ScheduledWrench& w = d.wrench;
    if (t < w.start_s || t >= w.end_s) continue;
    const auto body = static_cast<sim::BodyId>(w.object);
    const double scale = d.scale_at(t);
    if (w.point_m) {
      const ScenePose p = sim::shape_pose(model.sim.body(body), state.body_poses[w.object]);
      sim::apply_force_at_point(model.sim, state.sim, body, scale * w.force_n, p.position_m + p.orientation * *w.point_m);
    } else {
      sim::apply_force(model.sim, state.sim, body, scale * w.force_n);
    }
    sim::apply_torque(model.sim, state.sim, body, scale * w.torque_n_m);
  }
  return moved;
}

bool touch_objects(const SessionModel& model, SessionState& state) {
  if (state.bridge.update(model.sim, state.sim, state.body_poses, state.device_points_m, model.dt_s, state.contact) !=
      contact::ContactStatus::ok)
    return false;
  return state.bridge.apply(model.sim, state.sim) == contact::ContactStatus::ok;
}

avatar::FingerTargets hand_targets(const SessionModel& model, const SessionState& state) {
  avatar::FingerTargets targets;
  for (std::size_t i = 0; i < model.fingers.size(); ++i) {
    const auto f = static_cast<std::size_t>(model.fingers[i].finger);
    targets.active[f] = true;
    targets.position_m[f] = state.contact.proxies[i].record.proxy_point_m;
  }
  return targets;
}

bool follow_with_hand(const SessionModel& model, SessionState& state) {
  if (!model.hand) return true;
  // "wrist_from": the palm where the tracked wrist is at this tick's time, before the update
  if (model.wrist_track) place_tracked_wrist(*model.wrist_track, *model.hand, static_cast<double>(state.tick) * model.dt_s, state.hand);
  // {"device"}: the palm the wrist device gave this tick (read_inputs)
  if (model.wrist_device) avatar::set_wrist_pose(*model.hand, state.wrist_palm, state.hand);
  const avatar::FingerTargets targets = hand_targets(model, state);
  const avatar::UpdateStatus s = avatar::update(*model.hand, targets, state.hand).status;
  if (s != avatar::UpdateStatus::ok && s != avatar::UpdateStatus::no_active_finger) {
    state.refusal.hand = s;
    return false;
  }
  // the whole hand: the segments stop on what they touch, about the synergies' posture, and
  // push it (their forces go into this tick's step)
  if (model.whole_hand) {
    touch_with_hand(*model.whole_hand, *model.hand, model.sim, state.sim, avatar::wrist_pose(*model.hand, state.hand), state.hand.q,
                    *state.whole_hand);
    // the reactions: what the joints' ranges cannot take moves the wrist (avatar/wrist_yield.hpp),
    // what the joints hold moves z where the haptic fingertips leave it free (avatar/synergy_reaction.hpp)
    const WholeHandState& w = *state.whole_hand;
    avatar::yield_wrist(*model.hand, std::span<const avatar::SegmentContact>(w.contacts.data(), static_cast<std::size_t>(w.contact_count)),
                        w.result, model.whole_hand->margin_m, state.hand);
    const avatar::SoftHandSettings& soft = model.whole_hand->soft;
    avatar::feed_reactions(*model.hand, w.q, soft.joint_stiffness_n_m_per_rad, soft.synergy_reaction_gain_per_n_m, state.hand,
                           targets.active);
  }
  return true;
}

bool step_objects(const SessionModel& model, SessionState& state) {
  state.last_step = sim::step(model.sim, state.sim);
  return state.last_step.status == sim::StepStatus::ok && state.last_step.non_finite_bodies_reset == 0;
}

bool check_objects(const SessionModel& model, SessionState& state) {
  for (sim::BodyId b = 0; b < model.sim.body_count(); ++b) {
    const sim::Body& body = model.sim.body(b);
    if (body.motion != sim::MotionType::dynamic) continue;
    const double speed = fastest_point_speed(body, state.sim.linear_velocity_m_per_s[b], state.sim.angular_velocity_rad_per_s[b]);
    if (!(speed <= model.diverged_speed_m_per_s)) {
      state.diverged = {b, speed, state.tick};
      return false;
    }
  }
  return true;
}

void write_outputs(const SessionModel& model, const SessionState& state, std::span<haptics::DeviceCommand> commands) {
  for (std::size_t i = 0; i < model.fingers.size(); ++i) {
    const DeviceMap& map = model.fingers[i].map;
    // a fingertip in the palm's frame feels its force there
    const glm::dquat& turn = model.fingers[i].in_palm ? state.wrist_palm.orientation : map.orientation;
    const glm::dvec3 f = map.force_scale * (glm::conjugate(turn) * state.contact.proxies[i].record.force_n);
    commands[i].force_n = f;
  }
  // the wrist pushes nothing back (a SpaceMouse has no motor; a Falcon as the wrist point holds still)
  if (model.wrist_device) commands[model.fingers.size()].force_n = glm::dvec3(0.0);
}

static_assert(kFingerQuantities.size() == 24, "publish() writes the finger block in kFingerQuantities' order");

void publish(const SessionModel& model, const SessionState& state, Recording& recording, SnapshotBuffer& snapshots) {
  const double t = static_cast<double>(state.tick) * model.dt_s;
  const std::span<double> row = recording.next_row();
  Snapshot& s = snapshots.back();
  s.tick = state.tick;
  s.time_s = t;
  std::size_t c = 0;
  if (!row.empty()) {
    row[c++] = t;
    for (std::size_t i = 0; i < model.fingers.size(); ++i) {
      const contact::ProxyRecord& r = state.contact.proxies[i].record;
      const glm::dvec3 v[3] = {r.device_point_m, r.proxy_point_m, r.force_n};
      for (const glm::dvec3& x : v) {
        row[c++] = x.x;
        row[c++] = x.y;
        row[c++] = x.z;
      }
      row[c++] = r.normal_force_n;
      row[c++] = glm::length(r.tangential_force_n);
      row[c++] = friction_limit_n(model, i, r);
      row[c++] = r.in_contact ? r.cone_excess_n : 0.0;
      row[c++] = r.slipping ? 1.0 : 0.0;
      row[c++] = r.torsion_torque_n_m;
      row[c++] = r.in_contact ? 1.0 : 0.0;
      row[c++] = hand_error_m(model, state, i);
      // the normal and the point of application mean something only while touching
      const glm::dvec3 n = r.in_contact ? r.normal : glm::dvec3(0.0), p = r.in_contact ? r.contact_point_m : glm::dvec3(0.0);
      for (const double x : {n.x, n.y, n.z, p.x, p.y, p.z}) row[c++] = x;
      row[c++] = r.in_contact ? static_cast<double>(r.body) : -1.0;
    }
  }
  // each object's shape frame, once, into the row's object block and the snapshot
  for (std::size_t b = 0; b < state.body_poses.size(); ++b) {
    const ScenePose p = sim::shape_pose(model.sim.body(static_cast<sim::BodyId>(b)), state.body_poses[b]);
    if (!row.empty()) {
      const double v[7] = {p.position_m.x, p.position_m.y, p.position_m.z, p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z};
      for (const double x : v) row[c++] = x;
    }
    s.object_position_m[b] = p.position_m;
    s.object_orientation[b] = p.orientation;
  }
  if (!row.empty()) {
    for (const RecordedContact& pair : model.recorded_contacts) {
      contact_between(model, state, pair, &row[c]);
      c += contact_q::count;
    }
    // the grasp quality's columns: the recording's writer fills them from this row (grasp_columns.hpp)
    for (std::size_t k = 0; k < model.grasp.objects.size() * grasp_q::count; ++k) row[c++] = 0.0;
    if (state.whole_hand) c += segments_into(model, *state.whole_hand, &row[c]);
    recording.commit_row();
  }
  if (model.hand) {
    // the shown posture: with whole-hand contact the compliant one, resting on what it touches
    const avatar::JointVector& q = state.whole_hand ? state.whole_hand->q : state.hand.q;
    for (int j = 0; j < 20; ++j) s.joint_angles_rad[static_cast<std::size_t>(j)] = q[j];
    s.wrist = avatar::wrist_pose(*model.hand, state.hand);
  }
  for (std::size_t i = 0; i < s.fingers.size(); ++i) {
    const contact::ProxyRecord& r = state.contact.proxies[i].record;
    s.fingers[i] = {r.device_point_m, r.proxy_point_m, r.contact_point_m, r.normal, r.force_n, r.in_contact, r.slipping};
  }
  snapshots.publish();
}

}  // namespace graspsim::scenes::stages
