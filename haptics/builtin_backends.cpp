// The built-in backends: scripted, operator (virtual operator), replay and tracked_hand.
#include <memory>
#include <stdexcept>

#include "haptics/operator.hpp"
#include "haptics/registry.hpp"
#include "haptics/replay.hpp"
#include "haptics/scripted.hpp"
#include "haptics/session_log.hpp"
#include "haptics/tracked_hand.hpp"

namespace graspsim::haptics {
namespace {

std::string option(const DeviceOptions& options, std::string_view key, std::string fallback) {
  const auto it = options.find(key);
  return it == options.end() ? fallback : it->second;
}

// The option named by the range, within its physical range.
double number_option(const DeviceOptions& options, const NumberRange& range, double fallback,
                     const std::string& device) {
  const auto it = options.find(range.name);
  if (it == options.end()) return fallback;
  try {
    return parse_in_range(it->second, range, device + ": option");
  } catch (const std::invalid_argument& e) {
    throw DeviceError(e.what());
  }
}

bool has_suffix(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// A built-in trajectory's name or a .json/.csv file.
Trajectory trajectory_option(const DeviceOptions& options, const std::string& fallback,
                             const std::string& device) {
  const std::string value = option(options, "trajectory", fallback);
  try {
    for (const std::string& name : Trajectory::builtin_names())
      if (value == name) return Trajectory::builtin(value);
    // neither a built-in nor a file of a known kind: name the built-ins
    if (!has_suffix(value, ".json") && !has_suffix(value, ".csv")) Trajectory::builtin(value);
    return Trajectory::from_file(value);
  } catch (const std::invalid_argument& e) {
    throw DeviceError(device + ": " + e.what());
  }
}

std::shared_ptr<const SessionLog> replay_log(const DeviceOptions& options, const std::string& device) {
  const std::string file = option(options, "file", "");
  if (file.empty())
    throw DeviceError(device + ": replay needs the session log, option file=PATH (a .gslog "
                      "written by a recorded run)");
  try {
    return std::make_shared<const SessionLog>(read_session_log(file));
  } catch (const std::invalid_argument& e) {
    throw DeviceError(device + ": " + e.what());
  }
}

// The recording and the joint of a tracked_hand device: both options are needed.
std::unique_ptr<Device> tracked_hand_device(int index, const DeviceOptions& options) {
  const std::string name = "tracked_hand:" + std::to_string(index);
  const std::string file = option(options, "file", ""), joint = option(options, "joint", "");
  if (file.empty())
    throw DeviceError(name + ": tracked_hand needs the recording, option file=PATH (a .csv or .json of OpenXR hand joints)");
  const int j = tracked_hand_joint(joint);
  if (j < 0)
    throw DeviceError(name + ": option joint='" + joint + "' is not a tracked joint; use one of palm, wrist, thumb_tip, "
                      "index_tip, middle_tip, ring_tip, little_tip or another OpenXR joint name (e.g. index_distal)");
  // the joint's path is a keyframed trajectory, interpolated as the scripted backend's; nothing
  // renders the force (a tracked hand has no actuator), so the loop's safety sends zero
  DeviceLimits limits = virtual_device_limits();
  limits.has_force_output = false;
  try {
    return std::make_unique<ScriptedDevice>(name, tracked_joint_trajectory(read_tracked_hand_file(file), j), limits);
  } catch (const std::invalid_argument& e) {
    throw DeviceError(name + ": " + e.what());
  }
}

}  // namespace

void register_builtin_backends(Registry& registry) {
  registry.add(Backend{
      "scripted",
      "keyframed fingertip trajectories (option trajectory=still|press|square|FILE.json|FILE.csv)",
      {{"trajectory", "still, press, square (built in) or a .json/.csv keyframe file; default square"}},
      [](const DeviceOptions&) {
        return std::vector<DeviceInfo>{
            {"scripted:0", "scripted", "built-in or file trajectory, ignores force"}};
      },
      [](int index, const DeviceOptions& options) -> std::unique_ptr<Device> {
        const std::string name = "scripted:" + std::to_string(index);
        return std::make_unique<ScriptedDevice>(name, trajectory_option(options, "square", name));
      }});
  registry.add(Backend{
      "operator",
      "virtual operator: a mass-spring-damper finger following a trajectory, pushed by the "
      "force (options trajectory, mass_kg, stiffness_n_per_m, damping_ns_per_m)",
      {{"trajectory", "the intended motion: still, press, square or a .json/.csv file; default press"},
       {"mass_kg", "moving mass of finger and handle, kg; default 0.05"},
       {"stiffness_n_per_m", "stiffness pulling toward the intended point, N/m; default 200"},
       {"damping_ns_per_m", "damping toward the intended velocity, N s/m; default 2"}},
      [](const DeviceOptions&) {
        return std::vector<DeviceInfo>{
            {"operator:0", "operator", "virtual finger, closed loop with the rendered force"}};
      },
      [](int index, const DeviceOptions& options) -> std::unique_ptr<Device> {
        const std::string name = "operator:" + std::to_string(index);
        OperatorModel model;
        model.mass_kg = number_option(options, kOperatorMassRange, model.mass_kg, name);
        model.stiffness_n_per_m = number_option(options, kOperatorStiffnessRange, model.stiffness_n_per_m, name);
        model.damping_ns_per_m = number_option(options, kOperatorDampingRange, model.damping_ns_per_m, name);
        try {
          return std::make_unique<VirtualOperator>(name, trajectory_option(options, "press", name), model);
        } catch (const std::invalid_argument& e) {
          throw DeviceError(e.what());
        }
      }});
  registry.add(Backend{
      "replay",
      "a recorded session, tick for tick (option file=SESSION.gslog; replay:N is its device N)",
      {{"file", "the session log (.gslog) of a recorded run"}},
      [](const DeviceOptions& options) {
        std::vector<DeviceInfo> out;
        if (options.find("file") == options.end()) return out;
        const auto log = replay_log(options, "replay");
        for (std::size_t d = 0; d < log->devices(); ++d)
          out.push_back({"replay:" + std::to_string(d), "replay",
                         "recorded " + log->header.device_names[d] + ", " +
                             std::to_string(log->ticks()) + " ticks"});
        return out;
      },
      [](int index, const DeviceOptions& options) -> std::unique_ptr<Device> {
        const std::string name = "replay:" + std::to_string(index);
        const auto log = replay_log(options, name);
        try {
          return std::make_unique<ReplayDevice>(name, log, static_cast<std::size_t>(index));
        } catch (const std::invalid_argument& e) {
          throw DeviceError(std::string(e.what()) + " (" + option(options, "file", "") + ")");
        }
      }});
  registry.add(Backend{
      "tracked_hand",
      "one joint of a recorded tracked hand, OpenXR layout (options file=REC.csv|REC.json, joint=index_tip)",
      {{"file", "the recording (.csv or .json, 26 OpenXR hand joints per frame; haptics/README.md)"},
       {"joint", "the joint whose position is the device's: e.g. index_tip, thumb_tip (OpenXR names, lower case)"}},
      [](const DeviceOptions& options) {
        std::vector<DeviceInfo> out;
        if (options.find("file") == options.end()) return out;
        out.push_back({"tracked_hand:0", "tracked_hand", "recorded hand joint " + option(options, "joint", "(option joint)") +
                                                             " of " + option(options, "file", "")});
        return out;
      },
      tracked_hand_device});
}

}  // namespace graspsim::haptics
