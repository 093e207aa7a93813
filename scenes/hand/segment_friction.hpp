#pragma once
// Coulomb friction at the whole hand's segment contacts (issue 24), stable for light objects at
// 1 kHz. Each contact that pushes keeps a stick anchor: a point fixed on the touched body, set
// where the contact was made and matched tick to tick by segment part and body (the nearest
// anchor of that pair). The friction is the deadbeat one: the tangential impulse that, over one
// step, cancels the body's tangential velocity at the point (gravity's pull over the step
// included where nothing of sim's carries the body) and brings the anchor back onto the segment's contact
// point, with the body's effective mass at the point; a body's contacts are solved together by
// sequential impulses (Catto 2005, "Iterative dynamics with temporal coherence"), each kept in
// its Coulomb cone |f_t| <= mu f_n. On the cone the contact slides and its anchor moves to the
// contact point. This is the velocity-level friction of impulse solvers (Stewart and Trinkle
// 1996) with the stick-slip anchor of the god-object friction cone (contact/friction_cone.hpp)
// as its position term: no stiffness or viscosity is chosen, so no gain can be too stiff for a
// light body. The segments' joints do not take the tangential reaction (the hand is driven
// kinematically along the surface), and a static body (the table) takes none.
#include <array>
#include <span>

#include <glm/vec3.hpp>

#include "avatar/soft_hand.hpp"
#include "sim/model.hpp"
#include "sim/state.hpp"

namespace graspsim::scenes {

/// Skin on smooth hard objects, dry (scenes/hand/README.md says why this value).
inline constexpr double kDefaultSegmentFriction = 0.6;

/// One segment contact as friction sees it (world frame).
struct FrictionContact {
  int part = 0;                     ///< the segment part (WholeHandModel::parts index)
  sim::BodyId body = 0;             ///< the touched body
  glm::dvec3 point_m{0.0};          ///< the contact point
  glm::dvec3 normal{0.0, 0.0, 1.0}; ///< unit, from the body to the segment
  double normal_force_n = 0.0;      ///< the segment's push along -normal (0: not pushing)
};

/// The anchors, carried from tick to tick (hashed with the session's state).
struct FrictionAnchors {
  struct Anchor {
    int part = -1;
    sim::BodyId body = 0;
    glm::dvec3 in_body_m{0.0};  ///< the anchor in the body's principal frame
  };
  std::array<Anchor, avatar::kMaxSegmentContacts> anchors{};
  int count = 0;
};

/// Each contact's friction force on its body (world, in the tangent plane), written into
/// `force_out` (as many as contacts); zero on a contact that does not push or a body that is
/// not dynamic. Replaces `anchors` by this tick's. Allocates nothing.
void segment_friction(const sim::Model& world, const sim::State& sim, double mu, std::span<const FrictionContact> contacts,
                      FrictionAnchors& anchors, std::span<glm::dvec3> force_out);

}  // namespace graspsim::scenes
