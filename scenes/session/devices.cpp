// A session's devices: the offline backends built from the scene's scripts (scripted, operator),
// the others by name through the registry, or every one replayed from a session log.
#include <algorithm>
#include <map>
#include <stdexcept>

#include "haptics/operator.hpp"
#include "haptics/replay.hpp"
#include "haptics/scripted.hpp"
#include "haptics/session_log.hpp"
#include "haptics/trajectory.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/session/run.hpp"

namespace graspsim::scenes {
namespace {

haptics::Trajectory trajectory_of(const DeviceDescription& d) {
  const TrajectoryDescription& t = d.trajectory;
  if (!t.builtin.empty()) return haptics::Trajectory::builtin(t.builtin);
  std::vector<haptics::Keyframe> keys;
  for (const FingertipKeyframe& k : t.keyframes) {
    haptics::Keyframe key;
    key.time_s = k.time_s;
    key.position_m = {k.position_m.x, k.position_m.y, k.position_m.z};
    key.buttons = k.buttons;
    keys.push_back(key);
  }
  return haptics::Trajectory(std::move(keys), t.minimum_jerk ? haptics::Interpolation::minimum_jerk : haptics::Interpolation::linear,
                             t.loop, d.where + "/trajectory");
}

std::unique_ptr<haptics::Device> make_one(const DeviceDescription& d, const std::string& name, double dt_s,
                                          const haptics::Registry& registry) {
  // these two take their settings from "trajectory" and "operator": an option would be ignored
  if ((d.backend == "scripted" || d.backend == "operator") && !d.options.empty())
    throw SceneError(d.where + "/options/" + d.options.front().first + ": the " + d.backend +
                     " backend takes no options in a scene; give its settings in \"trajectory\"" +
                     (d.backend == "operator" ? " and \"operator\"" : ""));
  if (d.backend == "scripted") {
    return std::make_unique<haptics::ScriptedDevice>(name, trajectory_of(d), haptics::virtual_device_limits(), dt_s);
  }
  if (d.backend == "operator") {
    haptics::OperatorModel op;
    op.mass_kg = d.impedance.mass_kg;
    op.stiffness_n_per_m = d.impedance.stiffness_n_per_m;
    op.damping_ns_per_m = d.impedance.damping_ns_per_m;
    return std::make_unique<haptics::VirtualOperator>(name, trajectory_of(d), op, haptics::virtual_device_limits(), dt_s);
  }
  haptics::DeviceOptions options;
  for (const auto& [key, value] : d.options) options[key] = value;
  const haptics::Backend* backend = registry.find(d.backend);
  if (backend == nullptr) {
    std::vector<std::string_view> known;
    for (const haptics::Backend& b : registry.backends()) known.push_back(b.name);
    std::string list;
    for (const std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
    const std::string near = nearest_word(d.backend, known);
    throw SceneError(d.where + "/backend: no backend \"" + d.backend + "\"" + (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
                     "; this program has " + list);
  }
  // a scene must not carry a key the backend would ignore: it is a typo more often than not
  for (const haptics::UnknownOption& u : haptics::unknown_options(*backend, options)) {
    throw SceneError(d.where + "/options/" + u.key + ": " + haptics::describe_unknown_option(*backend, u));
  }
  return registry.create(name, options);
}

}  // namespace

std::vector<std::unique_ptr<haptics::Device>> make_devices(const SessionModel& model, const RunOptions& options) {
  std::vector<std::unique_ptr<haptics::Device>> out;
  const auto& fingers = model.scene.fingers;
  if (!options.replay_path.empty()) {
    std::shared_ptr<const haptics::SessionLog> log;
    try {
      log = std::make_shared<const haptics::SessionLog>(haptics::read_session_log(options.replay_path));
    } catch (const std::exception& e) {
      throw SceneError(std::string("--replay: ") + e.what());
    }
    if (log->devices() != model.devices()) {
      throw SceneError("--replay " + options.replay_path + ": the log holds " + std::to_string(log->devices()) +
                       " devices and the scene has " + std::to_string(fingers.size()) + " haptic fingers" +
                       (model.wrist_device ? " and a wrist device" : "") + ": replay a log recorded with this scene");
    }
    if (std::abs(log->header.period_s - model.dt_s) > 1e-12) {
      throw SceneError("--replay " + options.replay_path + ": the log was recorded at a period of " +
                       std::to_string(log->header.period_s) + " s and the scene steps " + std::to_string(model.dt_s) + " s");
    }
    for (std::size_t i = 0; i < model.devices(); ++i) {
      out.push_back(std::make_unique<haptics::ReplayDevice>("replay:" + std::to_string(i), log, i));
    }
    return out;
  }
  if (options.registry == nullptr) throw std::logic_error("make_devices: no registry");
  std::map<std::string, int> next_index;
  // the next free name of a backend, unique among the devices made so far
  const auto name_of = [&](const DeviceDescription& d, const char* user) {
    const int index = d.index >= 0 ? d.index : next_index[d.backend];
    next_index[d.backend] = index + 1;
    const std::string name = d.backend + ":" + std::to_string(index);
    for (const auto& other : out) {
      if (other->name() == name) throw SceneError(d.where + ": device " + name + " is already used by " + user);
    }
    return name;
  };
  for (const FingerDescription& f : fingers) {
    const DeviceDescription& d = f.device;
    const std::string name = name_of(d, "another finger");
    try {
      // a glove's device drives the scene finger it is given to unless it names another
      DeviceDescription with_finger = d;
      const bool names_finger = std::any_of(d.options.begin(), d.options.end(), [](const auto& kv) { return kv.first == "finger"; });
      if (d.backend == "glove" && !names_finger)
        with_finger.options.emplace_back("finger", std::string(kFingerNames[static_cast<std::size_t>(f.finger)]));
      out.push_back(make_one(with_finger, name, model.dt_s, *options.registry));
    } catch (const SceneError&) {
      throw;
    } catch (const std::exception& e) {
      throw SceneError(d.where + ": " + e.what());
    }
  }
  // the wrist device last, so that the loop reads, watches and faults it with the fingers'
  if (model.wrist_device) {
    const DeviceDescription& d = *model.scene.hand->wrist_from->device;
    const std::string name = name_of(d, "a finger: give the wrist's \"index\" another");
    try {
      out.push_back(make_one(d, name, model.dt_s, *options.registry));
    } catch (const SceneError&) {
      throw;
    } catch (const std::exception& e) {
      throw SceneError(d.where + ": " + e.what());
    }
  }
  return out;
}

}  // namespace graspsim::scenes
