#pragma once
// Inside graspsim::session only: where a quantity sits in a recording's row (quantities.hpp's
// blocks), shared by the expectations and the penetration probe.
#include <cstdio>
#include <string>
#include <string_view>

#include <glm/gtc/quaternion.hpp>

#include "scenes/format/quantities.hpp"
#include "scenes/session/recording.hpp"
#include "scenes/session/session.hpp"

namespace graspsim::scenes::check_detail {

inline constexpr std::size_t kFingerBlock = kFingerQuantities.size();
inline constexpr std::size_t kObjectBlock = kObjectQuantities.size();

inline std::string number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

inline std::size_t finger_of(const SessionModel& model, std::string_view name) {
  for (std::size_t i = 0; i < model.scene.fingers.size(); ++i) {
    if (kFingerNames[static_cast<std::size_t>(model.scene.fingers[i].finger)] == name) return i;
  }
  return static_cast<std::size_t>(-1);
}

inline std::size_t object_of(const SessionModel& model, std::string_view name) {
  for (std::size_t i = 0; i < model.scene.objects.size(); ++i) {
    if (model.scene.objects[i].name == name) return i;
  }
  return static_cast<std::size_t>(-1);
}

inline std::size_t finger_column(std::size_t finger, std::size_t quantity) { return 1 + finger * kFingerBlock + quantity; }
inline std::size_t object_column(const SessionModel& model, std::size_t object, std::size_t quantity) {
  return model.object_columns + object * kObjectBlock + quantity;
}

inline glm::dvec3 vec_at(const Recording& rec, std::size_t row, std::size_t column) {
  return {rec.at(row, column), rec.at(row, column + 1), rec.at(row, column + 2)};
}

inline glm::dquat quat_at(const Recording& rec, std::size_t row, std::size_t column) {
  return {rec.at(row, column), rec.at(row, column + 1), rec.at(row, column + 2), rec.at(row, column + 3)};
}

}  // namespace graspsim::scenes::check_detail
