#pragma once
// Postural synergies (seed paper eq. 3, after Santello, Flanders & Soechting 1998): q = q_m + S z,
// with the data of data/hand/santello_synergies.csv (SynGrasp 2.2, see data/hand/README.md)
// mapped from the data's joint conventions onto this skeleton's.
#include <string>

#include "avatar/hand_types.hpp"
#include "avatar/skeleton.hpp"

namespace graspsim::avatar {

/// The Santello data as stored: mean posture and 15 components, in the data's conventions.
struct SynergyData {
  JointVector mean_rad = JointVector::Zero();
  Eigen::Matrix<double, kJointCount, kMaxSynergies> components = Eigen::Matrix<double, kJointCount, kMaxSynergies>::Zero();
};

/// Reads santello_synergies.csv (header joint,mean_rad,pc1..pc15; 20 rows in paper order).
/// Throws std::invalid_argument naming the file, the line and the fix on any malformed input.
SynergyData load_synergy_csv(const std::string& path);

/// Per joint, q_skeleton = sign * q_data + offset_rad (see synergies.cpp for each choice).
struct JointMapping {
  JointVector sign = JointVector::Ones();
  JointVector offset_rad = JointVector::Zero();
};

/// The data-to-skeleton mapping: the abduction offsets depend on the skeleton's metacarpal
/// angles (the data measures abduction relative to the middle finger).
JointMapping data_to_skeleton(const Skeleton& skeleton);

/// Joint ranges (rad), skeleton convention.
struct JointLimits {
  JointVector lower_rad = JointVector::Zero();
  JointVector upper_rad = JointVector::Zero();
};

/// Table 2 of the seed paper (after Chao 1989) mapped into the skeleton's convention, each bound
/// the thumb's ranges slid so that the mapped mean lies 15 deg inside them (synergies.cpp).
JointLimits reconciled_limits(const JointMapping& mapping, const JointVector& mean_skeleton_rad);

/// The ranges of Table 2 exactly as written (rad), in the data's convention (see synergies.cpp).
JointLimits table2_limits_data_convention();

}  // namespace graspsim::avatar
