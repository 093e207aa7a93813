// The wrist taking the reaction the joints' ranges cannot (wrist_yield.hpp).
#include "avatar/wrist_yield.hpp"

#include <glm/gtc/quaternion.hpp>

namespace graspsim::avatar {

glm::dvec3 yield_wrist(const HandModel& model, std::span<const SegmentContact> contacts, const SoftHandResult& soft, HandState& state) {
  glm::dvec3 force(0.0);
  const auto n = static_cast<std::size_t>(soft.contacts);
  for (std::size_t i = 0; i < n && i < contacts.size(); ++i) force += soft.unheld_n[i] * contacts[i].normal;
  const double k_w = model.gains.wrist_gain_m_per_n;
  if (k_w > 0.0 && (force.x != 0.0 || force.y != 0.0 || force.z != 0.0))
    state.wrist_m += k_w * (glm::conjugate(model.palm_orientation) * force);
  return force;
}

}  // namespace graspsim::avatar
