#pragma once
// The mutable contact state: every proxy and the instanced proximity scene. The update writes
// it in place; it allocates everything here, once.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "contact/contact_model.hpp"
#include "contact/coupling.hpp"
#include "contact/proximity.hpp"

namespace graspsim::contact {

/// What one proxy did this tick: what regression scenes check. World frame, SI.
struct ProxyRecord {
  glm::dvec3 device_point_m{0.0};      ///< where the device put its point this tick
  glm::dvec3 proxy_point_m{0.0};       ///< the proxy sphere's centre
  glm::dvec3 contact_point_m{0.0};     ///< on the touched surface (= proxy point for r = 0)
  glm::dvec3 normal{0.0};              ///< contact normal, from the surface towards the proxy
  /// to the device: k (x_p - x_d) + b (v_p - v_d); on a body that answers (update() given its
  /// response), with x_p and v_p at the end of the coming step (contact/README.md, "Coupling")
  glm::dvec3 force_n{0.0};
  double normal_force_n = 0.0;         ///< force . normal
  glm::dvec3 tangential_force_n{0.0};  ///< force - normal part
  /// How far the coupling force was outside the friction cone before the cone's clamp (N):
  /// max(0, |F_t| - mu max(F_n, 0)) of the unclamped force, mu the clamp's (mu_d while sliding).
  /// The force above is the clamped one; this says what the clamp took off (a check's measure).
  double cone_excess_n = 0.0;
  std::uint32_t body = kNoBody;        ///< the touched body (the one the proxy rides on)
  bool in_contact = false;             ///< the proxy touches a surface the device pushes into
  bool slipping = false;               ///< the friction cone slides (Harwin & Melder)
  bool torsion_slipping = false;       ///< the soft finger's torsional proxy slides
  double torsion_torque_n_m = 0.0;     ///< about `normal`, on the touched body
  int constraint_count = 0;            ///< active planes (0 to 3)
  /// The proxy is not placed yet: its point lies inside `body` (a closed mesh), or so near a
  /// surface that it would overlap it or that the inside test cannot tell (`body` is then the
  /// nearest such body): a proxy there would be trapped. Nothing is felt; it is placed at the
  /// first device point that is clear.
  bool waiting_outside = false;
  /// The proxy centre at the start of the tick and after each straight sub-move (world), in
  /// path[0 .. path_length): every piece was a swept-sphere move, so a test can check the whole
  /// path, not just its ends.
  static constexpr int kMaxPath = 16;
  std::array<glm::dvec3, kMaxPath> path{};  ///< see kMaxPath
  int path_length = 0;                      ///< see kMaxPath
};

/// One proxy between ticks. The position is in the anchor body's frame (world if none), so a
/// proxy resting on a moving body moves with it (CHAI3D's dynamic proxy).
struct ProxyState {
  glm::dvec3 position_m{0.0};           ///< in the anchor body's frame, or world
  std::uint32_t anchor_body = kNoBody;  ///< the body it rests on, or kNoBody
  bool placed = false;                  ///< false until an update puts it at its device point
  /// false from a placement to the first update after it: there is no device velocity to damp yet
  bool has_velocity = false;
  bool slipping = false;                ///< the friction cone's state
  glm::dvec3 last_proxy_world_m{0.0};   ///< the proxy centre at the last update (world)
  glm::dvec3 last_device_m{0.0};        ///< the device point at the last update
  double torsion_proxy_rad = 0.0;       ///< the soft finger's torsional proxy angle theta_p
  double torsion_relative_rad = 0.0;    ///< the touched body's twist about n relative to the finger
  bool torsion_slipping = false;        ///< the torsional proxy's state
  double torsion_rate_rad_per_s = 0.0;  ///< the touched body's twist rate about n at the last update
  glm::dquat last_anchor_orientation{1.0, 0.0, 0.0, 0.0};  ///< the touched body's, at the last update
  ProxyRecord record;                   ///< what the last update did
};

/// Result of an update. Anything but ok leaves the proxies and their records as they were and
/// adds nothing to the wrenches; explain_bad_input() says why.
enum class ContactStatus {
  ok,         ///< the tick ran
  bad_input,  ///< refused: a state of another model, a wrong span size, a bad time step or a non-finite input
};

/// The mutable contact state of one ContactModel: every proxy and the instanced proximity scene.
/// A copy is a save: it shares the model (meshes, BVHs) and copies what a tick changes (the
/// proxies, the poses, the per-proxy caches); copying into a state of the same model allocates
/// nothing, and the copy continues bit for bit as the original would.
class ContactState {
 public:
  /// Sized for the model: one proxy per finger, none placed yet.
  explicit ContactState(const ContactModel& model);

  std::vector<ProxyState> proxies;  ///< one per finger, in finger order
  /// The bodies at the last update's poses (unit quaternions) and the queries' scratch. Those
  /// poses are hashed: the next update compares its own with them, to tell which bodies moved
  /// into a proxy.
  ProximityScene scene;
  /// The model this state was made for: update() refuses any other.
  const ContactModel* model = nullptr;
  /// During an update, the poses of the update before (scratch, sized once).
  std::vector<BodyPose> last_poses;
  bool have_last_poses = false;  ///< false before the first update and after forget_motion()
  /// During an update, the reactions' splits and the coupling solve's linear equations (scratch).
  CouplingScratch coupling;
  /// Per body, what the last update's coupling solve predicted (hashed: the next solve reads it).
  std::vector<BodyPrediction> predictions;

  /// Puts proxy i at a world point with no contact. A point inside a body or too near a surface
  /// is not kept: the next update() waits, and places it at the first device point that is clear
  /// (ProxyRecord::waiting_outside).
  void place_proxy(std::size_t i, const glm::dvec3& world_point_m);
  /// The next update() takes its poses as a jump (a reset, a restored state, a respawn), not as
  /// motion: no body is swept against the proxies on the way, and every proxy starts again at
  /// its last world point as if placed there (no velocity across the jump, no contact, and it
  /// waits if the jump left it inside or on a body). A reset releases every finger.
  void forget_motion();
  /// 64-bit FNV-1a (sim/hash.hpp) over everything the next update reads: every proxy's state
  /// (and of its last record, whether it touched and along which normal) and the scene's poses.
  /// Equal states hash equal.
  std::uint64_t hash() const;

  /// The state as bytes that another process restores (contact_state_bytes.cpp): the proxies,
  /// the scene's poses and per-proxy caches, the predictions, bit for bit, appended to `out`, so
  /// that a state restored from them continues as this one would. Native little-endian doubles.
  void append_bytes(std::vector<std::uint8_t>& out) const;
  /// Puts back bytes append_bytes() wrote, into a state of a model with as many fingers and
  /// bodies; throws std::invalid_argument saying what does not fit, the state left as it was.
  void restore_bytes(std::span<const std::uint8_t> bytes);
};

/// The 1 kHz contact stage (docs/architecture.md, stage 3). Moves the instances to poses_in, moves every
/// proxy towards its device point (device_points_in[i] for finger i) against all bodies with
/// friction, writes the records and adds each reaction wrench into wrenches_out (one per body;
/// the caller zeroes it). Allocates nothing.
ContactStatus update(const ContactModel& model, std::span<const BodyPose> poses_in,
                     std::span<const glm::dvec3> device_points_in, double dt_s, ContactState& state,
                     std::span<BodyWrench> wrenches_out);

/// The same, with each body's response over the coming step (one per body, in body order;
/// SimContact reads them from sim): the couplings of the fingers on a body that answers are
/// solved with its response (implicitly), so that a light body, a stiff coupling or a strong
/// damper stays stable; the fingers on a body that does not answer (zero inverse mass) are
/// coupled as update() above does. An empty span is that update(); a non-finite response is
/// taken as a body that does not answer.
ContactStatus update(const ContactModel& model, std::span<const BodyPose> poses_in,
                     std::span<const BodyResponse> responses_in, std::span<const glm::dvec3> device_points_in,
                     double dt_s, ContactState& state, std::span<BodyWrench> wrenches_out);

/// Why update() would refuse these inputs (bad_input), in words that name the body, finger or
/// argument and what to do; empty if it would take them. Allocates: call it after a refusal,
/// outside the tick.
std::string explain_bad_input(const ContactModel& model, std::span<const BodyPose> poses_in,
                              std::span<const glm::dvec3> device_points_in, double dt_s, const ContactState& state,
                              std::span<const BodyWrench> wrenches_out, std::span<const BodyResponse> responses_in = {});

}  // namespace graspsim::contact
