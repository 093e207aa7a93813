// The penetration probe of `no_penetration`: a proxy sphere's reach into the true shapes.
#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "contact/proximity.hpp"
#include "scenes/session/check.hpp"
#include "scenes/session/check_columns.hpp"
#include "sim/closest_points.hpp"

namespace graspsim::scenes {
namespace {

using namespace check_detail;

// Signed distance from a point to the true surface of a shape, in the shape's frame.
struct Clearance {
  glm::dvec3 p;
  double operator()(const SphereShape& s) const { return glm::length(p) - s.radius_m; }
  double operator()(const BoxShape& s) const {
    const glm::dvec3 q = glm::abs(p) - s.half_extents_m;
    const glm::dvec3 outside = glm::max(q, glm::dvec3(0.0));
    return glm::length(outside) + std::min(std::max({q.x, q.y, q.z}), 0.0);
  }
  double operator()(const CapsuleShape& s) const {
    const double z = std::clamp(p.z, -s.half_height_m, s.half_height_m);
    return glm::length(p - glm::dvec3(0.0, 0.0, z)) - s.radius_m;
  }
  double operator()(const PlaneShape&) const { return p.z; }
  double operator()(const HullShape&) const { return 0.0; }  // measured on sim's polytope below
  double operator()(const MeshShape&) const { return 0.0; }  // measured on the touched triangles
};

// Signed distance to a convex polytope (body frame): the nearest face polygon outside, the
// shallowest plane inside.
double polytope_clearance(const sim::ConvexPolytope& poly, const glm::dvec3& p) {
  double inside = -std::numeric_limits<double>::infinity();
  for (const auto& f : poly.faces) inside = std::max(inside, glm::dot(f.normal, p) - f.offset_m);
  if (inside <= 0.0) return inside;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& f : poly.faces) {
    const glm::dvec3 c = sim::closest_on_polygon(p, f.normal, f.offset_m, f.count,
                                                 [&](std::uint32_t k) { return poly.vertices_m[poly.face_vertices[f.first + k]]; });
    best = std::min(best, glm::length(c - p));
  }
  return best;
}

}  // namespace

PenetrationProbe::PenetrationProbe(const SessionModel& model)
    : model_(model), scene_(std::make_unique<contact::ProximityScene>(model.contact->proximity())),
      poses_(model.scene.objects.size()) {}

PenetrationProbe::~PenetrationProbe() = default;

void PenetrationProbe::set_row(const Recording& rec, std::size_t row) {
  row_ = row;
  for (std::size_t o = 0; o < poses_.size(); ++o) {
    const std::size_t pos = object_column(model_, o, 0);
    const sim::Pose shape{vec_at(rec, row, pos), quat_at(rec, row, pos + object_q::qw)};
    // sim's body frame is the principal frame: x_shape = inverse(shape_in_body) * x_body
    const sim::Pose& in_body = model_.sim.body(static_cast<sim::BodyId>(o)).shape_in_body;
    const glm::dquat q = shape.orientation * glm::conjugate(in_body.orientation);
    poses_[o] = {shape.position_m - q * in_body.position_m, q};
  }
  scene_->set_poses(poses_);
}

double PenetrationProbe::deepest_m(const Recording& rec, std::size_t finger) {
  const glm::dvec3 p = vec_at(rec, row_, finger_column(finger, finger_q::proxy_x));
  const double r = model_.scene.fingers[finger].radius_m;
  double deepest = -std::numeric_limits<double>::infinity();
  for (std::size_t o = 0; o < model_.scene.objects.size(); ++o) {
    const SceneObject& obj = model_.scene.objects[o];
    const std::size_t pos = object_column(model_, o, 0);
    const glm::dvec3 local = glm::conjugate(quat_at(rec, row_, pos + object_q::qw)) * (p - vec_at(rec, row_, pos));  // shape frame
    const sim::Body& body = model_.sim.body(static_cast<sim::BodyId>(o));
    const glm::dvec3 in_body = body.shape_in_body.position_m + body.shape_in_body.orientation * local;
    double d = 0.0;
    if (std::holds_alternative<HullShape>(obj.shape)) {
      d = polytope_clearance(body.polytope, in_body);
    } else if (std::holds_alternative<MeshShape>(obj.shape)) {
      // the touched triangles themselves: the distance to the nearest, negative inside
      const auto b = static_cast<std::uint32_t>(o);
      const contact::CastHit near = scene_->closest_point(p, r + 1e-3, b);
      d = near.hit() ? glm::length(near.point_m - p) : r + 1e-3;
      if (scene_->inside_body(p) == b && near.hit() && d > 0.0) d = -d;
    } else {
      d = std::visit(Clearance{local}, obj.shape);
    }
    deepest = std::max(deepest, r - d);
  }
  return deepest;
}

}  // namespace graspsim::scenes
