#pragma once
// One interpolator for every keyframed motion: a device's fingertip trajectory, a kinematic
// object's path and the calibration moves. Minimum jerk is Flash & Hogan 1985: the fifth-order
// blend with zero velocity and acceleration at both keyframes.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

namespace graspsim::haptics {

enum class Interpolation : std::uint8_t { linear, minimum_jerk };

/// The blend between two keyframes at fraction u in [0, 1]: the position fraction and its
/// derivative by u (divide by the segment's duration for a rate per second).
struct Blend {
  double shape = 0.0;
  double slope = 0.0;
};

inline Blend blend(Interpolation interpolation, double u) {
  if (interpolation == Interpolation::linear) return {u, 1.0};
  const double u2 = u * u;
  return {u2 * u * (10.0 - 15.0 * u + 6.0 * u2), 30.0 * u2 * (1.0 - 2.0 * u + u2)};
}

/// Where time t falls among keyframe times that strictly increase: before the first keyframe it
/// holds the first (`segment` 0), after the last the last (`segment` = count), or, looping, it
/// starts again from the first; otherwise t lies in [time(segment - 1), time(segment)) at
/// `fraction` of it. No allocation; O(log count).
struct KeyframeSpan {
  std::size_t segment = 0;
  double fraction = 0.0;
  double duration_s = 0.0;  ///< of the segment (0 when holding)
};

template <class Keyframe, class TimeOf>
KeyframeSpan locate(std::span<const Keyframe> keys, double t_s, bool loop, TimeOf time_of) {
  const double first = time_of(keys.front()), last = time_of(keys.back());
  double t = t_s;
  if (loop && t > last && last > first) t = first + std::fmod(t - first, last - first);
  if (t <= first) return {0, 0.0, 0.0};
  if (t >= last) return {keys.size(), 0.0, 0.0};
  // the first keyframe later than t ends the segment
  std::size_t lo = 1, hi = keys.size() - 1;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (time_of(keys[mid]) > t) hi = mid; else lo = mid + 1;
  }
  const double t0 = time_of(keys[lo - 1]), span = time_of(keys[lo]) - t0;
  return {lo, (t - t0) / span, span};
}

}  // namespace graspsim::haptics
