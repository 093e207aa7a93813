#pragma once
// A small HID report-descriptor walker for tests (Device Class Definition for HID 1.11, section
// 6.2.2): the input fields of each report, where they sit and which usages they carry, so that a
// test builds its report bytes from a device's own descriptor instead of from the decoder's
// assumptions. Short items only (no device here uses long ones); one usage page per field.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace graspsim::haptics::hw::test {

struct HidInputField {
  std::uint8_t report_id = 0;
  std::size_t bit_offset = 0;  ///< after the report id byte
  unsigned bits = 0;           ///< report size of one entry
  unsigned count = 0;          ///< report count
  bool array = false;          ///< Input(Array): each entry holds a usage; else one bit/value per usage
  bool constant = false;       ///< padding
  std::uint16_t usage_page = 0;
  std::uint32_t usage_min = 0, usage_max = 0;  ///< the usage range (Usage Minimum/Maximum)
  std::int32_t logical_min = 0, logical_max = 0;
};

inline std::vector<HidInputField> hid_input_fields(std::span<const std::uint8_t> d) {
  std::vector<HidInputField> out;
  std::uint16_t page = 0;
  std::int32_t lmin = 0, lmax = 0;
  unsigned size = 0, count = 0;
  std::uint8_t id = 0;
  std::vector<std::pair<std::uint8_t, std::size_t>> offsets;  // report id -> bits so far
  std::optional<std::uint32_t> umin, umax, first_usage;
  for (std::size_t at = 0; at < d.size();) {
    const std::uint8_t prefix = d[at];
    const std::size_t n = (prefix & 3) == 3 ? 4 : (prefix & 3);
    if (at + 1 + n > d.size()) break;
    std::uint32_t u = 0;
    for (std::size_t k = 0; k < n; ++k) u |= static_cast<std::uint32_t>(d[at + 1 + k]) << (8 * k);
    std::int32_t s = static_cast<std::int32_t>(u);
    if (n == 1) s = static_cast<std::int8_t>(u);
    if (n == 2) s = static_cast<std::int16_t>(u);
    at += 1 + n;
    switch (prefix & 0xfc) {
      case 0x04: page = static_cast<std::uint16_t>(u); break;  // Usage Page
      case 0x14: lmin = s; break;                              // Logical Minimum
      case 0x24: lmax = lmin < 0 ? s : static_cast<std::int32_t>(u); break;
      case 0x74: size = u; break;                              // Report Size
      case 0x94: count = u; break;                             // Report Count
      case 0x84: id = static_cast<std::uint8_t>(u); break;     // Report ID
      case 0x08: if (!first_usage) first_usage = u; break;     // Usage
      case 0x18: umin = u; break;                              // Usage Minimum
      case 0x28: umax = u; break;                              // Usage Maximum
      case 0x80: {                                             // Input
        std::size_t* bits = nullptr;
        for (auto& [rid, b] : offsets)
          if (rid == id) bits = &b;
        if (!bits) bits = &offsets.emplace_back(id, 0).second;
        HidInputField f;
        f.report_id = id;
        f.bit_offset = *bits;
        f.bits = size;
        f.count = count;
        f.array = (u & 2) == 0;
        f.constant = (u & 1) != 0;
        f.usage_page = page;
        f.usage_min = umin.value_or(first_usage.value_or(0));
        f.usage_max = umax.value_or(f.usage_min);
        f.logical_min = lmin;
        f.logical_max = lmax;
        out.push_back(f);
        *bits += static_cast<std::size_t>(size) * count;
        [[fallthrough]];
      }
      case 0x90: case 0xb0: case 0xa0: case 0xc0:  // main items end the local state
        umin.reset();
        umax.reset();
        first_usage.reset();
        break;
      default: break;
    }
  }
  return out;
}

/// Bytes of an input report with this id, the id included, as long as the descriptor makes it.
inline std::size_t hid_input_report_bytes(std::span<const HidInputField> fields, std::uint8_t id) {
  std::size_t bits = 0;
  for (const HidInputField& f : fields)
    if (f.report_id == id) bits = f.bit_offset + static_cast<std::size_t>(f.bits) * f.count;
  return bits == 0 ? 0 : 1 + (bits + 7) / 8;
}

/// Writes `value` into entry `entry` of field `f` of a report (little-endian bit order).
inline void hid_put(std::vector<std::uint8_t>& report, const HidInputField& f, unsigned entry, std::uint32_t value) {
  const std::size_t first = f.bit_offset + static_cast<std::size_t>(entry) * f.bits;
  for (unsigned b = 0; b < f.bits; ++b) {
    const std::size_t bit = first + b;
    if ((value >> b) & 1u) report[1 + bit / 8] |= static_cast<std::uint8_t>(1u << (bit % 8));
  }
}

}  // namespace graspsim::haptics::hw::test
