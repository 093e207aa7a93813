// The grasp-quality columns, filled from a recorded row (grasp_columns.hpp).
#include "scenes/session/grasp_columns.hpp"

#include <algorithm>
#include <string>

#include <glm/geometric.hpp>

#include "contact/soft_finger.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/format/quantities.hpp"

namespace graspsim::scenes {
namespace {

constexpr std::size_t kFingerBlock = kFingerQuantities.size();

}  // namespace

void append_grasp_columns(const SceneDescription& scene, std::vector<std::string>& columns) {
  for (const std::uint32_t o : scene.outputs.grasp_quality) {
    for (const QuantityInfo& q : kGraspQuantities) columns.push_back(scene.objects[o].name + "." + std::string(q.name));
  }
}

GraspObjects compile_grasp_objects(const SceneDescription& scene, const sim::Model& sim, std::size_t first_column) {
  GraspObjects out;
  out.first_column = first_column;
  out.cone_edges = scene.outputs.grasp_quality_edges;
  out.every = scene.outputs.grasp_quality_every;
  if (scene.outputs.grasp_quality.empty()) return out;
  // the L-infinity form's Minkowski sum when every finger touches (soft fingers: m + 2 primitives)
  std::size_t points = 1;
  for (std::size_t f = 0; f < scene.fingers.size(); ++f) points = std::min(points * (static_cast<std::size_t>(out.cone_edges) + 3), std::size_t{1} << 40);
  if (points > contact::kMaxMinkowskiPoints) {
    throw SceneError("\"outputs\": \"grasp_quality\": " + std::to_string(scene.fingers.size()) + " fingers with " +
                     std::to_string(out.cone_edges) + " cone edges give up to " + std::to_string(points) +
                     " points in the L-infinity form's Minkowski sum, above its limit of " + std::to_string(contact::kMaxMinkowskiPoints) +
                     ": lower \"grasp_quality_edges\"");
  }
  for (const std::uint32_t o : scene.outputs.grasp_quality) {
    const sim::Body& body = sim.body(o);
    GradedObject g;
    g.object = o;
    // x_body = shape_in_body * x_shape, and the body frame's origin is the centre of mass
    g.centre_in_shape_m = glm::conjugate(body.shape_in_body.orientation) * -body.shape_in_body.position_m;
    double reach = 0.0;
    for (const glm::dvec3& v : body.mesh.vertices_m) reach = std::max(reach, glm::length(v));
    if (!(reach > 0.0)) {
      throw SceneError("\"outputs\": \"grasp_quality\": \"" + scene.objects[o].name + "\" has no extent to scale its torques by: grade a solid object");
    }
    g.bounding_radius_m = reach;
    out.objects.push_back(g);
  }
  return out;
}

std::size_t grasp_contacts_of_row(const SessionModel& model, std::span<const double> row, std::uint32_t object,
                                  std::span<contact::GraspContact> out) {
  std::size_t n = 0;
  for (std::size_t f = 0; f < model.fingers.size() && n < out.size(); ++f) {
    const double* b = row.data() + 1 + f * kFingerBlock;
    if (b[finger_q::in_contact] == 0.0 || b[finger_q::touching] != static_cast<double>(object)) continue;
    const double mu = model.contact->friction(f, object).static_friction;
    const contact::SoftFingerSettings& soft = model.contact->finger(f).soft;
    const double f_n = b[finger_q::normal_force];
    const bool torsion = soft.torsional_stiffness_n_m_per_rad > 0.0 && soft.patch_coefficient > 0.0;
    out[n++] = {.point_m = {b[finger_q::contact_x], b[finger_q::contact_y], b[finger_q::contact_z]},
                .normal = {b[finger_q::normal_x], b[finger_q::normal_y], b[finger_q::normal_z]},
                .mu = mu,
                .torsion_m = torsion ? contact::torsion_gamma_m(soft, mu, f_n) : 0.0};
  }
  return n;
}

GraspColumnFiller::GraspColumnFiller(const SessionModel& model)
    : model_(model),
      last_(model.grasp.objects.size() * kGraspQuantities.size(), 0.0),
      counts_(model.grasp.objects.size(), 0),
      contacts_(model.fingers.size()) {}

void GraspColumnFiller::fill(std::span<double> row) {
  const GraspObjects& g = model_.grasp;
  if (g.objects.empty()) return;
  const bool due = calls_++ % static_cast<std::uint64_t>(g.every) == 0;
  for (std::size_t k = 0; k < g.objects.size(); ++k) {
    const GradedObject& o = g.objects[k];
    double* v = last_.data() + k * kGraspQuantities.size();
    const std::size_t n = grasp_contacts_of_row(model_, row, o.object, contacts_);
    // also when a finger touches or leaves: a grasp made or lost between evaluations is not
    // carried over from the rows before it
    if (!due && n == counts_[k]) continue;
    counts_[k] = n;
    if (n < 2) {  // no grasp: nothing resists every wrench
      std::fill(v, v + kGraspQuantities.size(), 0.0);
      continue;
    }
    const double* pose = row.data() + model_.object_columns + o.object * kObjectQuantities.size();
    const glm::dquat q(pose[object_q::qw], pose[object_q::qx], pose[object_q::qy], pose[object_q::qz]);
    const contact::GraspObject object{.centre_of_mass_m = glm::dvec3(pose[object_q::x], pose[object_q::y], pose[object_q::z]) + q * o.centre_in_shape_m,
                                      .orientation = q,
                                      .characteristic_length_m = o.bounding_radius_m};
    const contact::GraspQuality quality =
        contact::grasp_quality(std::span<const contact::GraspContact>(contacts_.data(), n), object, {.cone_edges = g.cone_edges});
    v[grasp_q::epsilon] = quality.epsilon_l1;
    v[grasp_q::epsilon_linf] = quality.epsilon_linf;
    v[grasp_q::volume] = quality.volume_l1;
  }
  std::copy(last_.begin(), last_.end(), row.begin() + static_cast<std::ptrdiff_t>(g.first_column));
}

}  // namespace graspsim::scenes
