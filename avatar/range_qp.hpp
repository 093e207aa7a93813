#pragma once
// The controller's step restricted to the joint ranges: each tick a small convex QP,
//   min_dz 0.5 dz^T M dz - c^T dz   s.t.   lo <= q + S dz <= hi,
// i.e. min 0.5 (dz - dz_des)^T M (dz - dz_des) with dz_des = M^-1 c, the step nearest (in the
// metric M) to the unconstrained one that keeps the shown posture inside the ranges. Solved by a
// primal active-set method (Nocedal & Wright 2006, Numerical Optimization, 2nd ed., section
// 16.5, Algorithm 16.3): from the feasible dz = 0, solve the equality-constrained problem on a
// working set W of bounds held at equality; a step that would cross a bound stops on it and adds
// it to W; at the minimiser on W, a bound whose Lagrange multiplier is negative (the step wants
// to leave it toward the feasible side) is dropped. Because the feasible set is a convex polytope
// and M is positive definite, this finds the exact constrained minimiser, also at vertices where
// several ranges meet, and never keeps a range the step pulls away from.
#include <cstdint>

#include "avatar/hand_model.hpp"
#include "avatar/synergy_algebra.hpp"

namespace graspsim::avatar {

/// A set of joint range bounds as a bit mask: bit 2 j is joint j's lower bound, bit 2 j + 1 its
/// upper bound (40 bounds).
using RangeSet = std::uint64_t;

/// What one solve did.
struct RangeStepResult {
  bool ok = true;      ///< false when a factorisation failed or the step was not finite
  int active = 0;      ///< bounds holding the step at the solution (the final working set)
  int iterations = 0;  ///< active-set iterations (each one equality-constrained solve)
};

/// Solves the QP above for `dz` (n_z entries). `metric` is M (n_z x n_z, symmetric positive
/// definite) with its Cholesky factor (factored by the caller), `c` the linear term, `q` the
/// current posture (inside the ranges up to round-off). All of it on inline arrays with plain
/// loops (synergy_algebra.hpp).
/// `working` holds on entry the bounds active at the end of the previous solve (the warm start;
/// bounds that are no longer met are ignored) and on return the final working set.
/// Allocates nothing.
RangeStepResult range_constrained_step(const HandModel& model, const JointVector& q, const SynergyMetric& metric,
                                       const SynergyVector& c, RangeSet& working, SynergyVector& dz);

}  // namespace graspsim::avatar
