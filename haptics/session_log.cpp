// The session log's codec and reader.
#include "haptics/session_log.hpp"

#include "haptics/bytes.hpp"
#include "haptics/file_io.hpp"
#include "haptics/finite.hpp"

#include <array>
#include <bit>
#include <cinttypes>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace graspsim::haptics {

namespace {

constexpr char kMagic[8] = {'G', 'S', 'P', 'L', 'O', 'G', '0', '1'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kTickBytes = 8 + 8 + 4;
constexpr std::size_t kDeviceBytes = 9 * 8 + 8 + 8 + 4 + 1 + 1 + 2 + 3 * 8;

const std::array<std::uint32_t, 256>& crc_table() {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}

}  // namespace

std::uint32_t crc32(std::span<const std::byte> bytes) {
  const auto& table = crc_table();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::byte b : bytes) c = table[(c ^ static_cast<std::uint32_t>(b)) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

SessionHeader make_session_header(std::span<Device* const> devices, double period_s) {
  SessionHeader h;
  h.period_s = period_s;
  for (Device* d : devices) {
    h.device_names.push_back(d->name());
    h.device_limits.push_back(d->limits());
  }
  return h;
}

std::size_t session_record_bytes(std::size_t devices) {
  return kTickBytes + devices * kDeviceBytes + 4;
}

std::vector<std::byte> encode_session_header(const SessionHeader& header) {
  const std::size_t n = header.device_names.size();
  if (header.device_limits.size() != n)
    throw std::invalid_argument("session log: as many device limits as device names are needed");
  std::size_t bytes = 8 + 4 + 4 + 8 + 4 + 4 + 4;
  for (const std::string& name : header.device_names) {
    if (name.size() > 0xFFFF) throw std::invalid_argument("session log: device name too long");
    bytes += 2 + name.size() + 7 * 8 + 1;
  }
  std::vector<std::byte> out(bytes);
  std::byte* p = out.data();
  std::memcpy(p, kMagic, 8);
  p += 8;
  put_bytes(p, kVersion);
  put_bytes(p, static_cast<std::uint32_t>(bytes));
  put_bytes(p, header.period_s);
  put_bytes(p, static_cast<std::uint32_t>(n));
  put_bytes(p, static_cast<std::uint32_t>(session_record_bytes(n)));
  for (std::size_t d = 0; d < n; ++d) {
    const std::string& name = header.device_names[d];
    const DeviceLimits& l = header.device_limits[d];
    put_bytes(p, static_cast<std::uint16_t>(name.size()));
    std::memcpy(p, name.data(), name.size());
    p += name.size();
    put_bytes(p, l.peak_force_n);
    put_bytes(p, l.stiffness_n_per_m);
    put_bytes(p, l.damping_ns_per_m);
    put_bytes(p, l.workspace_radius_m);
    put_bytes(p, l.workspace_center_m);
    put_bytes(p, static_cast<std::uint8_t>(l.has_force_output ? 1 : 0));
  }
  put_bytes(p, crc32({out.data(), bytes - 4}));
  return out;
}

void encode_session_record(std::span<std::byte> out, std::uint64_t tick, double time_s,
                           std::uint32_t loop_flags, std::span<const DeviceSample> samples,
                           std::span<const DeviceCommand> commands,
                           std::span<const std::uint16_t> safety_flags) {
  std::byte* p = out.data();
  put_bytes(p, tick);
  put_bytes(p, time_s);
  put_bytes(p, loop_flags);
  for (std::size_t d = 0; d < samples.size(); ++d) {
    const DeviceSample& s = samples[d];
    put_bytes(p, s.position_m);
    put_bytes(p, s.velocity_m_per_s);
    put_bytes(p, s.rotation_rad);
    put_bytes(p, s.timestamp_s);
    put_bytes(p, s.sequence);
    put_bytes(p, s.buttons);
    put_bytes(p, static_cast<std::uint8_t>(s.status));
    put_bytes(p, std::uint8_t{0});
    put_bytes(p, safety_flags[d]);
    put_bytes(p, commands[d].force_n);
  }
}

SessionLog read_session_log(const std::string& path) {
  return parse_session_log(read_regular_file(path, kMaxSessionLogBytes, "session log"), path);
}

namespace {

bool usable(double v) { return std::isfinite(v) && v >= 0.0; }

// Device d's status byte in a record: after the tick's fields and d device blocks, the
// device's position, velocity, rotation, timestamp, sequence and buttons.
constexpr std::size_t status_offset(std::size_t d) { return kTickBytes + d * kDeviceBytes + 9 * 8 + 8 + 8 + 4; }

// The first device whose status byte is no DeviceStatus (a log built or damaged by hand with
// a good CRC), or -1.
int bad_status_device(const std::byte* record, std::uint32_t devices) {
  for (std::uint32_t d = 0; d < devices; ++d)
    if (std::to_integer<unsigned>(record[status_offset(d)]) > static_cast<unsigned>(DeviceStatus::protocol_error))
      return static_cast<int>(d);
  return -1;
}

}  // namespace

SessionLog parse_session_log(std::string_view bytes, const std::string& path) {
  const auto* base = reinterpret_cast<const std::byte*>(bytes.data());
  const std::size_t size = bytes.size();
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument(path + ": not a readable graspsim session log (" + why + ")");
  };
  constexpr std::size_t fixed = 8 + 4 + 4 + 8 + 4 + 4;
  if (size < fixed + 4 || std::memcmp(base, kMagic, 8) != 0)
    throw bad("no GSPLOG01 header; was it written by graspsim?");
  const std::byte* p = base + 8;
  const auto version = get_bytes<std::uint32_t>(p);
  const auto header_bytes = get_bytes<std::uint32_t>(p);
  if (version != kVersion) throw bad("version " + std::to_string(version) + ", expected 1");
  if (header_bytes > size || header_bytes < fixed + 4) throw bad("header truncated");
  std::uint32_t stored_crc;
  std::memcpy(&stored_crc, base + header_bytes - 4, 4);
  if (crc32({base, header_bytes - 4u}) != stored_crc) throw bad("header checksum mismatch");

  SessionLog log;
  log.header.period_s = get_bytes<double>(p);
  if (!(log.header.period_s > 0.0 && log.header.period_s < 1.0))
    throw bad("its tick period is not in (0, 1) s; the header is damaged");
  const auto devices = get_bytes<std::uint32_t>(p);
  const auto record_bytes = get_bytes<std::uint32_t>(p);
  if (record_bytes != session_record_bytes(devices)) throw bad("record size does not match");
  for (std::uint32_t d = 0; d < devices; ++d) {
    if (static_cast<std::size_t>(p - base) + 2 > header_bytes) throw bad("header truncated");
    const auto len = get_bytes<std::uint16_t>(p);
    if (static_cast<std::size_t>(p - base) + len + 7 * 8 + 1 > header_bytes - 4u)
      throw bad("header truncated");
    log.header.device_names.emplace_back(reinterpret_cast<const char*>(p), len);
    p += len;
    DeviceLimits l;
    l.peak_force_n = get_bytes<double>(p);
    l.stiffness_n_per_m = get_bytes<double>(p);
    l.damping_ns_per_m = get_bytes<double>(p);
    l.workspace_radius_m = get_bytes<double>(p);
    l.workspace_center_m = get_bytes<glm::dvec3>(p);
    l.has_force_output = get_bytes<std::uint8_t>(p) != 0;
    if (!usable(l.peak_force_n) || !usable(l.stiffness_n_per_m) || !usable(l.damping_ns_per_m) ||
        !usable(l.workspace_radius_m) || !is_finite(l.workspace_center_m))
      throw bad("device " + std::to_string(d) + " ('" + log.header.device_names.back() +
                "') has limits that are not finite and non-negative; the header is damaged");
    log.header.device_limits.push_back(l);
  }

  std::size_t offset = header_bytes;
  const std::size_t count = (size - offset) / record_bytes;
  log.tick.reserve(count);
  log.samples.reserve(count * devices);
  while (offset + record_bytes <= size) {
    const std::byte* r = base + offset;
    std::uint32_t crc;
    std::memcpy(&crc, r + record_bytes - 4, 4);
    const auto at = [&] {
      return "record " + std::to_string(log.tick.size()) + " (byte offset " + std::to_string(offset) + ")";
    };
    if (crc32({r, record_bytes - 4u}) != crc) {  // the readable log ends here
      log.damage = at() + " fails its CRC-32 check";
      break;
    }
    if (const int d = bad_status_device(r, devices); d >= 0) {
      log.damage = at() + " holds status byte " + std::to_string(std::to_integer<int>(r[status_offset(d)])) +
                   " for device " + std::to_string(d) + ", which is no device status";
      break;
    }
    log.tick.push_back(get_bytes<std::uint64_t>(r));
    log.time_s.push_back(get_bytes<double>(r));
    log.loop_flags.push_back(get_bytes<std::uint32_t>(r));
    for (std::uint32_t d = 0; d < devices; ++d) {
      DeviceSample s;
      s.position_m = get_bytes<glm::dvec3>(r);
      s.velocity_m_per_s = get_bytes<glm::dvec3>(r);
      s.rotation_rad = get_bytes<glm::dvec3>(r);
      s.timestamp_s = get_bytes<double>(r);
      s.sequence = get_bytes<std::uint64_t>(r);
      s.buttons = get_bytes<std::uint32_t>(r);
      s.status = static_cast<DeviceStatus>(get_bytes<std::uint8_t>(r));
      r += 1;
      log.safety_flags.push_back(get_bytes<std::uint16_t>(r));
      log.commands.push_back(DeviceCommand{get_bytes<glm::dvec3>(r)});
      log.samples.push_back(s);
    }
    offset += record_bytes;
  }
  log.trailing_bytes = size - offset;
  log.source = path;
  if (log.damage.empty() && log.trailing_bytes > 0)
    log.damage = "a torn record of " + std::to_string(log.trailing_bytes) + " bytes at byte offset " + std::to_string(offset);
  return log;
}

namespace {

// RFC 4180: a field with a comma, quote or line break is quoted, its quotes doubled.
void append_csv_field(std::string& out, std::string_view field) {
  if (field.find_first_of(",\"\r\n") == std::string_view::npos) {
    out += field;
    return;
  }
  out += '"';
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

}  // namespace

void write_session_csv(const SessionLog& log, const std::function<void(std::string_view)>& write) {
  std::string out =
      "tick,time_s,loop_flags,device,px,py,pz,vx,vy,vz,rx,ry,rz,buttons,timestamp_s,"
      "sequence,status,safety_flags,fx,fy,fz\n";
  constexpr std::size_t piece = 64 * 1024;
  char numbers[512];  // the fields after the name: 16 numbers of at most 24 characters each
  for (std::size_t t = 0; t < log.ticks(); ++t) {
    for (std::size_t d = 0; d < log.devices(); ++d) {
      const DeviceSample& s = log.sample(t, d);
      const glm::dvec3& f = log.command(t, d).force_n;
      std::snprintf(numbers, sizeof numbers, "%" PRIu64 ",%.17g,%" PRIu32 ",", log.tick[t], log.time_s[t],
                    log.loop_flags[t]);
      out += numbers;
      append_csv_field(out, log.header.device_names[d]);
      std::snprintf(numbers, sizeof numbers,
                    ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%" PRIu32 ",%.17g,%" PRIu64
                    ",%s,%u,%.17g,%.17g,%.17g\n",
                    s.position_m[0], s.position_m[1], s.position_m[2], s.velocity_m_per_s[0],
                    s.velocity_m_per_s[1], s.velocity_m_per_s[2], s.rotation_rad[0], s.rotation_rad[1],
                    s.rotation_rad[2], s.buttons, s.timestamp_s, s.sequence, std::string(to_string(s.status)).c_str(),
                    static_cast<unsigned>(log.safety_flags[t * log.devices() + d]), f[0], f[1], f[2]);
      out += numbers;
      if (out.size() >= piece) {
        write(out);
        out.clear();
      }
    }
  }
  write(out);
}

}  // namespace graspsim::haptics
