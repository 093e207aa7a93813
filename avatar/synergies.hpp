#pragma once
// Postural synergies (seed paper eq. 3, after Santello, Flanders & Soechting 1998): q = q_m + S z,
// with the data of data/hand/santello_synergies.csv (SynGrasp 2.2, see data/hand/README.md)
// mapped from the data's joint conventions onto this skeleton's.
#include <string>
#include <string_view>

#include "avatar/hand_types.hpp"
#include "avatar/skeleton.hpp"

namespace graspsim::avatar {

/// The Santello data as stored: mean posture and 15 components, in the data's conventions.
struct SynergyData {
  JointVector mean_rad = JointVector::Zero();  ///< q_m (rad)
  /// S, all 15 columns (rad per unit of z)
  Eigen::Matrix<double, kJointCount, kMaxSynergies> components = Eigen::Matrix<double, kJointCount, kMaxSynergies>::Zero();
};

/// Parses the text of santello_synergies.csv (header joint,mean_rad,pc1..pc15; 20 rows in paper
/// order). `where` names the text in messages (e.g. its path). Throws std::invalid_argument
/// "<where>:<line>: <what> (<fix>)" on any malformed input. Reads no file: the caller does.
SynergyData parse_synergy_csv(std::string_view text, const std::string& where);

/// Largest synergy file a caller should read (the shipped one is about 8 kB).
inline constexpr std::size_t kMaxSynergyCsvBytes = std::size_t{1} << 20;

/// Per joint, q_skeleton = sign * q_data + offset_rad (see synergies.cpp for each choice).
struct JointMapping {
  JointVector sign = JointVector::Ones();        ///< +1 or -1
  JointVector offset_rad = JointVector::Zero();  ///< added after the sign
};

/// The data-to-skeleton mapping: the abduction offsets depend on the skeleton's metacarpal
/// angles (the data measures abduction relative to the middle finger).
JointMapping data_to_skeleton(const Skeleton& skeleton);

/// Joint ranges (rad), skeleton convention.
struct JointLimits {
  JointVector lower_rad = JointVector::Zero();  ///< per joint, paper order
  JointVector upper_rad = JointVector::Zero();  ///< per joint, paper order
};

/// Table 2 of the seed paper mapped into the skeleton's convention (the long fingers' abduction,
/// measured on its own axis, as it is), before the thumb's slide of reconciled_limits.
JointLimits table2_limits(const JointMapping& mapping);

/// Table 2 of the seed paper (after Chao 1989) mapped into the skeleton's convention, each bound
/// the thumb's ranges slid so that the mapped mean lies 15 deg inside them (synergies.cpp).
JointLimits reconciled_limits(const JointMapping& mapping, const JointVector& mean_skeleton_rad);

/// The ranges of Table 2 exactly as written (rad), in the data's convention (see synergies.cpp).
JointLimits table2_limits_data_convention();

}  // namespace graspsim::avatar
