#pragma once
// Recorded hand tracking (issue 25): frames of the 26 joints of OpenXR's XR_EXT_hand_tracking
// (palm, wrist, thumb metacarpal/proximal/distal/tip, index..little metacarpal/proximal/
// intermediate/distal/tip), each a pose (position in m, orientation quaternion) and a radius
// (m), at strictly increasing times (s, from 0). Read from CSV or JSON (README "Tracked-hand
// recordings"), as strictly as trajectories: one-line errors naming the file, line or field and
// the fix; size and frame limits refused before allocating; non-finite values refused.
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "haptics/trajectory.hpp"

namespace graspsim::haptics {

inline constexpr int kTrackedHandJoints = 26;

/// "palm", "wrist", "thumb_metacarpal", ..., "little_tip": OpenXR's joint names in its order,
/// lower case, without the XR_HAND_JOINT_ prefix and _EXT suffix.
std::string_view tracked_hand_joint_name(int joint);
/// The joint of that name, or -1.
int tracked_hand_joint(std::string_view name);

struct TrackedJointSample {
  glm::dvec3 position_m{0.0};
  glm::dquat orientation{1.0, 0.0, 0.0, 0.0};  ///< unit (normalised on reading)
  double radius_m = 0.0;
};

struct TrackedHandFrame {
  double time_s = 0.0;
  std::array<TrackedJointSample, kTrackedHandJoints> joints{};
};

struct TrackedHandRecording {
  std::optional<std::string> side;  ///< "right" or "left" when the file says
  std::vector<TrackedHandFrame> frames;
  std::string source;  ///< the file, for messages

  /// Largest recording file read: 64 MiB (some 25 000 CSV frames, 7 minutes at 60 Hz).
  static constexpr std::size_t max_file_bytes = std::size_t{64} << 20;
  /// Most frames in one recording: 100 000 (28 minutes at 60 Hz).
  static constexpr std::size_t max_frames = 100000;
  /// A quaternion whose norm is further than this from 1 is refused (a misordered or
  /// unnormalised file), not silently normalised.
  static constexpr double quaternion_norm_tolerance = 1e-3;
};

/// By extension (.csv / .json). Throws std::invalid_argument "<path>...: <why>; <fix>".
TrackedHandRecording read_tracked_hand_file(const std::string& path);
TrackedHandRecording parse_tracked_hand_csv(std::string_view text, std::string_view where);
TrackedHandRecording parse_tracked_hand_json(std::string_view text, std::string_view where);

/// One joint's positions over the recording as a linear, non-looping trajectory: the path the
/// tracked_hand backend's device follows (a ScriptedDevice on it: sample k is the joint at k ms,
/// interpolated between frames, held at the first frame before it and the last after it).
Trajectory tracked_joint_trajectory(const TrackedHandRecording& recording, int joint);

/// The CSV header: t, then per joint <name>_px,_py,_pz,_qx,_qy,_qz,_qw,_radius.
std::string tracked_hand_csv_header();
/// The recording as CSV (a "# side: ..." comment line when known), numbers with `digits`
/// significant digits.
std::string tracked_hand_csv(const TrackedHandRecording& recording, int digits = 17);

}  // namespace graspsim::haptics
