#include "haptics/hw/spacemouse_device.hpp"

#include <chrono>
#include <cstdio>

#include "haptics/hw/monotonic.hpp"

namespace graspsim::haptics::hw {

DeviceLimits spacemouse_limits(const SpaceMouseMapping& m) {
  DeviceLimits l;
  l.has_force_output = false;
  l.workspace_center_m = m.center_m;
  l.workspace_radius_m = m.control == SpaceMouseControl::position ? m.range_m * 1.7320508075688772 : m.workspace_radius_m;
  return l;
}

SpaceMouseDevice::SpaceMouseDevice(std::string name, HidTransportFactory factory, SpaceMouseOptions options)
    : name_(std::move(name)), factory_(std::move(factory)), options_(options) {}

SpaceMouseDevice::~SpaceMouseDevice() { close(); }

void SpaceMouseDevice::open() {
  if (transport_ && status_ == DeviceStatus::ok) return;
  stop_finder();
  transport_.reset();  // after a fault: open the node afresh
  transport_ = factory_();
  if (!transport_) throw DeviceError(name_ + ": no transport (the HID device could not be opened)");
  vendor_id_ = transport_->vendor_id();
  product_id_ = transport_->product_id();
  reconnections_ = 0;
  const auto id = identify_spacemouse(transport_->vendor_id(), transport_->product_id());
  swap_negate_yz_ = options_.swap_negate_yz.value_or(id ? id->swap_negate_yz : true);
  keys_ = spacemouse_keys(transport_->vendor_id(), transport_->product_id());
  if (id && id->generic && !generic_said_) {
    std::fprintf(stderr,
                 "graspsim: warning: %s: %s is not in the SpaceMouse model table; reading it with the newer "
                 "models' layout (option swap_yz=false if y and z come out swapped)\n",
                 name_.c_str(), id->name.c_str());
    generic_said_ = true;
  }
  malformed_reports_ = 0;
  raw_ = SpaceMouseRaw{};
  pose_ = spacemouse_rest_pose(options_.mapping);
  sample_ = DeviceSample{};
  sample_.position_m = pose_.position_m;
  error_[0] = '\0';
  status_ = DeviceStatus::ok;
  if (options_.reconnect) {
    stop_.store(false);
    finder_ = std::thread([this] { finder_main(); });
  }
}

void SpaceMouseDevice::close() {
  stop_finder();
  transport_.reset();
  status_ = DeviceStatus::not_open;
}

void SpaceMouseDevice::stop_finder() {
  if (finder_.joinable()) {
    stop_.store(true, std::memory_order_release);
    finder_.join();
  }
  delete lost_.exchange(nullptr);
  delete found_.exchange(nullptr);
  searching_.store(false);
}

void SpaceMouseDevice::finder_main() {
  const auto poll = std::chrono::duration<double>(options_.reconnect_poll_s);
  while (!stop_.load(std::memory_order_acquire)) {
    std::this_thread::sleep_for(poll);
    delete lost_.exchange(nullptr, std::memory_order_acq_rel);  // hid_close, off the tick
    if (!searching_.load(std::memory_order_acquire) || found_.load(std::memory_order_acquire) != nullptr) continue;
    try {
      std::unique_ptr<HidTransport> t = factory_();  // enumerates again: the node may have a new number
      if (t && t->vendor_id() == vendor_id_ && t->product_id() == product_id_)
        found_.store(t.release(), std::memory_order_release);
    } catch (const std::exception&) {
      // not back yet: look again at the next poll
    }
  }
}

void SpaceMouseDevice::lose_transport() {
  lost_.store(transport_.release(), std::memory_order_release);
  raw_ = SpaceMouseRaw{};  // the puck as released: no deflection, no button
  searching_.store(true, std::memory_order_release);
}

void SpaceMouseDevice::adopt_found() {
  HidTransport* t = found_.exchange(nullptr, std::memory_order_acq_rel);
  if (t == nullptr) return;
  transport_.reset(t);  // transport_ is empty while searching: nothing is closed here
  searching_.store(false, std::memory_order_release);
  ++reconnections_;
}

void SpaceMouseDevice::home() {
  pose_ = spacemouse_rest_pose(options_.mapping);
  sample_.position_m = pose_.position_m;
  sample_.rotation_rad = {0, 0, 0};
}

std::string SpaceMouseDevice::fault_message() const {
  const std::string_view e = error_;
  return std::string(e.substr(e.size() > name_.size() + 2 && e.substr(0, name_.size()) == name_ ? name_.size() + 2 : 0));
}

void SpaceMouseDevice::fault(DeviceStatus s, const char* what) {
  if (status_ != DeviceStatus::ok) return;
  status_ = s;
  std::snprintf(error_, sizeof error_, "%s: %s", name_.c_str(), what);
}

DeviceStatus SpaceMouseDevice::read(DeviceSample& out) {
  if (status_ == DeviceStatus::ok && searching_.load(std::memory_order_acquire)) adopt_found();
  if (status_ == DeviceStatus::ok && !searching_.load(std::memory_order_relaxed)) {
    for (int i = 0; i < options_.max_reports_per_read; ++i) {
      const IoResult r = transport_->read_report(report_.data(), report_.size(), options_.read_timeout_ms);
      if (r.status == IoStatus::no_device && options_.reconnect) {
        lose_transport();
        break;
      }
      if (r.status == IoStatus::no_device) {
        fault(DeviceStatus::disconnected, "the SpaceMouse vanished: plug it back in and open it again");
        break;
      }
      if (r.status == IoStatus::error) {
        fault(DeviceStatus::io_error, "a HID read failed: replug the SpaceMouse and open it again");
        break;
      }
      if (r.status == IoStatus::timeout || r.bytes == 0) break;  // drained
      // an input-only device loses nothing by skipping one report: count it and go on
      if (apply_spacemouse_report(report_.data(), r.bytes, raw_) == SpaceMouseReport::malformed) ++malformed_reports_;
    }
  }
  if (status_ == DeviceStatus::ok) {
    const double now = monotonic_now_s();
    const double dt = sample_.sequence > 0 ? now - sample_.timestamp_s : 0.0;
    const SpaceMouseAxes axes = normalise_spacemouse(raw_, swap_negate_yz_, options_.dead_band_counts);
    advance_spacemouse_pose(options_.mapping, axes, dt, pose_);
    sample_.position_m = pose_.position_m;
    sample_.velocity_m_per_s = pose_.velocity_m_per_s;
    sample_.rotation_rad = pose_.rotation_rad;
    sample_.buttons = spacemouse_buttons(raw_, keys_);
    sample_.timestamp_s = now;
    ++sample_.sequence;
  } else {
    sample_.velocity_m_per_s = {0, 0, 0};
  }
  out = sample_;
  out.status = status_;
  return status_;
}

DeviceStatus SpaceMouseDevice::write(const DeviceCommand&) { return status_; }  // no actuators

}  // namespace graspsim::haptics::hw
