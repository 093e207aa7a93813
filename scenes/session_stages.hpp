#pragma once
// The stages of the combined tick, in the order tick() calls them (internal header). Each says
// what it reads and writes; none allocates.
#include <span>

#include "haptics/device.hpp"
#include "scenes/recording.hpp"
#include "scenes/session.hpp"

namespace graspsim::scenes::stages {

/// How fast a body's fastest point can move: |v| + |w| times the reach of its bounds from its
/// centre of mass.
double fastest_point_speed(const sim::Body& body, const glm::dvec3& v, const glm::dvec3& w);

/// Reads the device samples, the device maps and sim's poses; writes the world device points,
/// the clutches, and the poses as this tick sees them (the recording's object block).
void read_inputs(const SessionModel& model, std::span<const haptics::DeviceSample> samples, SessionState& state);
/// Reads the kinematic paths and the force schedule at this tick's time; writes sim's kinematic
/// targets and external wrenches. False if sim refused a kinematic pose.
bool drive_objects(const SessionModel& model, SessionState& state);
/// Reads sim's poses and the device points; writes the proxies and their records, and adds
/// their reactions to sim's external wrenches. False if contact refused the inputs.
bool touch_objects(const SessionModel& model, SessionState& state);
/// Reads the proxies; writes the hand (synergies, joint angles, wrist). False if the controller
/// refused its targets.
bool follow_with_hand(const SessionModel& model, SessionState& state);
/// Writes sim's bodies: one step under gravity, body contacts and the reactions. False if the
/// step refused a body's pose or had to stop a body whose motion went non-finite.
bool step_objects(const SessionModel& model, SessionState& state);
/// Reads sim's velocities; writes the fault's object and speed. False if a dynamic object's
/// fastest point moves faster than model.diverged_speed_m_per_s (or not finitely): it diverged.
bool check_objects(const SessionModel& model, SessionState& state);
/// Reads the proxies' forces; writes one command per finger's device, in the device's frame.
void write_outputs(const SessionModel& model, const SessionState& state, std::span<haptics::DeviceCommand> commands);
/// Reads the whole state; writes the tick's row of the recording and the newest snapshot.
void publish(const SessionModel& model, const SessionState& state, Recording& recording, SnapshotBuffer& snapshots);

}  // namespace graspsim::scenes::stages
