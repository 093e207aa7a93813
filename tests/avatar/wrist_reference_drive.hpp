#pragma once
// The reference drive of RotationOffIsThePaperPathBitForBit (test_wrist_turn.cpp), also compiled
// against the controller before wrist rotation to record its state hash: 400 ticks of a pinch
// whose targets wander by up to 1 cm, the wrist translating by eq. 5. `tick` is the controller's
// update (or the Eigen reference's, reference_controller.hpp).
#include <cmath>

#include <glm/gtc/quaternion.hpp>

#include "avatar/controller.hpp"

template <typename Tick = decltype(&graspsim::avatar::update)>
graspsim::avatar::HandState reference_drive(graspsim::avatar::HandModel& m, Tick tick = &graspsim::avatar::update) {
  using namespace graspsim::avatar;
  m.gains.wrist_gain_m_per_n = 0.004;
  m.palm_orientation = glm::normalize(glm::dquat(0.9463566870790335, -0.24277856632729794, -0.052986589063905916, -0.2065429977806816));
  HandState s = mean_state(m, glm::dvec3(-0.08, 0.0, 0.18));
  const glm::dvec3 thumb = world_tracked_point(m, s, Finger::thumb), index = world_tracked_point(m, s, Finger::index);
  for (int k = 0; k < 400; ++k) {
    const double a = 0.01 * k;
    const glm::dvec3 d(0.01 * std::sin(a), 0.004 * (1.0 - std::cos(a)), -0.006 * std::sin(0.5 * a));
    tick(m, FingerTargets::pinch(thumb + d + glm::dvec3(0.0, 0.003, 0.0), index + d - glm::dvec3(0.0, 0.003, 0.0)), s);
  }
  return s;
}
