#include "scenes/program/glove_device.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>

#include "haptics/hw/monotonic.hpp"

namespace graspsim::haptics::hw {
namespace {

constexpr std::string_view kFingerNames[kGloveFingers] = {"thumb", "index", "middle", "ring", "pinky"};

// The glove's reading as the posture map's curls. The protocol numbers a finger's joints from
// the hand out; a long finger's joint 0 is its metacarpal, which the skeleton keeps rigid, so
// its joints 1..3 are MCP, PIP, DIP; the thumb's 0..2 are TM, MCP, IP.
avatar::GloveCurls curls_of(const GloveReading& r) {
  avatar::GloveCurls c;
  for (std::size_t f = 0; f < kGloveFingers; ++f) {
    const std::size_t first = f == 0 ? 0 : 1;
    for (std::size_t k = 0; k < 3; ++k) c[f].flexion[k] = r.joint_curl[f][first + k];
    c[f].splay = r.splay[f];
  }
  return c;
}

}  // namespace

int glove_finger_index(std::string_view name) {
  for (int f = 0; f < kGloveFingers; ++f)
    if (kFingerNames[f] == name) return f;
  return -1;
}

GloveLink::GloveLink(GloveOptions options)
    : options_(std::move(options)),
      skeleton_(avatar::build_skeleton(options_.side)),
      limits_(avatar::glove_limits(skeleton_)) {
  update_posture();
}

GloveLink::~GloveLink() { serial_.close(); }

void GloveLink::attach(int finger, const std::string& device_name) {
  const auto f = static_cast<std::size_t>(finger);
  if (attached_ & (1u << f))
    throw DeviceError(device_name + ": the " + std::string(kFingerNames[f]) + " of the glove on " + options_.port +
                      " is already " + owners_[f] + ": give each haptic finger its own option finger=");
  attached_ |= static_cast<std::uint8_t>(1u << f);
  owners_[f] = device_name;
}

void GloveLink::open() {
  if (open_count_++ > 0 && status_ == DeviceStatus::ok) return;
  serial_.open(options_.port, options_.baud, "glove on " + options_.port);
  lines_.clear();
  counters_ = GloveCounters{};
  reading_ = GloveReading{};
  update_posture();
  brakes_ = {};
  written_ = 0;
  command_size_ = command_sent_ = 0;
  opened_s_ = monotonic_now_s();
  last_line_s_ = -1.0;
  error_[0] = '\0';
  status_ = DeviceStatus::ok;
}

void GloveLink::close() {
  if (open_count_ == 0) return;
  if (--open_count_ > 0) return;
  if (serial_.is_open()) {  // the brakes off before letting go (may wait: close is no tick)
    std::array<char, kGloveCommandMaxBytes> zero{};
    const std::size_t n = encode_glove_command({0, 0, 0, 0, 0}, zero);
    serial_.write_all(std::span<const char>(zero.data(), n), 50);
  }
  serial_.close();
  status_ = DeviceStatus::not_open;
}

void GloveLink::fault(DeviceStatus s, const char* what) {
  if (status_ != DeviceStatus::ok) return;
  status_ = s;
  std::snprintf(error_, sizeof error_, "%s", what);
}

void GloveLink::update_posture() {
  q_ = avatar::glove_joint_angles(limits_, curls_of(reading_));
  for (const avatar::Finger f : avatar::kAllFingers)
    tips_[static_cast<std::size_t>(avatar::finger_index(f))] = avatar::fingertip(skeleton_, f, avatar::finger_joints(q_, f));
}

void GloveLink::take_line(std::string_view line, double now_s) {
  GloveReading r;
  const GloveLine s = parse_glove_line(line, options_.max_value, r);
  ++counters_.by_status[static_cast<std::size_t>(s)];
  if (s == GloveLine::ok) {
    reading_ = r;
    ++counters_.lines;
    last_line_s_ = now_s;
  } else if (s == GloveLine::info) {
    ++counters_.info;
  } else {
    ++counters_.malformed;  // a glove's noise must not stop a session: drop the line, go on
  }
}

void GloveLink::poll(double now_s) {
  if (status_ != DeviceStatus::ok) return;
  const std::uint64_t before = counters_.lines;
  for (int chunk = 0; chunk < 64; ++chunk) {  // bounds the tick's work: 16 KiB
    std::size_t got = 0;
    const SerialIo io = serial_.read_some(chunk_, got);
    if (io != SerialIo::ok) {
      char what[200];
      std::snprintf(what, sizeof what,
                    io == SerialIo::vanished
                        ? "the glove's port %s vanished (%s): plug the glove back in and start again"
                        : "reading the glove's port %s failed (%s): replug the glove and start again",
                    options_.port.c_str(), serial_.last_errno() != 0 ? std::strerror(serial_.last_errno()) : "hang-up");
      fault(io == SerialIo::vanished ? DeviceStatus::disconnected : DeviceStatus::io_error, what);
      serial_.close();
      return;
    }
    if (got == 0) break;
    lines_.feed(std::span<const char>(chunk_.data(), got), [&](std::string_view l) { take_line(l, now_s); },
                [&] {
                  ++counters_.by_status[static_cast<std::size_t>(GloveLine::too_long)];
                  ++counters_.malformed;
                });
  }
  if (counters_.lines != before) update_posture();
  const bool started = last_line_s_ >= 0.0;
  const double quiet = now_s - (started ? last_line_s_ : opened_s_);
  const double limit = started ? options_.line_timeout_s : options_.first_line_timeout_s;
  if (quiet > limit) {
    char what[200];
    std::snprintf(what, sizeof what,
                  "no line from the glove on %s for %.3f s (its watchdog allows %.3f s): check its cable, its baud (%d) "
                  "and that its firmware streams",
                  options_.port.c_str(), quiet, limit, options_.baud);
    fault(DeviceStatus::io_error, what);
  }
}

void GloveLink::set_brake(int finger, int brake) {
  const auto f = static_cast<std::size_t>(finger);
  brakes_[f] = status_ == DeviceStatus::ok ? brake : 0;
  written_ |= static_cast<std::uint8_t>(1u << f);
  if ((written_ & attached_) == attached_) {
    written_ = 0;
    send_command();
  }
}

void GloveLink::send_command() {
  if (!serial_.is_open()) return;
  if (command_sent_ < command_size_) {  // finish the line part-written, or the glove reads junk
    std::size_t put = 0;
    serial_.write_some(std::span<const char>(command_.data() + command_sent_, command_size_ - command_sent_), put);
    command_sent_ += put;
    if (command_sent_ < command_size_) {
      ++counters_.commands_skipped;
      return;
    }
    ++counters_.commands;
  }
  command_size_ = encode_glove_command(brakes_, command_);
  std::size_t put = 0;
  const SerialIo io = serial_.write_some(std::span<const char>(command_.data(), command_size_), put);
  if (io != SerialIo::ok) {
    char what[200];
    std::snprintf(what, sizeof what,
                  io == SerialIo::vanished ? "the glove's port %s vanished (%s): plug the glove back in and start again"
                                           : "writing to the glove's port %s failed (%s): replug the glove and start again",
                  options_.port.c_str(), std::strerror(serial_.last_errno()));
    serial_.close();
    fault(io == SerialIo::vanished ? DeviceStatus::disconnected : DeviceStatus::io_error, what);
    command_size_ = command_sent_ = 0;
    return;
  }
  command_sent_ = put;
  if (put == command_size_) ++counters_.commands;
}

GloveFingerDevice::GloveFingerDevice(std::string name, std::shared_ptr<GloveLink> link, int finger)
    : name_(std::move(name)), link_(std::move(link)), finger_(finger) {
  link_->attach(finger_, name_);
}

GloveFingerDevice::~GloveFingerDevice() { close(); }

DeviceLimits GloveFingerDevice::limits() const {
  DeviceLimits l;
  l.peak_force_n = link_->options().full_brake_force_n;  // more cannot be rendered: the brake is on
  l.stiffness_n_per_m = 2000.0;
  l.damping_ns_per_m = 5.0;
  l.workspace_radius_m = 0.25;  // about the palm's origin: any fingertip
  return l;
}

void GloveFingerDevice::open() {
  if (open_) return;
  link_->open();
  open_ = true;
  sample_ = DeviceSample{};
}

void GloveFingerDevice::close() {
  if (!open_) return;
  open_ = false;
  link_->close();
}

DeviceStatus GloveFingerDevice::read(DeviceSample& out) {
  if (!open_) {
    out = sample_;
    out.status = DeviceStatus::not_open;
    return out.status;
  }
  const double now = monotonic_now_s();
  link_->poll(now);
  const glm::dvec3 p = link_->fingertip(finger_);
  const double dt = sample_.sequence > 0 ? now - sample_.timestamp_s : 0.0;
  sample_.velocity_m_per_s = dt > 0.0 && link_->status() == DeviceStatus::ok ? (p - sample_.position_m) / dt : glm::dvec3(0.0);
  sample_.position_m = p;
  sample_.buttons = link_->reading().buttons;
  sample_.timestamp_s = now;
  ++sample_.sequence;
  sample_.status = link_->status();
  out = sample_;
  return sample_.status;
}

DeviceStatus GloveFingerDevice::write(const DeviceCommand& command) {
  if (!open_) return DeviceStatus::not_open;
  const glm::dvec3& f = command.force_n;
  link_->set_brake(finger_, glove_brake_for_force(std::sqrt(f.x * f.x + f.y * f.y + f.z * f.z),
                                                  link_->options().full_brake_force_n));
  return link_->status();
}

std::string GloveFingerDevice::fault_message() const { return link_->error(); }

std::shared_ptr<GloveLink> glove_link_for(const GloveOptions& options) {
  static std::mutex mutex;  // creation only, never in the tick
  static std::map<std::string, std::weak_ptr<GloveLink>> links;
  const std::lock_guard<std::mutex> lock(mutex);
  std::weak_ptr<GloveLink>& slot = links[options.port];
  if (std::shared_ptr<GloveLink> l = slot.lock()) {
    const GloveOptions& o = l->options();
    const char* differs = o.baud != options.baud                                 ? "baud"
                          : o.max_value != options.max_value                     ? "max_value"
                          : o.full_brake_force_n != options.full_brake_force_n   ? "full_brake_force_n"
                          : o.line_timeout_s != options.line_timeout_s           ? "line_timeout_s"
                          : o.first_line_timeout_s != options.first_line_timeout_s ? "first_line_timeout_s"
                          : o.side != options.side                               ? "side"
                                                                                 : nullptr;
    if (differs != nullptr)
      throw DeviceError("glove on " + options.port + ": option " + differs +
                        " differs between the fingers of this glove: give every finger the same");
    return l;
  }
  auto l = std::make_shared<GloveLink>(options);
  slot = l;
  return l;
}

}  // namespace graspsim::haptics::hw
