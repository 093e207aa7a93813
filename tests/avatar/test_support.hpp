#pragma once
// Helpers shared by the avatar tests: the model from the project's data, seeded postures.
#include <random>

#include "avatar/controller.hpp"

namespace graspsim::avatar::test {

inline const SynergyData& santello() {
  static const SynergyData data = load_synergy_csv(GRASPSIM_DATA_DIR "/hand/santello_synergies.csv");
  return data;
}

inline HandModel model(Side side, int n_z) { return build_hand_model(side, n_z, santello()); }

/// A posture drawn uniformly inside the joint ranges.
inline JointVector random_posture(const HandModel& m, std::mt19937_64& rng) {
  JointVector q;
  for (int j = 0; j < kJointCount; ++j) {
    std::uniform_real_distribution<double> u(m.limits.lower_rad[j], m.limits.upper_rad[j]);
    q[j] = u(rng);
  }
  return q;
}

}  // namespace graspsim::avatar::test
