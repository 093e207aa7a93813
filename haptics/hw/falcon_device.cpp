// Novint Falcon backend (docs/references.md section 5). libnifalcon does not handle hot-unplug:
// here LIBUSB_ERROR_NO_DEVICE faults the device, a zero command is attempted and the status
// says why.
#include "haptics/hw/falcon_device.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "haptics/hw/falcon_firmware.hpp"
#include "haptics/hw/monotonic.hpp"

namespace graspsim::haptics::hw {

DeviceLimits falcon_limits() {
  DeviceLimits l;
  l.peak_force_n = 8.0;
  l.stiffness_n_per_m = 3000.0;
  l.damping_ns_per_m = 20.0;
  l.workspace_radius_m = 0.04;
  l.workspace_center_m = {0.0, 0.0, 0.135};  // middle of z 0.095..0.175
  l.has_force_output = true;
  return l;
}

FalconDevice::FalconDevice(std::string name, UsbTransportFactory factory, FalconOptions options)
    : name_(std::move(name)), factory_(std::move(factory)), options_(std::move(options)) {}

FalconDevice::~FalconDevice() {
  try {
    close();
  } catch (...) {  // a destructor never throws; close() already tried zero force
  }
}

void FalconDevice::open() {
  if (transport_) return;
  transport_ = factory_();
  if (!transport_) throw DeviceError(name_ + ": no transport (the USB device could not be opened)");
  parser_.clear();
  error_[0] = '\0';
  homed_ = false;
  firmware_loaded_ = false;
  silent_reads_ = 0;
  errors_in_row_ = 0;
  transient_errors_ = 0;
  sample_ = DeviceSample{};
  try {
    falcon_set_normal_mode(*transport_, name_);
    if (!falcon_firmware_resident(*transport_, 50)) {
      if (options_.firmware_path.empty())
        throw DeviceError(name_ +
                          ": the Falcon's firmware is not loaded and no firmware file was given: pass the "
                          "path of Novint's firmware file (it is not redistributable, so graspsim ships none)");
      const auto fw = read_falcon_firmware_file(options_.firmware_path, name_);
      falcon_load_firmware(*transport_, fw, name_);
      firmware_loaded_ = true;
      if (!falcon_firmware_resident(*transport_, 200))
        throw DeviceError(name_ + ": the firmware from '" + options_.firmware_path +
                          "' loaded but the Falcon does not stream packets: is it Novint's Falcon firmware?");
    }
  } catch (...) {
    transport_.reset();
    throw;
  }
  parser_.clear();
  position_jacobian_ = Mat3{};
  sample_.position_m = falcon_limits().workspace_center_m;
  status_ = DeviceStatus::not_homed;
}

void FalconDevice::close() {
  if (!transport_) return;
  // zero force first, whatever state the device is in
  FalconPacket zero;
  send(zero);
  transport_.reset();
  status_ = DeviceStatus::not_open;
  homed_ = false;
}

IoStatus FalconDevice::send(const FalconPacket& packet) {
  const FalconWire w = encode_falcon_packet(packet);
  last_command_ = packet;
  const IoResult r = transport_->bulk_write(w.data(), w.size(), options_.write_timeout_ms);
  if (r.status == IoStatus::ok && r.bytes != w.size()) return IoStatus::timeout;
  return r.status;
}

bool FalconDevice::receive(FalconPacket& newest, IoStatus& io) {
  const IoResult r = transport_->bulk_read(rx_.data(), rx_.size(), options_.read_timeout_ms);
  io = r.status;
  if (r.status == IoStatus::no_device || r.status == IoStatus::error) return false;
  io = IoStatus::ok;
  parser_.feed_usb(rx_.data(), r.bytes);
  bool got = false;
  FalconPacket p;
  while (parser_.next(p)) {  // several may arrive at once: the newest wins
    newest = p;
    got = true;
  }
  return got;
}

std::string FalconDevice::fault_message() const {
  const std::string_view e = error_;
  return std::string(e.substr(e.size() > name_.size() + 2 && e.substr(0, name_.size()) == name_ ? name_.size() + 2 : 0));
}

void FalconDevice::fault(DeviceStatus s, const char* what) {
  if (status_ == DeviceStatus::disconnected || status_ == DeviceStatus::io_error ||
      status_ == DeviceStatus::protocol_error)
    return;  // the first error wins
  status_ = s;
  std::snprintf(error_, sizeof error_, "%s: %s", name_.c_str(), what);
  send(FalconPacket{});  // zero force first; may fail when the device is gone
}

void FalconDevice::home() {
  if (!transport_) throw DeviceError(name_ + ": home() before open(): open the device first");
  using clock = std::chrono::steady_clock;
  const auto deadline = clock::now() + std::chrono::duration<double>(options_.homing_timeout_s);
  FalconPacket cmd;
  cmd.flags = kFalconFlagHoming | kFalconFlagLedBlue;
  FalconPacket reply;
  while (true) {
    IoStatus io = send(cmd);
    if (io == IoStatus::no_device) {
      fault(DeviceStatus::disconnected, "unplugged during homing; plug it back in and open again");
      throw DeviceError(error_);
    }
    // lock-step: wait for the reply to this command
    bool got = false;
    const auto reply_deadline = clock::now() + std::chrono::milliseconds(50);
    while (!got && clock::now() < reply_deadline) {
      got = receive(reply, io);
      if (io == IoStatus::no_device) {
        fault(DeviceStatus::disconnected, "unplugged during homing; plug it back in and open again");
        throw DeviceError(error_);
      }
    }
    if (got && (reply.flags & kFalconHomedMask) == kFalconHomedMask) break;
    if (clock::now() > deadline)
      throw DeviceError(name_ + ": homing did not finish within " + std::to_string(options_.homing_timeout_s) +
                        " s: move the handle all the way out and back in until the LED turns green");
  }
  homed_ = true;
  // a full forward-kinematics solve from the workspace centre seeds the per-tick warm start
  const std::array<double, 3> th{falcon_encoder_to_theta1_rad(reply.values[0]),
                                 falcon_encoder_to_theta1_rad(reply.values[1]),
                                 falcon_encoder_to_theta1_rad(reply.values[2])};
  sample_.position_m = falcon_forward_kinematics(options_.geometry, th, falcon_limits().workspace_center_m, 50).position_m;
  update_kinematics(reply);
  sample_.velocity_m_per_s = {0, 0, 0};
  status_ = DeviceStatus::ok;
  // prime the lock-step so that the first tick's read() finds a reply
  FalconPacket idle;
  idle.flags = kFalconFlagLedGreen;
  send(idle);
}

void FalconDevice::update_kinematics(const FalconPacket& reply) {
  const std::array<double, 3> th{falcon_encoder_to_theta1_rad(reply.values[0]),
                                 falcon_encoder_to_theta1_rad(reply.values[1]),
                                 falcon_encoder_to_theta1_rad(reply.values[2])};
  const glm::dvec3 previous = sample_.position_m;
  FalconFkResult fk = falcon_forward_kinematics(options_.geometry, th, previous, options_.fk_iterations_per_tick);
  if (!fk.converged)  // lost the warm start (a jump): restart from the centre
    fk = falcon_forward_kinematics(options_.geometry, th, falcon_limits().workspace_center_m, 50);
  if (!fk.converged) return;  // keep the last good position; the encoders are out of reach
  const auto q = falcon_inverse_kinematics(options_.geometry, fk.position_m);
  const auto jx = q ? falcon_position_jacobian(options_.geometry, *q) : std::nullopt;
  if (jx) position_jacobian_ = *jx;
  const double now = monotonic_now_s();
  const double dt = now - sample_.timestamp_s;
  if (sample_.timestamp_s > 0.0 && dt > 0.0) {
    for (int k = 0; k < 3; ++k) {
      const double v = (fk.position_m[k] - previous[k]) / dt;
      sample_.velocity_m_per_s[k] += options_.velocity_filter * (v - sample_.velocity_m_per_s[k]);
    }
  }
  sample_.position_m = fk.position_m;
  sample_.buttons = reply.flags & kFalconButtonsMask;
  sample_.timestamp_s = now;
  ++sample_.sequence;
}

DeviceStatus FalconDevice::read(DeviceSample& out) {
  if (!transport_) {
    out = sample_;
    out.status = DeviceStatus::not_open;
    return out.status;
  }
  if (status_ == DeviceStatus::ok || status_ == DeviceStatus::not_homed) {
    FalconPacket reply;
    IoStatus io = IoStatus::ok;
    if (receive(reply, io)) {
      silent_reads_ = 0;
      errors_in_row_ = 0;
      if (homed_) update_kinematics(reply);
    } else if (io == IoStatus::no_device) {
      fault(DeviceStatus::disconnected, "the Falcon vanished (LIBUSB_ERROR_NO_DEVICE): zero force sent; "
                                        "plug it back in and open it again");
    } else if (io == IoStatus::error) {
      // one failed transfer (a CRC error on the bus, an FTDI overrun) need not end a session:
      // ride out a few with zero force, as long as the watchdog would allow a stall
      if (++errors_in_row_ > options_.max_transient_errors) {
        char what[160];
        std::snprintf(what, sizeof what,
                      "%d USB reads in a row failed, more than the %d a session rides out: zero force sent; "
                      "replug the Falcon and open it again",
                      errors_in_row_, options_.max_transient_errors);
        fault(DeviceStatus::io_error, what);
      } else {
        ++transient_errors_;
      }
    } else if (++silent_reads_ > options_.max_silent_reads) {
      fault(DeviceStatus::io_error, "no packets from the Falcon: zero force sent; check the cable and power");
    }
  }
  out = sample_;
  out.status = status_;
  return status_;
}

DeviceStatus FalconDevice::write(const DeviceCommand& command) {
  if (!transport_) return DeviceStatus::not_open;
  FalconPacket cmd;
  if (status_ == DeviceStatus::ok && errors_in_row_ > 0) {
    cmd.flags = kFalconFlagLedGreen;  // zero force until a reply shows the stream is back
  } else if (status_ == DeviceStatus::ok) {
    const FalconMotorCommand m = falcon_force_to_motor(position_jacobian_, command.force_n, options_.max_torque_n_m);
    cmd.values = m.motor;  // a NaN force maps to zero torque
    cmd.flags = kFalconFlagLedGreen;
  } else if (status_ == DeviceStatus::not_homed) {
    cmd.flags = kFalconFlagLedRed;
  }
  const IoStatus io = send(cmd);  // after a fault this sends zero
  if (status_ == DeviceStatus::ok || status_ == DeviceStatus::not_homed) {
    if (io == IoStatus::no_device)
      fault(DeviceStatus::disconnected, "the Falcon vanished (LIBUSB_ERROR_NO_DEVICE): zero force sent; "
                                        "plug it back in and open it again");
    else if (io == IoStatus::error)
      fault(DeviceStatus::io_error, "a USB write failed: zero force sent; replug the Falcon and open it again");
  }
  return status_;
}

}  // namespace graspsim::haptics::hw
