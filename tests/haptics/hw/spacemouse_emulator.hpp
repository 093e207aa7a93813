#pragma once
// A scripted SpaceMouse behind HidTransport (in-process): reports are queued by the test and
// read in order; vanish() makes every later read fail as an unplugged hidraw node does.
#include <array>
#include <cstdint>
#include <cstring>
#include <deque>
#include <vector>

#include "haptics/hw/transport.hpp"

namespace graspsim::haptics::hw::test {

// Report bytes (id first) for the three report kinds, little-endian int16 axes.
inline std::vector<std::uint8_t> spacemouse_axes_report(std::uint8_t id, std::int16_t a, std::int16_t b, std::int16_t c) {
  std::vector<std::uint8_t> r{id};
  for (std::int16_t v : {a, b, c}) {
    r.push_back(static_cast<std::uint8_t>(v & 0xff));
    r.push_back(static_cast<std::uint8_t>((v >> 8) & 0xff));
  }
  return r;
}
inline std::vector<std::uint8_t> spacemouse_six_axis_report(const std::array<std::int16_t, 6>& v) {
  auto r = spacemouse_axes_report(1, v[0], v[1], v[2]);
  const auto rot = spacemouse_axes_report(2, v[3], v[4], v[5]);
  r.insert(r.end(), rot.begin() + 1, rot.end());
  return r;
}
inline std::vector<std::uint8_t> spacemouse_button_report(std::uint16_t buttons) {
  return {3, static_cast<std::uint8_t>(buttons & 0xff), static_cast<std::uint8_t>(buttons >> 8)};
}

class ScriptedHidTransport final : public HidTransport {
 public:
  ScriptedHidTransport() = default;
  ScriptedHidTransport(std::uint16_t vendor_id, std::uint16_t product_id) : vid_(vendor_id), pid_(product_id) {}
  std::uint16_t vendor_id() const override { return vid_; }
  std::uint16_t product_id() const override { return pid_; }
  void push(std::vector<std::uint8_t> report) { reports_.push_back(std::move(report)); }
  void vanish() { gone_ = true; }
  IoResult read_report(std::uint8_t* data, std::size_t capacity, int) override {
    if (gone_) return {IoStatus::no_device, 0};
    if (reports_.empty()) return {IoStatus::timeout, 0};
    const auto& r = reports_.front();
    const std::size_t n = std::min(capacity, r.size());
    std::memcpy(data, r.data(), n);
    reports_.pop_front();
    return {IoStatus::ok, n};
  }

 private:
  std::deque<std::vector<std::uint8_t>> reports_;
  bool gone_ = false;
  std::uint16_t vid_ = 0, pid_ = 0;
};

// Report 0x1c of the SpaceMouse Enterprise: the Button usages held, 16 bits little-endian each.
inline std::vector<std::uint8_t> spacemouse_button_codes_report(const std::vector<std::uint16_t>& codes) {
  std::vector<std::uint8_t> r{0x1c};
  for (std::uint16_t c : codes) {
    r.push_back(static_cast<std::uint8_t>(c & 0xff));
    r.push_back(static_cast<std::uint8_t>(c >> 8));
  }
  while (r.size() < 13) r.push_back(0);
  return r;
}

}  // namespace graspsim::haptics::hw::test
