#pragma once
// The stages of the combined tick, in the order tick() calls them (internal header). Each says
// what it reads and writes; none allocates.
#include <cstddef>
#include <span>

#include "haptics/device.hpp"
#include "scenes/session/recording.hpp"
#include "scenes/session/session.hpp"

namespace graspsim::scenes::stages {

/// How fast a body's fastest point can move: |v| + |w| times the reach of its bounds from its
/// centre of mass.
double fastest_point_speed(const sim::Body& body, const glm::dvec3& v, const glm::dvec3& w);

/// Reads the device samples, the device maps and sim's poses; writes the world device points,
/// the clutches, the wrist device's palm, and the body poses as this tick sees them (read once:
/// contact touches them, publish records their shape frames).
/// False when the wrist device's sample is not finite: the palm then keeps its last pose (a
/// glove's tips stay finite) and the tick refuses it (SessionStatus::wrist_refused_input).
bool read_inputs(const SessionModel& model, std::span<const haptics::DeviceSample> samples, SessionState& state);
/// Reads the kinematic paths and the force schedule at this tick's time; writes sim's kinematic
/// targets and external wrenches. False if sim refused a kinematic pose.
bool drive_objects(const SessionModel& model, SessionState& state);
/// Reads the tick's body poses and the device points; writes the proxies and their records, and adds
/// their reactions to sim's external wrenches. False if contact refused the inputs.
bool touch_objects(const SessionModel& model, SessionState& state);
/// The avatar's targets: each haptic finger's proxy, in the world (the avatar turns them onto
/// its palm's axes).
avatar::FingerTargets hand_targets(const SessionModel& model, const SessionState& state);
/// Reads the proxies; writes the hand (synergies, joint angles, wrist). False if the controller
/// refused its targets.
bool follow_with_hand(const SessionModel& model, SessionState& state);
/// Writes sim's bodies: one step under gravity, body contacts and the reactions. False if the
/// step refused a body's pose or had to stop a body whose motion went non-finite.
bool step_objects(const SessionModel& model, SessionState& state);
/// Reads sim's velocities; writes the fault's object and speed. False if a dynamic object's
/// fastest point moves faster than model.diverged_speed_m_per_s (or not finitely): it diverged.
bool check_objects(const SessionModel& model, SessionState& state);
/// Reads the proxies' forces; writes one command per finger's device, in the device's frame, and
/// zero to the wrist device.
void write_outputs(const SessionModel& model, const SessionState& state, std::span<haptics::DeviceCommand> commands);
/// Reads the whole state (the proxies' records, the poses, sim's contacts of the recorded pairs);
/// writes the tick's row of the recording and the newest snapshot.
void publish(const SessionModel& model, const SessionState& state, Recording& recording, SnapshotBuffer& snapshots);

/// The one sequence of the tick's stages, for tick() and for graspsim bench's timed tick:
/// `at(k)` is called at each of the kStageBoundaries boundaries (0 before the input, 1 after
/// the objects are driven, then after contact, avatar, sim, output, and last after publish);
/// tick() passes a no-op, the benchmark a clock. The first refusal stays, and every stage after
/// it but publish is skipped.
inline constexpr std::size_t kStageBoundaries = 7;

template <class AtBoundary>
SessionStatus run_stages(const SessionModel& model, SessionState& state, std::span<const haptics::DeviceSample> samples_in,
                         std::span<haptics::DeviceCommand> commands_out, Recording& recording, SnapshotBuffer& snapshots,
                         AtBoundary&& at) {
  const auto ok = [&] { return state.status == SessionStatus::ok; };
  const auto fail = [&](SessionStatus why) {
    if (ok()) state.status = why;
  };
  // a caller's mistake, not a device's: nothing is read, written or published
  if (samples_in.size() < model.devices() || commands_out.size() < model.devices()) {
    fail(SessionStatus::wrong_span_sizes);
    return SessionStatus::wrong_span_sizes;
  }
  at(0);
  // 1. input: device samples into the world (maps, clutches); the poses this tick sees
  if (!read_inputs(model, samples_in, state)) fail(SessionStatus::wrist_refused_input);
  // kinematic objects along their paths, scheduled forces and torques on the others
  if (!drive_objects(model, state)) fail(SessionStatus::kinematic_refused_pose);
  at(1);
  // 2. contact: proxies against the objects, friction cone, soft finger; reactions into sim
  if (ok() && !touch_objects(model, state)) fail(SessionStatus::contact_refused_input);
  at(2);
  // 3. avatar: the haptic fingertips follow their proxies, the other fingers the synergies
  if (ok() && !follow_with_hand(model, state)) fail(SessionStatus::hand_refused_input);
  at(3);
  // 4. sim: one step under gravity, body contacts and the reactions
  if (ok() && !step_objects(model, state)) fail(SessionStatus::sim_refused_step);
  // a body that diverged is a fault, not a motion: zero force from this tick on
  if (ok() && !check_objects(model, state)) fail(SessionStatus::body_diverged);
  at(4);
  // 5. output: forces into each device's frame; zero once anything was refused
  if (ok()) {
    write_outputs(model, state, commands_out);
  } else {
    for (haptics::DeviceCommand& c : commands_out) c.force_n = glm::dvec3(0.0);
  }
  at(5);
  // 6. publish: the tick's row and the newest snapshot
  publish(model, state, recording, snapshots);
  state.tick += 1;
  at(6);
  return state.status;
}

}  // namespace graspsim::scenes::stages
