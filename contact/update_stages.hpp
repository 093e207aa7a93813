#pragma once
// The stages of contact::update, in the order update() calls them (internal header). Each says
// what it reads and writes, as sim/stages.hpp does.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

#include "contact/contact_state.hpp"

namespace graspsim::contact {

/// Nearest distinct planes kept per pass of the move.
inline constexpr std::size_t kMaxConstraints = 8;

/// A plane the proxy sphere touches: the unit normal (world, from the surface towards the proxy
/// centre), its body and triangle, and the distance from the centre to the triangle.
struct Constraint {
  glm::dvec3 normal{0.0};
  std::uint32_t body = kNoBody;
  std::uint32_t triangle = 0;
  double distance_m = 0.0;
  /// Where this plane's share of the reaction acts (world): on its body's crease or corner when
  /// the proxy rests on several of its faces, else the tangent point.
  glm::dvec3 point{0.0};
};

/// The planes of one pass; normals repeats items' normals for the cone projection.
struct ConstraintSet {
  std::array<Constraint, kMaxConstraints> items;
  std::array<glm::dvec3, kMaxConstraints> normals;
  std::size_t count = 0;
};

/// Where the move left the proxy (world): its centre, the frictionless goal g, the contact normal
/// (from g's force, g - x_d), the depth |g - x_d| and the touched body.
struct ProxyOutcome {
  glm::dvec3 position{0.0};
  glm::dvec3 goal{0.0};
  glm::dvec3 normal{0.0};
  double depth_m = 0.0;
  bool in_contact = false;
  std::uint32_t body = kNoBody;
  glm::dvec3 contact_point{0.0};  ///< the touched body's point of application (Constraint::point)
  int active_count = 0;
  std::array<glm::dvec3, ProxyRecord::kMaxPath> path;  // the first path_length hold the path
  int path_length = 0;
  void visit(const glm::dvec3& p) {
    if (path_length < ProxyRecord::kMaxPath) path[path_length++] = p;
  }
};

/// The time steps update() takes, in seconds: every rate a haptic loop or a regression scene runs
/// at, but not a step in milliseconds (1.0: damping 1000 times too weak) or a denormal one.
inline constexpr double kMinTimeStep = 1e-6, kMaxTimeStep = 0.1;

/// What is wrong with an update's inputs, if anything: the first problem found, and which body
/// or finger it is in. Plain values, so update() checks every tick without allocating;
/// explain_bad_input() turns it into words.
struct InputProblem {
  enum class Kind {
    none, state_model, pose_count, device_count, wrench_count, response_count, time_step, position, orientation, device
  };
  Kind kind = Kind::none;
  std::size_t index = 0;
};

/// Reads every input; writes nothing. responses: none, or one per body.
InputProblem check_inputs(const ContactModel& model, std::span<const BodyPose> poses,
                          std::span<const glm::dvec3> devices, double dt_s, const ContactState& state,
                          std::span<const BodyWrench> wrenches, std::span<const BodyResponse> responses = {});

/// Writes state.last_poses (the scene's poses so far) and the scene's poses (poses_in, unit
/// quaternions).
void move_bodies(std::span<const BodyPose> poses_in, ContactState& state);

/// Reads the scene; writes proxy `finger`: placed at its device point xd if it was not, or, if
/// its start point lies inside or on a body, unplaced with a waiting record. Returns whether the
/// proxy takes part in this tick.
bool start_proxy(const ContactModel& model, std::size_t finger, const glm::dvec3& xd, ContactState& state);

/// Reads the proxy, the scene's poses and last poses; writes the scene's query scratch. Returns
/// where the proxy starts this tick (world): carried by the body it rides on, pushed by any other
/// that moved into it.
glm::dvec3 carry_proxy(const ContactModel& model, std::size_t finger, ContactState& state);

/// Reads the scene (writes its scratch), the proxy's last record and ps.slipping; writes
/// ps.slipping (the friction cone's state) and cs (the last pass's planes, with every face the
/// proxy rests on where it stops, and each plane's point of application). Moves the proxy from
/// start towards xd against every body, the friction cone deciding each contact pass's target.
ProxyOutcome move_proxy(const ContactModel& model, std::size_t finger, const glm::dvec3& start, const glm::dvec3& xd,
                        ProximityScene& scene, ProxyState& ps, ConstraintSet& cs);

/// Reads ps's last points and has_velocity; writes has_velocity and split's velocities (v_p,
/// v_d). The force to the device, k (x_p - x_d) + b (v_p - v_d).
glm::dvec3 couple(const FingerSettings& finger, const glm::dvec3& proxy, const glm::dvec3& xd, double dt_s,
                  ProxyState& ps, ReactionSplit& split);

/// Reads ps's last record and anchor; writes ps.record (points, force and its normal and
/// tangential parts, what the cone's clamp took off it, stick or slip). Returns whether the proxy
/// touched the same body last tick.
bool record_contact(const ProxyOutcome& o, const glm::dvec3& xd,
                    const glm::dvec3& force, double cone_excess_n, ProxyState& ps);

/// Reads the touched body's orientation; writes the proxy's torsion state and the record's
/// torsion fields. Zero torque and a fresh torsional proxy out of contact or on a new body.
void soft_finger(const ContactModel& model, std::size_t finger, const ProxyOutcome& o, bool was_on, double dt_s,
                 const ProximityScene& scene, ProxyState& ps);

/// Reads the planes; writes split's points and shares: where the reaction -F goes (split between
/// the touched bodies by how hard the device pushes into each one's planes).
void split_reaction(const ProxyOutcome& o, const glm::dvec3& xd, const ConstraintSet& cs,
                    const ProxyRecord& rec, ReactionSplit& split);

/// Reads the split and the record's force; adds the reaction -F at the split's points into
/// wrenches_out.
void add_reaction_forces(const ReactionSplit& split, const ProximityScene& scene, const ProxyRecord& rec,
                         std::span<BodyWrench> wrenches_out);

/// Reads the record; adds the torsional torque about the normal on the touched body into
/// wrenches_out.
void add_torsion(const ProxyRecord& rec, std::span<BodyWrench> wrenches_out);

/// Reads the records and splits of the fingers marked solved (writes their marks), the responses
/// and the explicit wrenches so far; writes those fingers' records (the force and its parts, solved
/// with their body's response, coupling_solve.cpp) and adds their reactions into wrenches_out.
void solve_couplings(const ContactModel& model, std::span<const BodyResponse> responses, double dt_s,
                     ContactState& state, std::span<BodyWrench> wrenches_out);

/// Whether a body answers the fingers' forces: responses given, its own finite, with a mass to
/// move (a static or kinematic body does not).
bool answers(std::span<const BodyResponse> responses, std::uint32_t body);

/// The record's force and its normal and tangential parts set to force.
void set_record_force(const glm::dvec3& force, ProxyRecord& rec);

/// Writes ps's position (in the touched body's frame, or world), anchor and last points.
void anchor_proxy(const ProxyOutcome& o, const glm::dvec3& xd, const ProximityScene& scene, ProxyState& ps);

}  // namespace graspsim::contact
