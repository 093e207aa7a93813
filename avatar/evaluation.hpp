#pragma once
// Offline runs of the controller: tracking fixed pinch targets, and the approximation error
// against the number of synergies (the seed paper's future work, section 5).
#include <algorithm>
#include <cstdint>
#include <functional>
#include <span>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "avatar/controller.hpp"
#include "avatar/tracked_posture.hpp"

namespace graspsim::avatar {

/// The outcome of tracking fixed targets for a number of 1 ms ticks.
struct TrackRun {
  double thumb_error_m = 0.0;  ///< final |x_T - x_hat_T| (the tracked points)
  double index_error_m = 0.0;  ///< final |x_I - x_hat_I|
  int converged_tick = -1;     ///< first tick after which both stay under tolerance, or -1
  double max_limit_violation_rad = 0.0;  ///< over all ticks (0 when every joint kept its range)
  int failed_ticks = 0;                  ///< ticks whose update reported a status other than ok
};

/// Runs `ticks` controller updates toward fixed thumb and index targets (world, m) from `state`,
/// calling `on_tick(tick, state)` after each when given.
template <typename OnTick>
TrackRun track_pinch(const HandModel& model, const glm::dvec3& thumb_m, const glm::dvec3& index_m, int ticks, HandState& state,
                     OnTick&& on_tick, double tolerance_m = 0.5e-3);
TrackRun track_pinch(const HandModel& model, const glm::dvec3& thumb_m, const glm::dvec3& index_m, int ticks, HandState& state,
                     double tolerance_m = 0.5e-3);

/// Residual pinch error of one synergy count over a seeded target set.
struct EvaluationRow {
  int synergy_count = 0;
  double mean_error_m = 0.0;    ///< mean over targets of max(thumb, index) final error
  double median_error_m = 0.0;
  double p95_error_m = 0.0;
  double max_error_m = 0.0;
  double mean_thumb_error_m = 0.0;
  double mean_index_error_m = 0.0;
  double converged_fraction = 0.0;  ///< share of targets under 0.5 mm at the end
  /// The same without joint ranges: what the synergy subspace alone leaves (max(thumb, index)).
  double free_mean_error_m = 0.0;
  double free_median_error_m = 0.0;
};

/// Pinch targets: thumb and index tips of `count` postures of the full 20-joint hand drawn
/// uniformly inside the joint ranges with a fixed seed (std::mt19937_64).
std::vector<std::pair<glm::dvec3, glm::dvec3>> random_pinch_targets(const HandModel& model, int count, std::uint64_t seed);

/// Tracks every target from the mean posture for `ticks` ticks with n_z = 1..15, with the joint
/// ranges and (the free_ columns) without them. `progress`, if given, is called after each n_z
/// with the counts done and to do (15), for a progress line.
std::vector<EvaluationRow> evaluate_synergy_counts(Side side, const SynergyData& data, int target_count, int ticks,
                                                   std::uint64_t seed,
                                                   const std::function<void(int done, int total)>& progress = {});

/// Per finger (paper order), the median and the largest fingertip error over a recording (m).
struct FingerErrors {
  std::array<double, kFingerCount> median_m{};
  std::array<double, kFingerCount> max_m{};
};

/// The fingertip error against tracked fingertips at one synergy count.
struct TrackedEvaluationRow {
  int synergy_count = 0;
  /// q_m + S z with z = S^+ (q - q_m) of the tracked posture q (joint-space least squares,
  /// ranges not applied).
  FingerErrors projection;
  /// The controller (update()) pulled by all five tracked fingertips for `ticks_per_frame`
  /// ticks per frame from the previous frame's state, the palm at the tracked wrist pose
  /// (fingertip-space least squares, ranges applied).
  FingerErrors controller;
};

struct TrackedEvaluation {
  FingerErrors measured;  ///< the tracked posture q itself on the model (angle read-out and noise)
  std::vector<TrackedEvaluationRow> rows;  ///< n_z = 1..15
};

/// Fingertip errors of the model's hand against tracked frames (each frame's posture read by
/// posture_of_tracked_joints) for n_z = 1..15.
TrackedEvaluation evaluate_tracked_hand(Side side, const SynergyData& data, std::span<const TrackedJoints> frames,
                                        int ticks_per_frame, const HandSize& size = {});

// ---- implementation of the template

template <typename OnTick>
TrackRun track_pinch(const HandModel& model, const glm::dvec3& thumb_m, const glm::dvec3& index_m, int ticks, HandState& state,
                     OnTick&& on_tick, double tolerance_m) {
  const FingerTargets targets = FingerTargets::pinch(thumb_m, index_m);
  TrackRun run;
  for (int k = 1; k <= ticks; ++k) {
    if (update(model, targets, state).status != UpdateStatus::ok) ++run.failed_ticks;
    for (int j = 0; j < kJointCount; ++j)
      run.max_limit_violation_rad = std::max({run.max_limit_violation_rad, model.limits.lower_rad[j] - state.q[j],
                                              state.q[j] - model.limits.upper_rad[j]});
    run.thumb_error_m = glm::length(world_tracked_point(model, state, Finger::thumb) - thumb_m);
    run.index_error_m = glm::length(world_tracked_point(model, state, Finger::index) - index_m);
    if (run.thumb_error_m < tolerance_m && run.index_error_m < tolerance_m) {
      if (run.converged_tick < 0) run.converged_tick = k;
    } else {
      run.converged_tick = -1;
    }
    on_tick(k, state);
  }
  return run;
}

}  // namespace graspsim::avatar
