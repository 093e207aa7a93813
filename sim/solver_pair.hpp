#pragma once
// The two bodies of one manifold while its rows are solved (internal header of solver*.cpp).
// Most manifolds in a scene on a table have one body that the solve does not move (the table,
// static, or a platform, kinematic): the pair is specialised on which bodies are dynamic, so
// such a body costs neither loads, stores nor its half of every row. Its velocity's part of a
// row's speed is a constant, taken once per step (ContactConstraintPoint::fixed_speed_m_per_s).
#include <glm/geometric.hpp>

#include "sim/contact_constraint.hpp"
#include "sim/state.hpp"

namespace graspsim::sim {

/// Per-body vectors the solver reads and writes: the velocities, the split-impulse pseudo
/// velocities (rigid), or the moves since the step began (soft step).
struct Velocities {
  glm::dvec3* v;
  glm::dvec3* w;
};

inline Velocities real_velocities(State& s) { return {s.linear_velocity_m_per_s.data(), s.angular_velocity_rad_per_s.data()}; }
inline Velocities pseudo_velocities(State& s) {
  return {s.scratch.pseudo_linear_m_per_s.data(), s.scratch.pseudo_angular_rad_per_s.data()};
}
inline Velocities moves(State& s) { return {s.scratch.moved_m.data(), s.scratch.turned_rad.data()}; }

/// Row d's direction: 0 the normal, 1 and 2 the tangents.
inline const glm::dvec3& direction(const ContactConstraint& c, int d) { return d == 0 ? c.normal : c.tangent[d - 1]; }

/// Bodies a and b; A (B) when a (b) is dynamic, at least one of them is. Pseudo: the split
/// impulses' velocities, in which a fixed body stands still.
template <bool A, bool B, bool Pseudo>
struct Pair {
  glm::dvec3 va{0.0}, wa{0.0}, vb{0.0}, wb{0.0};

  Pair(const Velocities& vel, const ContactConstraint& c) {
    if constexpr (A) va = vel.v[c.body_a], wa = vel.w[c.body_a];
    if constexpr (B) vb = vel.v[c.body_b], wb = vel.w[c.body_b];
  }
  void store(const Velocities& vel, const ContactConstraint& c) const {
    if constexpr (A) vel.v[c.body_a] = va, vel.w[c.body_a] = wa;
    if constexpr (B) vel.v[c.body_b] = vb, vel.w[c.body_b] = wb;
  }
  double fixed(const ContactConstraintPoint& q, int d) const { return Pseudo ? 0.0 : q.fixed_speed_m_per_s[d]; }
  /// Relative velocity of b against a at the point along row d.
  double speed(const ContactConstraintPoint& q, const glm::dvec3& dir, int d) const {
    if constexpr (A && B) return glm::dot(dir, vb - va) + glm::dot(wb, q.arm_b[d]) - glm::dot(wa, q.arm_a[d]);
    else if constexpr (B) return glm::dot(dir, vb) + glm::dot(wb, q.arm_b[d]) - fixed(q, d);
    else return fixed(q, d) - glm::dot(dir, va) - glm::dot(wa, q.arm_a[d]);
  }
  /// The point's separation now: at the step's start plus the normal row applied to the bodies'
  /// moves since (a fixed body moves at its constant speed for `elapsed_s`). First order in the
  /// turn, which within a step is at most |w| dt: the narrowphase measures it afresh next step.
  double separation(const ContactConstraintPoint& q, const ContactConstraint& c, const Velocities& moved,
                    double elapsed_s) const {
    double gap = q.separation_m;
    if constexpr (A) gap -= glm::dot(c.normal, moved.v[c.body_a]) + glm::dot(moved.w[c.body_a], q.arm_a[0]);
    else gap += q.fixed_speed_m_per_s[0] * elapsed_s;
    if constexpr (B) gap += glm::dot(c.normal, moved.v[c.body_b]) + glm::dot(moved.w[c.body_b], q.arm_b[0]);
    else gap -= q.fixed_speed_m_per_s[0] * elapsed_s;
    return gap;
  }
  double spin_speed(const glm::dvec3& axis) const { return glm::dot(axis, wb - wa); }
  /// Angular impulse lambda about row d's axis (I^-1 axis precomputed): b gets +, a gets -.
  void apply_angular(const ContactConstraint& c, int d, double lambda) {
    if constexpr (A) wa -= lambda * c.angular_spin_a[d];
    if constexpr (B) wb += lambda * c.angular_spin_b[d];
  }
  /// Impulse lambda along row d at the point: b gets +, a gets -.
  void apply(const ContactConstraint& c, const ContactConstraintPoint& q, const glm::dvec3& dir, int d, double lambda) {
    if constexpr (A) {
      va -= (c.inverse_mass_a * lambda) * dir;
      wa -= lambda * q.spin_a[d];
    }
    if constexpr (B) {
      vb += (c.inverse_mass_b * lambda) * dir;
      wb += lambda * q.spin_b[d];
    }
  }
};

/// Calls f(pair) with the pair specialised for c's bodies, then stores the pair's velocities
/// unless f returns false.
template <bool Pseudo, class F>
void with_pair(const Velocities& vel, const ContactConstraint& c, F&& f) {
  auto run = [&](auto pair) {
    if (f(pair)) pair.store(vel, c);
  };
  if (c.dynamic_a && c.dynamic_b) run(Pair<true, true, Pseudo>(vel, c));
  else if (c.dynamic_b) run(Pair<false, true, Pseudo>(vel, c));
  else run(Pair<true, false, Pseudo>(vel, c));
}

}  // namespace graspsim::sim
