#pragma once
// The grasp-quality columns ("outputs": {"grasp_quality": [...]}, quantities.hpp's
// kGraspQuantities), filled off the tick: the tick leaves them 0, and the recording's writer thread
// (recording_stream.hpp) fills each row it takes from the ring before writing it, from the row's
// own finger, segment and object columns: the contacts, the object's pose. Every
// `grasp_quality_every`th row is evaluated, and every row where the number of fingers on the
// object changed or a grasp was made or lost; the rows between repeat the last value.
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

/// With whole-hand contact, each recorded segment pushing `object` in the row (its columns
/// hand.<segment>.*: its contacts on the object as one, at their centre of pressure) as a point
/// contact with friction, no torsion (a hard finger), mu from segment_grasp_friction.
std::size_t segment_contacts_of_row(const SessionModel& model, std::span<const double> row, std::uint32_t object,
                                    std::span<contact::GraspContact> out);
/// Both: the fingers' contacts on `object` (their number into *fingers when given), then the
/// segments'. `out` holds max_contacts_in_row(model).
std::size_t object_contacts_of_row(const SessionModel& model, std::span<const double> row, std::uint32_t object,
                                   std::span<contact::GraspContact> out, std::size_t* fingers = nullptr);
std::size_t max_contacts_in_row(const SessionModel& model);
/// The graded object as the row has it: its centre of mass and orientation, rho its bounding radius.
contact::GraspObject grasp_object_of_row(const SessionModel& model, std::span<const double> row, const GradedObject& o);
/// The friction coefficient of a segment's contact on `object` in the grasp wrench space: the
/// hand's segment friction, the one its contacts are solved with.
double segment_grasp_friction(const SessionModel& model, std::uint32_t object);

/// Fills the grasp columns of a row in sequence. Allocates (the hull): not for the tick.
class GraspColumnFiller {
 public:
  explicit GraspColumnFiller(const SessionModel& model);
  /// The row's grasp columns: evaluated on every Nth call and where an object's fingers changed
  /// in number or its grasp was made or lost, the last value copied on the others. With
  /// may_evaluate false (a writer behind the tick) a grasp due is not evaluated: the last value
  /// is copied and the next row evaluates it; returns whether that happened.
  bool fill(std::span<double> row, bool may_evaluate = true);

 private:
  const SessionModel& model_;
  std::uint64_t calls_ = 0;
  std::vector<double> last_;          // per graded object, kGraspQuantities values
  std::vector<std::size_t> counts_;   // per graded object, its contacts at the last evaluation
  std::vector<std::size_t> fingers_;  // per graded object, its haptic fingers then
  std::vector<char> pending_;         // per graded object, an evaluation deferred (fill's may_evaluate)
  std::vector<contact::GraspContact> contacts_;
  std::size_t linf_points_ = 1;  // the L-infinity form's bound on Minkowski points
};

}  // namespace graspsim::scenes
