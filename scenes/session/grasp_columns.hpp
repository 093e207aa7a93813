#pragma once
// The grasp-quality columns ("outputs": {"grasp_quality": [...]}, quantities.hpp's
// kGraspQuantities), filled off the tick: the tick leaves them 0, and the recording's writer thread
// (recording_stream.hpp) fills each row it takes from the ring before writing it, from the row's
// own finger and object columns: the contacts, the object's pose. Every `grasp_quality_every`th
// row is evaluated, and every row where the number of fingers on the object changed; the rows
// between repeat the last value.
#include <cstdint>
#include <span>
#include <vector>

#include "contact/grasp_quality.hpp"
#include "scenes/session/session.hpp"

namespace graspsim::scenes {

/// The quality's columns for the scene: one block per graded object, in the list's order.
void append_grasp_columns(const SceneDescription& scene, std::vector<std::string>& columns);

/// What the model holds for each graded object (compiled once).
GraspObjects compile_grasp_objects(const SceneDescription& scene, const sim::Model& sim, std::size_t first_column);

/// The contacts of the haptic fingers that touch `object` in a recorded row: point, outward
/// normal, the pair's mu_s and the soft finger's gamma at the row's normal force.
std::size_t grasp_contacts_of_row(const SessionModel& model, std::span<const double> row, std::uint32_t object,
                                  std::span<contact::GraspContact> out);

/// Fills the grasp columns of a row in sequence. Allocates (the hull): not for the tick.
class GraspColumnFiller {
 public:
  explicit GraspColumnFiller(const SessionModel& model);
  /// The row's grasp columns: evaluated on every Nth call and where an object's contacts changed
  /// in number, the last value copied on the others.
  void fill(std::span<double> row);

 private:
  const SessionModel& model_;
  std::uint64_t calls_ = 0;
  std::vector<double> last_;          // per graded object, kGraspQuantities values
  std::vector<std::size_t> counts_;  // per graded object, its contacts at the last evaluation
  std::vector<contact::GraspContact> contacts_;
};

}  // namespace graspsim::scenes
