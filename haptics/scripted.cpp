// The scripted backend: samples are the trajectory at the device's own tick times.
#include "haptics/scripted.hpp"

#include <stdexcept>

#include "haptics/bytes.hpp"

namespace graspsim::haptics {

DeviceLimits virtual_device_limits() {
  DeviceLimits l;
  l.peak_force_n = 8.0;  // Novint Falcon, docs/references.md section 4
  l.stiffness_n_per_m = 3000.0;
  l.damping_ns_per_m = 20.0;
  l.workspace_radius_m = 0.04;
  return l;
}

ScriptedDevice::ScriptedDevice(std::string name, Trajectory trajectory, DeviceLimits limits,
                               double dt_s)
    : name_(std::move(name)), trajectory_(std::move(trajectory)), limits_(limits), dt_s_(dt_s) {
  if (!(dt_s_ > 0.0)) throw std::invalid_argument(name_ + ": dt_s must be positive");
}

void ScriptedDevice::open() {
  open_ = true;
  sequence_ = 0;
  last_command_ = {};
}

void ScriptedDevice::close() {
  last_command_ = {};
  open_ = false;
}

DeviceStatus ScriptedDevice::read(DeviceSample& out) {
  if (!open_) {
    out.status = DeviceStatus::not_open;
    return out.status;
  }
  const double t = static_cast<double>(sequence_) * dt_s_;
  const TrajectoryPoint p = trajectory_.evaluate(t);
  out.position_m = p.position_m;
  out.velocity_m_per_s = p.velocity_m_per_s;
  out.rotation_rad = {0, 0, 0};
  out.buttons = p.buttons;
  out.timestamp_s = t;
  out.sequence = sequence_++;
  out.status = DeviceStatus::ok;
  return out.status;
}

DeviceStatus ScriptedDevice::write(const DeviceCommand& command) {
  if (!open_) return DeviceStatus::not_open;
  last_command_ = command;
  return DeviceStatus::ok;
}

namespace {
constexpr std::uint32_t kScriptedState = 0x31524353;  // "SCR1"
}

bool ScriptedDevice::save_state(std::vector<std::uint8_t>& out) const {
  StateWriter w(out, kScriptedState);
  w.put(static_cast<std::uint8_t>(open_));
  w.put(sequence_);
  w.put(last_command_.force_n);
  return true;
}

bool ScriptedDevice::restore_state(std::span<const std::uint8_t> bytes) {
  StateReader r(bytes, kScriptedState);
  std::uint8_t open = 0;
  std::uint64_t sequence = 0;
  glm::dvec3 force{0, 0, 0};
  r.get(open);
  r.get(sequence);
  r.get(force);
  if (!r.ok() || open > 1) return false;
  open_ = open != 0;
  sequence_ = sequence;
  last_command_.force_n = force;
  return true;
}

}  // namespace graspsim::haptics
