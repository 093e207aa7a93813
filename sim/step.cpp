// sim::step, one stage per line, and the external wrench inputs.
#include "sim/step.hpp"

#include <algorithm>

#include "sim/math.hpp"
#include "sim/stages.hpp"

namespace graspsim::sim {
namespace {

WrenchStatus check(const Model& model, BodyId body, const glm::dvec3& a, const glm::dvec3& b) {
  if (body >= model.body_count()) return WrenchStatus::rejected_bad_body;
  if (!is_finite(a) || !is_finite(b)) return WrenchStatus::rejected_non_finite;
  if (model.bodies[body].motion == MotionType::static_body) return WrenchStatus::ignored_static_body;
  if (model.bodies[body].motion == MotionType::kinematic) return WrenchStatus::ignored_kinematic_body;
  return WrenchStatus::applied;
}

}  // namespace

WrenchStatus apply_force_at_point(const Model& model, State& state, BodyId body, const glm::dvec3& force_n,
                                  const glm::dvec3& point_world_m) {
  const WrenchStatus status = check(model, body, force_n, point_world_m);
  if (status != WrenchStatus::applied) return status;
  state.external_force_n[body] += force_n;
  state.external_torque_n_m[body] += glm::cross(point_world_m - state.position_m[body], force_n);
  return status;
}

WrenchStatus apply_force(const Model& model, State& state, BodyId body, const glm::dvec3& force_n) {
  const WrenchStatus status = check(model, body, force_n, force_n);
  if (status == WrenchStatus::applied) state.external_force_n[body] += force_n;
  return status;
}

WrenchStatus apply_torque(const Model& model, State& state, BodyId body, const glm::dvec3& torque_n_m) {
  const WrenchStatus status = check(model, body, torque_n_m, torque_n_m);
  if (status == WrenchStatus::applied) state.external_torque_n_m[body] += torque_n_m;
  return status;
}

StepReport step(const Model& model, State& state) {
  StepReport report;
  // 0. input: a pose not finite or not unit refuses the step, nothing changed; a non-finite
  //    velocity or wrench stops its body
  if (!check_poses(model, state, report)) {
    report.status = StepStatus::refused_bad_pose;
    report.manifold_count = state.manifold_count;
    return report;
  }
  stop_non_finite_bodies(model, state, report);
  // 1. broadphase: world bounds, sweep and prune, candidate pairs in id order
  report.dropped_pairs = find_pairs(model, state);
  // 2. narrowphase: manifolds of up to 4 points, warm-start impulses matched by feature id
  report.dropped_pairs += update_contacts(model, state);
  // 3. solver rows: anchors, effective masses, mu_s or mu_d, approach speeds
  prepare_contacts(model, state);
  // 4. kinematic bodies' velocities to their targets; fixed bodies' part of their rows
  kinematic_velocities(model, state);
  fixed_speeds(model, state);
  const WorldSettings& ws = model.settings;
  if (ws.contact_solver == ContactSolver::rigid) {
    // 5. velocities from gravity and the external wrench (haptic input enters here)
    integrate_velocities(model, state, ws.dt_s);
    // 6. last step's impulses, applied up front
    warm_start(model, state, true);
    // 7. sequential impulses: friction cone and non-penetration
    solve_contacts(model, state, Pass::rigid);
    // 8. restitution
    apply_restitution(model, state);
    // 9. split-impulse position correction, on pseudo velocities only
    solve_positions(model, state);
    // 10. poses from the new velocities
    integrate_positions(model, state, report, ws.dt_s, true);
  } else {  // the soft step, in sub-steps of h
    const double h = ws.dt_s / ws.substeps;
    for (int k = 0; k < ws.substeps; ++k) {
      // 5. velocities from gravity and the external wrench over h
      integrate_velocities(model, state, h);
      // 6. the last sub-step's impulses (or a share of the last step's), applied up front
      warm_start(model, state, k == 0);
      // 7. sequential impulses, soft: friction cone, non-penetration pushing out softly
      solve_contacts(model, state, Pass::soft);
      // 8. poses from the new velocities
      integrate_positions(model, state, report, h, k == ws.substeps - 1);
      // 9. relax: the same rows rigid, the push-out speed taken back
      solve_contacts(model, state, Pass::relax);
    }
    // 10. restitution
    apply_restitution(model, state);
  }
  // 11. impulses into the manifolds, contact forces per body; the wrench is used up
  store_impulses(model, state);
  std::fill(state.external_force_n.begin(), state.external_force_n.end(), glm::dvec3(0.0));
  std::fill(state.external_torque_n_m.begin(), state.external_torque_n_m.end(), glm::dvec3(0.0));
  state.step_count += 1;
  state.time_s = static_cast<double>(state.step_count) * model.settings.dt_s;
  report.manifold_count = state.manifold_count;
  return report;
}

}  // namespace graspsim::sim
