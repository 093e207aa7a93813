#pragma once
// The constant Model: bodies (shape, mass properties, material) and world settings, built once
// from settings objects (Jolt's BodyCreationSettings) and never changed by the step.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sim/shape.hpp"
#include "sim/types.hpp"

namespace graspsim::sim {

/// How contacts are solved (sim/README.md).
enum class ContactSolver {
  /// Sequential impulses over the whole step, penetration removed by split impulses.
  rigid,
  /// Box2D v3's soft step: sub-steps, each a soft pass, a move and a rigid relax pass.
  soft_step,
};

/// World-wide settings: gravity, time step, solver effort and contact tolerances.
struct WorldSettings {
  glm::dvec3 gravity_m_per_s2{0.0, 0.0, -9.81};
  double dt_s = 1e-3;
  ContactSolver contact_solver = ContactSolver::rigid;
  int velocity_iterations = 10;  ///< rigid: sequential-impulse passes over all contacts
  int position_iterations = 4;   ///< rigid: split-impulse passes (pseudo velocities only)
  /// soft_step: sub-steps per step, each integrating the velocities over dt / substeps, then
  /// `soft_iterations` soft passes, the move, and `relax_iterations` rigid passes.
  int substeps = 4;
  int soft_iterations = 2;
  int relax_iterations = 1;
  double linear_damping_per_s = 0.0;
  double angular_damping_per_s = 0.0;
  /// Contacts are created this far before touching (speculative contacts, Catto 2013), so a
  /// fast body stops on the surface instead of tunnelling.
  double speculative_distance_m = 2e-3;
  /// rigid: penetration left uncorrected, so resting contacts stay warm and do not jitter.
  /// The soft step has none: a slop is a dead band a stack rocks in (with 0.2 mm, a tower of
  /// 20 boxes of 4 cm leaned 14 mm in 10 s).
  double penetration_slop_m = 2e-4;
  /// rigid: fraction of the penetration beyond the slop removed per step by the split impulse.
  double position_correction_rate = 0.2;
  /// soft_step: penetration is pushed out by a spring-damper of this natural frequency (per
  /// unit effective mass) and damping ratio (Catto's soft constraints), at most
  /// `max_push_speed_m_per_s`. The frequency is capped at a quarter of the sub-step rate.
  double contact_hertz = 1000.0;
  double contact_damping_ratio = 10.0;
  double max_push_speed_m_per_s = 3.0;
  /// Approach speeds below this bounce with no restitution (resting contacts stay put).
  double restitution_threshold_m_per_s = 0.05;
  /// A contact point sliding slower than this at the start of a step uses mu_s, else mu_d.
  double static_friction_speed_m_per_s = 1e-3;
  /// Room for this many touching body pairs (0: 8 per body + 64), and twice as many pairs of
  /// overlapping bounds. Pairs beyond are dropped and reported by the step.
  std::size_t max_contact_pairs = 0;
};

/// Everything needed to add one body.
struct BodySettings {
  ShapeSettings shape = SphereSettings{};
  MotionType motion = MotionType::dynamic;
  /// Pose of the shape frame (the frame the shape settings are written in) in the world.
  Pose pose;
  glm::dvec3 linear_velocity_m_per_s{0.0};   ///< of the centre of mass (dynamic and kinematic)
  glm::dvec3 angular_velocity_rad_per_s{0.0};
  /// Mass from the density unless a mass is given (dynamic bodies only).
  double density_kg_per_m3 = 1000.0;
  std::optional<double> mass_kg;
  Material material;
  std::string name;  ///< used in error messages
};

/// A built body. Its frame is the principal frame: origin at the centre of mass, axes along
/// the principal axes of inertia; all geometry below is expressed in it.
struct Body {
  std::string name;
  ShapeKind kind = ShapeKind::sphere;
  MotionType motion = MotionType::dynamic;
  Material material;

  double radius_m = 0.0;                ///< sphere, capsule
  double half_height_m = 0.0;           ///< capsule (the axis is the body z axis)
  glm::dvec3 half_extents_m{0.0};       ///< box
  ConvexPolytope polytope;              ///< box and convex hull
  /// One convex part of a compound, with the body-frame box enclosing it.
  struct Part {
    ConvexPolytope polytope;
    glm::dvec3 bounds_center_m{0.0};
    glm::dvec3 bounds_half_m{0.0};
  };
  std::vector<Part> parts;              ///< compound: its parts, body frame
  TriangleMesh mesh;                    ///< every shape, body frame (a compound: its parts' meshes)
  glm::dvec3 local_bounds_center_m{0.0};  ///< body-frame box enclosing the shape
  glm::dvec3 local_bounds_half_m{0.0};

  double mass_kg = 0.0;                   ///< 0 for static and kinematic bodies
  double inverse_mass_per_kg = 0.0;       ///< 0 for static and kinematic bodies
  glm::dvec3 principal_inertia_kg_m2{0.0};  ///< diagonal inertia in the body frame
  glm::dvec3 inverse_inertia_per_kg_m2{0.0};

  /// Where the user's shape frame sits in the body frame: x_body = shape_in_body * x_shape.
  Pose shape_in_body;
  /// Initial state (body frame pose, centre-of-mass velocities), copied by make_state.
  Pose initial_pose;
  glm::dvec3 initial_linear_velocity_m_per_s{0.0};
  glm::dvec3 initial_angular_velocity_rad_per_s{0.0};
};

/// The constant model of a world. Build it with ModelBuilder.
struct Model {
  WorldSettings settings;
  std::vector<Body> bodies;
  std::size_t max_contact_pairs = 0;   ///< capacity of the contact cache
  std::size_t max_polytope_vertices = 0;  ///< largest polytope, sizes the step's scratch
  std::size_t max_face_vertices = 0;      ///< largest polytope face
  std::size_t max_polytope_faces = 0;     ///< most faces of one polytope
  std::size_t max_polytope_edges = 0;     ///< most edges of one polytope
  std::vector<BodyId> half_spaces;        ///< the half-space bodies, in id order

  std::size_t body_count() const { return bodies.size(); }
  const Body& body(BodyId id) const { return bodies.at(id); }
};

/// Builds a Model. Every add_body validates its input and throws std::invalid_argument naming
/// the body and the fix (bad mass or density, NaN pose, degenerate hull, ...).
class ModelBuilder {
 public:
  explicit ModelBuilder(const WorldSettings& settings = {});
  /// Adds a body (computes its hull and mass properties now) and returns its id.
  BodyId add_body(const BodySettings& settings);
  /// The model with every body added so far.
  Model build() const;

 private:
  Model model_;
};

/// Shape frame pose of a body in the world, from its (principal frame) pose.
Pose shape_pose(const Body& body, const Pose& body_pose);

}  // namespace graspsim::sim
