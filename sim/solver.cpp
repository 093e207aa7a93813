// Contact solver: sequential impulses with accumulated clamping and warm starting (Catto 2005,
// 2014), speculative contacts (Catto 2013), restitution as a separate pass after the velocity
// iterations (Box2D v3), and split impulses for position correction (Catto 2006; Bullet's
// split impulse): penetration is removed by pseudo velocities that move the bodies but are
// then thrown away, so correction adds no kinetic energy.
//
// Friction is a circular cone: the two tangent impulses are solved together and their vector
// clamped to the disk of radius mu * normal impulse, so the friction force opposes the sliding
// direction whatever it is. mu is mu_s while the point slides slower than
// WorldSettings::static_friction_speed_m_per_s at the start of the step, mu_d otherwise.
// Per pair: mu = sqrt(mu_a mu_b) (each of mu_s, mu_d), restitution = max(e_a, e_b).
#include <algorithm>
#include <cmath>

#include "sim/math.hpp"
#include "sim/stages.hpp"

namespace graspsim::sim {
namespace {

struct Bodies {
  std::vector<glm::dvec3>& v;
  std::vector<glm::dvec3>& w;
  const std::vector<glm::dmat3>& inv_inertia;
  const Model& model;

  double inv_mass(BodyId id) const { return model.bodies[id].inverse_mass_per_kg; }
  glm::dvec3 point_velocity(BodyId id, const glm::dvec3& r) const { return v[id] + glm::cross(w[id], r); }
  // impulse p at anchor r on body id
  void apply(BodyId id, const glm::dvec3& r, const glm::dvec3& p) {
    if (model.bodies[id].motion == MotionType::static_body) return;
    v[id] += inv_mass(id) * p;
    w[id] += inv_inertia[id] * glm::cross(r, p);
  }
  void apply_pair(const ContactConstraint& c, const ContactConstraintPoint& q, const glm::dvec3& p) {
    apply(c.body_a, q.anchor_a_m, -p);
    apply(c.body_b, q.anchor_b_m, p);
  }
  glm::dvec3 relative_velocity(const ContactConstraint& c, const ContactConstraintPoint& q) const {
    return point_velocity(c.body_b, q.anchor_b_m) - point_velocity(c.body_a, q.anchor_a_m);
  }
};

Bodies velocities(const Model& model, State& s) {
  return {s.linear_velocity_m_per_s, s.angular_velocity_rad_per_s, s.scratch.inverse_inertia_world, model};
}
Bodies pseudo_velocities(const Model& model, State& s) {
  return {s.scratch.pseudo_linear_m_per_s, s.scratch.pseudo_angular_rad_per_s, s.scratch.inverse_inertia_world, model};
}

double effective_mass(const Model& model, const State& s, const ContactConstraint& c, const glm::dvec3& ra,
                      const glm::dvec3& rb, const glm::dvec3& dir) {
  const glm::dvec3 rna = glm::cross(ra, dir), rnb = glm::cross(rb, dir);
  const auto& inv_i = s.scratch.inverse_inertia_world;
  const double k = model.bodies[c.body_a].inverse_mass_per_kg + model.bodies[c.body_b].inverse_mass_per_kg +
                   glm::dot(rna, inv_i[c.body_a] * rna) + glm::dot(rnb, inv_i[c.body_b] * rnb);
  return k > 0.0 ? 1.0 / k : 0.0;
}

}  // namespace

void prepare_contacts(const Model& model, State& s) {
  StepScratch& w = s.scratch;
  for (std::size_t i = 0; i < model.body_count(); ++i)
    w.inverse_inertia_world[i] = rotate_diagonal(s.orientation[i], model.bodies[i].inverse_inertia_per_kg_m2);
  const Bodies vel = velocities(model, s);
  const double slow = model.settings.static_friction_speed_m_per_s;
  for (std::size_t m = 0; m < s.manifold_count; ++m) {
    const ContactManifold& man = s.manifolds[m];
    ContactConstraint& c = w.constraints[m];
    const Material& ma = model.bodies[man.body_a].material;
    const Material& mb = model.bodies[man.body_b].material;
    c.body_a = man.body_a;
    c.body_b = man.body_b;
    c.normal = man.normal;
    tangent_basis(c.normal, c.tangent[0], c.tangent[1]);
    c.restitution = std::max(ma.restitution, mb.restitution);
    const double mu_s = std::sqrt(ma.static_friction * mb.static_friction);
    const double mu_d = std::sqrt(ma.dynamic_friction * mb.dynamic_friction);
    c.point_count = man.point_count;
    for (std::uint32_t k = 0; k < man.point_count; ++k) {
      const ContactPoint& p = man.points[k];
      ContactConstraintPoint& q = c.points[k];
      q.anchor_a_m = p.position_m - s.position_m[c.body_a];
      q.anchor_b_m = p.position_m - s.position_m[c.body_b];
      q.normal_mass_kg = effective_mass(model, s, c, q.anchor_a_m, q.anchor_b_m, c.normal);
      for (int t = 0; t < 2; ++t) {
        q.tangent_mass_kg[t] = effective_mass(model, s, c, q.anchor_a_m, q.anchor_b_m, c.tangent[t]);
        q.tangent_impulse_n_s[t] = glm::dot(p.tangent_impulse_n_s, c.tangent[t]);
      }
      q.normal_impulse_n_s = p.normal_impulse_n_s;
      q.position_impulse_n_s = 0.0;
      q.max_normal_impulse_n_s = 0.0;
      q.separation_m = p.separation_m;
      const glm::dvec3 dv = vel.relative_velocity(c, q);
      q.relative_velocity_m_per_s = glm::dot(dv, c.normal);
      const double slip = glm::length(dv - q.relative_velocity_m_per_s * c.normal);
      q.friction = slip < slow ? mu_s : mu_d;
    }
  }
}

void warm_start(const Model& model, State& s) {
  Bodies vel = velocities(model, s);
  for (std::size_t m = 0; m < s.manifold_count; ++m) {
    const ContactConstraint& c = s.scratch.constraints[m];
    for (std::uint32_t k = 0; k < c.point_count; ++k) {
      const ContactConstraintPoint& q = c.points[k];
      vel.apply_pair(c, q, q.normal_impulse_n_s * c.normal + q.tangent_impulse_n_s[0] * c.tangent[0] +
                               q.tangent_impulse_n_s[1] * c.tangent[1]);
    }
  }
}

void solve_velocities(const Model& model, State& s) {
  Bodies vel = velocities(model, s);
  const double inv_dt = 1.0 / model.settings.dt_s;
  for (int it = 0; it < model.settings.velocity_iterations; ++it) {
    for (std::size_t m = 0; m < s.manifold_count; ++m) {
      ContactConstraint& c = s.scratch.constraints[m];
      // friction first, so non-penetration, solved last, is the most accurate
      for (std::uint32_t k = 0; k < c.point_count; ++k) {
        ContactConstraintPoint& q = c.points[k];
        const glm::dvec3 dv = vel.relative_velocity(c, q);
        double t0 = q.tangent_impulse_n_s[0] - q.tangent_mass_kg[0] * glm::dot(dv, c.tangent[0]);
        double t1 = q.tangent_impulse_n_s[1] - q.tangent_mass_kg[1] * glm::dot(dv, c.tangent[1]);
        const double limit = q.friction * q.normal_impulse_n_s;
        const double len = std::sqrt(t0 * t0 + t1 * t1);
        if (len > limit) {
          const double scale = len > 0.0 ? limit / len : 0.0;
          t0 *= scale, t1 *= scale;
        }
        const double d0 = t0 - q.tangent_impulse_n_s[0], d1 = t1 - q.tangent_impulse_n_s[1];
        q.tangent_impulse_n_s[0] = t0, q.tangent_impulse_n_s[1] = t1;
        vel.apply_pair(c, q, d0 * c.tangent[0] + d1 * c.tangent[1]);
      }
      for (std::uint32_t k = 0; k < c.point_count; ++k) {
        ContactConstraintPoint& q = c.points[k];
        const double vn = glm::dot(vel.relative_velocity(c, q), c.normal);
        // speculative: a gap may close this step but not overshoot (Catto 2013)
        const double target = q.separation_m > 0.0 ? -q.separation_m * inv_dt : 0.0;
        const double total = std::max(q.normal_impulse_n_s - q.normal_mass_kg * (vn - target), 0.0);
        const double delta = total - q.normal_impulse_n_s;
        q.normal_impulse_n_s = total;
        q.max_normal_impulse_n_s = std::max(q.max_normal_impulse_n_s, total);
        vel.apply_pair(c, q, delta * c.normal);
      }
    }
  }
}

void apply_restitution(const Model& model, State& s) {
  Bodies vel = velocities(model, s);
  const double threshold = model.settings.restitution_threshold_m_per_s;
  for (std::size_t m = 0; m < s.manifold_count; ++m) {
    ContactConstraint& c = s.scratch.constraints[m];
    if (c.restitution == 0.0) continue;
    for (std::uint32_t k = 0; k < c.point_count; ++k) {
      ContactConstraintPoint& q = c.points[k];
      if (q.relative_velocity_m_per_s > -threshold || q.max_normal_impulse_n_s == 0.0) continue;
      const double vn = glm::dot(vel.relative_velocity(c, q), c.normal);
      const double total =
          std::max(q.normal_impulse_n_s - q.normal_mass_kg * (vn + c.restitution * q.relative_velocity_m_per_s), 0.0);
      const double delta = total - q.normal_impulse_n_s;
      q.normal_impulse_n_s = total;
      vel.apply_pair(c, q, delta * c.normal);
    }
  }
}

void solve_positions(const Model& model, State& s) {
  StepScratch& w = s.scratch;
  std::fill(w.pseudo_linear_m_per_s.begin(), w.pseudo_linear_m_per_s.end(), glm::dvec3(0.0));
  std::fill(w.pseudo_angular_rad_per_s.begin(), w.pseudo_angular_rad_per_s.end(), glm::dvec3(0.0));
  Bodies pseudo = pseudo_velocities(model, s);
  const double rate = model.settings.position_correction_rate / model.settings.dt_s;
  const double slop = model.settings.penetration_slop_m;
  for (int it = 0; it < model.settings.position_iterations; ++it) {
    for (std::size_t m = 0; m < s.manifold_count; ++m) {
      ContactConstraint& c = w.constraints[m];
      for (std::uint32_t k = 0; k < c.point_count; ++k) {
        ContactConstraintPoint& q = c.points[k];
        const double target = rate * std::max(-q.separation_m - slop, 0.0);
        if (target == 0.0 && q.position_impulse_n_s == 0.0) continue;
        const double vn = glm::dot(pseudo.relative_velocity(c, q), c.normal);
        const double total = std::max(q.position_impulse_n_s - q.normal_mass_kg * (vn - target), 0.0);
        const double delta = total - q.position_impulse_n_s;
        q.position_impulse_n_s = total;
        pseudo.apply_pair(c, q, delta * c.normal);
      }
    }
  }
}

void store_impulses(const Model& model, State& s) {
  const double inv_dt = 1.0 / model.settings.dt_s;
  std::fill(s.contact_force_n.begin(), s.contact_force_n.end(), glm::dvec3(0.0));
  std::fill(s.contact_torque_n_m.begin(), s.contact_torque_n_m.end(), glm::dvec3(0.0));
  for (std::size_t m = 0; m < s.manifold_count; ++m) {
    const ContactConstraint& c = s.scratch.constraints[m];
    ContactManifold& man = s.manifolds[m];
    for (std::uint32_t k = 0; k < c.point_count; ++k) {
      const ContactConstraintPoint& q = c.points[k];
      ContactPoint& p = man.points[k];
      p.normal_impulse_n_s = q.normal_impulse_n_s;
      p.tangent_impulse_n_s = q.tangent_impulse_n_s[0] * c.tangent[0] + q.tangent_impulse_n_s[1] * c.tangent[1];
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
