#pragma once
// The controller's tick as it was written before its algebra was put on fixed-size arrays (main
// 801ce2d: Eigen's dynamic-size products, LLT and triangular solves on the synergy space), kept
// as the slow reference the fixed-size tick is checked against (test_fixed_size_controller.cpp):
// the same formulas, so the two differ by rounding only. Not for use outside the tests.
#include <Eigen/Cholesky>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "avatar/controller.hpp"
#include "avatar/linalg.hpp"
#include "avatar/range_qp.hpp"
#include "avatar/wrist_turn.hpp"

namespace graspsim::avatar::reference {

inline bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

inline bool unit(const glm::dquat& q) {
  const double n = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  return std::isfinite(n) && std::abs(n - 1.0) < 1e-9;
}

inline bool state_fits(const HandModel& model, const HandState& state) {
  return state.z.size() == model.synergy_count && state.z.allFinite() && state.q.allFinite() && finite(state.wrist_m) &&
         unit(state.wrist_turn);
}

// a point on the hand's (turned) axes onto the palm's start axes: the unturned wrist takes the
// paper's path, no rotation at all, so that its bits are what they were
inline glm::dvec3 unturn(const glm::dquat& turn, const glm::dvec3& x) { return is_identity(turn) ? x : turn * x; }

constexpr int kBoundCount = 2 * kJointCount;
// Each iteration adds or drops one bound; a degenerate vertex could cycle, so stop (at a
// feasible, improving point) after this many.
constexpr int kMaxIterations = 4 * kBoundCount;
constexpr double kTightRad = 1e-10;           // a bound this close to q is met (rad)
constexpr double kStepEpsilon = 1e-14;        // a step this small (in z) is zero
constexpr double kRateRelEpsilon = 1e-12;     // a_k^T p below this (relative) does not approach bound k
constexpr double kIndependentRelEpsilon = 1e-9;  // a normal this close to span(W) is dependent
constexpr double kMultiplierRelEpsilon = 1e-12;  // multipliers above -this * |c| count as >= 0

using Vector = SynergyVector;
using Square = SynergySquare;

// Bound k as a_k^T dz >= b_k: a_k = +-S_j^T, b_k = lo_j - q_j or q_j - hi_j.
inline double sign_of(int k) { return (k & 1) != 0 ? -1.0 : 1.0; }
inline double rhs_of(const HandModel& m, const JointVector& q, int k) {
  const int j = k / 2;
  return (k & 1) != 0 ? q[j] - m.limits.upper_rad[j] : m.limits.lower_rad[j] - q[j];
}

// The working set: bound ids, their normals a_k (columns) and an orthonormal basis of their span
// (to refuse dependent normals, which the active-set method requires).
struct WorkingSet {
  int size = 0;
  std::array<int, kMaxSynergies> id{};
  Square normals;
  Square basis;

  explicit WorkingSet(int n) : normals(n, n), basis(n, n) {}

  // Adds bound k with normal a unless a lies (numerically) in the span of the others.
  bool add(int k, const Vector& a) {
    if (size == normals.rows()) return false;
    Vector r = a;
    for (int b = 0; b < size; ++b) r -= basis.col(b).dot(r) * basis.col(b);
    const double len = r.norm();
    if (len <= kIndependentRelEpsilon * a.norm()) return false;
    id[static_cast<std::size_t>(size)] = k;
    normals.col(size) = a;
    basis.col(size) = r / len;
    ++size;
    return true;
  }

  void drop(int slot) {
    for (int s = slot; s + 1 < size; ++s) {
      id[static_cast<std::size_t>(s)] = id[static_cast<std::size_t>(s + 1)];
      normals.col(s) = normals.col(s + 1);
    }
    --size;
    for (int b = 0; b < size; ++b) {  // the remaining normals stay independent: re-orthonormalise
      Vector r = normals.col(b);
      for (int c = 0; c < b; ++c) r -= basis.col(c).dot(r) * basis.col(c);
      basis.col(b) = r / r.norm();
    }
  }

  bool contains(int k) const {
    for (int s = 0; s < size; ++s)
      if (id[static_cast<std::size_t>(s)] == k) return true;
    return false;
  }

  RangeSet mask() const {
    RangeSet m = 0;
    for (int s = 0; s < size; ++s) m |= RangeSet{1} << id[static_cast<std::size_t>(s)];
    return m;
  }
};

inline RangeStepResult range_step(const HandModel& model, const JointVector& q, const SynergySquare& metric,
                                       const Eigen::LLT<SynergySquare>& metric_llt, const SynergyVector& c,
                                       RangeSet& working, SynergyVector& dz) {
  const int n = model.synergy_count;
  const auto& s = model.synergies;
  RangeStepResult result;
  if (metric_llt.info() != Eigen::Success) return {false, 0, 0};

  // the joints the synergies move (a zero row of S: no z reaches the joint's bounds)
  std::uint32_t moving = 0;
  for (int j = 0; j < kJointCount; ++j)
    if (s.row(j).squaredNorm() != 0.0) moving |= std::uint32_t{1} << j;

  // warm start: the previous working set, where its bounds are still met (dz = 0 lies on them)
  WorkingSet w(n);
  for (int k = 0; k < kBoundCount; ++k) {
    if ((working & (RangeSet{1} << k)) == 0 || ((moving >> (k / 2)) & 1u) == 0) continue;
    if (rhs_of(model, q, k) < -kTightRad) continue;
    w.add(k, sign_of(k) * s.row(k / 2).transpose());
  }

  const double multiplier_tol = kMultiplierRelEpsilon * c.lpNorm<Eigen::Infinity>();
  dz.setZero(n);
  Vector g(n), y(n), p(n), lambda(n), normal_y(n);
  Square y_of_normals(n, n), schur(n, n);
  for (result.iterations = 1; result.iterations <= kMaxIterations; ++result.iterations) {
    // equality-constrained subproblem on W: M p + g = A lambda, A^T p = 0 (range-space form)
    g.noalias() = metric * dz;
    g -= c;
    y = metric_llt.solve(g);
    const int m = w.size;
    if (m == 0) {
      p = -y;
    } else {
      y_of_normals.leftCols(m) = metric_llt.solve(w.normals.leftCols(m));
      schur.topLeftCorner(m, m).noalias() = w.normals.leftCols(m).transpose() * y_of_normals.leftCols(m);
      const Eigen::LLT<Square> schur_llt(schur.topLeftCorner(m, m));
      if (schur_llt.info() != Eigen::Success) return {false, m, result.iterations};
      normal_y.head(m).noalias() = w.normals.leftCols(m).transpose() * y;
      lambda.head(m) = schur_llt.solve(normal_y.head(m));
      p.noalias() = y_of_normals.leftCols(m) * lambda.head(m);
      p -= y;
      // A^T p = 0 holds only to ~1e-12 relative through M (condition ~1e4): project it exactly,
      // so bounds whose normals lie in span(W) (a degenerate vertex) never look approached
      for (int b = 0; b < m; ++b) p -= w.basis.col(b).dot(p) * w.basis.col(b);
    }
    if (!p.allFinite()) return {false, m, result.iterations};

    // ratio test: the first bound outside W that the step p would cross. A joint's two bounds
    // share its row of S: its products with p and dz are taken once (the same dot products,
    // so the same bits, as one per bound; half the work of the stage's hottest loop).
    double alpha = 1.0;
    int blocking = -1;
    const double p_norm = p.norm();
    if (p_norm > kStepEpsilon) {
      for (int j = 0; j < kJointCount; ++j) {
        if (((moving >> j) & 1u) == 0) continue;
        const double row_p = s.row(j).dot(p);
        double row_dz = 0.0;
        bool row_dz_known = false;
        for (int k = 2 * j; k <= 2 * j + 1; ++k) {
          if (w.contains(k)) continue;
          const double rate = sign_of(k) * row_p;
          if (rate >= -kRateRelEpsilon * p_norm) continue;
          if (!row_dz_known) {
            row_dz = s.row(j).dot(dz);
            row_dz_known = true;
          }
          const double slack = std::max(sign_of(k) * row_dz - rhs_of(model, q, k), 0.0);
          const double t = slack / -rate;
          if (t < alpha) {
            alpha = t;
            blocking = k;
          }
        }
      }
      dz += alpha * p;
    }
    if (blocking >= 0) {
      const Vector a = sign_of(blocking) * s.row(blocking / 2).transpose();
      if (w.add(blocking, a)) continue;
      // a normal numerically in span(W) that still blocks: a nearly parallel partner of a bound
      // in W (the data's DIP rows are 2/3 of the PIP rows to 10 digits, so both flexions' lower
      // bounds meet at the same postures). Swap it for the member it mostly depends on, which
      // stays met, and go on; anything else is a degenerate vertex: stop at this feasible point.
      schur.topLeftCorner(m, m).noalias() = w.normals.leftCols(m).transpose() * w.normals.leftCols(m);
      normal_y.head(m).noalias() = w.normals.leftCols(m).transpose() * a;
      const Eigen::LLT<Square> gram_llt(schur.topLeftCorner(m, m));
      lambda.head(m) = gram_llt.solve(normal_y.head(m));
      int partner = 0;
      for (int i = 1; i < m; ++i)
        if (std::abs(lambda[i]) * w.normals.col(i).norm() > std::abs(lambda[partner]) * w.normals.col(partner).norm())
          partner = i;
      w.drop(partner);
      if (!w.add(blocking, a)) break;
      continue;
    }
    // dz now minimises on W; lambda are its multipliers: drop the most negative, else done
    if (m == 0) break;
    int worst = -1;
    double worst_lambda = -multiplier_tol;
    for (int i = 0; i < m; ++i)
      if (lambda[i] < worst_lambda) {
        worst_lambda = lambda[i];
        worst = i;
      }
    if (worst < 0) break;
    w.drop(worst);
  }
  // Round-off leaves the held bounds off by up to ~1e-12 rad (M has condition ~1e4): put dz back
  // on them with the least Euclidean correction, so the shown posture needs no clamping
  if (w.size > 0) {
    const int m = w.size;
    for (int i = 0; i < m; ++i) {
      const int k = w.id[static_cast<std::size_t>(i)];
      normal_y[i] = rhs_of(model, q, k) - w.normals.col(i).dot(dz);
    }
    schur.topLeftCorner(m, m).noalias() = w.normals.leftCols(m).transpose() * w.normals.leftCols(m);
    const Eigen::LLT<Square> gram_llt(schur.topLeftCorner(m, m));
    lambda.head(m) = gram_llt.solve(normal_y.head(m));
    dz.noalias() += w.normals.leftCols(m) * lambda.head(m);
  }
  result.iterations = std::min(result.iterations, kMaxIterations);
  result.active = w.size;
  working = w.mask();
  result.ok = dz.allFinite();
  return result;
}

inline UpdateResult update(const HandModel& model, const FingerTargets& targets, HandState& state) {
  const ControllerGains& g = model.gains;
  const int n = model.synergy_count;
  if (!state_fits(model, state)) return {UpdateStatus::invalid_state, 0};
  int active = 0;
  for (Finger f : kAllFingers) {
    const auto i = static_cast<std::size_t>(finger_index(f));
    if (!targets.active[i]) continue;
    if (!finite(targets.position_m[i])) return {UpdateStatus::invalid_target, 0};
    ++active;
  }
  if (active == 0) return {UpdateStatus::no_active_finger, 0};

  // springs and sigma = S_bar^T J^T F, G = S_bar^T J^T J S_bar (per finger blocks of eq. 4), on
  // the hand's axes: the targets are turned there once (a turned wrist: onto the start's axes,
  // less the wrist, then back by the turn)
  const glm::dquat to_palm = glm::conjugate(model.palm_orientation);
  const bool turned = !is_identity(state.wrist_turn);
  const glm::dquat to_hand = glm::conjugate(state.wrist_turn);
  const Vec3 wrist = to_eigen(state.wrist_m);
  SynergyVector sigma = SynergyVector::Zero(n);
  SynergySquare gram = SynergySquare::Zero(n, n);
  Vec3 force_sum = Vec3::Zero();
  Vec3 moment = Vec3::Zero();  // M_w on the hand's axes: the tracked points are their own lever arms
  for (Finger f : kAllFingers) {
    const int i = finger_index(f);
    if (!targets.active[static_cast<std::size_t>(i)]) continue;
    glm::dvec3 tip;
    const FingerJacobian j = distal_point_jacobian(model.skeleton, f, finger_joints(state.q, f),
                                                   model.tracked_point_m[static_cast<std::size_t>(i)], &tip);
    const glm::dvec3 target = to_palm * targets.position_m[static_cast<std::size_t>(i)];
    Vec3 stretch = turned ? Vec3(to_eigen(to_hand * (target - state.wrist_m)) - to_eigen(tip))
                          : Vec3(to_eigen(target) - (wrist + to_eigen(tip)));
    const double len = stretch.norm();
    if (len > g.max_stretch_m) stretch *= g.max_stretch_m / len;
    const Vec3 force = g.spring_n_per_m * stretch;
    force_sum += force;
    moment += to_eigen(tip).cross(force);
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
  if (metric_llt.info() != Eigen::Success) return {UpdateStatus::numerical_failure, 0};
  // the posture spring, filtered twice by M^-1 = mu (G + mu I)^-1 so that it acts only where the
  // fingertips leave z free: along an eigendirection of G where the tips move by sqrt(g_i) m/rad
  // it keeps (mu / (g_i + mu))^2 of its strength, and so does not hold a tip off its target
  sigma.noalias() -= g.posture_stiffness_n_m_per_rad * metric_llt.solve(metric_llt.solve(state.z));
  const SynergyVector c = g.synergy_gain_rad_per_n_m * sigma;
  SynergyVector dz(n);
  RangeSet working = state.active_ranges;
  const RangeStepResult step = range_step(model, state.q, metric, metric_llt, c, working, dz);
  if (!step.ok) return {UpdateStatus::numerical_failure, 0};
  state.z += dz;
  state.q = model.mean_rad + model.synergies * state.z;
  // round-off only (<= 1e-12 rad): the shown posture is never outside its range
  clamp_to_limits(model, state.q);
  state.active_ranges = working;
  UpdateResult result;
  result.ranges_met = step.active;
  // eq. 5: the wrist follows the mean spring force (on the start's axes); and turns by its moment
  const glm::dvec3 mean_force = unturn(state.wrist_turn, to_glm(force_sum / static_cast<double>(active)));
  state.wrist_m = to_glm(wrist + g.wrist_gain_m_per_n * to_eigen(mean_force));
  if (g.wrist_rotation_gain_rad_per_n_m != 0.0) state.wrist_turn = turn_step(g, state.wrist_turn, moment);
  return result;
}

}  // namespace graspsim::avatar::reference
