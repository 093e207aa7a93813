// The combined 1 kHz tick (docs/architecture.md): stages::run_stages (session_stages.hpp), one
// stage per line; the session state, its hash and the words for a refused input.
#include <cstdio>
#include <cstring>

#include "scenes/session/session.hpp"
#include "scenes/session/session_stages.hpp"
#include "sim/hash.hpp"

namespace graspsim::scenes {

SessionState::SessionState(const SessionModel& model)
    : sim(sim::make_state(model.sim)),
      contact(*model.contact),
      bridge(*model.contact),
      hand(model.hand_start),
      whole_hand(model.whole_hand ? std::optional<WholeHandState>(std::in_place, *model.whole_hand, model.sim, model.hand_start.q)
                                  : std::nullopt),
      device_points_m(model.fingers.size(), glm::dvec3(0.0)),
      body_poses(model.object_count),
      clutches(model.devices()) {}

SessionState::SessionState(const SessionState& other) : contact(other.contact), bridge(*other.contact.model) { *this = other; }

SessionState& SessionState::operator=(const SessionState& other) {
  // the bridge holds only this tick's scratch (poses, wrenches): it is not state
  tick = other.tick;
  sim = other.sim;
  contact = other.contact;
  hand = other.hand;
  whole_hand = other.whole_hand;
  device_points_m = other.device_points_m;
  wrist_palm = other.wrist_palm;
  body_poses = other.body_poses;
  clutches = other.clutches;
  last_step = other.last_step;
  status = other.status;
  refusal = other.refusal;
  diverged = other.diverged;
  return *this;
}

void reset_session(const SessionModel& model, SessionState& state) {
  const SessionState start(model);
  state.tick = start.tick;
  state.sim = start.sim;
  state.hand = start.hand;
  state.whole_hand = start.whole_hand;
  state.clutches = start.clutches;
  state.last_step = start.last_step;
  state.status = SessionStatus::ok;
  state.refusal = {};
  state.diverged = {};
  state.contact.forget_motion();
}

SessionStatus tick(const SessionModel& model, SessionState& state, std::span<const haptics::DeviceSample> samples_in,
                   std::span<haptics::DeviceCommand> commands_out, Recording& recording, SnapshotBuffer& snapshots) {
  return stages::run_stages(model, state, samples_in, commands_out, recording, snapshots, [](std::size_t) {});
}

std::string explain_status(const SessionModel& model, const SessionState& state) {
  switch (state.status) {
    case SessionStatus::ok:
      return "";
    case SessionStatus::contact_refused_input:
      return state.bridge.explain_bad_input(state.sim, state.device_points_m, model.dt_s, state.contact);
    case SessionStatus::hand_refused_input:
      return "the hand controller refused its targets (" + std::string(avatar::to_string(state.refusal.hand)) + "): " +
             avatar::explain(state.refusal.hand, *model.hand, stages::hand_targets(model, state), state.hand) +
             "; zero force was sent";
    case SessionStatus::sim_refused_step:
      return "the simulation refused to step: " + sim::explain(model.sim, state.sim, state.last_step) + "; zero force was sent";
    case SessionStatus::wrong_span_sizes:
      return "tick() was given fewer samples or commands than the scene's " + std::to_string(model.devices()) +
             " devices (one of each per haptic finger, in the scene's finger order" +
             std::string(model.wrist_device ? ", then the wrist device's" : "") + "); nothing was sent";
    case SessionStatus::wrist_refused_input: {
      const DeviceDescription& d = *model.scene.hand->wrist_from->device;
      std::string name = d.backend;
      if (d.index >= 0) name += ':' + std::to_string(d.index);
      std::string out = "the wrist device (" + name + ", " + d.where;
      out += ") gave a sample that is not finite (its point or rotation is NaN or infinite) at tick ";
      out += std::to_string(state.tick - 1);
      out += "; zero force was sent. Check its connection, or the samples given to tick() (the wrist's row is the last)";
      return out;
    }
    case SessionStatus::kinematic_refused_pose:
      return "the path of kinematic object '" + model.scene.objects[state.refusal.body].name +
             "' gave a pose sim refused: " + sim::explain_move(model.sim, state.refusal.body, state.refusal.pose, state.refusal.move) +
             "; zero force was sent";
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
  // the compliant posture is state only with whole-hand contact (other hashes stay as they were)
  if (state.whole_hand) {
    h.bytes(state.whole_hand->q.data(), sizeof(double) * avatar::kJointCount);
    // and the friction's stick anchors, which the next tick's forces depend on
    const FrictionAnchors& a = state.whole_hand->anchors;
    h.value_of(a.count);
    for (int k = 0; k < a.count; ++k) {
      const FrictionAnchors::Anchor& x = a.anchors[static_cast<std::size_t>(k)];
      h.value_of(x.part);
      h.value_of(x.body);
      h.bytes(&x.in_body_m.x, sizeof(double) * 3);
    }
  }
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
