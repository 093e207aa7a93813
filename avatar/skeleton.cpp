// Skeleton and forward kinematics (seed paper section 2, Table 1; DH after Denavit & Hartenberg
// 1964, Jacobian by the cross-product rule of Sciavicco & Siciliano 2000).
//
// Layout, in the palm frame (see skeleton.hpp), every chain after Rz(+90 deg):
// - Index: the paper's rows (Table 1): fixed row (a = mc_I, theta = 22 deg), then
//   (0, -90 deg, 0, q4), (pp_I, 0, 0, q5), (mp_I, 0, 0, q6), (dp_I, 0, 0, q7).
//   The paper writes -22 deg about a carpus z that points out of the palm; our z points out of
//   the back (the data's convention, in which positive flexion closes the hand), so the same
//   physical rotation, toward the thumb, is +22 deg.
// - Middle, ring, pinky: the index's rows with their own lengths; the fixed row's angle points
//   the metacarpal at the paradigmatic hand's MCP base position (x, y) = (-8, 73), (8, 73),
//   (24, 73) mm: theta = atan2(-x, y) = +6.26, -6.26, -18.21 deg.
// - Thumb: the paper's rows (Table 1): fixed row (a_o, 0, d_1, 51 deg; sign as for the index),
//   then (0, 90 deg, 0, q0), (mc_T, 90 deg, 0, q1), (pp_T, 0, 0, q2), (dp_T, 0, 0, q3). The paper
//   does not give a_o and d_1: a_o = 58.26 mm is the distance of the paradigmatic thumb base
//   (-37, 45, 0) mm from the carpus, d_1 = 0 (that base lies in the palm plane).
#include "avatar/skeleton.hpp"

#include "avatar/kinematics.hpp"

#include <cmath>
#include <numbers>

namespace graspsim::avatar {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Fixed-row angles of the long fingers (rad), from the paradigmatic MCP base positions.
double base_angle_from_position(double x_mm, double y_mm) { return std::atan2(-x_mm, y_mm); }

// ct, st: cos and sin of theta = q + the row's offset; ca, sa: of its alpha (FingerChain keeps
// them: a tick computes only theta's)
Transform dh_transform(const DhRow& row, double ca, double sa, double ct, double st) {
  Transform t = Transform::Identity();
  t.linear() << ct, -st * ca, st * sa,  //
      st, ct * ca, -ct * sa,            //
      0.0, sa, ca;
  t.translation() << row.a_m * ct, row.a_m * st, row.d_m;
  return t;
}

Transform rot_z(double angle) {
  Transform t = Transform::Identity();
  t.linear() = Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
  return t;
}

// Frame in which every chain starts: the DH x axis along the palm's +y.
const Transform& chain_root() {
  static const Transform root = rot_z(90.0 * kDeg);
  return root;
}

FingerChain long_finger(const BoneLengths& b, double base_angle_rad) {
  FingerChain c;
  c.fixed = {b.mc_m, 0.0, 0.0, base_angle_rad};
  c.rows = {{{0.0, -90.0 * kDeg, 0.0, 0.0}, {b.pp_m, 0.0, 0.0, 0.0}, {b.mp_m, 0.0, 0.0, 0.0}, {b.dp_m, 0.0, 0.0, 0.0}}};
  return c;
}

FingerChain thumb(const BoneLengths& b, double scale) {
  FingerChain c;
  const double a_o_m = std::hypot(0.037, 0.045) * scale;
  c.fixed = {a_o_m, 0.0, 0.0, 51.0 * kDeg};
  c.rows = {{{0.0, 90.0 * kDeg, 0.0, 0.0}, {b.mc_m, 90.0 * kDeg, 0.0, 0.0}, {b.pp_m, 0.0, 0.0, 0.0}, {b.dp_m, 0.0, 0.0, 0.0}}};
  return c;
}

// Frames in the right-hand layout (before mirroring).
using ChainFrames = std::array<Transform, kJointsPerFinger + 1>;

Transform dh_transform(const DhRow& row, double q) {
  const double theta = q + row.theta_offset_rad;
  return dh_transform(row, std::cos(row.alpha_rad), std::sin(row.alpha_rad), std::cos(theta), std::sin(theta));
}

Transform frame_of(const FingerChain::Frame& m) {
  Transform t;
  t.matrix() = m;
  return t;
}

// The constants of the chain's kinematics (FingerChain): computed here as the tick computed them
// before they were kept, so the kept numbers are those bits.
void keep_constants(FingerChain& c) {
  c.first_frame = (chain_root() * dh_transform(c.fixed, 0.0)).matrix();
  c.metacarpal_frame = Transform(chain_root() * rot_z(c.fixed.theta_offset_rad)).matrix();
  for (int k = 0; k < kJointsPerFinger; ++k) {
    c.cos_alpha[static_cast<std::size_t>(k)] = std::cos(c.rows[static_cast<std::size_t>(k)].alpha_rad);
    c.sin_alpha[static_cast<std::size_t>(k)] = std::sin(c.rows[static_cast<std::size_t>(k)].alpha_rad);
  }
}

// The joint rows' cos and sin of theta, for bone_transforms, which turns by the same angles.
struct RowTurns {
  std::array<double, kJointsPerFinger> c{}, s{};
};

ChainFrames unmirrored_frames(const FingerChain& c, const FingerJoints& q, RowTurns* turns = nullptr) {
  ChainFrames f;
  f[0] = frame_of(c.first_frame);
  for (int k = 0; k < kJointsPerFinger; ++k) {
    const auto r = static_cast<std::size_t>(k);
    const double theta = q[k] + c.rows[r].theta_offset_rad;
    const double ct = std::cos(theta), st = std::sin(theta);
    f[r + 1] = f[r] * dh_transform(c.rows[r], c.cos_alpha[r], c.sin_alpha[r], ct, st);
    if (turns != nullptr) turns->c[r] = ct, turns->s[r] = st;
  }
  return f;
}

// rot_z(angle) given cos and sin of the angle: Eigen's AngleAxis::toRotationMatrix for the axis
// (0, 0, 1) written out term by term, zeros and all, so its entries are rot_z's bits (signed
// zeros included) without a second sin and cos of an angle the chain's row already turned by
Transform rot_z(double c, double s) {
  Transform t = Transform::Identity();
  const double one_less = 1.0 - c;
  const double sx = s * 0.0, sy = s * 0.0, cx = one_less * 0.0, cy = one_less * 0.0;
  t.linear() << cx * 0.0 + c, cx * 0.0 - s, cx * 1.0 + sy,  //
      cx * 0.0 + s, cy * 0.0 + c, cy * 1.0 - sx,            //
      cx * 1.0 - sy, cy * 1.0 + sx, one_less * 1.0 * 1.0 + c;
  return t;
}

}  // namespace

Skeleton build_skeleton(Side side, const HandSize& size) {
  check_hand_size(size);
  Skeleton s;
  s.side = side;
  s.size = size;
  for (Finger f : kAllFingers) s.bones[finger_index(f)] = bone_lengths(side, f, size);
  s.chains[0] = thumb(s.bones[0], size.scale);
  s.chains[1] = long_finger(s.bones[1], 22.0 * kDeg);
  s.chains[2] = long_finger(s.bones[2], base_angle_from_position(-8.0, 73.0));
  s.chains[3] = long_finger(s.bones[3], base_angle_from_position(8.0, 73.0));
  s.chains[4] = long_finger(s.bones[4], base_angle_from_position(24.0, 73.0));
  for (FingerChain& c : s.chains) keep_constants(c);
  return s;
}

ChainFrames finger_transforms(const Skeleton& skeleton, Finger finger, const FingerJoints& q) {
  ChainFrames f = unmirrored_frames(skeleton.chains[finger_index(finger)], q);
  if (skeleton.side == Side::left)
    for (auto& h : f) h = mirror(h);
  return f;
}

FingerFrames finger_frames(const Skeleton& skeleton, Finger finger, const FingerJoints& q) {
  const ChainFrames t = finger_transforms(skeleton, finger, q);
  FingerFrames f;
  for (std::size_t k = 0; k < t.size(); ++k) f.frames[k] = to_pose(t[k]);
  return f;
}

glm::dvec3 fingertip(const Skeleton& skeleton, Finger finger, const FingerJoints& q) {
  return to_glm(finger_transforms(skeleton, finger, q)[kJointsPerFinger].translation());
}

glm::dvec3 tip_in_distal_frame(const Skeleton& skeleton, Finger finger) {
  const double a = skeleton.chains[finger_index(finger)].rows[kJointsPerFinger - 1].a_m;
  return {skeleton.side == Side::left ? -a : a, 0.0, 0.0};
}

namespace {

// The point in the right-hand layout's chain frames: the distal bone frame has the tip frame's
// axes (its last row has alpha = 0), so p = tip + R_tip (p_bone - (dp, 0, 0)); the left hand's
// point is given in the mirrored frame, M p.
Vec3 unmirrored_point(const Skeleton& skeleton, Finger finger, const ChainFrames& f, const glm::dvec3& point_in_distal_m) {
  glm::dvec3 p = point_in_distal_m;
  if (skeleton.side == Side::left) p.x = -p.x;
  const Vec3 offset(p.x - skeleton.chains[finger_index(finger)].rows[kJointsPerFinger - 1].a_m, p.y, p.z);
  const Vec3& tip = f[kJointsPerFinger].translation();
  if (offset.isZero(0.0)) return tip;  // the tip itself, bit for bit
  return tip + f[kJointsPerFinger].linear() * offset;
}

}  // namespace

glm::dvec3 distal_point(const Skeleton& skeleton, Finger finger, const FingerJoints& q,
                        const glm::dvec3& point_in_distal_m) {
  glm::dvec3 p = to_glm(unmirrored_point(skeleton, finger, unmirrored_frames(skeleton.chains[finger_index(finger)], q),
                                         point_in_distal_m));
  if (skeleton.side == Side::left) p.x = -p.x;
  return p;
}

FingerJacobian distal_point_jacobian(const Skeleton& skeleton, Finger finger, const FingerJoints& q,
                                     const glm::dvec3& point_in_distal_m, glm::dvec3* point_out) {
  // Revolute joint k turns about z of frames[k] through its origin: column = z_k x (p - o_k).
  const ChainFrames f = unmirrored_frames(skeleton.chains[finger_index(finger)], q);
  Vec3 p = unmirrored_point(skeleton, finger, f, point_in_distal_m);
  FingerJacobian j;
  for (int k = 0; k < kJointsPerFinger; ++k) j.col(k) = f[k].linear().col(2).cross(p - f[k].translation());
  // Left hand: p_left(q) = M p_right(q), so J_left = M J_right.
  if (skeleton.side == Side::left) {
    j.row(0) *= -1.0;
    p.x() = -p.x();
  }
  if (point_out != nullptr) *point_out = to_glm(p);
  return j;
}

FingerJacobian fingertip_jacobian(const Skeleton& skeleton, Finger finger, const FingerJoints& q,
                                  glm::dvec3* tip_out) {
  return distal_point_jacobian(skeleton, finger, q, tip_in_distal_frame(skeleton, finger), tip_out);
}

FingerJacobian bone_point_jacobian(const Skeleton& skeleton, Finger finger, Bone bone, const FingerJoints& q,
                                   const glm::dvec3& point_palm_m) {
  // The joints a bone follows are those of the rows before its frame's (bone_transforms): the
  // thumb's metacarpal turns with TM (joints 0, 1); a long finger's follows none.
  const int b = static_cast<int>(bone);
  const int follows = finger == Finger::thumb ? (bone == Bone::mc ? 2 : (bone == Bone::pp ? 3 : 4)) : (b == 0 ? 0 : b + 1);
  const ChainFrames f = unmirrored_frames(skeleton.chains[finger_index(finger)], q);
  // the left hand's frames are the right's mirrored: work on the mirrored point, then J = M J
  Vec3 p = to_eigen(point_palm_m);
  if (skeleton.side == Side::left) p.x() = -p.x();
  FingerJacobian j = FingerJacobian::Zero();
  for (int k = 0; k < follows; ++k) j.col(k) = f[k].linear().col(2).cross(p - f[k].translation());
  if (skeleton.side == Side::left) j.row(0) *= -1.0;
  return j;
}

std::array<glm::dvec3, 3> joint_positions(const Skeleton& skeleton, Finger finger, const FingerJoints& q) {
  const ChainFrames f = finger_transforms(skeleton, finger, q);
  // Frames 0 and 1 share the 2-DoF joint's centre (a = 0 in the first joint row).
  return {to_glm(f[0].translation()), to_glm(f[2].translation()), to_glm(f[3].translation())};
}

void bone_transforms(const Skeleton& skeleton, const JointVector& q, BoneTransforms& out) {
  for (Finger finger : kAllFingers) {
    const int fi = finger_index(finger);
    const FingerChain& c = skeleton.chains[fi];
    const FingerJoints qf = finger_joints(q, finger);
    RowTurns turns;
    const ChainFrames f = unmirrored_frames(c, qf, &turns);
    // A bone frame: the proximal joint's frame turned by that joint, before the bone's length.
    auto bone_at_row = [&](int row) {  // row 0 = the fixed row, 1..4 = joint rows
      if (row == 0) return frame_of(c.metacarpal_frame);
      const auto r = static_cast<std::size_t>(row - 1);
      return Transform(f[r] * rot_z(turns.c[r], turns.s[r]));
    };
    Transform* slot = &out[static_cast<std::size_t>(fi * kBonesPerFinger)];
    if (finger == Finger::thumb) {
      // The thumb's metacarpal moves with the TM joint (row 2); the fixed row is carpal offset.
      slot[0] = bone_at_row(2);
      slot[1] = bone_at_row(3);
      slot[3] = bone_at_row(4);
      slot[2] = slot[3];
    } else {
      slot[0] = bone_at_row(0);
      slot[1] = bone_at_row(2);
      slot[2] = bone_at_row(3);
      slot[3] = bone_at_row(4);
    }
    if (skeleton.side == Side::left)
      for (int b = 0; b < kBonesPerFinger; ++b) slot[b] = mirror(slot[b]);
  }
}

void bone_poses(const Skeleton& skeleton, const JointVector& q, BonePoses& out) {
  BoneTransforms t;
  bone_transforms(skeleton, q, t);
  for (std::size_t b = 0; b < t.size(); ++b) out[b] = to_pose(t[b]);
}

}  // namespace graspsim::avatar
