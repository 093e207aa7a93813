// Sequential-impulse passes over the contact rows. The rigid solver's are its velocity
// iterations over the whole step. The soft step's (Box2D v3; Catto's Solver2D study) are, per
// sub-step, soft passes before the bodies move, in which penetration is pushed out by a soft
// constraint (softness.hpp), then rigid "relax" passes after the move, which take the push-out
// speed back out of the velocities, so correction moves the bodies but leaves no kinetic
// energy (what the rigid solver's split impulses do). The separation a row sees is updated from
// the bodies' moves within the step, so each sub-step pushes only what is still to push.
// Speculative contacts (Catto 2013): a gap may close within a sub-step but not overshoot.
#include <algorithm>
#include <cmath>

#include "sim/math.hpp"
#include "sim/softness.hpp"
#include "sim/solver_pair.hpp"
#include "sim/stages.hpp"

namespace graspsim::sim {
namespace {

// A row whose impulse would change by less than its effective mass times this is converged:
// the change is not applied, and a manifold with none left is skipped until a neighbour moves
// one of its bodies. 1e-12 m/s of residual speed is 1e-12 m of drift per second.
constexpr double kConvergedSpeed = 1e-12;

// Torsion about the normal (row 0) and rolling about the tangents (rows 1, 2, one 2-D block
// clamped to a disk like the friction cone), limited by coefficient * the manifold's normal impulse.
template <class P>
void solve_resistance(ContactConstraint& c, P& pv) {
  double normal = 0.0;
  for (std::uint32_t k = 0; k < c.point_count; ++k) normal += c.points[k].normal_impulse_n_s;
  double lambda[3];
  const double torsion_limit = c.torsional_friction_m * normal;
  lambda[0] = std::clamp(c.angular_impulse_n_m_s[0] - c.torsion_mass_kg_m2 * pv.spin_speed(c.normal), -torsion_limit,
                         torsion_limit);
  lambda[1] = c.angular_impulse_n_m_s[1], lambda[2] = c.angular_impulse_n_m_s[2];
  solve_disk_impulse(c.rolling_inverse_mass, c.rolling_mass, pv.spin_speed(c.tangent[0]), pv.spin_speed(c.tangent[1]),
                     c.rolling_friction_m * normal, lambda[1], lambda[2]);
  for (int d = 0; d < 3; ++d) {
    pv.apply_angular(c, d, lambda[d] - c.angular_impulse_n_m_s[d]);
    c.angular_impulse_n_m_s[d] = lambda[d];
  }
}

// Friction (the disk) and non-penetration rows of one manifold; false if nothing changed.
// Rigid: the separation is the step's start's; else it follows the moves within the step.
template <class P>
bool solve_manifold(ContactConstraint& c, P& pv, const Velocities& moved, double elapsed_s, double inv_h, Pass pass,
                    const Softness& softness, double max_push) {
  bool moved_any = false;
  if (c.rolling_friction_m > 0.0 || c.torsional_friction_m > 0.0) {
    solve_resistance(c, pv);
    moved_any = true;
  }
  // friction first, so non-penetration, solved last, is the most accurate
  for (std::uint32_t k = 0; k < c.point_count; ++k) {
    ContactConstraintPoint& q = c.points[k];
    double t0 = q.tangent_impulse_n_s[0], t1 = q.tangent_impulse_n_s[1];
    solve_disk_impulse(q.tangent_inverse_mass, q.tangent_mass, pv.speed(q, c.tangent[0], 1), pv.speed(q, c.tangent[1], 2),
                       q.friction * q.normal_impulse_n_s, t0, t1);
    const double d0 = t0 - q.tangent_impulse_n_s[0], d1 = t1 - q.tangent_impulse_n_s[1];
    const double quiet = kConvergedSpeed * q.normal_mass_kg;
    if (std::abs(d0) <= quiet && std::abs(d1) <= quiet) continue;  // converged: keep the bits
    pv.apply(c, q, c.tangent[0], 1, d0);
    pv.apply(c, q, c.tangent[1], 2, d1);
    q.tangent_impulse_n_s[0] = t0, q.tangent_impulse_n_s[1] = t1;
    moved_any = true;
  }
  for (std::uint32_t k = 0; k < c.point_count; ++k) {
    ContactConstraintPoint& q = c.points[k];
    const double vn = pv.speed(q, c.normal, 0);
    const double gap = pass == Pass::rigid ? q.separation_m : pv.separation(q, c, moved, elapsed_s);
    // a soft pass pushes a penetrating point out softly; every other row is rigid
    double bias = 0.0, mass_scale = 1.0, impulse_scale = 0.0;
    if (gap > 0.0) {
      bias = gap * inv_h;  // speculative: close the gap in this (sub-)step, no more
    } else if (pass == Pass::soft) {
      bias = std::max(softness.bias_rate * gap, -max_push);
      mass_scale = softness.mass_scale, impulse_scale = softness.impulse_scale;
    }
    const double lambda = q.normal_impulse_n_s;
    const double total = std::max(lambda - mass_scale * q.normal_mass_kg * (vn + bias) - impulse_scale * lambda, 0.0);
    if (std::abs(total - lambda) <= kConvergedSpeed * q.normal_mass_kg) {
      q.max_normal_impulse_n_s = std::max(q.max_normal_impulse_n_s, lambda);
      continue;
    }
    pv.apply(c, q, c.normal, 0, total - lambda);
    q.normal_impulse_n_s = total;
    q.max_normal_impulse_n_s = std::max(q.max_normal_impulse_n_s, total);
    moved_any = true;
  }
  return moved_any;
}

}  // namespace

void solve_contacts(const Model& model, State& s, Pass pass) {
  const WorldSettings& ws = model.settings;
  const Velocities vel = real_velocities(s);
  const Velocities moved = moves(s);
  const double h = pass == Pass::rigid ? ws.dt_s : ws.dt_s / ws.substeps, inv_h = 1.0 / h;
  // capped at a quarter of the sub-step rate, as Box2D v3 does: at half of it both towers of
  // tests/sim/stack_test.cpp fall (the softness is what lets two passes hold a stack)
  const Softness softness = make_soft(std::min(ws.contact_hertz, 0.25 * inv_h), ws.contact_damping_ratio, h);
  const double elapsed_s = s.scratch.elapsed_s;
  std::vector<std::uint32_t>& changes = s.scratch.velocity_changes;
  std::fill(changes.begin(), changes.end(), 0u);
  for (std::size_t m = 0; m < s.manifold_count; ++m) s.scratch.constraints[m].settled = false;
  const int passes = pass == Pass::rigid  ? ws.velocity_iterations
                     : pass == Pass::soft ? ws.soft_iterations
                                          : ws.relax_iterations;
  for (int it = 0; it < passes; ++it) {
    for (std::size_t m = 0; m < s.manifold_count; ++m) {
      ContactConstraint& c = s.scratch.constraints[m];
      // a manifold that changed nothing, on bodies nothing has moved since, would change nothing
      if (c.settled && changes[c.body_a] == c.changes_seen_a && changes[c.body_b] == c.changes_seen_b) continue;
      bool changed = false;
      with_pair<false>(vel, c, [&](auto& pv) {
        changed = solve_manifold(c, pv, moved, elapsed_s, inv_h, pass, softness, ws.max_push_speed_m_per_s);
        return changed;
      });
      if (changed) {
        if (c.dynamic_a) ++changes[c.body_a];
        if (c.dynamic_b) ++changes[c.body_b];
      }
      c.settled = !changed;
      c.changes_seen_a = changes[c.body_a], c.changes_seen_b = changes[c.body_b];
    }
  }
}

}  // namespace graspsim::sim
