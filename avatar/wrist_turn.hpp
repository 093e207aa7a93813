#pragma once
// Wrist rotation, the seed paper's future work, as eq. 5 for the turn: the couplings' moment about
// the wrist drives the wrist's angular velocity,
//   M_w = sum_i (p_i - p_w) x F_i                 F_i the fingertip springs of eq. 4, p_i the
//                                                 tracked points, p_w the wrist (palm origin)
//   w   = k_r (M_w - k_r0 theta)                  theta = log(T), the turn from the start (axis
//                                                 times angle), k_r0 a spring back to the start
//   T  <- T exp(w)                                exact exponential map, renormalised
// then T is held inside the wrist's range: T = swing * twist about the hand's long axis (the palm
// frame's +y, toward the fingers: pronation/supination), the twist angle inside
// [twist_min, twist_max] and the swing (flexion/extension about the palm's x, deviation about its
// z) inside an elliptical cone. Everything is on the hand's own (turned) axes, where the
// fingertips and their forces are computed; theta is the same on the start's axes.
#include <glm/gtc/quaternion.hpp>

#include "avatar/hand_model.hpp"
#include "avatar/linalg.hpp"

namespace graspsim::avatar {

/// True when q is exactly the identity (1, 0, 0, 0): the unturned wrist of the paper, where every
/// world point is computed as before wrist rotation existed (bit for bit).
inline bool is_identity(const glm::dquat& q) { return q.w == 1.0 && q.x == 0.0 && q.y == 0.0 && q.z == 0.0; }

/// exp of a rotation vector (axis times angle, rad) as a unit quaternion, exact (a series below
/// 1e-4 rad where sin(a/2)/a loses digits).
glm::dquat rotation_exp(const Vec3& w);

/// The rotation vector of a unit quaternion (angle in [0, pi]).
Vec3 rotation_log(const glm::dquat& q);

/// The twist angle of q about the palm's +y (rad, in (-pi, pi]) and its swing's rotation vector
/// (perpendicular to y): q = swing * twist.
struct SwingTwist {
  double twist_rad = 0.0;
  Vec3 swing = Vec3::Zero();
};
SwingTwist swing_twist(const glm::dquat& q);

/// How far outside the range q lies: 0 inside; else the largest of the twist's excess (rad) and
/// the swing's elliptical norm less 1.
double range_excess(const WristRange& range, const glm::dquat& q);

/// q held inside the range: unchanged (the same bits) inside it, else its twist clamped and its
/// swing scaled onto the ellipse's boundary.
glm::dquat clamp_to_range(const WristRange& range, const glm::dquat& q);

/// One tick of the turn: T <- clamp(T exp(k_r (moment - k_r0 log T))), renormalised. `moment` is
/// M_w on the hand's turned axes (N m). Allocates nothing.
glm::dquat turn_step(const ControllerGains& gains, const glm::dquat& turn, const Vec3& moment);

}  // namespace graspsim::avatar
