// Contact solver: the rows of each manifold, prepared once per step, and what is done with
// them around the passes (solver_iterate.cpp): warm starting (Catto 2005, 2014), restitution
// as a separate pass after the velocity passes (Box2D v3), the rigid solver's split impulses
// for position correction (Catto 2006; Bullet's split impulse: penetration is removed by
// pseudo velocities that move the bodies but are then thrown away, so correction adds no
// kinetic energy), and the step's impulses (the soft step's summed over its sub-steps) for
// the next step and the contact forces.
//
// Friction is a circular cone: the two tangent impulses are one 2-D block with its 2x2
// effective mass, and the impulse is the one of least kinetic energy in the disk of radius
// mu * normal impulse (disk_impulse.hpp), so the friction force opposes the slip whatever the
// tangent basis: friction is isotropic. mu is mu_s while the point slides slower than
// WorldSettings::static_friction_speed_m_per_s at the start of the step, mu_d otherwise.
// Rolling and torsional resistance (optional) are angular rows per manifold about the
// tangents (one 2-D block, as friction) and the normal, each limited to coefficient * the
// manifold's normal impulse.
// Per pair: mu = sqrt(mu_a mu_b) (each of mu_s, mu_d, rolling, torsional), restitution =
// max(e_a, e_b).
#include <algorithm>
#include <cmath>

#include "sim/math.hpp"
#include "sim/solver_pair.hpp"
#include "sim/stages.hpp"

namespace graspsim::sim {

void prepare_contacts(const Model& model, State& s) {
  StepScratch& w = s.scratch;
  for (std::size_t i = 0; i < model.body_count(); ++i)  // only dynamic bodies' are read
    if (model.bodies[i].motion == MotionType::dynamic)
      w.inverse_inertia_world[i] = rotate_diagonal(s.orientation[i], model.bodies[i].inverse_inertia_per_kg_m2);
  const double slow = model.settings.static_friction_speed_m_per_s;
  // each sub-step starts from the last one's impulses: the first from the last step's share
  const bool soft = model.settings.contact_solver == ContactSolver::soft_step;
  const double share = soft ? 1.0 / model.settings.substeps : 1.0;
  if (soft) {  // the moves since the step began, which the rows' separations follow
    std::fill(w.moved_m.begin(), w.moved_m.end(), glm::dvec3(0.0));
    std::fill(w.turned_rad.begin(), w.turned_rad.end(), glm::dvec3(0.0));
  }
  w.elapsed_s = 0.0;
  for (std::size_t m = 0; m < s.manifold_count; ++m) {
    const ContactManifold& man = s.manifolds[m];
    ContactConstraint& c = w.constraints[m];
    const Body& ba = model.bodies[man.body_a];
    const Body& bb = model.bodies[man.body_b];
    c.body_a = man.body_a;
    c.body_b = man.body_b;
    c.normal = man.normal;
    tangent_basis(c.normal, c.tangent[0], c.tangent[1]);
    c.restitution = std::max(ba.material.restitution, bb.material.restitution);
    c.inverse_mass_a = ba.inverse_mass_per_kg;
    c.inverse_mass_b = bb.inverse_mass_per_kg;
    c.dynamic_a = ba.motion == MotionType::dynamic;
    c.dynamic_b = bb.motion == MotionType::dynamic;
    const bool static_a = ba.motion == MotionType::static_body, static_b = bb.motion == MotionType::static_body;
    const glm::dmat3& inv_ia = w.inverse_inertia_world[c.body_a];
    const glm::dmat3& inv_ib = w.inverse_inertia_world[c.body_b];
    const double mu_s = std::sqrt(ba.material.static_friction * bb.material.static_friction);
    const double mu_d = std::sqrt(ba.material.dynamic_friction * bb.material.dynamic_friction);
    c.rolling_friction_m = std::sqrt(ba.material.rolling_friction_m * bb.material.rolling_friction_m);
    c.torsional_friction_m = std::sqrt(ba.material.torsional_friction_m * bb.material.torsional_friction_m);
    for (int d = 0; d < 3; ++d) {
      c.angular_impulse_n_m_s[d] = share * glm::dot(man.angular_impulse_n_m_s, direction(c, d));
      c.angular_impulse_sum_n_m_s[d] = 0.0;
    }
    if (c.rolling_friction_m > 0.0 || c.torsional_friction_m > 0.0) {
      for (int d = 0; d < 3; ++d) {
        if (c.dynamic_a) c.angular_spin_a[d] = inv_ia * direction(c, d);
        if (c.dynamic_b) c.angular_spin_b[d] = inv_ib * direction(c, d);
      }
      // angular effective inverse masses: axis_i^T (I_a^-1 + I_b^-1) axis_j (dynamic bodies')
      auto angular = [&](int i, int j) {
        double k = 0.0;
        if (c.dynamic_a) k += glm::dot(direction(c, i), c.angular_spin_a[j]);
        if (c.dynamic_b) k += glm::dot(direction(c, i), c.angular_spin_b[j]);
        return k;
      };
      const double torsion = angular(0, 0);
      c.torsion_mass_kg_m2 = torsion > 0.0 ? 1.0 / torsion : 0.0;
      c.rolling_inverse_mass = {angular(1, 1), angular(1, 2), angular(2, 2)};
      c.rolling_mass = c.rolling_inverse_mass.inverse();
    }
    c.point_count = man.point_count;
    const glm::dvec3 dv_lin = s.linear_velocity_m_per_s[c.body_b] - s.linear_velocity_m_per_s[c.body_a];
    for (std::uint32_t k = 0; k < man.point_count; ++k) {
      const ContactPoint& p = man.points[k];
      ContactConstraintPoint& q = c.points[k];
      q.anchor_a_m = p.position_m - s.position_m[c.body_a];
      q.anchor_b_m = p.position_m - s.position_m[c.body_b];
      for (int d = 0; d < 3; ++d) {  // a static body's arms are never read
        const glm::dvec3& dir = direction(c, d);
        if (!static_a) q.arm_a[d] = glm::cross(q.anchor_a_m, dir);
        if (!static_b) q.arm_b[d] = glm::cross(q.anchor_b_m, dir);
        if (c.dynamic_a) q.spin_a[d] = inv_ia * q.arm_a[d];
        if (c.dynamic_b) q.spin_b[d] = inv_ib * q.arm_b[d];
      }
      // J M^-1 J^T between rows i and j (directions orthonormal, so the linear part is diagonal;
      // a body the solve does not move adds nothing)
      auto inverse_mass = [&](int i, int j) {
        double k = i == j ? c.inverse_mass_a + c.inverse_mass_b : 0.0;
        if (c.dynamic_a) k += glm::dot(q.arm_a[i], q.spin_a[j]);
        if (c.dynamic_b) k += glm::dot(q.arm_b[i], q.spin_b[j]);
        return k;
      };
      const double kn = inverse_mass(0, 0);
      q.normal_mass_kg = kn > 0.0 ? 1.0 / kn : 0.0;
      q.tangent_inverse_mass = {inverse_mass(1, 1), inverse_mass(1, 2), inverse_mass(2, 2)};
      q.tangent_mass = q.tangent_inverse_mass.inverse();
      for (int t = 0; t < 2; ++t) {
        q.tangent_impulse_n_s[t] = share * glm::dot(p.tangent_impulse_n_s, c.tangent[t]);
        q.tangent_impulse_sum_n_s[t] = 0.0;
      }
      q.normal_impulse_n_s = share * p.normal_impulse_n_s;
      q.normal_impulse_sum_n_s = 0.0;
      q.position_impulse_n_s = 0.0;
      q.max_normal_impulse_n_s = 0.0;
      q.separation_m = p.separation_m;
      // velocities before this step's gravity and wrench (Box2D v3 order; a static body has none)
      glm::dvec3 dv = dv_lin;
      if (!static_b) dv += glm::cross(s.angular_velocity_rad_per_s[c.body_b], q.anchor_b_m);
      if (!static_a) dv -= glm::cross(s.angular_velocity_rad_per_s[c.body_a], q.anchor_a_m);
      q.relative_velocity_m_per_s = glm::dot(dv, c.normal);
      const double slip = glm::length(dv - q.relative_velocity_m_per_s * c.normal);
      q.friction = slip < slow ? mu_s : mu_d;
    }
  }
}

void fixed_speeds(const Model& model, State& s) {
  const Velocities vel = real_velocities(s);
  for (std::size_t m = 0; m < s.manifold_count; ++m) {
    ContactConstraint& c = s.scratch.constraints[m];
    if (c.dynamic_a && c.dynamic_b) continue;
    // a static body has no speed; a kinematic one keeps its velocity through the step
    const BodyId f = c.dynamic_a ? c.body_b : c.body_a;
    const bool moving = model.bodies[f].motion == MotionType::kinematic;
    for (std::uint32_t k = 0; k < c.point_count; ++k) {
      ContactConstraintPoint& q = c.points[k];
      for (int d = 0; d < 3; ++d)
        q.fixed_speed_m_per_s[d] =
            moving ? glm::dot(direction(c, d), vel.v[f]) + glm::dot(vel.w[f], c.dynamic_a ? q.arm_b[d] : q.arm_a[d]) : 0.0;
    }
  }
}

void warm_start(const Model& /*model*/, State& s, bool first) {
  const Velocities vel = real_velocities(s);
  for (std::size_t m = 0; m < s.manifold_count; ++m) {
    ContactConstraint& c = s.scratch.constraints[m];
    const bool resistance = c.rolling_friction_m > 0.0 || c.torsional_friction_m > 0.0;
    if (!first) {  // the last sub-step's impulses are done: into the step's sums
      for (std::uint32_t k = 0; k < c.point_count; ++k) {
        ContactConstraintPoint& q = c.points[k];
        q.normal_impulse_sum_n_s += q.normal_impulse_n_s;
        q.tangent_impulse_sum_n_s[0] += q.tangent_impulse_n_s[0];
        q.tangent_impulse_sum_n_s[1] += q.tangent_impulse_n_s[1];
      }
      if (resistance)
        for (int d = 0; d < 3; ++d) c.angular_impulse_sum_n_m_s[d] += c.angular_impulse_n_m_s[d];
    }
    with_pair<false>(vel, c, [&](auto& pv) {
      for (std::uint32_t k = 0; k < c.point_count; ++k) {
        const ContactConstraintPoint& q = c.points[k];
        pv.apply(c, q, c.normal, 0, q.normal_impulse_n_s);
        pv.apply(c, q, c.tangent[0], 1, q.tangent_impulse_n_s[0]);
        pv.apply(c, q, c.tangent[1], 2, q.tangent_impulse_n_s[1]);
      }
      if (resistance)
        for (int d = 0; d < 3; ++d) pv.apply_angular(c, d, c.angular_impulse_n_m_s[d]);
      return true;
    });
  }
}

void apply_restitution(const Model& model, State& s) {
  const Velocities vel = real_velocities(s);
  const double threshold = model.settings.restitution_threshold_m_per_s;
  for (std::size_t m = 0; m < s.manifold_count; ++m) {
    ContactConstraint& c = s.scratch.constraints[m];
    if (c.restitution == 0.0) continue;
    with_pair<false>(vel, c, [&](auto& pv) {
      for (std::uint32_t k = 0; k < c.point_count; ++k) {
        ContactConstraintPoint& q = c.points[k];
        if (q.relative_velocity_m_per_s > -threshold || q.max_normal_impulse_n_s == 0.0) continue;
        const double vn = pv.speed(q, c.normal, 0);
        const double total =
            std::max(q.normal_impulse_n_s - q.normal_mass_kg * (vn + c.restitution * q.relative_velocity_m_per_s), 0.0);
        pv.apply(c, q, c.normal, 0, total - q.normal_impulse_n_s);
        q.normal_impulse_n_s = total;
      }
      return true;
    });
  }
}

void solve_positions(const Model& model, State& s) {
  StepScratch& w = s.scratch;
  std::fill(w.pseudo_linear_m_per_s.begin(), w.pseudo_linear_m_per_s.end(), glm::dvec3(0.0));
  std::fill(w.pseudo_angular_rad_per_s.begin(), w.pseudo_angular_rad_per_s.end(), glm::dvec3(0.0));
  Velocities pseudo = pseudo_velocities(s);
  const double rate = model.settings.position_correction_rate / model.settings.dt_s;
  const double slop = model.settings.penetration_slop_m;
  // the manifolds with a point deeper than the slop; the others have nothing to correct
  std::size_t deep = 0;
  for (std::size_t m = 0; m < s.manifold_count; ++m) {
    ContactConstraint& c = w.constraints[m];
    c.position_target = false;
    for (std::uint32_t k = 0; k < c.point_count; ++k) {
      ContactConstraintPoint& q = c.points[k];
      q.position_target_m_per_s = rate * std::max(-q.separation_m - slop, 0.0);
      c.position_target = c.position_target || q.position_target_m_per_s != 0.0;
    }
    deep += c.position_target ? 1 : 0;
  }
  for (int it = 0; it < model.settings.position_iterations && deep > 0; ++it) {
    for (std::size_t m = 0; m < s.manifold_count; ++m) {
      ContactConstraint& c = w.constraints[m];
      if (!c.position_target) continue;
      with_pair<true>(pseudo, c, [&](auto& pv) {
        bool changed = false;
        for (std::uint32_t k = 0; k < c.point_count; ++k) {
          ContactConstraintPoint& q = c.points[k];
          const double target = q.position_target_m_per_s;
          if (target == 0.0 && q.position_impulse_n_s == 0.0) continue;
          const double vn = pv.speed(q, c.normal, 0);
          const double total = std::max(q.position_impulse_n_s - q.normal_mass_kg * (vn - target), 0.0);
          pv.apply(c, q, c.normal, 0, total - q.position_impulse_n_s);
          q.position_impulse_n_s = total;
          changed = true;
        }
        return changed;
      });
    }
  }
}

void store_impulses(const Model& model, State& s) {
  const double inv_dt = 1.0 / model.settings.dt_s;
  const bool soft = model.settings.contact_solver == ContactSolver::soft_step;
  std::fill(s.contact_force_n.begin(), s.contact_force_n.end(), glm::dvec3(0.0));
  std::fill(s.contact_torque_n_m.begin(), s.contact_torque_n_m.end(), glm::dvec3(0.0));
  for (std::size_t m = 0; m < s.manifold_count; ++m) {
    const ContactConstraint& c = s.scratch.constraints[m];
    ContactManifold& man = s.manifolds[m];
    // the step's impulses: the sub-steps' before the last, and the last's (rigid: one step)
    double angular[3];
    for (int d = 0; d < 3; ++d)
      angular[d] = soft ? c.angular_impulse_sum_n_m_s[d] + c.angular_impulse_n_m_s[d] : c.angular_impulse_n_m_s[d];
    man.angular_impulse_n_m_s = angular[0] * c.normal + angular[1] * c.tangent[0] + angular[2] * c.tangent[1];
    s.contact_torque_n_m[c.body_b] += inv_dt * man.angular_impulse_n_m_s;
    s.contact_torque_n_m[c.body_a] -= inv_dt * man.angular_impulse_n_m_s;
    for (std::uint32_t k = 0; k < c.point_count; ++k) {
      const ContactConstraintPoint& q = c.points[k];
      ContactPoint& p = man.points[k];
      double normal = q.normal_impulse_n_s, t0 = q.tangent_impulse_n_s[0], t1 = q.tangent_impulse_n_s[1];
      if (soft) normal += q.normal_impulse_sum_n_s, t0 += q.tangent_impulse_sum_n_s[0], t1 += q.tangent_impulse_sum_n_s[1];
      p.normal_impulse_n_s = normal;
      p.tangent_impulse_n_s = t0 * c.tangent[0] + t1 * c.tangent[1];
      p.position_impulse_n_s = q.position_impulse_n_s;
      const glm::dvec3 force = inv_dt * (p.normal_impulse_n_s * c.normal + p.tangent_impulse_n_s);
      s.contact_force_n[c.body_b] += force;
      s.contact_torque_n_m[c.body_b] += glm::cross(q.anchor_b_m, force);
      s.contact_force_n[c.body_a] -= force;
      s.contact_torque_n_m[c.body_a] -= glm::cross(q.anchor_a_m, force);
    }
  }
}

}  // namespace graspsim::sim
