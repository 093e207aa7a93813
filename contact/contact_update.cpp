// contact::update, one stage per line: the god-object / finger proxy (Zilles & Salisbury 1995;
// Ruspini, Kolarov & Khatib 1997) with the friction cone (Harwin & Melder 2002), the soft finger
// (Barbagli et al. 2004) and the visco-elastic coupling to the device. update_stages.hpp says
// what each stage reads and writes; the move is in proxy_move.cpp, and what it is felt as here,
// in the update's own file, so that the compiler can inline those stages into it.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "contact/friction_cone.hpp"
#include "contact/soft_finger.hpp"
#include "contact/update_stages.hpp"
#include "sim/finite.hpp"

namespace graspsim::contact {

InputProblem check_inputs(const ContactModel& model, std::span<const BodyPose> poses,
                          std::span<const glm::dvec3> devices, double dt_s, const ContactState& state,
                          std::span<const BodyWrench> wrenches, std::span<const BodyResponse> responses) {
  if (state.model != &model || state.proxies.size() != model.finger_count()) return {InputProblem::Kind::state_model};
  if (poses.size() != model.body_count()) return {InputProblem::Kind::pose_count};
  if (devices.size() != model.finger_count()) return {InputProblem::Kind::device_count};
  if (wrenches.size() != model.body_count()) return {InputProblem::Kind::wrench_count};
  if (!responses.empty() && responses.size() != model.body_count()) return {InputProblem::Kind::response_count};
  if (!(dt_s >= kMinTimeStep && dt_s <= kMaxTimeStep)) return {InputProblem::Kind::time_step};
  for (std::size_t b = 0; b < poses.size(); ++b) {
    const glm::dquat& q = poses[b].orientation;
    const double qq = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
    if (!sim::is_finite(poses[b].position_m)) return {InputProblem::Kind::position, b};
    if (!std::isfinite(qq) || std::abs(qq - 1.0) > 1e-6) return {InputProblem::Kind::orientation, b};
  }
  for (std::size_t f = 0; f < devices.size(); ++f) {
    if (!sim::is_finite(devices[f])) return {InputProblem::Kind::device, f};
  }
  return {};
}

namespace {

void add_wrench(std::span<BodyWrench> wrenches, const ProximityScene& scene, std::uint32_t body,
                const glm::dvec3& force, const glm::dvec3& point) {
  BodyWrench& w = wrenches[body];
  w.force_n += force;
  w.torque_n_m += glm::cross(point - scene.pose(body).position_m, force);
}

}  // namespace

glm::dvec3 couple(const FingerSettings& finger, const glm::dvec3& proxy, const glm::dvec3& xd, double dt_s,
                  ProxyState& ps, ReactionSplit& split) {
  // the first tick after a placement has no device velocity yet, and (x_d - placement) / dt
  // would be a damping spike of b / dt times the offset
  const bool moving = ps.has_velocity;
  ps.has_velocity = true;
  const glm::dvec3 v_p = moving ? (proxy - ps.last_proxy_world_m) / dt_s : glm::dvec3(0.0);
  const glm::dvec3 v_d = moving ? (xd - ps.last_device_m) / dt_s : glm::dvec3(0.0);
  split.proxy_velocity_m_per_s = v_p;
  split.device_velocity_m_per_s = v_d;
  return (proxy - xd) * finger.stiffness_n_per_m + (v_p - v_d) * finger.damping_ns_per_m;
}

void set_record_force(const glm::dvec3& force, ProxyRecord& rec) {
  const double normal_force = rec.in_contact ? glm::dot(force, rec.normal) : 0.0;
  rec.force_n = force;
  rec.normal_force_n = normal_force;
  rec.tangential_force_n = rec.in_contact ? force - rec.normal * normal_force : glm::dvec3(0.0);
}

bool record_contact(const ProxyOutcome& o, const glm::dvec3& xd,
                    const glm::dvec3& force, double cone_excess_n, ProxyState& ps) {
  ProxyRecord& rec = ps.record;
  const bool was_on = rec.in_contact && ps.anchor_body == o.body;
  // every field, in place: a fresh record would clear the whole path first
  const double normal_force = o.in_contact ? glm::dot(force, o.normal) : 0.0;
  rec.device_point_m = xd;
  rec.proxy_point_m = o.position;
  rec.contact_point_m = o.in_contact ? o.contact_point : o.position;
  rec.normal = o.in_contact ? o.normal : glm::dvec3(0.0);
  rec.force_n = force;
  rec.normal_force_n = normal_force;
  rec.tangential_force_n = o.in_contact ? force - o.normal * normal_force : glm::dvec3(0.0);
  rec.cone_excess_n = cone_excess_n;
  rec.body = o.in_contact ? o.body : kNoBody;
  rec.in_contact = o.in_contact;
  rec.slipping = o.in_contact && ps.slipping;
  rec.torsion_slipping = false;
  rec.torsion_torque_n_m = 0.0;
  rec.constraint_count = o.active_count;
  rec.waiting_outside = false;
  std::copy_n(o.path.begin(), o.path_length, rec.path.begin());
  rec.path_length = o.path_length;
  return was_on;
}

void soft_finger(const ContactModel& model, std::size_t finger, const ProxyOutcome& o, bool was_on, double dt_s,
                 const ProximityScene& scene, ProxyState& ps) {
  if (!o.in_contact || !was_on) {
    ps.torsion_relative_rad = 0.0;
    ps.torsion_proxy_rad = 0.0;
    ps.torsion_slipping = false;
    ps.torsion_rate_rad_per_s = 0.0;
  }
  if (!o.in_contact) return;
  // the touched body's twist about the normal since the last tick, relative to the finger
  const glm::dquat q_now = scene.pose(o.body).orientation;
  double twist_rate = 0.0;
  if (was_on) {
    const double delta = twist_about(q_now * glm::conjugate(ps.last_anchor_orientation), o.normal);
    ps.torsion_relative_rad += delta;
    twist_rate = delta / dt_s;
  }
  ps.last_anchor_orientation = q_now;
  const FingerSettings& fs = model.finger(finger);
  if (!(fs.soft.torsional_stiffness_n_m_per_rad > 0.0)) return;
  const double tau_max = torsion_limit_n_m(fs.soft, model.friction(finger, o.body),
                                          {.normal_force_n = fs.stiffness_n_per_m * o.depth_m,
                                           .torsion_slipping = ps.torsion_slipping,
                                           .slipping = ps.slipping,
                                           .cone_offset_m = glm::length(o.position - o.goal),
                                           .depth_m = o.depth_m});
  const TorsionTorque t = torsion_torque(fs.soft, {.proxy_angle_rad = ps.torsion_proxy_rad,
                                                   .relative_angle_rad = ps.torsion_relative_rad,
                                                   .twist_rate_rad_per_s = twist_rate,
                                                   .last_twist_rate_rad_per_s = ps.torsion_rate_rad_per_s,
                                                   .max_torque_n_m = tau_max});
  ps.torsion_rate_rad_per_s = twist_rate;
  ps.torsion_proxy_rad = t.proxy_angle_rad;
  ps.torsion_slipping = t.slipping;
  ps.record.torsion_slipping = t.slipping;
  ps.record.torsion_torque_n_m = t.torque_n_m;
}

void split_reaction(const ProxyOutcome& o, const glm::dvec3& xd, const ConstraintSet& cs, const ProxyRecord& rec,
                    ReactionSplit& split) {
  static_assert(ReactionSplit::kMaxPoints == kMaxConstraints, "a reaction point per plane");
  // -F, split between the touched bodies by how hard the device pushes into each one's planes
  // (usually one body takes it all), at each contact point
  split.count = 0;
  double total = 0.0;
  for (std::size_t k = 0; k < cs.count; ++k) total += std::max(0.0, -glm::dot(cs.items[k].normal, xd - o.position));
  if (total > 0.0) {
    for (std::size_t k = 0; k < cs.count; ++k) {
      const double w = std::max(0.0, -glm::dot(cs.items[k].normal, xd - o.position)) / total;
      if (w > 0.0) {
        split.body[split.count] = cs.items[k].body;
        split.share[split.count] = w;
        split.point[split.count] = cs.items[k].point;  // on the crease where it rests on several faces
        ++split.count;
      }
    }
  } else {
    split.body[0] = o.body;
    split.share[0] = 1.0;
    split.point[0] = rec.contact_point_m;
    split.count = 1;
  }
}

void add_reaction_forces(const ReactionSplit& split, const ProximityScene& scene, const ProxyRecord& rec,
                         std::span<BodyWrench> wrenches_out) {
  for (std::size_t k = 0; k < split.count; ++k) {
    add_wrench(wrenches_out, scene, split.body[k], -rec.force_n * split.share[k], split.point[k]);
  }
}

void add_torsion(const ProxyRecord& rec, std::span<BodyWrench> wrenches_out) {
  // the torsional torque acts on the touched body about the normal
  wrenches_out[rec.body].torque_n_m += rec.normal * rec.torsion_torque_n_m;
}

void anchor_proxy(const ProxyOutcome& o, const glm::dvec3& xd, const ProximityScene& scene, ProxyState& ps) {
  ps.anchor_body = o.in_contact ? o.body : kNoBody;
  ps.position_m = o.in_contact ? to_body(scene.pose(o.body), o.position) : o.position;
  ps.last_proxy_world_m = o.position;
  ps.last_device_m = xd;
}

ContactStatus update(const ContactModel& model, std::span<const BodyPose> poses_in,
                     std::span<const glm::dvec3> device_points_in, double dt_s, ContactState& state,
                     std::span<BodyWrench> wrenches_out) {
  return update(model, poses_in, {}, device_points_in, dt_s, state, wrenches_out);
}

bool answers(std::span<const BodyResponse> responses, std::uint32_t body) {
  if (responses.empty()) return false;
  const BodyResponse& r = responses[body];
  const glm::dmat3& i = r.inverse_inertia_world;
  return r.inverse_mass_per_kg > 0.0 && std::isfinite(r.inverse_mass_per_kg) && sim::is_finite(i[0]) &&
         sim::is_finite(i[1]) && sim::is_finite(i[2]) && sim::is_finite(r.free_linear_m_per_s) &&
         sim::is_finite(r.free_angular_rad_per_s) && sim::is_finite(r.linear_m_per_s) &&
         sim::is_finite(r.angular_rad_per_s);
}

ContactStatus update(const ContactModel& model, std::span<const BodyPose> poses_in,
                     std::span<const BodyResponse> responses_in, std::span<const glm::dvec3> device_points_in,
                     double dt_s, ContactState& state, std::span<BodyWrench> wrenches_out) {
  // 0. refuse what cannot be meant, before anything is written
  if (check_inputs(model, poses_in, device_points_in, dt_s, state, wrenches_out, responses_in).kind !=
      InputProblem::Kind::none) {
    return ContactStatus::bad_input;
  }
  // 1. the bodies to this tick's poses, keeping the last ones to tell which bodies moved
  move_bodies(poses_in, state);
  ConstraintSet cs;
  for (std::size_t i = 0; i < model.finger_count(); ++i) {
    ProxyState& ps = state.proxies[i];
    ReactionSplit& split = state.coupling.splits[i];
    split.solved = false;
    const FingerSettings& finger = model.finger(i);
    const glm::dvec3 xd = device_points_in[i];
    // 2. a proxy starts only outside every body and clear of its skin; until then nothing is felt
    if (!start_proxy(model, i, xd, state)) continue;
    // 3. it rides on the body it touched last tick and is pushed by any other that moved into it
    const glm::dvec3 start = carry_proxy(model, i, state);
    // 4. the god-object move towards the device point, the friction cone deciding each contact pass
    const ProxyOutcome o = move_proxy(model, i, start, xd, state.scene, ps, cs);
    // 5. the visco-elastic coupling: the force to the device, as much of it as the contact passes
    const glm::dvec3 coupled = couple(finger, o.position, xd, dt_s, ps, split);
    glm::dvec3 force = coupled;
    double excess = 0.0;
    if (o.in_contact) {
      const FrictionPair mu = model.friction(i, o.body);
      const double mu_now = ps.slipping ? mu.dynamic_friction : mu.static_friction;
      force = limit_to_cone(coupled, o.normal, mu_now);
      excess = cone_excess(coupled, o.normal, mu_now);
    }
    // 6. what was felt: the force's normal and friction parts, what the cone took off, stick or slip
    const bool was_on = record_contact(o, xd, force, excess, ps);
    // 7. the soft finger: torsional friction about the normal
    soft_finger(model, i, o, was_on, dt_s, state.scene, ps);
    // 8. the reactions on the touched bodies; on a body that answers, after its fingers' solve
    if (o.in_contact) {
      split_reaction(o, xd, cs, ps.record, split);
      split.solved = answers(responses_in, o.body);
      if (!split.solved) add_reaction_forces(split, state.scene, ps.record, wrenches_out);
      add_torsion(ps.record, wrenches_out);
    }
    // 9. the proxy kept in the frame of the body it rests on
    anchor_proxy(o, xd, state.scene, ps);
  }
  // 10. the couplings on each body that answers, solved with its response over the coming step
  solve_couplings(model, responses_in, dt_s, state, wrenches_out);
  state.have_last_poses = true;
  return ContactStatus::ok;
}

}  // namespace graspsim::contact
