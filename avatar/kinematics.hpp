#pragma once
// Avatar-internal forward kinematics in Eigen, for the skinning and the controller; skeleton.hpp
// gives the same frames as GLM poses at the module boundary.
#include <array>

#include "avatar/linalg.hpp"
#include "avatar/skeleton.hpp"

namespace graspsim::avatar {

/// The reflection x -> -x between the hands applied to a frame, M H M (it keeps H a rotation,
/// and is its own inverse: it maps the right-hand layout to the left and back).
inline Transform mirror(const Transform& h) {
  Transform m = h;
  m.linear().row(0) *= -1.0;
  m.linear().col(0) *= -1.0;
  m.translation().x() *= -1.0;
  return m;
}

/// The frames of finger_frames() as transforms.
std::array<Transform, kJointsPerFinger + 1> finger_transforms(const Skeleton& skeleton, Finger finger,
                                                              const FingerJoints& q);

/// The bone frames of bone_poses() as transforms.
using BoneTransforms = std::array<Transform, kFingerCount * kBonesPerFinger>;
void bone_transforms(const Skeleton& skeleton, const JointVector& q, BoneTransforms& out);

}  // namespace graspsim::avatar
