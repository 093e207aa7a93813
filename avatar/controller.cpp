// Synergy controller (seed paper section 3, eq. 4-5); see controller.hpp for the law and why.
#include "avatar/controller.hpp"

#include "avatar/range_qp.hpp"

#include <cmath>

namespace graspsim::avatar {
namespace {

bool finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

}  // namespace

FingerTargets FingerTargets::pinch(const Vec3& thumb_m, const Vec3& index_m) {
  FingerTargets t;
  t.active[finger_index(Finger::kThumb)] = true;
  t.active[finger_index(Finger::kIndex)] = true;
  t.position_m[finger_index(Finger::kThumb)] = thumb_m;
  t.position_m[finger_index(Finger::kIndex)] = index_m;
  return t;
}

HandState mean_state(const HandModel& model, const Vec3& wrist_m) {
  HandState s;
  s.z = SynergyVector::Zero(model.synergy_count);
  s.q = model.mean_rad;
  s.wrist_m = wrist_m;
  return s;
}

Vec3 world_fingertip(const HandModel& model, const HandState& state, Finger f) {
  return state.wrist_m + fingertip(model, f, state.q);
}

UpdateResult update(const HandModel& model, const FingerTargets& targets, HandState& state) {
  const ControllerGains& g = model.gains;
  const int n = model.synergy_count;
  int active = 0;
  for (Finger f : kAllFingers) {
    const int i = finger_index(f);
    if (!targets.active[static_cast<std::size_t>(i)]) continue;
    if (!finite(targets.position_m[static_cast<std::size_t>(i)])) return {UpdateStatus::kInvalidTarget, 0};
    ++active;
  }
  if (active == 0) return {UpdateStatus::kNoActiveFinger, 0};

  // springs and sigma = S_bar^T J^T F, G = S_bar^T J^T J S_bar (per finger blocks of eq. 4)
  SynergyVector sigma = SynergyVector::Zero(n);
  SynergySquare gram = SynergySquare::Zero(n, n);
  Vec3 force_sum = Vec3::Zero();
  for (Finger f : kAllFingers) {
    const int i = finger_index(f);
    if (!targets.active[static_cast<std::size_t>(i)]) continue;
    Vec3 tip;
    const FingerJacobian j = fingertip_jacobian(model.skeleton, f, finger_joints(state.q, f), &tip);
    Vec3 stretch = targets.position_m[static_cast<std::size_t>(i)] - (state.wrist_m + tip);
    const double len = stretch.norm();
    if (len > g.max_stretch_m) stretch *= g.max_stretch_m / len;
    const Vec3 force = g.spring_n_per_m * stretch;
    force_sum += force;
    const Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxSynergies> js =
        j * model.synergies.middleRows<kJointsPerFinger>(i * kJointsPerFinger);
    sigma.noalias() += js.transpose() * force;
    gram.noalias() += js.transpose() * js;
  }

  // dz = k_sigma M^-1 sigma, M = I + G/mu, restricted to the ranges: the QP
  //   min 0.5 (dz - dz_des)^T M (dz - dz_des), M dz_des = c = k_sigma sigma,
  // on lo <= q + S dz <= hi (range_qp.hpp), warm-started from the last tick's active ranges
  SynergySquare metric = gram / g.damping_m2_per_rad2;
  metric.diagonal().array() += 1.0;
  const Eigen::LLT<SynergySquare> metric_llt(metric);
  if (metric_llt.info() != Eigen::Success) return {UpdateStatus::kNumericalFailure, 0};
  // the posture spring, a weak pull toward the mean filtered twice by M^-1 = mu (G + mu I)^-1 so
  // that it acts only where the fingertips leave z free: along an eigendirection of G where the
  // tips move by sqrt(g_i) m/rad it keeps (mu / (g_i + mu))^2 of its strength (1 in the null space
  // of J S, 0.25 at 1 mm/rad, under 0.004 from 4 mm/rad on), so it no longer holds a tip off a
  // target along a weakly coupled synergy (with one filter, 2 of 500 near-boundary n_z = 6
  // targets stayed 0.5-0.65 mm off; with the bare -kappa z, 4 stayed up to 0.77 mm off)
  sigma.noalias() -= g.posture_stiffness_nm_per_rad * metric_llt.solve(metric_llt.solve(state.z));
  const SynergyVector c = g.synergy_gain_rad_per_nm * sigma;
  SynergyVector dz(n);
  RangeSet working = state.active_ranges;
  const RangeStepResult step = range_constrained_step(model, state.q, metric, metric_llt, c, working, dz);
  if (!step.ok) return {UpdateStatus::kNumericalFailure, 0};
  state.z += dz;
  state.q = model.mean_rad + model.synergies * state.z;
  // round-off only (<= 1e-12 rad): the shown posture is never outside its range
  clamp_to_limits(model, state.q);
  state.active_ranges = working;
  UpdateResult result;
  result.ranges_met = step.active;
  // eq. 5: the wrist follows the mean spring force
  state.wrist_m += g.wrist_gain_m_per_n * (force_sum / static_cast<double>(active));
  return result;
}

}  // namespace graspsim::avatar
