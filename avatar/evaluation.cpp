#include "avatar/evaluation.hpp"

#include <algorithm>
#include <random>
#include <stdexcept>

namespace graspsim::avatar {
namespace {
constexpr double kNoRangeRad = 1e3;  // "no range": far beyond any angle a run reaches
}  // namespace

TrackRun track_pinch(const HandModel& model, const glm::dvec3& thumb_m, const glm::dvec3& index_m, int ticks, HandState& state,
                     double tolerance_m) {
  return track_pinch(model, thumb_m, index_m, ticks, state, [](int, const HandState&) {}, tolerance_m);
}

std::vector<std::pair<glm::dvec3, glm::dvec3>> random_pinch_targets(const HandModel& model, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::pair<glm::dvec3, glm::dvec3>> targets;
  targets.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    JointVector q;
    for (int j = 0; j < kJointCount; ++j) {
      std::uniform_real_distribution<double> u(model.limits.lower_rad[j], model.limits.upper_rad[j]);
      q[j] = u(rng);
    }
    targets.emplace_back(fingertip(model, Finger::thumb, q), fingertip(model, Finger::index, q));
  }
  return targets;
}

std::vector<EvaluationRow> evaluate_synergy_counts(Side side, const SynergyData& data, int target_count, int ticks,
                                                   std::uint64_t seed,
                                                   const std::function<void(int done, int total)>& progress) {
  if (target_count < 1 || ticks < 1) throw std::invalid_argument("evaluate: need at least one target and one tick");
  // the target set depends only on the skeleton and the ranges, which n_z does not change
  const auto targets = random_pinch_targets(build_hand_model(side, 1, data), target_count, seed);
  std::vector<EvaluationRow> rows;
  for (int n_z = 1; n_z <= kMaxSynergies; ++n_z) {
    const HandModel model = build_hand_model(side, n_z, data);
    HandModel free_model = model;
    free_model.limits.lower_rad.setConstant(-kNoRangeRad);
    free_model.limits.upper_rad.setConstant(kNoRangeRad);
    std::vector<double> errors, free_errors;
    EvaluationRow row;
    row.synergy_count = n_z;
    for (const auto& [thumb, index] : targets) {
      HandState state = mean_state(model);
      const TrackRun run = track_pinch(model, thumb, index, ticks, state);
      errors.push_back(std::max(run.thumb_error_m, run.index_error_m));
      row.mean_thumb_error_m += run.thumb_error_m;
      row.mean_index_error_m += run.index_error_m;
      if (errors.back() < 0.5e-3) row.converged_fraction += 1.0;
      HandState free_state = mean_state(free_model);
      const TrackRun free_run = track_pinch(free_model, thumb, index, ticks, free_state);
      free_errors.push_back(std::max(free_run.thumb_error_m, free_run.index_error_m));
    }
    const double n = static_cast<double>(targets.size());
    row.mean_thumb_error_m /= n;
    row.mean_index_error_m /= n;
    row.converged_fraction /= n;
    for (double e : errors) row.mean_error_m += e / n;
    for (double e : free_errors) row.free_mean_error_m += e / n;
    std::sort(errors.begin(), errors.end());
    std::sort(free_errors.begin(), free_errors.end());
    auto quantile = [](const std::vector<double>& v, double p) {
      return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
    };
    row.median_error_m = quantile(errors, 0.5);
    row.p95_error_m = quantile(errors, 0.95);
    row.max_error_m = errors.back();
    row.free_median_error_m = quantile(free_errors, 0.5);
    rows.push_back(row);
    if (progress) progress(n_z, kMaxSynergies);
  }
  return rows;
}

}  // namespace graspsim::avatar
