// Synergy controller (seed paper section 3, eq. 4-5); see controller.hpp for the law and why.
#include "avatar/controller.hpp"

#include <Eigen/Cholesky>

#include <cmath>

namespace graspsim::avatar {
namespace {

constexpr double kRateEpsilon = 1e-15;    // rad of joint motion per unit step: "not moving"
constexpr double kStepEpsilon = 1e-14;    // z step too small to matter

bool finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

// The damped step k_sigma mu (P G P + mu I)^-1 P sigma, P projecting out the first `met`
// columns of `basis` (the normals of the ranges met): the paper's step re-solved among the
// synergy directions that keep every range met where it is. With no range met, P = I.
bool damped_step(const HandModel& model, const SynergySquare& gram, const SynergyVector& sigma,
                 const SynergySquare& basis, int met, SynergyVector& dz) {
  const ControllerGains& g = model.gains;
  const int n = model.synergy_count;
  SynergySquare a = gram;
  SynergyVector rhs = sigma;
  if (met > 0) {
    SynergySquare p = SynergySquare::Identity(n, n);
    p.noalias() -= basis.leftCols(met) * basis.leftCols(met).transpose();
    const SynergySquare gp = gram * p;
    a.noalias() = p * gp;
    rhs.noalias() = p * sigma;
  }
  a.diagonal().array() += g.damping_m2_per_rad2;
  const Eigen::LLT<SynergySquare> llt(a);
  dz = llt.solve(rhs);
  dz *= g.synergy_gain_rad_per_nm * g.damping_m2_per_rad2;
  return llt.info() == Eigen::Success && dz.allFinite();
}

// Moves z inside {lo <= q_m + S z <= hi} (see header): takes the damped step up to the first
// range it meets, then re-solves the rest of the step among the directions that stay on the
// ranges met. Returns the number of ranges met, or -1 if a step was not finite; keeps
// q = q_m + S z.
int constrained_step(const HandModel& model, const SynergySquare& gram, const SynergyVector& sigma, SynergyVector& z,
                     JointVector& q) {
  const int n = model.synergy_count;
  const auto& s = model.synergies;
  SynergySquare basis(n, n);  // orthonormal normals of the ranges met, in its first `met` columns
  SynergyVector dz(n);
  int met = 0;
  double remaining = 1.0;  // fraction of this tick's step still to take
  for (int pass = 0; pass <= n; ++pass) {
    if (!damped_step(model, gram, sigma, basis, met, dz)) return -1;
    dz *= remaining;
    if (dz.norm() < kStepEpsilon) break;
    const JointVector rate = s * dz;
    double t = 1.0;
    int blocking = -1;
    for (int j = 0; j < kJointCount; ++j) {
      double tj = 1.0;
      if (rate[j] > kRateEpsilon) tj = (model.limits.upper_rad[j] - q[j]) / rate[j];
      else if (rate[j] < -kRateEpsilon) tj = (model.limits.lower_rad[j] - q[j]) / rate[j];
      else continue;
      tj = std::max(tj, 0.0);
      if (tj < t) {
        t = tj;
        blocking = j;
      }
    }
    z += t * dz;
    q = model.mean_rad + s * z;
    if (blocking < 0 || met == n) break;
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxSynergies, 1> normal = s.row(blocking).transpose();
    for (int b = 0; b < met; ++b) normal -= basis.col(b).dot(normal) * basis.col(b);
    const double len = normal.norm();
    if (len < 1e-12) break;
    basis.col(met++) = normal / len;
    remaining *= (1.0 - t);
  }
  // Round-off only (<= 1e-12 rad): the shown posture is never outside its range.
  clamp_to_limits(model, q);
  return met;
}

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

  // the posture spring: a weak pull toward the mean that acts where the fingertips leave z free
  sigma.noalias() -= g.posture_stiffness_nm_per_rad * state.z;
  // dz = k_sigma (I + G/mu)^-1 sigma = k_sigma mu (G + mu I)^-1 sigma, within the ranges
  const SynergyVector z_before = state.z;
  const JointVector q_before = state.q;
  UpdateResult result;
  result.ranges_met = constrained_step(model, gram, sigma, state.z, state.q);
  if (result.ranges_met < 0) {
    state.z = z_before;
    state.q = q_before;
    return {UpdateStatus::kNumericalFailure, 0};
  }
  // eq. 5: the wrist follows the mean spring force
  state.wrist_m += g.wrist_gain_m_per_n * (force_sum / static_cast<double>(active));
  return result;
}

}  // namespace graspsim::avatar
