#pragma once
// The whole hand touching what it grasps (issue 24): each tick every segment's shape
// (hand_shapes.hpp) is posed on its bone at the hand's shown posture and its contacts with the
// world's bodies found by sim's narrowphase (sim/query.hpp); the soft-synergy hand
// (avatar/soft_hand.hpp) gives the posture those contacts allow about the controller's
// reference q_r = q_m + S z and each contact's force; the forces go to sim as forces on the
// touched bodies (equal and opposite, at the contact points). A segment so stops on a surface,
// the table's included, and pushes a dynamic object at most SoftHandSettings::max_force_n hard
// per contact. The haptic fingers' distal segments are left to their god-object proxies: what
// the operator feels is the proxies' force, unchanged where no other segment touches anything.
// Each pushing contact also takes Coulomb friction (segment_friction.hpp) onto the body.
#include <array>
#include <span>
#include <vector>

#include "avatar/soft_hand.hpp"
#include "scenes/hand/hand_shapes.hpp"
#include "scenes/hand/segment_friction.hpp"
#include "sim/query.hpp"

namespace graspsim::scenes {

/// The whole hand, compiled once (constant during the run).
struct WholeHandModel {
  HandShapes shapes;
  /// One collision part: a segment's capsule or one of its hulls, posed in its bone frame.
  struct Part {
    int slot = 0;
    int hull = -1;        ///< which of the segment's hulls; -1: its capsule
    sim::QueryShape shape;  ///< a hull's polytope is filled in where it is used (shape_of), so a copy of the model stays valid
    sim::Pose in_bone;    ///< the part's frame in the segment's bone frame
  };
  std::vector<Part> parts;
  /// The part's shape, its polytope pointing into this model's hulls.
  sim::QueryShape shape_of(const Part& p) const;
  std::array<bool, avatar::kSkinSlots> left_to_proxy{};  ///< segments that do not collide (the haptic fingertips)
  avatar::SoftHandSettings soft;
  double segment_friction = kDefaultSegmentFriction;  ///< mu between a segment and any object
  /// Contacts are found this far out: a contact the last tick closed (to the linearisation's
  /// rounding, about a millimetre on a turning phalanx) is seen again and keeps its force; with
  /// a margin under that step the posture would jump back to the reference every other tick.
  double margin_m = 0.005;
};

/// Builds the parts for `mesh`; `haptic` lists the fingers whose distal segment is a proxy.
/// Throws std::invalid_argument naming a segment that cannot be fitted.
WholeHandModel compile_whole_hand(const avatar::HandMesh& mesh, std::span<const avatar::Finger> haptic,
                                  const avatar::SoftHandSettings& soft);

/// What changes tick by tick.
struct WholeHandState {
  WholeHandState(const WholeHandModel& model, const sim::Model& world, const avatar::JointVector& q_start);
  avatar::JointVector q = avatar::JointVector::Zero();  ///< the shown, compliant posture (hashed)
  int contact_count = 0;
  std::array<avatar::SegmentContact, avatar::kMaxSegmentContacts> contacts{};
  std::array<sim::BodyId, avatar::kMaxSegmentContacts> bodies{};
  std::array<int, avatar::kMaxSegmentContacts> parts{};  ///< each contact's part (WholeHandModel::parts index)
  avatar::SoftHandResult result;
  FrictionAnchors anchors;  ///< the stick anchors of the pushing contacts (hashed)
  std::array<glm::dvec3, avatar::kMaxSegmentContacts> friction_n{};  ///< each contact's friction force on its body
  std::size_t contacts_left_out = 0;  ///< over kMaxSegmentContacts this tick
  // scratch, not state
  sim::QueryScratch scratch;
  std::array<sim::QueryContact, 32> found{};
  std::array<FrictionContact, avatar::kMaxSegmentContacts> friction_in{};
};

/// One tick: contacts at the shown posture, the soft posture about q_reference with the palm at
/// `wrist`, the forces onto sim's dynamic bodies. Allocates nothing.
void touch_with_hand(const WholeHandModel& model, const avatar::HandModel& hand, const sim::Model& world, sim::State& sim,
                     const avatar::Pose& wrist, const avatar::JointVector& q_reference, WholeHandState& state);

}  // namespace graspsim::scenes
