// Wrist rotation (the seed paper's future work); see wrist_turn.hpp for the law.
#include "avatar/wrist_turn.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace graspsim::avatar {

glm::dquat rotation_exp(const Vec3& w) {
  const double a = w.norm();
  // sin(a/2)/a = 1/2 - a^2/48 + a^4/3840 - ...: below 1e-4 rad the first two terms are exact to
  // round-off (the next is 2.6e-19 of 1/2)
  const double s = a < 1e-4 ? 0.5 - a * a / 48.0 : std::sin(0.5 * a) / a;
  return {std::cos(0.5 * a), s * w.x(), s * w.y(), s * w.z()};
}

Vec3 rotation_log(const glm::dquat& q) {
  // the shorter way round: q and -q are one rotation
  const double sign = q.w < 0.0 ? -1.0 : 1.0;
  const Vec3 v(sign * q.x, sign * q.y, sign * q.z);
  const double n = v.norm();
  if (n == 0.0) return Vec3::Zero();
  return (2.0 * std::atan2(n, sign * q.w) / n) * v;
}

SwingTwist swing_twist(const glm::dquat& q) {
  // twist = (w, 0, y, 0) / |.|, swing = q twist^-1 (Baerlocher and Boulic's swing-twist split)
  SwingTwist st;
  const double n = std::hypot(q.w, q.y);
  if (n == 0.0) {  // a half turn about an axis perpendicular to y: all swing
    st.swing = rotation_log(q);
    return st;
  }
  const glm::dquat twist(q.w / n, 0.0, q.y / n, 0.0);
  st.twist_rad = 2.0 * std::atan2(twist.y, twist.w);
  if (st.twist_rad > std::numbers::pi) st.twist_rad -= 2.0 * std::numbers::pi;
  if (st.twist_rad <= -std::numbers::pi) st.twist_rad += 2.0 * std::numbers::pi;
  st.swing = rotation_log(q * glm::conjugate(twist));
  return st;
}

namespace {

// the swing's elliptical norm: 1 on the cone's boundary
double swing_norm(const WristRange& range, const Vec3& swing) {
  return std::hypot(swing.x() / range.flexion_rad, swing.z() / range.deviation_rad);
}

}  // namespace

double range_excess(const WristRange& range, const glm::dquat& q) {
  const SwingTwist st = swing_twist(q);
  const double twist = std::max(st.twist_rad - range.twist_max_rad, range.twist_min_rad - st.twist_rad);
  return std::max({0.0, twist, swing_norm(range, st.swing) - 1.0});
}

glm::dquat clamp_to_range(const WristRange& range, const glm::dquat& q) {
  const SwingTwist st = swing_twist(q);
  const double n = swing_norm(range, st.swing);
  if (n <= 1.0 && st.twist_rad >= range.twist_min_rad && st.twist_rad <= range.twist_max_rad) return q;
  const double twist = std::clamp(st.twist_rad, range.twist_min_rad, range.twist_max_rad);
  const Vec3 swing = n > 1.0 ? Vec3(st.swing / n) : st.swing;
  return glm::normalize(rotation_exp(swing) * rotation_exp(Vec3(0.0, twist, 0.0)));
}

glm::dquat turn_step(const ControllerGains& gains, const glm::dquat& turn, const Vec3& moment) {
  const Vec3 w = gains.wrist_rotation_gain_rad_per_n_m *
                 (moment - gains.wrist_rotation_stiffness_n_m_per_rad * rotation_log(turn));
  return clamp_to_range(gains.wrist_range, glm::normalize(turn * rotation_exp(w)));
}

}  // namespace graspsim::avatar
