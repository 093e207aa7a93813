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

double segment_grasp_friction(const SessionModel& model, std::uint32_t object) {
  // the mu the segments' friction is solved with (scene "hand": {"segment_friction"}), the
  // object's own mu_s only where no whole hand is (a test's hand-made row)
  return model.whole_hand ? model.whole_hand->segment_friction : model.sim.body(object).material.static_friction;
}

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

std::size_t segment_contacts_of_row(const SessionModel& model, std::span<const double> row, std::uint32_t object,
                                    std::span<contact::GraspContact> out) {
  if (!model.whole_hand) return 0;
  std::size_t n = 0;
  for (std::size_t s = 0; s < kRecordedSegments && n < out.size(); ++s) {
    const double* b = row.data() + model.segment_columns + s * segment_q::count;
    const glm::dvec3 normal(b[segment_q::normal_x], b[segment_q::normal_y], b[segment_q::normal_z]);
    // a point contact with friction (a hard finger: no torsion) where the segment pushes
    if (!(b[segment_q::normal_force] > 0.0) || b[segment_q::object] != static_cast<double>(object) || normal == glm::dvec3(0.0)) continue;
    out[n++] = {.point_m = {b[segment_q::contact_x], b[segment_q::contact_y], b[segment_q::contact_z]},
                .normal = normal,
                .mu = segment_grasp_friction(model, object),
                .torsion_m = 0.0};
  }
  return n;
}

std::size_t object_contacts_of_row(const SessionModel& model, std::span<const double> row, std::uint32_t object,
                                   std::span<contact::GraspContact> out, std::size_t* fingers) {
  const std::size_t f = grasp_contacts_of_row(model, row, object, out);
  if (fingers != nullptr) *fingers = f;
  return f + segment_contacts_of_row(model, row, object, out.subspan(f));
}

contact::GraspObject grasp_object_of_row(const SessionModel& model, std::span<const double> row, const GradedObject& o) {
  const double* pose = row.data() + model.object_columns + o.object * kObjectQuantities.size();
  const glm::dquat q(pose[object_q::qw], pose[object_q::qx], pose[object_q::qy], pose[object_q::qz]);
  return {.centre_of_mass_m = glm::dvec3(pose[object_q::x], pose[object_q::y], pose[object_q::z]) + q * o.centre_in_shape_m,
          .orientation = q,
          .characteristic_length_m = o.bounding_radius_m};
}

std::size_t max_contacts_in_row(const SessionModel& model) { return model.fingers.size() + (model.whole_hand ? kRecordedSegments : 0); }

GraspColumnFiller::GraspColumnFiller(const SessionModel& model)
    : model_(model),
      last_(model.grasp.objects.size() * kGraspQuantities.size(), 0.0),
      counts_(model.grasp.objects.size(), 0),
      fingers_(model.grasp.objects.size(), 0),
      pending_(model.grasp.objects.size(), 0),
      contacts_(max_contacts_in_row(model)) {
  // the L-infinity form within what the scene's fingers alone reach (compile_grasp_objects
  // refuses a scene past kMaxMinkowskiPoints): a segment's contact multiplies its points by
  // m + 1 and its cost about tenfold (contact/README.md), so past that bound it is NaN
  for (std::size_t f = 0; f < model.fingers.size(); ++f) linf_points_ *= static_cast<std::size_t>(model.grasp.cone_edges) + 3;
}

bool GraspColumnFiller::fill(std::span<double> row, bool may_evaluate) {
  const GraspObjects& g = model_.grasp;
  if (g.objects.empty()) return false;
  const bool due = calls_++ % static_cast<std::uint64_t>(g.every) == 0;
  bool deferred = false;
  for (std::size_t k = 0; k < g.objects.size(); ++k) {
    const GradedObject& o = g.objects[k];
    double* v = last_.data() + k * kGraspQuantities.size();
    std::size_t fingers = 0;
    const std::size_t n = object_contacts_of_row(model_, row, o.object, contacts_, &fingers);
    // also when a finger touches or leaves, or a grasp is made or lost: it is not carried over
    // from the rows before it. A segment's contact coming or going alone waits for the next
    // due row, so that a hand resting on an object's facets does not evaluate every tick.
    const bool changed = fingers != fingers_[k] || (n >= 2) != (counts_[k] >= 2);
    if (!due && !changed && pending_[k] == 0) continue;
    if (!may_evaluate && n >= 2) {  // the writer is behind: repeat the last value, evaluate later
      pending_[k] = 1;
      deferred = true;
      continue;
    }
    pending_[k] = 0;
    counts_[k] = n;
    fingers_[k] = fingers;
    if (n < 2) {  // no grasp: nothing resists every wrench
      std::fill(v, v + kGraspQuantities.size(), 0.0);
      continue;
    }
    const contact::GraspQuality quality =
        contact::grasp_quality(std::span<const contact::GraspContact>(contacts_.data(), n), grasp_object_of_row(model_, row, o),
                               {.cone_edges = g.cone_edges, .max_minkowski_points = linf_points_});
    v[grasp_q::epsilon] = quality.epsilon_l1;
    v[grasp_q::epsilon_linf] = quality.epsilon_linf;
    v[grasp_q::volume] = quality.volume_l1;
  }
  std::copy(last_.begin(), last_.end(), row.begin() + static_cast<std::ptrdiff_t>(g.first_column));
  return deferred;
}

}  // namespace graspsim::scenes
