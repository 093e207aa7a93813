#pragma once
// Keyframed fingertip trajectories (issue 5, scripted backend): a list of (time, position,
// buttons) keyframes, interpolated linearly or by minimum-jerk segments (Flash & Hogan 1985:
// p = p0 + (p1 - p0)(10 s^3 - 15 s^4 + 6 s^5), zero velocity and acceleration at each
// keyframe, the profile of a reaching hand). Read from JSON or CSV, or built in.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "haptics/device.hpp"
#include "haptics/interpolation.hpp"

namespace graspsim::haptics {

struct Keyframe {
  double time_s = 0.0;
  glm::dvec3 position_m{0, 0, 0};
  std::uint32_t buttons = 0;  ///< held from this keyframe until the next
};


/// Where the trajectory is at time t; before the first keyframe it waits at the first, after
/// the last it holds the last (or starts again when looping).
struct TrajectoryPoint {
  glm::dvec3 position_m{0, 0, 0};
  glm::dvec3 velocity_m_per_s{0, 0, 0};
  std::uint32_t buttons = 0;
};

class Trajectory {
 public:
  /// Throws std::invalid_argument when there are no keyframes, a time is negative, times do not
  /// strictly increase, a value is not finite or a button mask is over max_keyframe_buttons;
  /// `where` names the source in the message.
  Trajectory(std::vector<Keyframe> keyframes, Interpolation interpolation, bool loop,
             std::string_view where = "trajectory");

  /// Largest trajectory file read: 16 MiB (about 300 000 CSV keyframes).
  static constexpr std::size_t max_file_bytes = std::size_t{16} << 20;
  /// The largest button mask of a keyframe: 16 buttons, as a scene's inline keyframes allow.
  static constexpr std::uint32_t max_keyframe_buttons = 65535;

  /// JSON: {"interpolation": "linear"|"minimum_jerk", "loop": false,
  ///        "keyframes": [{"t": 0.0, "p": [x, y, z], "buttons": 0}, ...]}, as strict as a
  ///        scene's inline keyframes: no other key, t a number of seconds from 0, p three
  ///        numbers, buttons a whole number from 0 to 65535, interpolation a string, loop a boolean.
  /// CSV: a header line "t,x,y,z" or "t,x,y,z,buttons", then one keyframe per line
  ///      (linear interpolation, no loop). Chosen by the extension (.json / .csv).
  static Trajectory from_file(const std::string& path);
  static Trajectory from_json_text(std::string_view text, std::string_view where);
  static Trajectory from_csv_text(std::string_view text, std::string_view where);

  /// Built-in trajectories, in metres about the device frame's origin:
  /// "still" (rest at the origin), "press" (from 20 mm above down to 10 mm below and back,
  /// minimum jerk, 3 s), "square" (a 40 mm square in x-y, 1 s per side, linear, looping).
  static Trajectory builtin(std::string_view name);
  static std::vector<std::string> builtin_names();

  /// No allocation; O(log keyframes).
  TrajectoryPoint evaluate(double t_s) const;

  double duration_s() const { return keyframes_.back().time_s - keyframes_.front().time_s; }
  const std::vector<Keyframe>& keyframes() const { return keyframes_; }
  Interpolation interpolation() const { return interpolation_; }
  bool loops() const { return loop_; }

 private:
  std::vector<Keyframe> keyframes_;
  Interpolation interpolation_;
  bool loop_;
};

}  // namespace graspsim::haptics
