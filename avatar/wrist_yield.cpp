// The wrist taking the reaction the joints' ranges cannot (wrist_yield.hpp).
#include "avatar/wrist_yield.hpp"

#include <glm/gtc/quaternion.hpp>

namespace graspsim::avatar {

glm::dvec3 yield_wrist(const HandModel& model, std::span<const SegmentContact> contacts, const SoftHandResult& soft, double max_step_m,
                       HandState& state) {
  glm::dvec3 force(0.0);
  const auto n = static_cast<std::size_t>(soft.contacts);
  for (std::size_t i = 0; i < n && i < contacts.size(); ++i) force += soft.unheld_n[i] * contacts[i].normal;
  const double k_w = model.gains.wrist_gain_m_per_n;
  if (!(k_w > 0.0) || (force.x == 0.0 && force.y == 0.0 && force.z == 0.0)) return force;
  // at most max_step_m a tick (wrist_yield.hpp): a step past the contacts' margin would lose them
  const double step = k_w * glm::length(force);
  const double s = step > max_step_m ? max_step_m / step : 1.0;
  state.wrist_m += (s * k_w) * (glm::conjugate(model.palm_orientation) * force);
  return force;
}

}  // namespace graspsim::avatar
