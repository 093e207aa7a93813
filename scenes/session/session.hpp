#pragma once
// The session: a scene compiled once into a constant SessionModel (shapes, hulls, BVHs, the
// hand) and the mutable SessionState that the combined 1 kHz tick (docs/architecture.md) changes:
//   input -> contact -> avatar -> sim -> output -> publish   (session_tick.cpp)
// The tick allocates nothing, takes no lock, touches no file; the state can be hashed, saved and
// restored at any tick.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "avatar/controller.hpp"
#include "avatar/hand_mesh.hpp"
#include "contact/contact_state.hpp"
#include "contact/sim_bridge.hpp"
#include "haptics/device.hpp"
#include "scenes/hand/whole_hand.hpp"
#include "scenes/session/recording.hpp"
#include "scenes/session/device_wrist.hpp"
#include "scenes/session/tracked_wrist.hpp"
#include "scenes/format/scene.hpp"
#include "sim/sim.hpp"

namespace graspsim::scenes {

/// Where the compiler finds the project's data (the hand synergies).
struct CompileOptions {
  std::string data_dir;
};

/// A haptic finger as the tick reads it: the avatar finger it drives and its device's map.
struct SessionFinger {
  avatar::Finger finger = avatar::Finger::thumb;
  DeviceMap map;
  /// A glove's finger with a wrist device: its point is a fingertip in the palm's frame, mapped
  /// by this tick's palm (point_in_palm, the map's scale kept) instead of the map's offset and turn.
  bool in_palm = false;
};

/// A kinematic object's path, by the sim body it moves.
struct KinematicDrive {
  sim::BodyId body = 0;
  KinematicPath path;
};


/// A dynamic object whose fastest point (|v| + |w| times its bounding radius) moves faster than
/// this has diverged: nothing a hand grasps or throws moves at 100 m/s. A scene that starts an
/// object faster gets twice its start speed on top (SessionModel::diverged_speed_m_per_s).
inline constexpr double kDivergedSpeed = 100.0;

/// One piece of a ramp: scale(t) = scale + slope (t - start_s) from start_s to end_s.
struct RampSegment {
  double start_s = 0.0, end_s = 0.0;
  double scale = 1.0, slope = 0.0;
};

/// A scheduled force and torque compiled for the tick: its keyframed magnitude as segments.
struct WrenchDrive {
  ScheduledWrench wrench;          ///< its `ramp` is left empty: the tick reads `segments`
  std::vector<RampSegment> segments;  ///< sorted by start; empty: a constant scale of 1
  /// The scale at time t: the segment holding t, the first one's start before it, the last
  /// one's end after it. No allocation.
  double scale_at(double t_s) const;
};

/// An object whose grasp quality is recorded (grasp_columns.hpp).
struct GradedObject {
  std::uint32_t object = 0;           ///< scene object index (= sim body)
  glm::dvec3 centre_in_shape_m{0.0};  ///< its centre of mass in its shape frame (the row's pose)
  double bounding_radius_m = 1.0;     ///< rho: the farthest vertex of its mesh from the centre of mass
};
struct GraspObjects {
  std::vector<GradedObject> objects;  ///< in "grasp_quality"'s order
  std::size_t first_column = 0;      ///< kGraspQuantities columns each, from here
  int cone_edges = 8;
  int every = 1;
};

/// Everything constant about a session. Build it with compile_session. The tick reads only the
/// compiled parts (sim, contact, hand, fingers, paths, wrenches); `scene` is kept for what comes
/// before and after the ticks (making the devices, the outputs, the expectations).
struct SessionModel {
  SceneDescription scene;
  std::vector<SessionFinger> fingers;         ///< in column order, one per haptic finger
  std::vector<KinematicDrive> kinematic;      ///< the kinematic objects' paths
  std::vector<WrenchDrive> wrenches;          ///< scheduled forces and torques, by object index
  std::size_t object_count = 0;               ///< objects, one sim body each, in scene order
  sim::Model sim;
  std::unique_ptr<contact::ContactModel> contact;
  std::optional<avatar::HandModel> hand;
  std::optional<avatar::HandMesh> hand_mesh;       ///< the skinned hand fitted to `hand` (drawn)
  avatar::HandState hand_start;                      ///< the posture and wrist the run starts from
  std::optional<WholeHandModel> whole_hand;          ///< "contact": "whole": the segments' shapes and the soft hand
  std::size_t segment_columns = 0;                   ///< first column of the hand segments' block
  std::optional<WristTrack> wrist_track;             ///< "wrist_from": the palm set each tick (tracked_wrist.hpp)
  /// "wrist_from": {"device"}: the palm from one more device, after the fingers' (device_wrist.hpp)
  std::optional<WristDevice> wrist_device;
  double dt_s = 1e-3;
  std::uint64_t ticks = 0;                 ///< the run's length: duration / dt
  std::vector<std::string> column_names;   ///< of the recording (quantities.hpp)
  std::size_t object_columns = 0;          ///< first column of the objects' block
  std::size_t contact_columns = 0;         ///< first column of the recorded contacts' block
  /// the recorded contacts' sim body pairs, the lower id first (sim's manifold order), in the
  /// scene's order: kContactQuantities columns each
  std::vector<RecordedContact> recorded_contacts;
  GraspObjects grasp;  ///< the objects whose grasp quality the writer records (none: no columns)
  /// kDivergedSpeed plus twice the fastest start speed of a dynamic object (a fault beyond it)
  double diverged_speed_m_per_s = kDivergedSpeed;
  /// The devices the tick reads and writes: one per haptic finger, then the wrist device's.
  std::size_t devices() const { return fingers.size() + (wrist_device ? 1 : 0); }
};

/// Why the tick stopped feeling: the inputs contact refused (a NaN device point), a body that
/// diverged. The tick then sends zero force and asks the loop to stop.
enum class SessionStatus {
  ok,
  contact_refused_input,
  hand_refused_input,
  sim_refused_step,
  kinematic_refused_pose,
  body_diverged,  ///< a dynamic object's fastest point beyond SessionModel::diverged_speed_m_per_s
  wrong_span_sizes,  ///< fewer samples or commands than devices (model.devices()): nothing was read or written
  wrist_refused_input,  ///< the wrist device's sample is not finite (its point or rotation): the palm kept its last pose
};


/// One finger's clutch: while its button is held the device moves without moving its world
/// point; the offset it gathered stays after release (the workspace is re-centred).
struct Clutch {
  bool held = false;
  glm::dvec3 frozen_m{0.0};
  glm::dvec3 offset_m{0.0};
};

/// The object that diverged (SessionStatus::body_diverged): which, how fast its fastest point
/// moved (m/s), at which tick.
struct DivergedBody {
  std::uint32_t object = 0;
  double speed_m_per_s = 0.0;
  std::uint64_t tick = 0;
};

/// Everything the tick changes.
struct SessionState {
  explicit SessionState(const SessionModel& model);
  /// A copy is a save of the whole session at a tick; assigning it back restores it, and the run
  /// goes on to the same bits. Copying into a state of the same model allocates nothing.
  SessionState(const SessionState& other);
  SessionState& operator=(const SessionState& other);

  std::uint64_t tick = 0;
  sim::State sim;
  contact::ContactState contact;
  contact::SimContact bridge;
  avatar::HandState hand;
  std::optional<WholeHandState> whole_hand;  ///< with whole-hand contact: the shown, compliant posture and its contacts
  std::vector<glm::dvec3> device_points_m;  ///< this tick's, world, one per haptic finger
  /// this tick's palm from the wrist device (read_inputs; set on the hand by follow_with_hand)
  avatar::Pose wrist_palm;
  /// Each object's body pose (centre of mass frame) at the tick's start, read from sim once a
  /// tick: contact touches these, and the recording's object block is their shape frames.
  std::vector<sim::Pose> body_poses;
  std::vector<Clutch> clutches;  ///< one per device (model.devices()): the wrist device's last
  sim::StepReport last_step;  ///< what sim's last step said
  SessionStatus status = SessionStatus::ok;
  /// What the refusing module said, for explain_status (not hashed: it follows from the rest).
  struct Refusal {
    avatar::UpdateStatus hand = avatar::UpdateStatus::ok;
    sim::MoveStatus move = sim::MoveStatus::ok;
    sim::BodyId body = 0;  ///< the kinematic body whose target was refused
    sim::Pose pose;        ///< and that target
  } refusal;
  DivergedBody diverged;  ///< for body_diverged
};

/// Where a kinematic object's path puts its frame at time t (linear or minimum-jerk between
/// keyframes, orientations by slerp; before the first keyframe at the first, after the last at
/// the last, or around again when it loops).
ScenePose pose_on_path(const KinematicPath& path, double t_s);

/// The most triangles contact may touch, summed over the objects (about 120 bytes each in the
/// meshes and BVHs: some 1 GB); compile_session refuses a scene past it.
inline constexpr std::size_t kMaxContactTriangles = 8'000'000;
/// Columns of the recording: t_s, 24 per haptic finger, 7 per object, 3 per recorded contact,
/// 3 per graded object (grasp quality), 9 per hand segment with whole-hand contact.
std::size_t recording_columns(const SceneDescription& scene);
/// The bytes the recording of the whole run takes (its row file: ticks x columns doubles).
double recording_bytes(const SceneDescription& scene);
/// The most bytes forces.csv takes for a number: the longest shortest-exact double
/// ("-2.2250738585072014e-308") and its comma.
inline constexpr std::size_t kCsvNumberBytes = 25;
/// The most bytes forces.csv of the whole run takes, writing every `every`th row.
double forces_csv_bytes(const SceneDescription& scene, int every);
/// Refuses (SceneError naming the limit and the estimate) a scene whose contact triangles would
/// pass kMaxContactTriangles; session_budget.cpp.
void check_scene_cost(const SceneDescription& scene);

/// Compiles a scene: sim bodies (CGAL hulls), contact meshes and BVHs, the hand. Throws
/// SceneError naming the scene file and the object or finger when a part cannot be built.
std::unique_ptr<SessionModel> compile_session(SceneDescription scene, const CompileOptions& options);

/// The combined tick (docs/architecture.md): one device sample per haptic finger in, one command per
/// finger's device out (in its frame), one row of `recording` and a snapshot out; with a wrist
/// device (device_wrist.hpp) one more of each after the fingers' (its command always zero).
SessionStatus tick(const SessionModel& model, SessionState& state, std::span<const haptics::DeviceSample> samples_in,
                   std::span<haptics::DeviceCommand> commands_out, Recording& recording, SnapshotBuffer& snapshots);

/// Why the tick refused its inputs, in words naming the finger or object (allocates: call it
/// after a tick returned a status other than ok).
std::string explain_status(const SessionModel& model, const SessionState& state);

/// Back to the scene's start: objects, hand, clutches and the tick count as compiled. The proxies
/// restart where they are, as if just placed (contact's forget_motion): the objects' jump pushes
/// and carries nothing, so a finger resting on an object is released, not dragged along with it.
/// Allocates (outside the tick).
void reset_session(const SessionModel& model, SessionState& state);

/// FNV-1a over the whole state: sim's, contact's, the hand's and the session's own.
std::uint64_t hash_session(const SessionState& state);

/// An empty recording in memory with the model's columns and room for the whole run (tests and
/// tools driving tick() themselves; run_scene streams its recording to disk instead).
Recording make_recording(const SessionModel& model);
/// A snapshot buffer sized for the model.
void size_snapshots(const SessionModel& model, SnapshotBuffer& snapshots);

}  // namespace graspsim::scenes
