#pragma once
// The session log (issue 5): a compact binary file of every tick, every device's sample and
// the command sent to it, and flags. Little-endian, fixed-size records, each closed by a
// CRC-32, so a reader can stop cleanly at a torn or truncated tail (a process killed mid-write).
//
//   header: "GSPLOG01", u32 version (1), u32 header bytes, f64 period_s, u32 devices,
//           u32 record bytes; per device: u16 name length, name, f64 peak force, stiffness,
//           damping, workspace radius, centre x, y, z, u8 has force output; u32 CRC-32.
//   record: u64 tick, f64 time_s, u32 loop flags; per device: f64 position[3], velocity[3],
//           rotation[3], timestamp, u64 sequence, u32 buttons, u8 status, u8 0, u16 safety
//           flags, f64 force[3]; u32 CRC-32 of the record.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "haptics/device.hpp"

namespace graspsim::haptics {

/// Flags of a whole tick.
enum LoopFlag : std::uint32_t {
  loop_missed_deadline = 1u << 0,  ///< this tick started more than one period late
  loop_log_overrun = 1u << 1,      ///< records were dropped before this one (ring full)
  loop_watchdog = 1u << 2,         ///< the watchdog tripped: this is the last record
  loop_fault = 1u << 3,            ///< a device fault or tick error: this is the last record
  loop_stopped = 1u << 4,          ///< the loop stopped (request, signal, end): last record
};

struct SessionHeader {
  double period_s = 0.001;
  std::vector<std::string> device_names;
  std::vector<DeviceLimits> device_limits;  ///< same order as the names
};

/// A log read back. Samples, commands and safety flags are tick-major: [tick * devices + d].
struct SessionLog {
  SessionHeader header;
  std::vector<std::uint64_t> tick;
  std::vector<double> time_s;
  std::vector<std::uint32_t> loop_flags;
  std::vector<DeviceSample> samples;
  std::vector<DeviceCommand> commands;
  std::vector<std::uint16_t> safety_flags;
  std::size_t trailing_bytes = 0;  ///< bytes after the last whole valid record (a torn tail)
  std::string source;              ///< the file (or `where`) it was read from, for messages
  /// Empty, or where and why the readable log stops before its end: "record 4 (byte offset
  /// 812) fails its CRC-32 check", "... holds status byte 200 for device 0, which is no status",
  /// or "a torn record of 60 bytes at byte offset 812" (a process killed mid-write).
  std::string damage;

  std::size_t ticks() const { return tick.size(); }
  std::size_t devices() const { return header.device_names.size(); }
  const DeviceSample& sample(std::size_t t, std::size_t d) const { return samples[t * devices() + d]; }
  const DeviceCommand& command(std::size_t t, std::size_t d) const { return commands[t * devices() + d]; }
};

/// The header naming these devices, with their limits, for a loop at `period_s`.
SessionHeader make_session_header(std::span<Device* const> devices, double period_s = 0.001);

/// Bytes of one record on disk (payload and CRC) for `devices` devices.
std::size_t session_record_bytes(std::size_t devices);

/// The header's bytes. Throws std::invalid_argument when names and limits differ in number.
std::vector<std::byte> encode_session_header(const SessionHeader& header);

/// Writes one record's payload (all but the CRC) into `out` (session_record_bytes - 4 bytes).
/// No allocation: this runs in the tick.
void encode_session_record(std::span<std::byte> out, std::uint64_t tick, double time_s,
                           std::uint32_t loop_flags, std::span<const DeviceSample> samples,
                           std::span<const DeviceCommand> commands,
                           std::span<const std::uint16_t> safety_flags);

/// CRC-32 (IEEE 802.3, reflected, as zlib's crc32).
std::uint32_t crc32(std::span<const std::byte> bytes);

/// Largest session log read: 1 GiB (about 1.9 hours of one device at 1 kHz, 160 bytes a tick).
inline constexpr std::size_t kMaxSessionLogBytes = std::size_t{1} << 30;

/// Reads a log (a regular file within kMaxSessionLogBytes), stopping at the first truncated or
/// corrupt record (counted in trailing_bytes, described in damage): a record whose CRC-32 does
/// not match, or that holds a status byte which is no DeviceStatus. Throws std::invalid_argument naming the file
/// when it cannot be read, the header is bad, or a device's limits or the period are not
/// usable numbers.
SessionLog read_session_log(const std::string& path);
/// The same from the file's bytes; `where` names the source in messages.
SessionLog parse_session_log(std::string_view bytes, const std::string& where);

/// One row per tick and device: tick,time_s,loop_flags,device,px,py,pz,vx,vy,vz,rx,ry,rz,
/// buttons,timestamp_s,sequence,status,safety_flags,fx,fy,fz (doubles with 17 digits; the
/// device name quoted as CSV when it has a comma, quote or line break). The text goes to
/// `write` in pieces of up to 64 KiB.
void write_session_csv(const SessionLog& log, const std::function<void(std::string_view)>& write);

}  // namespace graspsim::haptics
