#include "avatar/evaluation.hpp"

#include <algorithm>
#include <random>
#include <stdexcept>

namespace graspsim::avatar {
namespace {
constexpr double kNoRangeRad = 1e3;  // "no range": far beyond any angle a run reaches

// The value at quantile p of sorted values (nearest rank).
double quantile(const std::vector<double>& v, double p) {
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
}

// Per finger median and max of errors[f][frame].
FingerErrors summarise(std::array<std::vector<double>, kFingerCount>& errors) {
  FingerErrors out;
  for (std::size_t f = 0; f < errors.size(); ++f) {
    std::sort(errors[f].begin(), errors[f].end());
    out.median_m[f] = quantile(errors[f], 0.5);
    out.max_m[f] = errors[f].back();
  }
  return out;
}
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
    row.median_error_m = quantile(errors, 0.5);
    row.p95_error_m = quantile(errors, 0.95);
    row.max_error_m = errors.back();
    row.free_median_error_m = quantile(free_errors, 0.5);
    rows.push_back(row);
    if (progress) progress(n_z, kMaxSynergies);
  }
  return rows;
}

TrackedEvaluation evaluate_tracked_hand(Side side, const SynergyData& data, std::span<const TrackedJoints> frames,
                                        int ticks_per_frame, const HandSize& size) {
  if (frames.empty() || ticks_per_frame < 1) throw std::invalid_argument("evaluate: need at least one frame and one tick");
  // the angles depend on the skeleton alone, which n_z does not change
  const HandModel reader = build_hand_model(side, 1, data, size);
  std::vector<TrackedPosture> postures;
  for (const TrackedJoints& j : frames) postures.push_back(posture_of_tracked_joints(reader, j));
  const auto tip_error = [&](const HandModel& m, std::size_t i, const JointVector& q, Finger f) {
    const glm::dvec3 tracked = frames[i].pose[static_cast<std::size_t>(tracked_tip(f))].position_m;
    return glm::length(fingertip_at(m, postures[i].palm, q, f) - tracked);
  };
  TrackedEvaluation out;
  {
    std::array<std::vector<double>, kFingerCount> e;
    for (std::size_t i = 0; i < frames.size(); ++i)
      for (Finger f : kAllFingers) e[static_cast<std::size_t>(finger_index(f))].push_back(tip_error(reader, i, postures[i].q_rad, f));
    out.measured = summarise(e);
  }
  for (int n_z = 1; n_z <= kMaxSynergies; ++n_z) {
    const HandModel model = build_hand_model(side, n_z, data, size);
    std::array<std::vector<double>, kFingerCount> projected, tracked;
    HandState state = mean_state(model);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const JointVector q = synergy_posture(model, project_on_synergies(model, postures[i].q_rad));
      for (Finger f : kAllFingers) projected[static_cast<std::size_t>(finger_index(f))].push_back(tip_error(model, i, q, f));
      // the palm where the wrist was tracked, as a session's "wrist_from" puts it (the model's
      // start orientation the identity); the five tips pull with equal springs
      set_wrist_pose(model, postures[i].palm, state);
      FingerTargets targets;
      for (Finger f : kAllFingers) {
        targets.active[static_cast<std::size_t>(finger_index(f))] = true;
        targets.position_m[static_cast<std::size_t>(finger_index(f))] = frames[i].pose[static_cast<std::size_t>(tracked_tip(f))].position_m;
      }
      for (int k = 0; k < ticks_per_frame; ++k) update(model, targets, state);
      for (Finger f : kAllFingers) tracked[static_cast<std::size_t>(finger_index(f))].push_back(tip_error(model, i, state.q, f));
    }
    out.rows.push_back({n_z, summarise(projected), summarise(tracked)});
  }
  return out;
}

}  // namespace graspsim::avatar
