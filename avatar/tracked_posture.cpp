// Tracked hand joints and the avatar's posture; conventions in README "Tracked hands".
#include "avatar/tracked_posture.hpp"

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <limits>

#include "avatar/kinematics.hpp"

namespace graspsim::avatar {
namespace {

// Joint radii written by the generator (m): a mid-sized adult hand's, palm and wrist larger.
constexpr std::array<double, kFingerCount> kFingerRadiusM = {0.010, 0.009, 0.009, 0.0085, 0.0075};
constexpr double kPalmRadiusM = 0.020, kWristRadiusM = 0.025;

// The palm frame (x toward the little finger on the right hand, y toward the fingers, z out of
// the back) as OpenXR's wrist axes (X the same, Y out of the back, Z back toward the forearm):
// columns X = x, Y = z, Z = -y.
Mat3 palm_to_openxr() {
  Mat3 w;
  w << 1, 0, 0,  //
      0, 0, -1,  //
      0, 1, 0;
  return w;
}

// A bone frame (x along the bone, y palmar, z the flexion axis toward the thumb, right hand) as
// OpenXR's joint axes: X = -z, Y = -y (out of the back), Z = -x (back along the bone). The left
// hand's bone frames are the right ones conjugated by the mirror M, so its map is M C M.
Mat3 bone_to_openxr(Side side) {
  Mat3 c;
  c << 0, 0, -1,  //
      0, -1, 0,   //
      -1, 0, 0;
  if (side == Side::left) {
    c.row(0) *= -1.0;
    c.col(0) *= -1.0;
  }
  return c;
}

Eigen::Quaterniond to_eigen_quat(const glm::dquat& q) { return {q.w, q.x, q.y, q.z}; }
glm::dquat to_glm_quat(const Mat3& r) {
  const Eigen::Quaterniond q(r);
  return {q.w(), q.x(), q.y(), q.z()};
}

// The right-hand layout of the left hand's frames (the mirror undone): the angle formulas below
// are the right hand's, and the left hand's joint angles are the same numbers.
std::array<Transform, kJointsPerFinger + 1> right_frames(const HandModel& model, Finger f, const FingerJoints& q) {
  auto t = finger_transforms(model.skeleton, f, q);
  if (model.side == Side::left)
    for (auto& h : t) h = mirror(h);
  return t;
}

// Signed angle from a to b about the unit axis n, both projected on the plane normal to n.
double angle_about(const Vec3& a, const Vec3& b, const Vec3& n) {
  const Vec3 pa = a - a.dot(n) * n, pb = b - b.dot(n) * n;
  return std::atan2(pa.cross(pb).dot(n), pa.dot(pb));
}

// The palm frame's axes (columns, in the tracking space) of OpenXR's wrist joint.
Mat3 palm_axes(const Pose& wrist) {
  return to_eigen_quat(glm::normalize(wrist.orientation)).toRotationMatrix() * palm_to_openxr().transpose();
}

// How far an angle lies from the middle of its joint's range, in half-ranges.
double off_centre(const HandModel& model, int joint, double angle) {
  const double lo = model.limits.lower_rad[joint], hi = model.limits.upper_rad[joint];
  return std::abs(angle - 0.5 * (lo + hi)) / (0.5 * (hi - lo));
}

}  // namespace

TrackedJoints tracked_joints_of_posture(const HandModel& model, const Pose& palm, const JointVector& q) {
  const Mat3 r_palm = to_eigen_quat(palm.orientation).toRotationMatrix();
  const Vec3 o_palm = to_eigen(palm.position_m);
  const auto world = [&](const Vec3& p) { return to_glm(o_palm + r_palm * p); };
  const Mat3 c = bone_to_openxr(model.side);
  BoneTransforms bones;
  bone_transforms(model.skeleton, q, bones);
  TrackedJoints out;
  for (Finger f : kAllFingers) {
    const int fi = finger_index(f);
    const auto slot = [&](Bone b) { return bones[static_cast<std::size_t>(bone_slot(f, b))]; };
    // the bones whose base each tracked joint is (the thumb has no intermediate)
    std::array<Transform, 4> base = {slot(Bone::mc), slot(Bone::pp), slot(Bone::mp), slot(Bone::dp)};
    const int count = f == Finger::thumb ? 3 : 4;
    if (f == Finger::thumb) base[2] = slot(Bone::dp);
    for (int k = 0; k < count; ++k) {
      const int j = tracked_joint(f, k);
      out.pose[static_cast<std::size_t>(j)] = {world(base[static_cast<std::size_t>(k)].translation()),
                                               to_glm_quat(r_palm * base[static_cast<std::size_t>(k)].linear() * c)};
      out.radius_m[static_cast<std::size_t>(j)] = kFingerRadiusM[static_cast<std::size_t>(fi)];
    }
    // the tip: the end of the chain, with the distal bone's axes
    const int tip = tracked_tip(f);
    out.pose[static_cast<std::size_t>(tip)] = {world(to_eigen(fingertip(model, f, q))),
                                               to_glm_quat(r_palm * slot(Bone::dp).linear() * c)};
    out.radius_m[static_cast<std::size_t>(tip)] = 0.8 * kFingerRadiusM[static_cast<std::size_t>(fi)];
  }
  out.pose[kTrackedWrist] = {palm.position_m, to_glm_quat(r_palm * palm_to_openxr())};
  out.radius_m[kTrackedWrist] = kWristRadiusM;
  // OpenXR's palm joint: the middle of the middle finger's metacarpal, with its axes
  const Transform& mid_mc = bones[static_cast<std::size_t>(bone_slot(Finger::middle, Bone::mc))];
  const Vec3 mid_mcp = finger_transforms(model.skeleton, Finger::middle, finger_joints(q, Finger::middle))[0].translation();
  out.pose[kTrackedPalm] = {world(0.5 * (mid_mc.translation() + mid_mcp)), to_glm_quat(r_palm * mid_mc.linear() * c)};
  out.radius_m[kTrackedPalm] = kPalmRadiusM;
  return out;
}

Pose palm_of_tracked_wrist(const Pose& wrist) { return {wrist.position_m, to_glm_quat(palm_axes(wrist))}; }

TrackedPosture posture_of_tracked_joints(const HandModel& model, const TrackedJoints& joints) {
  TrackedPosture out;
  const Pose& wrist = joints.pose[kTrackedWrist];
  const Mat3 r_palm = palm_axes(wrist);
  out.palm = palm_of_tracked_wrist(wrist);
  // a joint's position on the palm's axes, in the right-hand layout
  const auto local = [&](int j) {
    Vec3 p = r_palm.transpose() * (to_eigen(joints.pose[static_cast<std::size_t>(j)].position_m) - to_eigen(wrist.position_m));
    if (model.side == Side::left) p.x() = -p.x();
    return p;
  };
  for (Finger f : kAllFingers) {
    const bool thumb = f == Finger::thumb;
    // the joint centres the chain turns about: thumb TM, MCP, IP, tip; long fingers MCP, PIP, DIP, tip
    const int first = thumb ? 0 : 1;
    const Vec3 p0 = local(tracked_joint(f, first)), p1 = local(tracked_joint(f, first + 1)),
               p2 = local(tracked_joint(f, first + 2)), p3 = local(tracked_tip(f));
    const auto frames0 = right_frames(model, f, FingerJoints::Zero());
    const Mat3 r0 = frames0[0].linear();  // the first joint's frame: q-independent
    // the first segment on the first joint's axes: long fingers (cos fl cos ab, cos fl sin ab, -sin fl),
    // the thumb (cos fl cos ab, cos fl sin ab, +sin fl) (skeleton.cpp's rows)
    const Vec3 u1 = r0.transpose() * (p1 - p0).normalized();
    const double in_plane = std::hypot(u1.x(), u1.y());
    // a direction has two (abduction, flexion) pairs, (a, f) and (a + pi, pi - f) wrapped: the
    // thumb's TM flexion range crosses -90 deg, so the pair nearer the middle of both ranges is it
    const double lift = thumb ? u1.z() : -u1.z();
    FingerJoints qf = FingerJoints::Zero();
    double best = std::numeric_limits<double>::infinity();
    for (const double sign : {1.0, -1.0}) {
      const double abd = std::atan2(sign * u1.y(), sign * u1.x()), flex = std::atan2(lift, sign * in_plane);
      const double off = off_centre(model, joint_index(f, 0), abd) + off_centre(model, joint_index(f, 1), flex);
      if (off < best) best = off, qf[0] = abd, qf[1] = flex;
    }
    out.min_flexion_cos = std::min(out.min_flexion_cos, in_plane);
    // the remaining flexions turn about one axis, that of the second flexion joint's frame
    const Vec3 axis = right_frames(model, f, qf)[2].linear().col(2);
    const Vec3 u2 = (p2 - p1).normalized(), u3 = (p3 - p2).normalized();
    qf[2] = angle_about(r0 * u1, u2, axis);
    qf[3] = angle_about(u2, u3, axis);
    out.q_rad.segment<kJointsPerFinger>(finger_index(f) * kJointsPerFinger) = qf;
  }
  return out;
}

SynergyVector project_on_synergies(const HandModel& model, const JointVector& q) {
  // S has full column rank (Santello's principal components): the least-squares z is unique
  return model.synergies.colPivHouseholderQr().solve(q - model.mean_rad);
}

glm::dvec3 fingertip_at(const HandModel& model, const Pose& palm, const JointVector& q, Finger f) {
  return palm.position_m + palm.orientation * fingertip(model, f, q);
}

}  // namespace graspsim::avatar
