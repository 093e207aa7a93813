// The combined 1 kHz tick of DESIGN.md, one stage per line; the session state, its hash and the
// words for a refused input.
#include <cstdio>
#include <cstring>

#include "scenes/session.hpp"
#include "scenes/session_stages.hpp"
#include "sim/hash.hpp"

namespace graspsim::scenes {

SessionState::SessionState(const SessionModel& model)
    : sim(sim::make_state(model.sim)),
      contact(*model.contact),
      bridge(*model.contact),
      device_points_m(model.scene.fingers.size(), glm::dvec3(0.0)),
      object_poses(model.scene.objects.size()),
      clutches(model.scene.fingers.size()) {
  if (model.hand) {
    const HandDescription& h = *model.scene.hand;
    const glm::dvec3 w = glm::conjugate(model.palm_orientation) * h.wrist.position_m;
    hand = avatar::mean_state(*model.hand, w);
    if (!h.start_z.empty()) {
      for (int k = 0; k < model.hand->synergy_count; ++k) hand.z[k] = h.start_z[static_cast<std::size_t>(k)];
      hand.q = avatar::synergy_posture(*model.hand, hand.z);
    }
  }
}

namespace {

bool ok(const SessionState& state) { return state.status == SessionStatus::ok; }
// the first refusal stays: the session feels nothing more until it is reset
void fail(SessionState& state, SessionStatus why) {
  if (ok(state)) state.status = why;
}

}  // namespace

SessionState::SessionState(const SessionState& other) : contact(other.contact), bridge(*other.contact.model) { *this = other; }

SessionState& SessionState::operator=(const SessionState& other) {
  // the bridge holds only this tick's scratch (poses, wrenches): it is not state
  tick = other.tick;
  sim = other.sim;
  contact = other.contact;
  hand = other.hand;
  device_points_m = other.device_points_m;
  object_poses = other.object_poses;
  clutches = other.clutches;
  last_step = other.last_step;
  status = other.status;
  diverged = other.diverged;
  return *this;
}

void reset_session(const SessionModel& model, SessionState& state) {
  const SessionState start(model);
  state.tick = start.tick;
  state.sim = start.sim;
  state.hand = start.hand;
  state.clutches = start.clutches;
  state.last_step = start.last_step;
  state.status = SessionStatus::ok;
  state.diverged = {};
  state.contact.forget_motion();
}

SessionStatus tick(const SessionModel& model, SessionState& state, std::span<const haptics::DeviceSample> samples_in,
                   std::span<haptics::DeviceCommand> commands_out, Recording& recording, SnapshotBuffer& snapshots) {
  // 1. input: device samples into the world (maps, clutches); the poses this tick sees
  stages::read_inputs(model, samples_in, state);
  // kinematic objects along their paths, scheduled forces and torques on the others
  if (!stages::drive_objects(model, state)) fail(state, SessionStatus::kinematic_refused_pose);
  // 2. contact: proxies against the objects, friction cone, soft finger; reactions into sim
  if (ok(state) && !stages::touch_objects(model, state)) fail(state, SessionStatus::contact_refused_input);
  // 3. avatar: the haptic fingertips follow their proxies, the other fingers the synergies
  if (ok(state) && !stages::follow_with_hand(model, state)) fail(state, SessionStatus::hand_refused_input);
  // 4. sim: one step under gravity, body contacts and the reactions
  if (ok(state) && !stages::step_objects(model, state)) fail(state, SessionStatus::sim_refused_step);
  // a body that diverged is a fault, not a motion: zero force from this tick on
  if (ok(state) && !stages::check_objects(model, state)) fail(state, SessionStatus::body_diverged);
  // 5. output: forces into each device's frame; zero once anything was refused
  if (ok(state)) {
    stages::write_outputs(model, state, commands_out);
  } else {
    for (haptics::DeviceCommand& c : commands_out) c.force_n = glm::dvec3(0.0);
  }
  // 6. publish: the tick's row and the newest snapshot
  stages::publish(model, state, recording, snapshots);
  state.tick += 1;
  return state.status;
}

std::string explain_status(const SessionModel& model, const SessionState& state) {
  switch (state.status) {
    case SessionStatus::ok:
      return "";
    case SessionStatus::contact_refused_input:
      return state.bridge.explain_bad_input(state.sim, state.device_points_m, model.dt_s, state.contact);
    case SessionStatus::hand_refused_input:
      return "the hand controller refused its targets (a proxy position is not finite); zero force was sent";
    case SessionStatus::sim_refused_step:
      return "the simulation refused to step: " + sim::explain(model.sim, state.sim, state.last_step) + "; zero force was sent";
    case SessionStatus::kinematic_refused_pose:
      return "a kinematic object's path gave a pose sim refused (not finite); zero force was sent";
    case SessionStatus::body_diverged: {
      const std::size_t o = state.diverged.object;
      char speed[160];
      std::snprintf(speed, sizeof speed, "moved at %.6g m/s at tick %llu, beyond the %.6g m/s nothing in a grasp reaches",
                    state.diverged.speed_m_per_s, static_cast<unsigned long long>(state.diverged.tick), model.diverged_speed_m_per_s);
      return "object " + std::to_string(o) + " (\"" + model.scene.objects[o].name + "\") diverged: its fastest point " +
             speed + "; zero force was sent. Its motion blew up: check its mass and the forces on it (a scheduled " +
             "force, a finger's stiffness and damping), or give the scene a smaller time step";
    }
  }
  return "";
}

std::uint64_t hash_session(const SessionState& state) {
  sim::Fnv1a h;
  h.value_of(state.tick);
  h.value_of(sim::hash_state(state.sim));
  h.value_of(state.contact.hash());
  std::vector<std::uint8_t> hand;  // avatar knows nothing of sim's hash: it gives its bytes
  avatar::save_state(state.hand, hand);
  h.bytes(hand.data(), hand.size());
  for (const Clutch& c : state.clutches) {
    const unsigned char held = c.held;
    h.value_of(held);
    h.bytes(&c.frozen_m.x, sizeof(double) * 3);
    h.bytes(&c.offset_m.x, sizeof(double) * 3);
  }
  const auto status = static_cast<int>(state.status);
  h.value_of(status);
  if (state.status == SessionStatus::body_diverged) h.value_of(state.diverged.object);
  return h.value;
}

}  // namespace graspsim::scenes
