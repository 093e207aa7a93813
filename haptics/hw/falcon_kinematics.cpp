// Novint Falcon kinematics (docs/references.md section 5; geometry and equations as published in
// libnifalcon, BSD-3, Martin & Hillier 2009; the Jz correction is checked by finite
// differences in tests/haptics/hw/falcon_kinematics_test.cpp).
#include "haptics/hw/falcon_kinematics.hpp"

#include <cmath>
#include <limits>

namespace graspsim::haptics::hw {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
}  // namespace

double falcon_encoder_to_theta1_rad(std::int16_t counts) {
  return (static_cast<double>(counts) * kFalconDegPerCount + kFalconEncoderOffsetDeg) * kDegToRad;
}

std::int16_t falcon_theta1_rad_to_encoder(double theta1_rad) {
  const double counts = std::round((theta1_rad / kDegToRad - kFalconEncoderOffsetDeg) / kFalconDegPerCount);
  if (!(counts > -32768.0)) return -32768;  // also catches NaN
  if (counts > 32767.0) return 32767;
  return static_cast<std::int16_t>(counts);
}

std::optional<FalconAngles> falcon_inverse_kinematics(const FalconGeometry& g, const glm::dvec3& p) {
  FalconAngles out;
  for (int i = 0; i < 3; ++i) {
    const double cp = std::cos(g.phi_rad[i]), sp = std::sin(g.phi_rad[i]);
    // leg frame: u along the leg's base, v across, w = z
    const double u = cp * p[0] + sp * p[1] - g.r;
    const double v = -sp * p[0] + cp * p[1] - g.s;
    const double w = p[2];
    const double c3 = (v + g.f) / g.b;
    if (!(std::abs(c3) <= 1.0)) return std::nullopt;
    const double theta3 = std::acos(c3);
    const double k = g.d + g.e + g.b * std::sin(theta3);
    // tangent half-angle substitution of (u + c - a cos t1)^2 + (w - a sin t1)^2 = K^2
    const double base = w * w + u * u + 2.0 * g.c * u + g.a * g.a + g.c * g.c - k * k;
    const double l0 = base - 2.0 * g.a * u - 2.0 * g.a * g.c;
    const double l2 = base + 2.0 * g.a * u + 2.0 * g.a * g.c;
    const double l1 = -4.0 * g.a * w;
    const double disc = l1 * l1 - 4.0 * l0 * l2;
    if (!(disc >= 0.0) || l2 == 0.0) return std::nullopt;
    const double theta1 = 2.0 * std::atan((-l1 - std::sqrt(disc)) / (2.0 * l2));
    const double c2 = (u + g.c - g.a * std::cos(theta1)) / k;
    if (!(std::abs(c2) <= 1.0)) return std::nullopt;
    out[i] = {theta1, std::acos(c2), theta3};
  }
  return out;
}

Mat3 falcon_angle_jacobian(const FalconGeometry& g, const FalconAngles& q) {
  Mat3 j{};
  for (int i = 0; i < 3; ++i) {
    const double cp = std::cos(g.phi_rad[i]), sp = std::sin(g.phi_rad[i]);
    const double s2 = std::sin(q[i].theta2_rad), c2 = std::cos(q[i].theta2_rad);
    const double s3 = std::sin(q[i].theta3_rad), c3 = std::cos(q[i].theta3_rad);
    const double den = g.a * s3 * std::sin(q[i].theta2_rad - q[i].theta1_rad);
    j[i] = {(cp * c2 * s3 - sp * c3) / den, (sp * c2 * s3 + cp * c3) / den, s2 * s3 / den};
  }
  return j;
}

std::optional<Mat3> invert3(const Mat3& m) {
  const double c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
  const double c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
  const double c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
  const double det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
  if (!std::isfinite(det) || std::abs(det) < std::numeric_limits<double>::min()) return std::nullopt;
  const double inv = 1.0 / det;
  Mat3 r;
  r[0] = {c00 * inv, (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * inv, (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * inv};
  r[1] = {c01 * inv, (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * inv, (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * inv};
  r[2] = {c02 * inv, (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * inv, (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * inv};
  return r;
}

glm::dvec3 transpose_times(const Mat3& m, const glm::dvec3& v) {
  glm::dvec3 r{0, 0, 0};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) r[i] += m[k][i] * v[k];
  return r;
}

glm::dvec3 times(const Mat3& m, const glm::dvec3& v) {
  glm::dvec3 r{0, 0, 0};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) r[i] += m[i][k] * v[k];
  return r;
}

std::optional<Mat3> falcon_position_jacobian(const FalconGeometry& g, const FalconAngles& angles) {
  return invert3(falcon_angle_jacobian(g, angles));
}

FalconFkResult falcon_forward_kinematics(const FalconGeometry& g, const std::array<double, 3>& theta1_rad,
                                         const glm::dvec3& guess_m, int max_iterations, double tolerance_m) {
  FalconFkResult res;
  res.position_m = guess_m;
  auto q = falcon_inverse_kinematics(g, res.position_m);
  if (!q) return res;  // the guess itself is unreachable
  for (int it = 0; it < max_iterations; ++it) {
    const auto jinv = falcon_position_jacobian(g, *q);
    if (!jinv) return res;
    const glm::dvec3 residual{(*q)[0].theta1_rad - theta1_rad[0], (*q)[1].theta1_rad - theta1_rad[1],
                        (*q)[2].theta1_rad - theta1_rad[2]};
    glm::dvec3 step = times(*jinv, residual);
    // a full Newton step from far away may leave the reachable set: halve it until it does not
    std::optional<FalconAngles> next;
    glm::dvec3 x = res.position_m;
    for (int half = 0; half < 20; ++half) {
      for (int k = 0; k < 3; ++k) x[k] = res.position_m[k] - step[k];
      next = falcon_inverse_kinematics(g, x);
      if (next) break;
      step *= 0.5;
    }
    if (!next) return res;
    res.position_m = x;
    q = next;
    res.iterations = it + 1;
    if (std::sqrt(step[0] * step[0] + step[1] * step[1] + step[2] * step[2]) < tolerance_m) {
      res.converged = true;
      return res;
    }
  }
  return res;
}

FalconMotorCommand falcon_force_to_motor(const Mat3& jx, const glm::dvec3& force_n, double max_torque_n_m) {
  FalconMotorCommand out;
  glm::dvec3 tau = transpose_times(jx, force_n);
  double worst = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double t = tau[i];
    if (!std::isfinite(t)) return out;  // a NaN force or singular Jacobian: zero torque
    worst = std::max(worst, std::abs(t));
  }
  if (worst > max_torque_n_m) {
    const double scale = max_torque_n_m / worst;
    tau *= scale;
    out.scaled = true;
  }
  for (int i = 0; i < 3; ++i) {
    out.torque_n_m[i] = tau[i];
    double counts = std::round(-tau[i] * kFalconCountsPerNewtonMetre);
    counts = std::min(32767.0, std::max(-32767.0, counts));
    out.motor[i] = static_cast<std::int16_t>(counts);
  }
  return out;
}

}  // namespace graspsim::haptics::hw
