#pragma once
// Novint Falcon kinematics: the delta-like parallel mechanism of three legs (docs/references.md
// section 5, after libnifalcon's FalconKinematicStamper, Martin & Hillier 2009). Pure
// functions of constants; no state, no allocation.
#include <array>
#include <cstdint>
#include <optional>

#include "haptics/device.hpp"

namespace graspsim::haptics::hw {

using Mat3 = std::array<glm::dvec3, 3>;  ///< row-major: m[row][col]

/// The three joint angles of one leg, radians: theta1 = thigh (the motor), theta2 and theta3
/// the passive knee angles.
struct FalconLegAngles {
  double theta1_rad = 0.0;
  double theta2_rad = 0.0;
  double theta3_rad = 0.0;
};
using FalconAngles = std::array<FalconLegAngles, 3>;

/// Geometry, metres; leg placement angles, radians (105, -15, -135 degrees).
struct FalconGeometry {
  double a = 0.060, b = 0.1025, c = 0.01443, d = 0.01125, e = 0.01125, f = -0.025;
  double r = 0.0400, s = -0.02309;
  std::array<double, 3> phi_rad{1.8325957145940461, -0.26179938779914941, -2.3561944901923448};
};

/// Encoder counts <-> thigh angle: theta1 [deg] = enc * 0.0364347 + 35.
inline constexpr double kFalconDegPerCount = 0.0364347;
inline constexpr double kFalconEncoderOffsetDeg = 35.0;
double falcon_encoder_to_theta1_rad(std::int16_t counts);
/// Nearest encoder count for a thigh angle (used by emulators); saturates to int16.
std::int16_t falcon_theta1_rad_to_encoder(double theta1_rad);

/// Inverse kinematics: the leg angles that put the handle at position_m. Empty when the point
/// lies outside the reachable set (an acos or sqrt argument leaves its domain).
std::optional<FalconAngles> falcon_inverse_kinematics(const FalconGeometry& g, const glm::dvec3& position_m);

/// d(theta1_i)/d(x_j): row i is leg i's Jx, Jy, Jz of docs/references.md section 5, with the
/// corrected Jz = sin(theta2) sin(theta3) / den (libnifalcon squares sin(theta2)).
Mat3 falcon_angle_jacobian(const FalconGeometry& g, const FalconAngles& angles);

/// dx/d(theta1): the inverse of falcon_angle_jacobian. Empty at a singular configuration.
std::optional<Mat3> falcon_position_jacobian(const FalconGeometry& g, const FalconAngles& angles);

struct FalconFkResult {
  glm::dvec3 position_m{0, 0, 0};
  int iterations = 0;
  bool converged = false;
};

/// Forward kinematics: no closed form, so Newton on the inverse kinematics,
/// x <- x - (d theta1/dx)^-1 (theta1(x) - theta1_measured), warm-started from guess_m.
/// Stops when the step is below tolerance_m or after max_iterations.
FalconFkResult falcon_forward_kinematics(const FalconGeometry& g, const std::array<double, 3>& theta1_rad,
                                         const glm::dvec3& guess_m, int max_iterations = 10,
                                         double tolerance_m = 1e-10);

/// The force-to-motor mapping: tau = (dx/dtheta)^T F; if any |tau| exceeds max_torque_n_m all
/// three are scaled down together (the direction of the force is kept); motor command =
/// -tau * 10000, rounded and saturated to int16.
struct FalconMotorCommand {
  std::array<std::int16_t, 3> motor{0, 0, 0};
  std::array<double, 3> torque_n_m{0, 0, 0};  ///< after scaling
  bool scaled = false;                       ///< the limit was hit
};
inline constexpr double kFalconCountsPerNewtonMetre = 10000.0;
inline constexpr double kFalconMaxTorqueNewtonMetres = 32767.0 / kFalconCountsPerNewtonMetre;
FalconMotorCommand falcon_force_to_motor(const Mat3& position_jacobian, const glm::dvec3& force_n,
                                         double max_torque_n_m = kFalconMaxTorqueNewtonMetres);

/// Small 3x3 helpers (exposed for the tests).
std::optional<Mat3> invert3(const Mat3& m);
glm::dvec3 transpose_times(const Mat3& m, const glm::dvec3& v);  ///< m^T v
glm::dvec3 times(const Mat3& m, const glm::dvec3& v);            ///< m v

}  // namespace graspsim::haptics::hw
