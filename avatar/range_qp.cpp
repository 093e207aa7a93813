// Primal active-set QP for the range-constrained controller step (Nocedal & Wright 2006,
// Algorithm 16.3); see range_qp.hpp.
#include "avatar/range_qp.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace graspsim::avatar {
namespace {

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
double sign_of(int k) { return (k & 1) != 0 ? -1.0 : 1.0; }
double rhs_of(const HandModel& m, const JointVector& q, int k) {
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

}  // namespace

RangeStepResult range_constrained_step(const HandModel& model, const JointVector& q, const SynergySquare& metric,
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

}  // namespace graspsim::avatar
