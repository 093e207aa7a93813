#pragma once
// Solver rows of one contact manifold, built each step from the manifold (Catto 2005,
// "Iterative dynamics with temporal coherence"; Box2D v3 contact_solver.c).
#include <array>
#include <cstdint>

#include <glm/mat3x3.hpp>

#include "sim/disk_impulse.hpp"
#include "sim/types.hpp"

namespace graspsim::sim {

struct ContactConstraintPoint {
  glm::dvec3 anchor_a_m{0.0}, anchor_b_m{0.0};  ///< contact point from each centre of mass
  // Jacobian angular parts r x d and their images I^-1 (r x d) for d = normal, tangent 0, 1,
  // precomputed so an iteration needs no matrix products (Jolt's AxisConstraintPart).
  glm::dvec3 arm_a[3], arm_b[3];
  glm::dvec3 spin_a[3], spin_b[3];  ///< only for a dynamic body
  /// A body the solve does not move (static or kinematic): its velocity's part of each row's
  /// speed, dot(dir, v) + dot(w, arm) (solver_pair.hpp).
  double fixed_speed_m_per_s[3] = {0.0, 0.0, 0.0};
  double normal_mass_kg = 0.0;                  ///< 1 / (J M^-1 J^T) along the normal
  /// J M^-1 J^T of the two tangent rows (1/kg) and its inverse: friction is solved as one block
  Sym2 tangent_inverse_mass, tangent_mass;
  /// This sub-step's accumulated impulses (each sub-step starts from the last one's)
  double normal_impulse_n_s = 0.0;
  double tangent_impulse_n_s[2] = {0.0, 0.0};
  /// The impulses of the sub-steps before this one, summed (the step's total is this plus the above)
  double normal_impulse_sum_n_s = 0.0;
  double tangent_impulse_sum_n_s[2] = {0.0, 0.0};
  double position_impulse_n_s = 0.0;     ///< rigid: split impulse
  double max_normal_impulse_n_s = 0.0;   ///< largest accumulated normal impulse (restitution)
  double relative_velocity_m_per_s = 0.0;  ///< normal approach speed before the solve
  double separation_m = 0.0;             ///< at the start of the step
  double position_target_m_per_s = 0.0;  ///< rigid: split-impulse speed that removes the depth beyond the slop
  double friction = 0.0;                 ///< mu_s or mu_d, chosen from the sliding speed
};

struct ContactConstraint {
  BodyId body_a = 0, body_b = 0;
  glm::dvec3 normal{0.0}, tangent[2] = {glm::dvec3(0.0), glm::dvec3(0.0)};
  double restitution = 0.0;
  double rolling_friction_m = 0.0, torsional_friction_m = 0.0;
  // angular rows about the normal (torsion) and the two tangents (rolling)
  glm::dvec3 angular_spin_a[3], angular_spin_b[3];  ///< I^-1 axis for each body
  double torsion_mass_kg_m2 = 0.0;     ///< 1 / (n^T (I_a^-1 + I_b^-1) n)
  Sym2 rolling_inverse_mass, rolling_mass;  ///< the two rolling rows, solved as one block
  double angular_impulse_n_m_s[3] = {0.0, 0.0, 0.0};
  double angular_impulse_sum_n_m_s[3] = {0.0, 0.0, 0.0};  ///< of the sub-steps before this one
  double inverse_mass_a = 0.0, inverse_mass_b = 0.0;  ///< 0 for static bodies
  bool dynamic_a = false, dynamic_b = false;
  bool position_target = false;  ///< rigid: a point is deeper than the slop (split impulses to apply)
  /// The last velocity pass changed no impulse, when its bodies had these velocity_changes
  /// counts: until one of them changes, another pass would change nothing either.
  bool settled = false;
  std::uint32_t changes_seen_a = 0, changes_seen_b = 0;
  std::uint32_t point_count = 0;
  std::array<ContactConstraintPoint, 4> points{};
};

}  // namespace graspsim::sim
