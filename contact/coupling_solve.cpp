// The couplings of the fingers on a body that answers, solved with its response over the coming
// step (contact/README.md, "Coupling"). Each finger's spring-damper takes the body's velocity
// change over the step implicitly (linearly implicit Euler with the body; the virtual coupling
// integrated with the object as Otaduy & Lin 2006 do, the implicit spring of the soft step of
// Catto's Box2D v3 solver), the device's point held over the step:
//   F_i = k_i (x_p,i - x_d,i) + b_i (v_p,i - v_d,i) + (k_i dt + b_i) (v_p,i+ - v_p,i,now),
//   v_p,i+ = v_free,i - sum_j W_ij F_j,  W_ij = dt (s_j / m - [a_i]x I^-1 [r_j]x),
// a_i the proxy centre and r_j the reaction's point from the centre of mass, s_j the share of the
// reaction on this body, v_p,i the proxy's velocity over the last tick. Every finger starts with
// 3 unknowns (stuck to the body over the step); one whose force would leave its cone (mu_s, mu_d
// while it slides) lies on the cone's rim, F = f (n + mu t) with t where the solve put it, with
// one row along n; one that would pull is released (F = 0), and the rest are solved again.
// v_free is the body's velocity at the step's end without the fingers: sim's response (gravity,
// the wrench so far) plus what its contacts did over the last step beyond the last prediction
// (a support's push), bounded.
#include <cmath>
#include <cstddef>

#include <glm/geometric.hpp>

#include "contact/friction_cone.hpp"
#include "contact/update_stages.hpp"
#include "sim/finite.hpp"

namespace graspsim::contact {
namespace {

enum Mode : std::uint8_t { kStuck = 0, kRim = 1, kReleased = 2 };

std::size_t unknowns(const SolveMember& m) { return m.mode == kStuck ? 3 : m.mode == kRim ? 1 : 0; }

// The j-th direction of a member's unknown force, or of its row.
glm::dvec3 basis(const SolveMember& m, std::size_t j) {
  if (m.mode == kRim) return m.rim;
  glm::dvec3 e(0.0);
  e[static_cast<glm::length_t>(j)] = 1.0;
  return e;
}
glm::dvec3 row(const SolveMember& m, const glm::dvec3& normal, std::size_t j) {
  return m.mode == kRim ? normal : basis(m, j);
}

// Solves the n x n row-major system in place by Gaussian elimination with partial pivoting (the
// first largest pivot: the same bits every run); the answer is left in rhs. False if singular.
bool solve_in_place(std::size_t n, double* a, double* rhs) {
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < n; ++r) {
      if (std::abs(a[r * n + c]) > std::abs(a[pivot * n + c])) pivot = r;
    }
    if (!(std::abs(a[pivot * n + c]) > 1e-300)) return false;
    if (pivot != c) {
      for (std::size_t k = 0; k < n; ++k) std::swap(a[c * n + k], a[pivot * n + k]);
      std::swap(rhs[c], rhs[pivot]);
    }
    for (std::size_t r = c + 1; r < n; ++r) {
      const double f = a[r * n + c] / a[c * n + c];
      if (f == 0.0) continue;
      for (std::size_t k = c; k < n; ++k) a[r * n + k] -= f * a[c * n + k];
      rhs[r] -= f * rhs[c];
    }
  }
  for (std::size_t c = n; c-- > 0;) {
    double v = rhs[c];
    for (std::size_t k = c + 1; k < n; ++k) v -= a[c * n + k] * rhs[k];
    rhs[c] = v / a[c * n + c];
  }
  return true;
}

struct Body {
  const BodyResponse& response;
  glm::dvec3 centre;
  double dt;
  // how the proxy of g moves, per second, under a force F on the finger of h (the reaction -F)
  glm::dvec3 mobility(const SolveMember& g, const SolveMember& h, const glm::dvec3& f) const {
    const glm::dvec3 spin = response.inverse_inertia_world * glm::cross(h.moment_arm, f);
    return dt * (response.inverse_mass_per_kg * h.share * f + glm::cross(spin, g.arm));
  }
};

// The forces of the group's members for their present modes, into each member's record.force_n
// (not yet its parts). False if the system is singular.
bool solve_modes(const Body& body, std::span<SolveMember> group, const ContactState& state,
                 CouplingScratch& scratch, std::span<glm::dvec3> forces) {
  std::size_t n = 0;
  for (SolveMember& m : group) {
    m.offset = n;
    n += unknowns(m);
  }
  double* a = scratch.matrix.data();
  double* rhs = scratch.rhs.data();
  for (const SolveMember& g : group) {
    const glm::dvec3& normal = state.proxies[g.finger].record.normal;
    for (std::size_t i = 0; i < unknowns(g); ++i) rhs[g.offset + i] = glm::dot(row(g, normal, i), g.target);
    // each column of g's rows once: how g's proxy answers h's unknown
    for (const SolveMember& h : group) {
      for (std::size_t j = 0; j < unknowns(h); ++j) {
        const glm::dvec3 b = basis(h, j);
        const glm::dvec3 column = (&g == &h ? b : glm::dvec3(0.0)) + g.gain_ns_per_m * body.mobility(g, h, b);
        for (std::size_t i = 0; i < unknowns(g); ++i) a[(g.offset + i) * n + h.offset + j] = glm::dot(row(g, normal, i), column);
      }
    }
  }
  if (!solve_in_place(n, a, rhs)) return false;
  for (std::size_t k = 0; k < group.size(); ++k) {
    const SolveMember& m = group[k];
    glm::dvec3 f(0.0);
    for (std::size_t j = 0; j < unknowns(m); ++j) f += rhs[m.offset + j] * basis(m, j);
    forces[k] = f;
  }
  return true;
}

// The members that left their mode's bounds move on: a stuck finger beyond mu F_n (mu_s, or mu_d
// while it slides) to the rim, one that would pull is released. Returns whether any moved.
bool update_modes(const ContactModel& model, std::uint32_t body, std::span<SolveMember> group,
                  const ContactState& state, std::span<const glm::dvec3> forces) {
  bool moved = false;
  for (std::size_t k = 0; k < group.size(); ++k) {
    SolveMember& m = group[k];
    if (m.mode == kReleased) continue;
    const glm::dvec3& normal = state.proxies[m.finger].record.normal;
    const double f_n = glm::dot(forces[k], normal);
    if (!(f_n > 0.0)) {
      m.mode = kReleased;
      moved = true;
      continue;
    }
    const glm::dvec3 f_t = forces[k] - normal * f_n;
    const FrictionPair pair = model.friction(m.finger, body);
    const double mu = state.proxies[m.finger].slipping ? pair.dynamic_friction : pair.static_friction;
    const double t = glm::length(f_t);
    if (m.mode == kStuck && t > mu * f_n) {
      m.mode = kRim;
      m.rim = normal + f_t * (mu / t);
      moved = true;
    }
  }
  return moved;
}

// What sim's contacts and anything else unknown to the last prediction did to the body's
// velocity over the last step (measured: now less predicted), to go on doing it over this one; no
// more than the change the prediction knew of (gravity, the fingers), so that a support's
// steady push is kept and an impact's one-off kick is not repeated.
glm::dvec3 unpredicted(const glm::dvec3& now, const glm::dvec3& start, const glm::dvec3& predicted) {
  const glm::dvec3 d = now - predicted;
  const double bound = glm::length(predicted - start), size = glm::length(d);
  return size > bound ? d * (bound / size) : d;
}

// One body's fingers: the members of the group, every one stuck to start with.
void solve_body(const ContactModel& model, const BodyResponse& response, std::uint32_t body, double dt_s,
                std::span<SolveMember> group, ContactState& state, std::span<BodyWrench> wrenches_out) {
  const glm::dvec3 centre = state.scene.pose(body).position_m;
  // what already acts on the body this step: the response's free velocity, and the explicit
  // reactions gathered so far (torsion, shares of fingers on other bodies)
  const BodyWrench& explicit_wrench = wrenches_out[body];
  const glm::dvec3 v_known = response.free_linear_m_per_s + dt_s * response.inverse_mass_per_kg * explicit_wrench.force_n;
  const glm::dvec3 w_known =
      response.free_angular_rad_per_s + dt_s * (response.inverse_inertia_world * explicit_wrench.torque_n_m);
  const glm::dvec3 v0 = v_known + state.coupling.unpredicted_linear[body];
  const glm::dvec3 w0 = w_known + state.coupling.unpredicted_angular[body];
  for (SolveMember& m : group) {
    const ProxyRecord& rec = state.proxies[m.finger].record;
    const ReactionSplit& split = state.coupling.splits[m.finger];
    const FingerSettings& fs = model.finger(m.finger);
    m.arm = rec.proxy_point_m - centre;
    m.share = 0.0;
    m.moment_arm = glm::dvec3(0.0);
    for (std::size_t k = 0; k < split.count; ++k) {
      if (split.body[k] != body) continue;
      m.share += split.share[k];
      m.moment_arm += split.share[k] * (split.point[k] - centre);
    }
    m.gain_ns_per_m = fs.stiffness_n_per_m * dt_s + fs.damping_ns_per_m;
    const glm::dvec3 v_free = v0 + glm::cross(w0, m.arm);
    // the explicit coupling k (x_p - x_d) + b (v_p - v_d), v_p the proxy's velocity over the last
    // tick, plus (k dt + b) times the change the step makes to it, v_p+ - v_p,now: where the body
    // keeps its velocity this is the explicit force (an object carried with the device feels no
    // drag), where the fingers' forces change it they are held back by it
    const glm::dvec3 v_now = response.linear_m_per_s + glm::cross(response.angular_rad_per_s, m.arm);
    m.target = fs.stiffness_n_per_m * (rec.proxy_point_m - rec.device_point_m) +
               fs.damping_ns_per_m * (split.proxy_velocity_m_per_s - split.device_velocity_m_per_s) +
               m.gain_ns_per_m * (v_free - v_now);
    // a sliding finger too: the body's response decides where in the cone its force lies, and the
    // way it slides (its direction from last tick's spring would flip with every overshoot)
    m.mode = kStuck;
  }
  const Body b{response, centre, dt_s};
  // at most every member moved twice (stuck, rim, released): then the modes hold
  const std::span<glm::dvec3> forces(state.coupling.forces.data(), group.size());
  bool solved = false;
  for (std::size_t round = 0; round <= 2 * group.size(); ++round) {
    solved = solve_modes(b, group, state, state.coupling, forces);
    if (!solved || !update_modes(model, body, group, state, forces)) break;
  }
  // the velocities at the step's end under what this solve knew of, for the next tick
  glm::dvec3 v_end = v_known, w_end = w_known;
  for (std::size_t k = 0; k < group.size() && solved; ++k) {
    const SolveMember& m = group[k];
    v_end -= dt_s * response.inverse_mass_per_kg * m.share * forces[k];
    w_end -= dt_s * (response.inverse_inertia_world * glm::cross(m.moment_arm, forces[k]));
  }
  state.predictions[body] = {response.linear_m_per_s, response.angular_rad_per_s, v_end, w_end, solved};
  state.coupling.solved[body] = 1;
  for (std::size_t k = 0; k < group.size(); ++k) {
    const SolveMember& m = group[k];
    ProxyState& ps = state.proxies[m.finger];
    ProxyRecord& rec = ps.record;
    if (solved && sim::is_finite(forces[k])) {
      // the cone once more, for rounding: a stuck force on its rim may lie an ulp outside (and
      // what it took off is recorded: more than rounding would be the solve's fault)
      const FrictionPair mu = model.friction(m.finger, body);
      const double mu_now = ps.slipping ? mu.dynamic_friction : mu.static_friction;
      set_record_force(limit_to_cone(forces[k], rec.normal, mu_now), rec);
      rec.cone_excess_n = cone_excess(forces[k], rec.normal, mu_now);
    }
    add_reaction_forces(state.coupling.splits[m.finger], state.scene, rec, wrenches_out);
  }
}

}  // namespace

void solve_couplings(const ContactModel& model, std::span<const BodyResponse> responses, double dt_s,
                     ContactState& state, std::span<BodyWrench> wrenches_out) {
  CouplingScratch& scratch = state.coupling;
  if (responses.empty()) {
    // an update without responses predicts nothing: the next one with them starts afresh
    for (BodyPrediction& p : state.predictions) p.valid = false;
    return;
  }
  // what each body's last prediction missed, before this tick's replace them
  for (std::uint32_t b = 0; b < state.predictions.size(); ++b) {
    const BodyPrediction& p = state.predictions[b];
    const BodyResponse& r = responses[b];
    const bool known = p.valid && answers(responses, b);
    scratch.unpredicted_linear[b] =
        known ? unpredicted(r.linear_m_per_s, p.start_linear_m_per_s, p.end_linear_m_per_s) : glm::dvec3(0.0);
    scratch.unpredicted_angular[b] =
        known ? unpredicted(r.angular_rad_per_s, p.start_angular_rad_per_s, p.end_angular_rad_per_s) : glm::dvec3(0.0);
    scratch.solved[b] = 0;
  }
  for (std::size_t i = 0; i < model.finger_count(); ++i) {
    if (!scratch.splits[i].solved) continue;
    // the fingers on this body, in finger order
    const std::uint32_t body = state.proxies[i].record.body;
    std::size_t count = 0;
    for (std::size_t j = i; j < model.finger_count(); ++j) {
      if (!scratch.splits[j].solved || state.proxies[j].record.body != body) continue;
      scratch.splits[j].solved = false;
      scratch.members[count++].finger = static_cast<std::uint32_t>(j);
    }
    solve_body(model, responses[body], body, dt_s, {scratch.members.data(), count}, state, wrenches_out);
  }
  // every other body that answers is predicted too, so that the tick a finger lands on it knows
  // what held it up the step before (a table's push; without, that tick's solve would have the
  // fingers carry its weight)
  for (std::uint32_t b = 0; b < state.predictions.size(); ++b) {
    if (scratch.solved[b]) continue;
    BodyPrediction& p = state.predictions[b];
    p.valid = answers(responses, b);
    if (!p.valid) continue;
    const BodyResponse& r = responses[b];
    p.start_linear_m_per_s = r.linear_m_per_s;
    p.start_angular_rad_per_s = r.angular_rad_per_s;
    p.end_linear_m_per_s = r.free_linear_m_per_s + dt_s * r.inverse_mass_per_kg * wrenches_out[b].force_n;
    p.end_angular_rad_per_s = r.free_angular_rad_per_s + dt_s * (r.inverse_inertia_world * wrenches_out[b].torque_n_m);
  }
}

}  // namespace graspsim::contact
