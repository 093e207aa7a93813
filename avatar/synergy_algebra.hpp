#pragma once
// Avatar-internal linear algebra of the synergy space (n_z <= 15): inline arrays and plain loops,
// for the controller's tick and its range-constrained step. Eigen's dynamic-size kernels (its
// blocked triangular solves and products, sized at run time) spent most of the tick's
// instructions on bookkeeping for matrices of size 6; these loops do only the arithmetic, in one
// fixed order (each sum left to right), so the same inputs give the same bits everywhere.
#include <array>
#include <cmath>
#include <utility>

#include "avatar/hand_types.hpp"

namespace graspsim::avatar {

/// Row stride of every square below: entry (i, j) of an n x n matrix is [i * kSynergyStride + j].
inline constexpr int kSynergyStride = kMaxSynergies;
using SynergyArray = std::array<double, kMaxSynergies>;
using SynergySquareArray = std::array<double, kMaxSynergies * kMaxSynergies>;

inline double dot(const double* a, const double* b, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

namespace detail {

// The factor and the solve for a size known at compile time, so that the compiler unrolls the
// short loops (a size-6 solve is then its 36 products and 12 divisions, not loop counters);
// SynergyCholesky picks the instance for its n once, when it factors.
template <int N>
bool cholesky_factor(const double* a, double* lower, double* upper) {
  double pivot[N];  // the diagonal of L, kept apart so the rows below read it from registers
  for (int i = 0; i < N; ++i) {
    double* li = lower + i * kSynergyStride;
#pragma GCC unroll 16
    for (int j = 0; j < i; ++j) {
      const double* lj = lower + j * kSynergyStride;
      double s = a[i * kSynergyStride + j];
#pragma GCC unroll 16
      for (int k = 0; k < j; ++k) s -= li[k] * lj[k];
      li[j] = s / pivot[j];
    }
    double d = a[i * kSynergyStride + i];
#pragma GCC unroll 16
    for (int k = 0; k < i; ++k) d -= li[k] * li[k];
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    li[i] = pivot[i] = std::sqrt(d);
  }
  for (int i = 0; i < N; ++i)
    for (int j = 0; j <= i; ++j) upper[j * kSynergyStride + i] = lower[i * kSynergyStride + j];
  return true;
}

template <int N>
void cholesky_solve(const double* lower, const double* upper, double* x) {
  for (int i = 0; i < N; ++i) {
    const double* li = lower + i * kSynergyStride;
    double s = x[i];
    for (int k = 0; k < i; ++k) s -= li[k] * x[k];
    x[i] = s / li[i];
  }
  for (int i = N - 1; i >= 0; --i) {
    const double* ui = upper + i * kSynergyStride;
    double s = x[i];
    for (int k = i + 1; k < N; ++k) s -= ui[k] * x[k];
    x[i] = s / ui[i];
  }
}

using CholeskyFactor = bool (*)(const double*, double*, double*);
using CholeskySolve = void (*)(const double*, const double*, double*);

template <int... N>
constexpr std::array<CholeskyFactor, sizeof...(N) + 1> factors(std::integer_sequence<int, N...>) {
  return {nullptr, &cholesky_factor<N + 1>...};
}
template <int... N>
constexpr std::array<CholeskySolve, sizeof...(N) + 1> solves(std::integer_sequence<int, N...>) {
  return {nullptr, &cholesky_solve<N + 1>...};
}
inline constexpr auto kFactors = factors(std::make_integer_sequence<int, kMaxSynergies>{});
inline constexpr auto kSolves = solves(std::make_integer_sequence<int, kMaxSynergies>{});

}  // namespace detail

/// The Cholesky factor A = L L^T of a symmetric positive definite n x n matrix (1 <= n <= 15),
/// read from A's lower triangle (Cholesky-Banachiewicz, row by row: Golub & Van Loan 2013, Matrix
/// Computations, 4th ed., section 4.2). L is kept twice, by rows and by columns, so that both
/// triangular solves run along contiguous memory.
class SynergyCholesky {
 public:
  // (the arrays are left unset: only the n x n corner is ever written and read, and zeroing all
  // 15 x 15 each tick cost more than the factorisation)

  /// Factors `a`; false (the factor unusable) when n is outside 1..15 or a pivot is not
  /// positive or not finite.
  bool factor(const SynergySquareArray& a, int n) {
    n_ = 0;
    if (n < 1 || n > kMaxSynergies) return false;
    if (!detail::kFactors[static_cast<std::size_t>(n)](a.data(), lower_.data(), upper_.data())) return false;
    n_ = n;
    return true;
  }

  /// x <- A^-1 x (n entries): L y = x forward, then L^T x = y back. Only after a factor() that
  /// returned true.
  void solve(double* x) const { detail::kSolves[static_cast<std::size_t>(n_)](lower_.data(), upper_.data(), x); }

  int size() const { return n_; }

 private:
  int n_ = 0;
  SynergySquareArray lower_;  ///< L by rows: L(i, j) at [i * stride + j], j <= i
  SynergySquareArray upper_;  ///< L^T by rows: L(i, j) at [j * stride + i]
};

/// The controller's metric M = I + G / mu (n x n, symmetric positive definite) with its factor.
struct SynergyMetric {
  int n = 0;
  SynergySquareArray m;  ///< M by rows (symmetric: both triangles filled); only n x n of it is set
  SynergyCholesky llt;

  /// y = M x (n entries each).
  void multiply(const double* x, double* y) const {
    for (int i = 0; i < n; ++i) y[i] = dot(&m[static_cast<std::size_t>(i * kSynergyStride)], x, n);
  }
};

}  // namespace graspsim::avatar
