// The per-tick proxy update: god-object / finger proxy (Zilles & Salisbury 1995; Ruspini,
// Kolarov & Khatib 1997) with the friction cone (Harwin & Melder 2002), the soft finger
// (Barbagli et al. 2004) and the visco-elastic coupling to the device.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include <glm/geometric.hpp>

#include "contact/cone_projection.hpp"
#include "contact/contact_state.hpp"
#include "contact/friction_cone.hpp"
#include "contact/triangle_queries.hpp"

namespace graspsim::contact {
namespace {

constexpr int kMaxPasses = 8;             // 3 planes, plus slides that leave a convex surface
constexpr int kMaxPushOuts = 4;           // depenetration steps when a body moves into a proxy
constexpr std::size_t kMaxConstraints = 8;  // nearest distinct planes kept per pass
// Normals closer than 4.5e-8 rad (1 - cos) merge into one plane. It must stay below the sweep's
// approach tolerance (1e-7, triangle_queries.cpp), so that sliding along a merged plane never
// counts as approaching its partner.
constexpr double kParallel = 1e-15;
// A slide that ends at most this far off the surface it slid on needs no drop back this tick:
// the next tick starts from there (1 um, a tenth of the 0.01 mm a proxy may float).
constexpr double kSlideGap = 1e-6;
constexpr double kMinTimeStep = 1e-6, kMaxTimeStep = 0.1;

struct Constraint {
  glm::dvec3 normal{0.0};  // world, from the surface towards the proxy centre
  std::uint32_t body = kNoBody;
  std::uint32_t triangle = 0;
  double distance_m = 0.0;  // from the proxy centre to the triangle
};

struct ConstraintSet {
  std::array<Constraint, kMaxConstraints> items;
  std::array<glm::dvec3, kMaxConstraints> normals;
  std::size_t count = 0;
};

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The planes a sphere at x touches: every triangle within reach_m, as unit normals; parallel
// planes merge (the first by body and triangle id wins), the nearest kMaxConstraints are kept.
void collect_constraints(ProximityScene& scene, std::size_t finger, const glm::dvec3& x, double reach_m,
                         ConstraintSet& out) {
  out.count = 0;
  scene.gather(x, x, reach_m, finger);  // on overflow the gathered ones are still the right kind
  const ProximityModel& model = scene.model();
  for (const Candidate& c : scene.gathered()) {
    glm::dvec3 a, b, cc;
    model.triangle_in_body(c.body, c.triangle, a, b, cc);
    const BodyPose& pose = scene.pose(c.body);
    const glm::dvec3 p = to_body(pose, x);
    glm::dvec3 n(0.0);
    if (!contact_normal(p, closest_point_on_triangle(p, a, b, cc), a, b, cc, n)) continue;
    const glm::dvec3 nw = glm::normalize(pose.orientation * n);
    bool merged = false;
    for (std::size_t k = 0; k < out.count && !merged; ++k) {
      if (glm::dot(out.items[k].normal, nw) > 1.0 - kParallel) {
        out.items[k].distance_m = std::min(out.items[k].distance_m, c.distance_m);
        merged = true;
      }
    }
    if (merged) continue;
    const Constraint item{nw, c.body, c.triangle, c.distance_m};
    if (out.count < kMaxConstraints) {
      out.items[out.count++] = item;
    } else {
      std::size_t far = 0;
      for (std::size_t k = 1; k < out.count; ++k) {
        if (out.items[k].distance_m > out.items[far].distance_m) far = k;
      }
      if (item.distance_m < out.items[far].distance_m) out.items[far] = item;
    }
  }
  for (std::size_t k = 0; k < out.count; ++k) out.normals[k] = out.items[k].normal;
}

// Twist of the rotation q about the unit axis n (swing-twist decomposition), in (-pi, pi].
double twist_about(glm::dquat q, const glm::dvec3& n) {
  if (q.w < 0.0) q = -q;
  return 2.0 * std::atan2(q.x * n.x + q.y * n.y + q.z * n.z, q.w);
}

// What is wrong with an update's inputs, if anything: the first problem found, and which body or
// finger it is in. Plain values, so update() can check every tick without allocating;
// explain_bad_input() turns it into words.
struct InputProblem {
  enum Kind {
    none,
    state_model,
    pose_count,
    device_count,
    wrench_count,
    time_step,
    position,
    orientation,
    device
  } kind = none;
  std::size_t index = 0;
};

InputProblem check_inputs(const ContactModel& model, std::span<const BodyPose> poses,
                          std::span<const glm::dvec3> devices, double dt_s, const ContactState& state,
                          std::span<const BodyWrench> wrenches) {
  if (state.model != &model || state.proxies.size() != model.finger_count()) return {InputProblem::state_model};
  if (poses.size() != model.body_count()) return {InputProblem::pose_count};
  if (devices.size() != model.finger_count()) return {InputProblem::device_count};
  if (wrenches.size() != model.body_count()) return {InputProblem::wrench_count};
  // seconds: 1e-6 to 0.1 s covers every rate a haptic loop or a regression scene runs at, and
  // refuses a step in milliseconds (1.0: damping 1000 times too weak) or a denormal one (an
  // infinite damping force)
  if (!(dt_s >= kMinTimeStep && dt_s <= kMaxTimeStep)) return {InputProblem::time_step};
  for (std::size_t b = 0; b < poses.size(); ++b) {
    const glm::dquat& q = poses[b].orientation;
    const double qq = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
    if (!finite(poses[b].position_m)) return {InputProblem::position, b};
    if (!std::isfinite(qq) || std::abs(qq - 1.0) > 1e-6) return {InputProblem::orientation, b};
  }
  for (std::size_t f = 0; f < devices.size(); ++f) {
    if (!finite(devices[f])) return {InputProblem::device, f};
  }
  return {};
}

// Whether any of the constraints' triangles is still within reach of a sphere at x.
bool still_touching(const ProximityScene& scene, const ConstraintSet& cs, const glm::dvec3& x, double reach_m) {
  for (std::size_t k = 0; k < cs.count; ++k) {
    glm::dvec3 a, b, c;
    scene.model().triangle_in_body(cs.items[k].body, cs.items[k].triangle, a, b, c);
    const glm::dvec3 p = to_body(scene.pose(cs.items[k].body), x);
    if (point_triangle_distance(p, a, b, c) <= reach_m) return true;
  }
  return false;
}

struct ProxyOutcome {
  glm::dvec3 position{0.0};
  glm::dvec3 goal{0.0};
  glm::dvec3 normal{0.0};
  double depth_m = 0.0;
  bool in_contact = false;
  std::uint32_t body = kNoBody;
  int active_count = 0;
  std::array<glm::dvec3, ProxyRecord::kMaxPath> path{};
  int path_length = 0;
  void visit(const glm::dvec3& p) {
    if (path_length < ProxyRecord::kMaxPath) path[path_length++] = p;
  }
};

// Moves one proxy from x towards the device point xd: at most three planes at once, every
// move checked by a swept sphere so it never passes through a surface.
ProxyOutcome move_proxy(const ContactModel& model, std::size_t finger, ProximityScene& scene, glm::dvec3 x,
                        const glm::dvec3& xd, ProxyState& ps, ConstraintSet& cs) {
  const FingerSettings& fs = model.finger(finger);
  const double skin = model.settings().skin_m;
  const double radius = fs.radius_m + skin;
  const double reach = radius + skin;  // touching band: the skin plus as much again
  ProxyOutcome out;
  bool decided = false;
  int push_outs = 0;
  out.visit(x);
  bool settled = false;
  // the last contact normal, this tick's or the last tick's: where to look first when the proxy
  // has lifted off a surface it slid over
  glm::dvec3 last_normal = ps.record.in_contact ? ps.record.normal : glm::dvec3(0.0);
  for (int pass = 0; pass <= kMaxPasses && !settled; ++pass) {
    collect_constraints(scene, finger, x, reach, cs);
    const bool last = pass == kMaxPasses;  // out of passes: only describe where the proxy is
    // a body moved into the sphere (or rounding ate the skin): push out along the deepest normal
    std::size_t deepest = cs.count;
    for (std::size_t k = 0; k < cs.count; ++k) {
      if (cs.items[k].distance_m < fs.radius_m + 0.5 * skin &&
          (deepest == cs.count || cs.items[k].distance_m < cs.items[deepest].distance_m)) {
        deepest = k;
      }
    }
    if (deepest < cs.count && push_outs < kMaxPushOuts && !last) {
      ++push_outs;
      const glm::dvec3 out_to = x + cs.items[deepest].normal * (radius - cs.items[deepest].distance_m);
      const CastHit block = scene.sphere_cast(x, out_to, fs.radius_m, finger, reach);
      x = block.hit() ? x + (out_to - x) * block.fraction : out_to;
      out.visit(x);
      --pass;
      continue;
    }

    const ConeProjection proj = project_onto_cone({cs.normals.data(), cs.count}, xd - x);
    out.goal = x + proj.z;
    out.active_count = proj.active_count;
    out.depth_m = proj.active_count > 0 ? glm::length(out.goal - xd) : 0.0;
    out.in_contact = out.depth_m > 0.0;
    glm::dvec3 target = out.goal;
    if (out.in_contact) {
      out.normal = (out.goal - xd) / out.depth_m;
      // the touched body: the plane the device pushes into hardest (lowest id on a tie)
      double push = -1.0;
      for (std::size_t k = 0; k < cs.count; ++k) {
        const double p = -glm::dot(cs.items[k].normal, xd - x);
        if (p > push) {
          push = p;
          out.body = cs.items[k].body;
        }
      }
      const FrictionConeStep step = friction_cone_step(x, out.goal, out.depth_m, model.friction(finger, out.body),
                                                       fs.hysteresis, ps.slipping, !decided);
      decided = true;
      ps.slipping = step.slipping;
      target = step.target;
    } else {
      out.body = kNoBody;
    }
    if (target == x || last) break;
    // a proxy that slid off a facet floats at most kSlideGap above the next one: look there
    // first (a few micrometres of a motion millimetres long)
    double first_window = 0.0;
    if (cs.count == 0 && target != x) {
      const double down = -glm::dot(last_normal, glm::normalize(target - x));
      if (down > 0.05) first_window = 4.0 * (kSlideGap + reach - fs.radius_m) / down;
    }
    if (out.in_contact) last_normal = out.normal;
    // it keeps what the next pass's constraints will need where it stops
    const CastHit hit = scene.sphere_cast(x, target, radius, finger, reach, first_window);
    if (!hit.hit()) {
      x = target;
      out.visit(x);
      // sliding along a plane can leave a convex surface (the tangent plane of an edge or a
      // facet): if no touched triangle is within reach any more, drop back onto the surface
      // and slide again. Without passes left for both, end on this slide: the cone holds
      // exactly and the gap is the square of a slide that shrinks with every round.
      settled = !out.in_contact || still_touching(scene, cs, x, reach + kSlideGap) || pass + 2 >= kMaxPasses;
      continue;
    }
    x = x + (target - x) * hit.fraction;
    out.visit(x);
  }
  if (!out.in_contact) ps.slipping = false;
  out.position = x;
  return out;
}

// A body other than the one the proxy rides on that moved since the last tick may have moved
// into the proxy: its motion relative to the proxy is a sweep in its frame, from where the proxy
// was in its last pose to where it is in this one, here done in world at this pose. Where that
// meets the surface, the body has pushed the proxy there. Without it a body that moves more than
// the proxy's radius a tick passed through it (all of a point proxy), and the proxy then held
// the device from inside. Bodies that did not move cost one comparison.
glm::dvec3 carry_by_moving_bodies(const ContactModel& model, std::size_t finger, ContactState& state,
                                  const ProxyState& ps, glm::dvec3 start) {
  const double radius = model.finger(finger).radius_m + model.settings().skin_m;
  for (std::uint32_t b = 0; b < state.last_poses.size(); ++b) {
    const BodyPose& now = state.scene.pose(b);
    const BodyPose& last = state.last_poses[b];
    if (b == ps.anchor_body || (now.position_m == last.position_m && now.orientation == last.orientation)) continue;
    const glm::dvec3 from = to_world(now, to_body(last, ps.last_proxy_world_m));
    if (from == start) continue;
    const CastHit hit = state.scene.sphere_cast(from, start, radius, finger, 0.0, 0.0, b);
    if (hit.hit()) start = from + (start - from) * hit.fraction;
  }
  return start;
}

void add_wrench(std::span<BodyWrench> wrenches, const ProximityScene& scene, std::uint32_t body,
                const glm::dvec3& force, const glm::dvec3& point) {
  BodyWrench& w = wrenches[body];
  w.force_n += force;
  w.torque_nm += glm::cross(point - scene.pose(body).position_m, force);
}

}  // namespace

ContactState::ContactState(const ContactModel& model)
    : proxies(model.finger_count()),
      scene(model.proximity(), 1u << 14, model.finger_count()),
      model(&model),
      last_poses(model.body_count()) {}

void ContactState::place_proxy(std::size_t i, const glm::dvec3& world_point_m) {
  ProxyState& ps = proxies[i];
  ps = ProxyState{};
  ps.position_m = world_point_m;
  ps.placed = true;
  ps.last_proxy_world_m = world_point_m;
  ps.last_device_m = world_point_m;
}

void ContactState::forget_motion() {
  have_last_poses = false;
  // each proxy starts again where it was, as if just placed: no velocity across the jump, and the
  // start rule, since a body may have landed on it (or its own may have moved off under it)
  for (std::size_t i = 0; i < proxies.size(); ++i) {
    if (proxies[i].placed) place_proxy(i, proxies[i].last_proxy_world_m);
  }
}

std::uint64_t ContactState::hash() const {
  std::uint64_t h = 1469598103934665603ull;
  const auto mix = [&h](const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      h ^= bytes[i];
      h *= 1099511628211ull;
    }
  };
  const auto mix_vec = [&mix](const glm::dvec3& v) { mix(&v.x, sizeof(double) * 3); };
  for (const ProxyState& p : proxies) {
    mix_vec(p.position_m);
    mix(&p.anchor_body, sizeof p.anchor_body);
    const unsigned char flags[4] = {p.placed, p.has_velocity, p.slipping, p.torsion_slipping};
    mix(flags, sizeof flags);
    mix_vec(p.last_proxy_world_m);
    mix_vec(p.last_device_m);
    mix(&p.torsion_proxy_rad, sizeof(double));
    mix(&p.torsion_relative_rad, sizeof(double));
    const double q[4] = {p.last_anchor_orientation.w, p.last_anchor_orientation.x, p.last_anchor_orientation.y,
                         p.last_anchor_orientation.z};
    mix(q, sizeof q);
  }
  // the last update's poses decide which bodies moved into a proxy at the next
  const unsigned char have = have_last_poses;
  mix(&have, 1);
  for (std::uint32_t b = 0; b < last_poses.size(); ++b) {
    const BodyPose& p = scene.pose(b);
    mix_vec(p.position_m);
    const double q[4] = {p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z};
    mix(q, sizeof q);
  }
  return h;
}

ContactStatus update(const ContactModel& model, std::span<const BodyPose> poses_in,
                     std::span<const glm::dvec3> device_points_in, double dt_s, ContactState& state,
                     std::span<BodyWrench> wrenches_out) {
  if (check_inputs(model, poses_in, device_points_in, dt_s, state, wrenches_out).kind != InputProblem::none) {
    return ContactStatus::bad_input;
  }
  // 1. instances to this tick's poses, unit quaternions (set_poses normalises them: a proxy
  // carried into a body's frame and back must land where it was); only the top level is
  // rebuilt. The last update's poses are kept to tell which bodies moved.
  for (std::uint32_t b = 0; b < state.last_poses.size(); ++b) state.last_poses[b] = state.scene.pose(b);
  state.scene.set_poses(poses_in);
  const ProximityScene& scene = state.scene;
  ConstraintSet cs;
  for (std::size_t i = 0; i < model.finger_count(); ++i) {
    ProxyState& ps = state.proxies[i];
    const FingerSettings& fs = model.finger(i);
    const glm::dvec3 xd = device_points_in[i];
    // a proxy starts only outside every body and clear of its skin: placed inside one it would
    // be held there from within and pull the device in, and one placed on a surface has no side
    // to leave by. Until the device is clear the finger feels nothing.
    if (!ps.has_velocity) {
      const glm::dvec3 at = ps.placed ? ps.position_m : xd;
      const std::uint32_t inside = state.scene.inside_body(at, fs.radius_m + 0.5 * model.settings().skin_m);
      if (inside != kNoBody) {
        ps = ProxyState{};  // not placed: the next update tries again at its device point
        ps.record.device_point_m = xd;
        ps.record.proxy_point_m = xd;
        ps.record.contact_point_m = xd;
        ps.record.body = inside;
        ps.record.waiting_outside = true;
        continue;
      }
    }
    if (!ps.placed) state.place_proxy(i, xd);

    // 2. the proxy rides on the body it touched last tick, and is pushed by any other that moved
    // into it
    glm::dvec3 start = ps.anchor_body == kNoBody ? ps.position_m : to_world(scene.pose(ps.anchor_body), ps.position_m);
    // (not one placed this tick: it had no place among last tick's poses)
    if (state.have_last_poses && ps.has_velocity) start = carry_by_moving_bodies(model, i, state, ps, start);

    // 3. god-object move with friction
    const ProxyOutcome o = move_proxy(model, i, state.scene, start, xd, ps, cs);

    // 4. visco-elastic coupling; the first tick after a placement has no device velocity yet, and
    // (x_d - placement) / dt would be a damping spike of b / dt times the offset
    const bool moving = ps.has_velocity;
    ps.has_velocity = true;
    const glm::dvec3 v_p = moving ? (o.position - ps.last_proxy_world_m) / dt_s : glm::dvec3(0.0);
    const glm::dvec3 v_d = moving ? (xd - ps.last_device_m) / dt_s : glm::dvec3(0.0);
    const glm::dvec3 force = (o.position - xd) * fs.stiffness_n_per_m + (v_p - v_d) * fs.damping_ns_per_m;

    ProxyRecord& rec = ps.record;
    const bool was_on = rec.in_contact && ps.anchor_body == o.body;
    rec = ProxyRecord{};
    rec.device_point_m = xd;
    rec.proxy_point_m = o.position;
    rec.contact_point_m = o.position;
    rec.force_n = force;
    rec.in_contact = o.in_contact;
    rec.constraint_count = o.active_count;
    rec.path = o.path;
    rec.path_length = o.path_length;

    // 5. soft finger torsion and the reaction on the touched bodies
    if (o.in_contact) {
      rec.normal = o.normal;
      rec.body = o.body;
      rec.slipping = ps.slipping;
      rec.normal_force_n = glm::dot(force, o.normal);
      rec.tangential_force_n = force - o.normal * rec.normal_force_n;
      rec.contact_point_m = o.position - o.normal * fs.radius_m;
      const glm::dquat q_now = scene.pose(o.body).orientation;
      double twist_rate = 0.0;
      if (was_on) {
        const double delta = twist_about(q_now * glm::conjugate(ps.last_anchor_orientation), o.normal);
        ps.torsion_relative_rad += delta;
        twist_rate = delta / dt_s;
      } else {
        ps.torsion_relative_rad = 0.0;
        ps.torsion_proxy_rad = 0.0;
        ps.torsion_slipping = false;
      }
      ps.last_anchor_orientation = q_now;
      const SoftFingerSettings& soft = fs.soft;
      if (soft.torsional_stiffness_nm_per_rad > 0.0) {
        const FrictionPair fr = model.friction(i, o.body);
        const double mu = ps.torsion_slipping ? fr.dynamic_friction : fr.static_friction;
        const double f_n = fs.stiffness_n_per_m * o.depth_m;
        double tau_max = torsion_gamma_m(soft, mu, f_n) * f_n;
        // the limit curve (f_t / f_t,max)^2 + (tau / tau_max)^2 <= 1 (REFERENCES.md 3): f_t,max is
        // the linear contact's cone, mu_d while it slides, so a sliding contact holds no torque
        const double mu_t = ps.slipping ? fr.dynamic_friction : fr.static_friction;
        if (soft.limit_curve && mu_t > 0.0) {
          const double ratio = std::min(1.0, glm::length(o.position - o.goal) / (mu_t * o.depth_m));
          tau_max *= std::sqrt(1.0 - ratio * ratio);
        }
        const TorsionStep ts =
            torsion_step(ps.torsion_proxy_rad, ps.torsion_relative_rad, tau_max, soft.torsional_stiffness_nm_per_rad);
        ps.torsion_proxy_rad = ts.proxy_angle_rad;
        ps.torsion_slipping = ts.slipping;
        rec.torsion_slipping = ts.slipping;
        // damping only while stuck, and never beyond tau_max: friction bounds the whole torque
        double torque = ts.torque_nm;
        if (!ts.slipping) {
          torque = std::clamp(torque - soft.torsional_damping_nms_per_rad * twist_rate, -tau_max, tau_max);
        }
        rec.torsion_torque_nm = torque;
      }
      // the reaction -F, split between the touched bodies by how hard the device pushes into
      // each one's planes (usually one body takes it all), at each contact point
      double total = 0.0;
      for (std::size_t k = 0; k < cs.count; ++k) total += std::max(0.0, -glm::dot(cs.items[k].normal, xd - o.position));
      if (total > 0.0) {
        for (std::size_t k = 0; k < cs.count; ++k) {
          const double w = std::max(0.0, -glm::dot(cs.items[k].normal, xd - o.position)) / total;
          if (w > 0.0) {
            add_wrench(wrenches_out, state.scene, cs.items[k].body, -force * w,
                       o.position - cs.items[k].normal * fs.radius_m);
          }
        }
      } else {
        add_wrench(wrenches_out, state.scene, o.body, -force, rec.contact_point_m);
      }
      wrenches_out[o.body].torque_nm += o.normal * rec.torsion_torque_nm;
      ps.anchor_body = o.body;
      ps.position_m = to_body(scene.pose(o.body), o.position);
    } else {
      ps.anchor_body = kNoBody;
      ps.position_m = o.position;
      ps.torsion_relative_rad = 0.0;
      ps.torsion_proxy_rad = 0.0;
      ps.torsion_slipping = false;
    }
    ps.last_proxy_world_m = o.position;
    ps.last_device_m = xd;
  }
  state.have_last_poses = true;
  return ContactStatus::ok;
}

std::string explain_bad_input(const ContactModel& model, std::span<const BodyPose> poses_in,
                              std::span<const glm::dvec3> device_points_in, double dt_s, const ContactState& state,
                              std::span<const BodyWrench> wrenches_out) {
  const InputProblem p = check_inputs(model, poses_in, device_points_in, dt_s, state, wrenches_out);
  const std::size_t bodies = model.body_count(), fingers = model.finger_count();
  char text[320] = "";
  switch (p.kind) {
    case InputProblem::none:
      return "";
    case InputProblem::state_model:
      std::snprintf(text, sizeof text,
                    "contact update: the contact state was made for %s (%zu fingers) and the model has %zu "
                    "fingers and %zu bodies: make a new ContactState from this model (after a scene reload too)",
                    state.model == &model ? "this model but holds a different number of proxies" : "another model",
                    state.proxies.size(), fingers, bodies);
      break;
    case InputProblem::pose_count:
    case InputProblem::device_count:
    case InputProblem::wrench_count: {
      // a span of the wrong length: what was passed, how many, what the model has, what to pass
      struct Count {
        const char *before, *what;
        std::size_t given, wanted;
        const char *units, *fix;
      };
      const Count c =
          p.kind == InputProblem::pose_count
              ? Count{"", "body poses", poses_in.size(), bodies, "bodies",
                      "pass one pose per contact body, in body order"}
          : p.kind == InputProblem::device_count
              ? Count{"", "device points", device_points_in.size(), fingers, "fingers",
                      "pass one device point per finger, in finger order"}
              : Count{"room for ", "wrenches", wrenches_out.size(), bodies, "bodies",
                      "pass one wrench per contact body"};
      std::snprintf(text, sizeof text, "contact update: %s%zu %s for a model of %zu %s: %s", c.before, c.given, c.what,
                    c.wanted, c.units, c.fix);
      break;
    }
    case InputProblem::time_step:
      std::snprintf(text, sizeof text,
                    "contact update: time step %.9g s: it must be positive and finite, in seconds, from %g to %g "
                    "(0.001 at 1 kHz)",
                    dt_s, kMinTimeStep, kMaxTimeStep);
      break;
    case InputProblem::position:
    case InputProblem::device: {
      const bool body = p.kind == InputProblem::position;
      const glm::dvec3& x = body ? poses_in[p.index].position_m : device_points_in[p.index];
      std::snprintf(text, sizeof text, "contact update: %s %zu's %s (%.9g, %.9g, %.9g) is not finite: %s",
                    body ? "body" : "finger", p.index, body ? "position" : "device point", x.x, x.y, x.z,
                    body ? "the simulation state that gave it has diverged; restore or reset the body"
                         : "the device reported garbage or vanished; pass its last good point or stop the session");
      break;
    }
    case InputProblem::orientation: {
      const glm::dquat& q = poses_in[p.index].orientation;
      std::snprintf(text, sizeof text,
                    "contact update: body %zu's orientation (w, x, y, z) = (%.9g, %.9g, %.9g, %.9g) has |q|^2 = %.9g, "
                    "not 1 within 1e-6: normalise it",
                    p.index, q.w, q.x, q.y, q.z, glm::dot(q, q));
      break;
    }
  }
  return text;
}

}  // namespace graspsim::contact
