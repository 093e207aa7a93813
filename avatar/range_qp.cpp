// Primal active-set QP for the range-constrained controller step (Nocedal & Wright 2006,
// Algorithm 16.3); see range_qp.hpp.
#include "avatar/range_qp.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <utility>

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

// Bound k as a_k^T dz >= b_k: a_k = +-S_j^T, b_k = lo_j - q_j or q_j - hi_j.
double sign_of(int k) { return (k & 1) != 0 ? -1.0 : 1.0; }
double rhs_of(const HandModel& m, const JointVector& q, int k) {
  const int j = k / 2;
  return (k & 1) != 0 ? q[j] - m.limits.upper_rad[j] : m.limits.lower_rad[j] - q[j];
}

std::size_t at(int i, int j) { return static_cast<std::size_t>(i * kSynergyStride + j); }

// S(j, a): the synergy matrix is stored by columns of kJointCount
double s_at(const double* s, int j, int a) { return s[j + kJointCount * a]; }

// a = sign * S_j^T, the normal of bound k
void normal_of(const double* s, int n, int k, double* a) {
  const double sign = sign_of(k);
  for (int i = 0; i < n; ++i) a[i] = sign * s_at(s, k / 2, i);
}

double norm(const double* a, int n) { return std::sqrt(dot(a, a, n)); }

// The working set: bound ids, their normals a_k (rows) and an orthonormal basis of their span
// (to refuse dependent normals, which the active-set method requires). N = n_z.
template <int N>
struct WorkingSet {
  static constexpr int n = N;
  int size = 0;
  std::array<int, kMaxSynergies> id{};
  SynergySquareArray normals;  // row s: the normal of member s
  SynergySquareArray basis;    // row s: the s-th orthonormal direction

  const double* normal(int slot) const { return &normals[at(slot, 0)]; }
  const double* direction(int slot) const { return &basis[at(slot, 0)]; }

  // r <- r less its projection on the first `count` basis directions (modified Gram-Schmidt)
  void orthogonalise(double* r, int count) const {
    for (int b = 0; b < count; ++b) {
      const double* e = direction(b);
      const double d = dot(e, r, n);
      for (int i = 0; i < n; ++i) r[i] -= d * e[i];
    }
  }

  // Adds bound k with normal a unless a lies (numerically) in the span of the others.
  bool add(int k, const double* a) {
    if (size == n) return false;
    SynergyArray r;
    for (int i = 0; i < n; ++i) r[static_cast<std::size_t>(i)] = a[i];
    orthogonalise(r.data(), size);
    const double len = norm(r.data(), n);
    if (len <= kIndependentRelEpsilon * norm(a, n)) return false;
    id[static_cast<std::size_t>(size)] = k;
    for (int i = 0; i < n; ++i) {
      normals[at(size, i)] = a[i];
      basis[at(size, i)] = r[static_cast<std::size_t>(i)] / len;
    }
    ++size;
    return true;
  }

  void drop(int slot) {
    for (int s = slot; s + 1 < size; ++s) {
      id[static_cast<std::size_t>(s)] = id[static_cast<std::size_t>(s + 1)];
      for (int i = 0; i < n; ++i) normals[at(s, i)] = normals[at(s + 1, i)];
    }
    --size;
    for (int b = 0; b < size; ++b) {  // the remaining normals stay independent: re-orthonormalise
      SynergyArray r;
      for (int i = 0; i < n; ++i) r[static_cast<std::size_t>(i)] = normals[at(b, i)];
      orthogonalise(r.data(), b);
      const double len = norm(r.data(), n);
      for (int i = 0; i < n; ++i) basis[at(b, i)] = r[static_cast<std::size_t>(i)] / len;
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

  // The members' Gram matrix A^T A (lower triangle) and A^T a: the least Euclidean combination
  // of the normals, lambda = (A^T A)^-1 rhs, for the partner search and the final correction
  bool gram_solve(double* rhs_in_lambda_out) const {
    SynergySquareArray gram;
    for (int s = 0; s < size; ++s)
      for (int t = 0; t <= s; ++t) gram[at(s, t)] = dot(normal(s), normal(t), n);
    SynergyCholesky llt;
    if (!llt.factor(gram, size)) return false;
    llt.solve(rhs_in_lambda_out);
    return true;
  }
};

// The solve for n_z = N known at compile time, so that every loop over z is unrolled
// (range_constrained_step picks the instance).
template <int N>
RangeStepResult step_of_size(const HandModel& model, const JointVector& q, const SynergyMetric& metric,
                             const SynergyVector& c_in, RangeSet& working, SynergyVector& dz_out) {
  constexpr int n = N;
  const double* s = model.synergies.data();
  const double* c = c_in.data();
  RangeStepResult result;
  if (metric.n != n || metric.llt.size() != n) return {false, 0, 0};

  // the joints the synergies move (a zero row of S: no z reaches the joint's bounds); the sums
  // run along S's columns, 20 contiguous joints at a time
  JointVector row_squares = JointVector::Zero();
  for (int a = 0; a < n; ++a)
    for (int j = 0; j < kJointCount; ++j) row_squares[j] += s_at(s, j, a) * s_at(s, j, a);
  std::uint32_t moving = 0;
  for (int j = 0; j < kJointCount; ++j)
    if (row_squares[j] != 0.0) moving |= std::uint32_t{1} << j;

  // warm start: the previous working set, where its bounds are still met (dz = 0 lies on them)
  WorkingSet<N> w;
  SynergyArray a;
  for (RangeSet left = working & ((RangeSet{1} << kBoundCount) - 1); left != 0; left &= left - 1) {
    const int k = std::countr_zero(left);  // the set bits in increasing order, as a scan would meet them
    if (((moving >> (k / 2)) & 1u) == 0) continue;
    if (rhs_of(model, q, k) < -kTightRad) continue;
    normal_of(s, n, k, a.data());
    w.add(k, a.data());
  }

  double c_max = 0.0;
  for (int i = 0; i < n; ++i) c_max = std::max(c_max, std::abs(c[i]));
  const double multiplier_tol = kMultiplierRelEpsilon * c_max;
  SynergyArray dz{}, y, p, lambda;
  bool dz_zero = true;                 // dz = 0 until the first step: M dz is then 0
  SynergySquareArray y_of_normals;     // row s: M^-1 a_s
  SynergySquareArray schur;
  for (result.iterations = 1; result.iterations <= kMaxIterations; ++result.iterations) {
    // equality-constrained subproblem on W: M p + g = A lambda, A^T p = 0 (range-space form)
    if (dz_zero) {
      for (int i = 0; i < n; ++i) y[static_cast<std::size_t>(i)] = -c[i];
    } else {
      metric.multiply(dz.data(), y.data());
      for (int i = 0; i < n; ++i) y[static_cast<std::size_t>(i)] -= c[i];
    }
    metric.llt.solve(y.data());  // y = M^-1 g, g = M dz - c
    const int m = w.size;
    if (m == 0) {
      for (int i = 0; i < n; ++i) p[static_cast<std::size_t>(i)] = -y[static_cast<std::size_t>(i)];
    } else {
      for (int t = 0; t < m; ++t) {
        double* yt = &y_of_normals[at(t, 0)];
        for (int i = 0; i < n; ++i) yt[i] = w.normals[at(t, i)];
        metric.llt.solve(yt);
      }
      for (int r = 0; r < m; ++r)
        for (int t = 0; t <= r; ++t) schur[at(r, t)] = dot(w.normal(r), &y_of_normals[at(t, 0)], n);
      SynergyCholesky schur_llt;
      if (!schur_llt.factor(schur, m)) return {false, m, result.iterations};
      for (int r = 0; r < m; ++r) lambda[static_cast<std::size_t>(r)] = dot(w.normal(r), y.data(), n);
      schur_llt.solve(lambda.data());
      for (int i = 0; i < n; ++i) {
        double v = 0.0;
        for (int t = 0; t < m; ++t) v += y_of_normals[at(t, i)] * lambda[static_cast<std::size_t>(t)];
        p[static_cast<std::size_t>(i)] = v - y[static_cast<std::size_t>(i)];
      }
      // A^T p = 0 holds only to ~1e-12 relative through M (condition ~1e4): project it exactly,
      // so bounds whose normals lie in span(W) (a degenerate vertex) never look approached
      w.orthogonalise(p.data(), m);
    }
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(p[static_cast<std::size_t>(i)])) return {false, m, result.iterations};

    // ratio test: the first bound outside W that the step p would cross. A joint's two bounds
    // share its row of S: S p and S dz are taken once for all joints, along S's columns (each
    // row's sum in the same order as its dot product, so the same bits).
    double alpha = 1.0;
    int blocking = -1;
    const double p_norm = norm(p.data(), n);
    if (p_norm > kStepEpsilon) {
      JointVector rows_p = JointVector::Zero(), rows_dz = JointVector::Zero();
      for (int a = 0; a < n; ++a) {
        const double pa = p[static_cast<std::size_t>(a)], dza = dz[static_cast<std::size_t>(a)];
        for (int j = 0; j < kJointCount; ++j) {
          rows_p[j] += s_at(s, j, a) * pa;
          rows_dz[j] += s_at(s, j, a) * dza;
        }
      }
      for (int j = 0; j < kJointCount; ++j) {
        if (((moving >> j) & 1u) == 0) continue;
        for (int k = 2 * j; k <= 2 * j + 1; ++k) {
          const double rate = sign_of(k) * rows_p[j];
          if (rate >= -kRateRelEpsilon * p_norm) continue;
          if (w.contains(k)) continue;
          const double slack = std::max(sign_of(k) * rows_dz[j] - rhs_of(model, q, k), 0.0);
          const double t = slack / -rate;
          if (t < alpha) {
            alpha = t;
            blocking = k;
          }
        }
      }
      for (int i = 0; i < n; ++i) dz[static_cast<std::size_t>(i)] += alpha * p[static_cast<std::size_t>(i)];
      dz_zero = false;
    }
    if (blocking >= 0) {
      normal_of(s, n, blocking, a.data());
      if (w.add(blocking, a.data())) continue;
      // a normal numerically in span(W) that still blocks: a nearly parallel partner of a bound
      // in W (the data's DIP rows are 2/3 of the PIP rows to 10 digits, so both flexions' lower
      // bounds meet at the same postures). Swap it for the member it mostly depends on, which
      // stays met, and go on; anything else is a degenerate vertex: stop at this feasible point.
      for (int r = 0; r < m; ++r) lambda[static_cast<std::size_t>(r)] = dot(w.normal(r), a.data(), n);
      if (!w.gram_solve(lambda.data())) break;
      int partner = 0;
      for (int i = 1; i < m; ++i)
        if (std::abs(lambda[static_cast<std::size_t>(i)]) * norm(w.normal(i), n) >
            std::abs(lambda[static_cast<std::size_t>(partner)]) * norm(w.normal(partner), n))
          partner = i;
      w.drop(partner);
      if (!w.add(blocking, a.data())) break;
      continue;
    }
    // dz now minimises on W; lambda are its multipliers: drop the most negative, else done
    if (m == 0) break;
    int worst = -1;
    double worst_lambda = -multiplier_tol;
    for (int i = 0; i < m; ++i)
      if (lambda[static_cast<std::size_t>(i)] < worst_lambda) {
        worst_lambda = lambda[static_cast<std::size_t>(i)];
        worst = i;
      }
    if (worst < 0) break;
    w.drop(worst);
  }
  // Round-off leaves the held bounds off by up to ~1e-12 rad (M has condition ~1e4): put dz back
  // on them with the least Euclidean correction, so the shown posture needs no clamping
  if (w.size > 0) {
    const int m = w.size;
    for (int r = 0; r < m; ++r)
      lambda[static_cast<std::size_t>(r)] =
          rhs_of(model, q, w.id[static_cast<std::size_t>(r)]) - dot(w.normal(r), dz.data(), n);
    if (w.gram_solve(lambda.data()))
      for (int i = 0; i < n; ++i) {
        double v = 0.0;
        for (int r = 0; r < m; ++r) v += w.normals[at(r, i)] * lambda[static_cast<std::size_t>(r)];
        dz[static_cast<std::size_t>(i)] += v;
      }
  }
  result.iterations = std::min(result.iterations, kMaxIterations);
  result.active = w.size;
  working = w.mask();
  dz_out.resize(n);
  result.ok = true;
  for (int i = 0; i < n; ++i) {
    dz_out[i] = dz[static_cast<std::size_t>(i)];
    if (!std::isfinite(dz_out[i])) result.ok = false;
  }
  return result;
}

using StepOfSize = RangeStepResult (*)(const HandModel&, const JointVector&, const SynergyMetric&, const SynergyVector&,
                                       RangeSet&, SynergyVector&);
template <int... N>
constexpr std::array<StepOfSize, sizeof...(N)> steps_of_size(std::integer_sequence<int, N...>) {
  return {&step_of_size<N + 1>...};
}
constexpr auto kStepsOfSize = steps_of_size(std::make_integer_sequence<int, kMaxSynergies>{});

}  // namespace

RangeStepResult range_constrained_step(const HandModel& model, const JointVector& q, const SynergyMetric& metric,
                                       const SynergyVector& c, RangeSet& working, SynergyVector& dz) {
  const int n = model.synergy_count;
  if (n < 1 || n > kMaxSynergies) return {false, 0, 0};
  return kStepsOfSize[static_cast<std::size_t>(n - 1)](model, q, metric, c, working, dz);
}

}  // namespace graspsim::avatar
