// The whole hand touching the world (whole_hand.hpp).
#include "scenes/hand/whole_hand.hpp"

#include <cmath>
#include <cstring>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "avatar/kinematics.hpp"
#include "sim/step.hpp"

namespace graspsim::scenes {
namespace {

// The capsule [a, b] as sim's capsule (its axis z, centred): the frame at the midpoint with z
// turned onto b - a.
sim::Pose capsule_frame(const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 axis = b - a;
  const double len = glm::length(axis);
  glm::dquat turn(1.0, 0.0, 0.0, 0.0);
  if (len > 0.0) {
    // the shortest turn of z onto d: q = (1 + z.d, z x d) normalised; half a turn about x for d = -z
    const glm::dvec3 d = axis / len, z(0.0, 0.0, 1.0);
    const glm::dvec3 c = glm::cross(z, d);
    turn = 1.0 + d.z > 1e-12 ? glm::normalize(glm::dquat(1.0 + d.z, c.x, c.y, c.z)) : glm::dquat(0.0, 1.0, 0.0, 0.0);
  }
  return {0.5 * (a + b), turn};
}

std::vector<const sim::ConvexPolytope*> hulls_of(const WholeHandModel& m) {
  std::vector<const sim::ConvexPolytope*> out;
  for (const WholeHandModel::Part& p : m.parts)
    if (p.hull >= 0) out.push_back(m.shape_of(p).polytope);
  return out;
}

}  // namespace

sim::QueryShape WholeHandModel::shape_of(const Part& p) const {
  sim::QueryShape s = p.shape;
  if (p.hull >= 0) s.polytope = &shapes.segments[static_cast<std::size_t>(p.slot)].hulls[static_cast<std::size_t>(p.hull)];
  return s;
}

namespace {
// each part's bounding ball, found once (the polytope pointer is only borrowed for it)
void bound_parts(WholeHandModel& m) {
  for (WholeHandModel::Part& p : m.parts) {
    sim::QueryShape s = m.shape_of(p);
    sim::bound_query_shape(s);
    p.shape.bound_centre_m = s.bound_centre_m;
    p.shape.bound_radius_m = s.bound_radius_m;
  }
}
}  // namespace

WholeHandModel compile_whole_hand(const avatar::HandMesh& mesh, std::span<const avatar::Finger> haptic,
                                  const avatar::SoftHandSettings& soft) {
  WholeHandModel m;
  m.shapes = fit_hand_shapes(mesh);
  m.soft = soft;
  for (const avatar::Finger f : haptic) m.left_to_proxy[static_cast<std::size_t>(avatar::bone_slot(f, avatar::Bone::dp))] = true;
  for (int s = 0; s < avatar::kSkinSlots; ++s) {
    const SegmentShape& shape = m.shapes.segments[static_cast<std::size_t>(s)];
    if (m.left_to_proxy[static_cast<std::size_t>(s)]) continue;
    if (shape.kind == SegmentShapeKind::capsule) {
      const avatar::SegmentCapsule& c = shape.capsule;
      m.parts.push_back({s, -1, {sim::ShapeKind::capsule, nullptr, c.radius_m, 0.5 * glm::length(c.b_m - c.a_m)}, capsule_frame(c.a_m, c.b_m)});
    } else if (shape.kind == SegmentShapeKind::hull) {
      for (std::size_t h = 0; h < shape.hulls.size(); ++h)
        m.parts.push_back({s, static_cast<int>(h), {sim::ShapeKind::convex_hull, nullptr, 0.0, 0.0}, {}});
    }
  }
  bound_parts(m);
  return m;
}

WholeHandState::WholeHandState(const WholeHandModel& model, const sim::Model& world, const avatar::JointVector& q_start)
    : q(q_start), scratch(world, hulls_of(model)) {}

namespace {

bool same_bits(const sim::Pose& a, const sim::Pose& b) {
  return std::memcmp(&a.position_m, &b.position_m, sizeof a.position_m) == 0 &&
         std::memcmp(&a.orientation, &b.orientation, sizeof a.orientation) == 0;
}

// The part in the world: wrist * bone * in_bone (the palm's bone frame is the palm frame).
sim::Pose world_pose(const WholeHandModel::Part& part, const avatar::BoneTransforms& bones, const avatar::Pose& wrist) {
  sim::Pose in_palm = part.in_bone;
  if (part.slot < avatar::kPalmSlot) {
    const avatar::Transform& t = bones[static_cast<std::size_t>(part.slot)];
    const Eigen::Quaterniond r(t.linear());
    const glm::dquat bone_turn(r.w(), r.x(), r.y(), r.z());
    const Eigen::Vector3d o = t * Eigen::Vector3d(part.in_bone.position_m.x, part.in_bone.position_m.y, part.in_bone.position_m.z);
    in_palm = {{o.x(), o.y(), o.z()}, bone_turn * part.in_bone.orientation};
  }
  return {wrist.position_m + wrist.orientation * in_palm.position_m, wrist.orientation * in_palm.orientation};
}

}  // namespace

void touch_with_hand(const WholeHandModel& model, const avatar::HandModel& hand, const sim::Model& world, sim::State& sim,
                     const avatar::Pose& wrist, const avatar::JointVector& q_reference, WholeHandState& state) {
  avatar::BoneTransforms bones;
  avatar::bone_transforms(hand.skeleton, state.q, bones);
  state.contact_count = 0;
  state.contacts_left_out = 0;
  // The hull parts of a segment follow one another and share its frame (in_bone the identity):
  // their world pose is made once, from the same inputs by the same operations, so the same bits.
  int posed_slot = -1;
  sim::Pose posed_in_bone, pose;
  for (std::size_t part_index = 0; part_index < model.parts.size(); ++part_index) {
    const WholeHandModel::Part& part = model.parts[part_index];
    if (part.slot != posed_slot || !same_bits(part.in_bone, posed_in_bone)) {
      pose = world_pose(part, bones, wrist);
      posed_slot = part.slot;
      posed_in_bone = part.in_bone;
    }
    const std::size_t n = sim::query_contacts(world, sim, model.shape_of(part), pose, model.margin_m, state.scratch, state.found);
    for (std::size_t i = 0; i < n && i < state.found.size(); ++i) {
      if (state.contact_count == avatar::kMaxSegmentContacts) {
        ++state.contacts_left_out;
        continue;
      }
      const sim::QueryContact& c = state.found[i];
      const auto k = static_cast<std::size_t>(state.contact_count++);
      // the gap's rate from the body's motion at the point (the palm's damper reads it)
      const double rate = -glm::dot(c.normal, sim.point_velocity(c.body, c.position_m));
      state.contacts[k] = {part.slot, c.position_m, c.normal, c.separation_m, rate};
      state.bodies[k] = c.body;
      state.parts[k] = static_cast<int>(part_index);
    }
    if (n > state.found.size()) state.contacts_left_out += n - state.found.size();
  }
  avatar::soft_posture(hand, wrist, q_reference, state.q,
                       std::span<const avatar::SegmentContact>(state.contacts.data(), static_cast<std::size_t>(state.contact_count)),
                       model.soft, state.result);
  for (int i = 0; i < state.contact_count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    state.friction_in[k] = {state.parts[k], state.bodies[k], state.contacts[k].point_m, state.contacts[k].normal, state.result.force_n[k]};
  }
  const auto n = static_cast<std::size_t>(state.contact_count);
  segment_friction(world, sim, model.segment_friction, std::span<const FrictionContact>(state.friction_in.data(), n), state.anchors,
                   std::span<glm::dvec3>(state.friction_n.data(), n));
  for (std::size_t i = 0; i < n; ++i) {
    const double f = state.result.force_n[i];
    const sim::BodyId b = state.bodies[i];
    if (!(f > 0.0) || world.body(b).motion != sim::MotionType::dynamic) continue;
    const avatar::SegmentContact& c = state.contacts[i];
    sim::apply_force_at_point(world, sim, b, -f * c.normal + state.friction_n[i], c.point_m);
  }
  state.q = state.result.q;
}

}  // namespace graspsim::scenes
