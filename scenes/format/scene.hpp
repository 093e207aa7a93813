#pragma once
// A scene as the user wrote it (scenes/README.md is the reference of the file format): plain
// values in SI units, validated by the loader (scene_loader.hpp) and compiled once into a
// session model (scenes/session/session.hpp); the tick reads only what was compiled from it.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "haptics/interpolation.hpp"
#include "sim/model.hpp"
#include "sim/shape.hpp"
#include "sim/types.hpp"

namespace graspsim::scenes {

/// The fingers in the avatar's order; a haptic finger's name is its column prefix.
inline constexpr std::array<std::string_view, 5> kFingerNames = {"thumb", "index", "middle", "ring", "pinky"};

/// A rigid placement, x_parent = position_m + orientation * x_child: sim's pose, the one pose
/// type across the modules.
using ScenePose = sim::Pose;

/// Torsional patch of a soft finger (Barbagli et al. 2004): a = coefficient * f_n^exponent.
struct TorsionPatch {
  enum class Pressure { uniform, hertz } pressure = Pressure::uniform;
  double coefficient = 0.0;  ///< c, m per N^exponent (exponent 0: the patch radius in m)
  double exponent = 0.0;     ///< g in [0, 1/3]
};

struct SceneMaterial {
  std::string name;
  double static_friction = 0.6;
  double dynamic_friction = 0.5;
  double restitution = 0.0;
  double rolling_friction_m = 0.0;
  double torsional_friction_m = 0.0;  ///< body-body spinning resistance (sim)
  TorsionPatch patch;                 ///< used when a finger of this material touches
};

// The primitives are sim's own (sim/shape.hpp), so a scene's shape reaches sim unchanged.
using SphereShape = sim::SphereSettings;
using BoxShape = sim::BoxSettings;
using CapsuleShape = sim::CapsuleSettings;
using HullShape = sim::ConvexHullSettings;
struct PlaneShape {  ///< static half-space z <= 0 of its frame (the table top)
  double half_size_m = 2.0;
};
/// A glTF 2.0 mesh: its triangles are touched; dynamics use their convex hull, or the convex
/// parts the scene lists.
struct MeshShape {
  std::string file;       ///< resolved path
  double scale = 1.0;
  std::vector<glm::dvec3> vertices_m;                ///< loaded, scaled, shape frame
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::vector<glm::dvec3>> convex_parts_m;  ///< empty: the hull of the vertices
  std::string convex_parts_file;  ///< resolved path of the parts' .json file, or empty (inline, none)
};
using SceneShape = std::variant<SphereShape, BoxShape, CapsuleShape, HullShape, PlaneShape, MeshShape>;

enum class Motion { static_body, dynamic, kinematic };

/// A keyframe of a kinematic object's path (or of an operator's trajectory).
struct PoseKeyframe {
  double time_s = 0.0;
  ScenePose pose;
};

struct KinematicPath {
  haptics::Interpolation interpolation = haptics::Interpolation::linear;
  bool loop = false;
  std::vector<PoseKeyframe> keyframes;
};

struct SceneObject {
  std::string name;
  SceneShape shape;
  Motion motion = Motion::dynamic;
  ScenePose pose;
  glm::dvec3 velocity_m_per_s{0.0};
  glm::dvec3 angular_velocity_rad_per_s{0.0};
  std::optional<double> mass_kg;
  double density_kg_per_m3 = 1000.0;
  std::uint32_t material = 0;  ///< index into SceneDescription::materials
  std::array<double, 3> colour{0.7, 0.7, 0.7};
  KinematicPath path;  ///< kinematic objects only
};

/// How a device's frame sits in the world: x_world = offset_m + scale * orientation * x_device,
/// F_device = force_scale * orientation^-1 * F_world.
struct DeviceMap {
  double scale = 1.0;
  glm::dquat orientation{1.0, 0.0, 0.0, 0.0};
  glm::dvec3 offset_m{0.0};
  double force_scale = 1.0;
  int clutch_button = -1;  ///< while held, moving the device does not move its world point
};

struct OperatorImpedance {
  double mass_kg = 0.05;
  double stiffness_n_per_m = 200.0;
  double damping_ns_per_m = 2.0;
};

/// A fingertip keyframe in the device frame.
struct FingertipKeyframe {
  double time_s = 0.0;
  glm::dvec3 position_m{0.0};
  std::uint32_t buttons = 0;  ///< held from this keyframe to the next
};

/// A keyframed fingertip path in the device frame (haptics::Trajectory's form): a built-in
/// one, a file, or keyframes written in the scene.
struct TrajectoryDescription {
  std::string builtin;  ///< a built-in name, or empty
  std::string file;     ///< the .json or .csv trajectory file the keyframes were read from, or empty
  std::vector<FingertipKeyframe> keyframes;  ///< inline or read from `file` by the loader
  bool minimum_jerk = false;
  bool loop = false;
};

struct DeviceDescription {
  std::string where;    ///< "file: /fingers/0/device", for messages when the device is made
  std::string backend;  ///< scripted, operator, replay, falcon, spacemouse, ...
  int index = -1;       ///< -1: the next free index of this backend, in finger order
  std::vector<std::pair<std::string, std::string>> options;
  TrajectoryDescription trajectory;  ///< scripted and operator
  OperatorImpedance impedance;       ///< operator
  DeviceMap map;
};

/// One frame of a tracked-hand recording's wrist joint (OpenXR axes) in its tracking space.
struct TrackedWristKey {
  double time_s = 0.0;
  glm::dvec3 position_m{0.0};
  glm::dquat orientation{1.0, 0.0, 0.0, 0.0};
};

/// "wrist_from": {"tracked_hand": FILE, "map": {...}}: the palm set each tick from a recording's
/// wrist joint, mapped into the world as a device's point is (the map of the tracked fingers);
/// or {"device": {...}}: from one more device's sample each tick (scenes/session/device_wrist.hpp).
struct WristFromDescription {
  std::string file;                   ///< the recording, resolved in the scene's folder
  std::vector<TrackedWristKey> keys;  ///< its wrist joint, one per frame, times increasing
  DeviceMap map;                      ///< scale, orientation, offset_m (force_scale unused)
  /// the wrist device (falcon, spacemouse; scripted or replay for tests): its map puts the point
  /// into the world, `keys` and `file` are then empty
  std::optional<DeviceDescription> device;
};

struct HandDescription {
  enum class Side { right, left } side = Side::left;
  int synergies = 3;
  double scale = 1.0;                ///< every bone length times this
  double thumb_distal_m = 0.022;     ///< dp_T; the other lengths follow Table 1's ratios
  double index_distal_m = 0.019;     ///< dp_I; middle, ring and pinky follow it
  // controller gains (avatar::ControllerGains); defaults there
  std::optional<double> spring_n_per_m, synergy_gain_rad_per_n_m, damping_m2_per_rad2,
      posture_stiffness_n_m_per_rad, wrist_gain_m_per_n, max_stretch_m;
  // wrist rotation ("hand": {"wrist": {...}}, avatar::ControllerGains); defaults there
  std::optional<double> wrist_rotation_gain_rad_per_n_m, wrist_rotation_stiffness_n_m_per_rad;
  std::optional<double> wrist_flexion_deg, wrist_deviation_deg, wrist_twist_min_deg, wrist_twist_max_deg;
  std::vector<double> start_z;  ///< empty: the mean posture
  ScenePose wrist;              ///< palm frame in the world at the start
  /// "contact": "whole": every segment touches (scenes/hand/whole_hand.hpp), the joints compliant
  /// about the synergies' posture; "fingertips" (the default): only the haptic fingertips do.
  bool whole_hand_contact = false;
  double joint_stiffness_n_m_per_rad = 0.5;  ///< K_q of the soft-synergy hand, every joint
  double segment_force_limit_n = 20.0;       ///< the most one segment contact pushes
  double segment_friction = 0.6;             ///< Coulomb mu at the segments (scenes::kDefaultSegmentFriction)
  /// The palm driven each tick from outside (scenes/session/tracked_wrist.hpp); none: eq. 5.
  std::optional<WristFromDescription> wrist_from;
  double synergy_reaction_gain = 0.01;       ///< k_c, the joints' reaction into z (avatar/synergy_reaction.hpp)
};

struct FingerDescription {
  int finger = 0;  ///< avatar finger: 0 thumb, 1 index, 2 middle, 3 ring, 4 pinky
  double radius_m = 0.008;
  double stiffness_n_per_m = 1000.0;
  double damping_ns_per_m = 0.0;
  double hysteresis = 0.6;
  std::uint32_t material = 0;
  double torsional_stiffness_n_m_per_rad = 0.05;
  double torsional_damping_n_m_s_per_rad = 0.0;
  bool limit_curve = false;
  DeviceDescription device;
};

/// An external force and torque on an object over [start_s, end_s) (world frame; the force acts
/// at the object's centre of mass, or at `point_m` of the object's frame when given).
/// A keyframe of a scheduled force's magnitude: at time t_s (of the scene) the force and torque
/// are `scale` times their given values.
struct RampKey {
  double t_s = 0.0;
  double scale = 1.0;
};

struct ScheduledWrench {
  std::uint32_t object = 0;
  double start_s = 0.0;
  double end_s = 0.0;
  glm::dvec3 force_n{0.0};
  glm::dvec3 torque_n_m{0.0};
  std::optional<glm::dvec3> point_m;
  /// keyframed magnitude, times strictly increasing: linear between keys, the first key's scale
  /// before it and the last one's after it; empty: a constant scale of 1
  std::vector<RampKey> ramp;
};

struct Camera {
  bool given = false;
  glm::dvec3 position_m{0.3, -0.4, 0.3};
  glm::dvec3 target_m{0.0, 0.0, 0.05};
  glm::dvec3 up{0.0, 0.0, 1.0};
  double field_of_view_deg = 40.0;
};

/// A pair of objects whose contact is recorded (forces.csv's "<a>/<b>.<quantity>" columns),
/// by object index, in the order the scene names them.
struct RecordedContact {
  std::uint32_t a = 0, b = 0;
};

struct Outputs {
  int log_every = 1;          ///< forces.csv gets one row every this many ticks
  double frame_rate_hz = 30;  ///< rendered frames per simulated second
  std::vector<RecordedContact> contacts;  ///< object pairs whose contact forces are recorded
  /// objects whose grasp quality is recorded ("grasp_quality": ["ball"]), by index, in the
  /// scene's order of that list: kGraspQuantities columns each
  std::vector<std::uint32_t> grasp_quality;
  int grasp_quality_edges = 8;  ///< each friction cone linearised by this many edges (3 to 64)
  int grasp_quality_every = 1;  ///< evaluated every this many rows; the rows between repeat it
};

/// How the objects are simulated and felt ("simulation"; scenes/README.md): sim's solver and
/// its iterations, the speed below which friction is static, and how closely contact's
/// tessellation of a sphere or capsule follows its surface. Defaults: sim::WorldSettings' and
/// contact_settings_from_sim's.
struct SimulationSettings {
  sim::ContactSolver contact_solver = sim::WorldSettings{}.contact_solver;
  int velocity_iterations = sim::WorldSettings{}.velocity_iterations;  ///< rigid
  int position_iterations = sim::WorldSettings{}.position_iterations;  ///< rigid
  int substeps = sim::WorldSettings{}.substeps;                        ///< soft_step
  int soft_iterations = sim::WorldSettings{}.soft_iterations;          ///< soft_step, per sub-step
  int relax_iterations = sim::WorldSettings{}.relax_iterations;        ///< soft_step, per sub-step
  double static_friction_speed_m_per_s = sim::WorldSettings{}.static_friction_speed_m_per_s;
};

/// One line of `graspsim check`: a quantity against a bound.
struct Expectation {
  enum class Kind { quantity, friction_cone, held, slipped, no_penetration, grasp_quality } kind = Kind::quantity;
  /// slope / acceleration: of a least-squares line / parabola through the interval's values;
  /// difference: the value at to_s less the value at from_s
  enum class Statistic { at, min, max, mean, final, drift, slope, acceleration, difference } statistic = Statistic::at;
  std::string label;     ///< as written, for the report
  std::string quantity;  ///< a forces.csv column or a derived quantity
  glm::dvec3 axis{0.0, 0.0, 1.0};  ///< for rotation_about, or the axis a vector quantity is projected on
  bool project = false;            ///< a vector quantity projected on `axis` (a signed scalar)
  double from_s = 0.0, to_s = 0.0; ///< interval; at: from_s == to_s
  std::optional<double> at_least, at_most;
  std::string subject;  ///< finger or object name for the cone, held, slipped; "" = all
  double tolerance = 0.0;      ///< the cone's relative tolerance, or held/slipped/no_penetration's distance (m)
  double tolerance_rad = 0.0;  ///< held / slipped: the rotation bound (rad)
  double tolerance_n = 0.0;    ///< friction_cone: tangential forces up to this count as none (N)
  /// friction_cone: also the coupling force before contact clamped it to the cone (cone_excess_n)
  bool before_clamp = true;
  /// quantity: the scene turned about gravity by each of these angles gives the same measure,
  /// within `within` (empty: the scene as written only)
  std::vector<double> turned_about_gravity_rad;
  double within = 0.0;
};

struct SceneDescription {
  std::string file;  ///< where it was read from (messages)
  std::string name;
  std::string description;
  glm::dvec3 gravity_m_per_s2{0.0, 0.0, -9.81};
  double time_step_s = 1e-3;
  double duration_s = 5.0;
  std::vector<SceneMaterial> materials;
  std::vector<SceneObject> objects;
  std::optional<HandDescription> hand;
  std::vector<FingerDescription> fingers;
  std::vector<ScheduledWrench> wrenches;
  Camera camera;
  Outputs outputs;
  SimulationSettings simulation;
  std::vector<Expectation> expectations;
  /// The session's hash at the end of the run that `graspsim check` expects (expect_hash.hpp).
  std::optional<std::uint64_t> expect_hash;
};

}  // namespace graspsim::scenes
