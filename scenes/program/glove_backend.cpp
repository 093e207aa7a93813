#include "scenes/program/glove_backend.hpp"

#include <unistd.h>

#include <cstdio>

#include "haptics/numbers.hpp"

namespace graspsim::haptics::hw {
namespace {

double number_in(const DeviceOptions& o, std::string_view key, double lo, double hi, double fallback, const char* unit) {
  const auto it = o.find(key);
  if (it == o.end()) return fallback;
  const ParsedNumber n = parse_number(it->second);
  if (n.status != NumberStatus::ok || !(n.value >= lo && n.value <= hi)) {
    char range[120];
    std::snprintf(range, sizeof range, "a number from %g to %g %s", lo, hi, unit);
    throw DeviceError("glove: option " + std::string(key) + "='" + it->second + "' must be " + range);
  }
  return n.value;
}

}  // namespace

std::vector<OptionInfo> glove_option_infos() {
  return {{"port", "the glove's serial port, e.g. /dev/ttyUSB0 or /dev/serial/by-id/usb-..."},
          {"usb_id", "instead of port: a part of the port's /dev/serial/by-id name, e.g. 1a86_USB_Serial"},
          {"baud", "the firmware's serial speed; default 115200"},
          {"finger", "thumb, index, middle, ring or pinky; default: glove:0 the thumb .. glove:4 the pinky"},
          {"max_value", "the count of a fully curled finger (the ADC's top); default 4095"},
          {"full_brake_force_n", "the finger force at which its brake is fully on, N; default 4"},
          {"line_timeout_s", "the glove's watchdog: longest gap between lines, s; default 0.1"},
          {"first_line_timeout_s", "how long open waits for the first line, s; default 3"},
          {"side", "right or left: the hand whose fingertips the curls give; default right"}};
}

GloveOptions glove_options_from(const DeviceOptions& o) {
  GloveOptions g;
  const auto port = o.find("port");
  const auto usb = o.find("usb_id");
  if (port != o.end() && usb != o.end())
    throw DeviceError("glove: give option port or option usb_id, not both");
  if (port != o.end()) {
    g.port = port->second;
    if (g.port.empty()) throw DeviceError("glove: option port is empty: name the glove's serial port, e.g. port=/dev/ttyUSB0");
  } else if (usb != o.end()) {
    g.port = find_serial_port_by_id(usb->second);
    if (g.port.empty())
      throw DeviceError("glove: no port in /dev/serial/by-id has '" + usb->second +
                        "' in its name: plug the glove in, or see `ls /dev/serial/by-id`");
  } else {
    throw DeviceError("glove: option port is missing: name the glove's serial port, e.g. port=/dev/ttyUSB0 "
                      "(`graspsim devices` lists the ports)");
  }
  g.baud = static_cast<int>(number_in(o, "baud", 1, 4000000, g.baud, "baud"));
  if (!glove_baud_supported(g.baud))
    throw DeviceError("glove: option baud=" + std::to_string(g.baud) +
                      " is not a standard serial speed (9600, 19200, 38400, 57600, 115200, 230400, 460800, 500000, "
                      "921600, 1000000, 2000000 or 4000000)");
  g.max_value = static_cast<int>(number_in(o, "max_value", 1, 1 << 24, g.max_value, "counts"));
  g.full_brake_force_n = number_in(o, "full_brake_force_n", 0.01, 100.0, g.full_brake_force_n, "N");
  g.line_timeout_s = number_in(o, "line_timeout_s", 0.002, 10.0, g.line_timeout_s, "s");
  g.first_line_timeout_s = number_in(o, "first_line_timeout_s", 0.002, 60.0, g.first_line_timeout_s, "s");
  if (const auto s = o.find("side"); s != o.end()) {
    if (s->second == "right") g.side = avatar::Side::right;
    else if (s->second == "left") g.side = avatar::Side::left;
    else throw DeviceError("glove: option side='" + s->second + "' must be right or left");
  }
  return g;
}

int glove_finger_from(const DeviceOptions& o, int index) {
  if (const auto it = o.find("finger"); it != o.end()) {
    const int f = glove_finger_index(it->second);
    if (f < 0) throw DeviceError("glove: option finger='" + it->second + "' must be thumb, index, middle, ring or pinky");
    return f;
  }
  if (index < 0 || index >= kGloveFingers)
    throw DeviceError("glove:" + std::to_string(index) + ": a glove has 5 fingers, glove:0 (thumb) to glove:4 (pinky); "
                      "or name it with option finger=");
  return index;
}

std::vector<DeviceInfo> describe_gloves(const DeviceOptions& o) {
  std::vector<DeviceInfo> out;
  if (o.count("port") != 0 || o.count("usb_id") != 0) {
    const GloveOptions g = glove_options_from(o);
    if (::access(g.port.c_str(), F_OK) != 0)
      throw DeviceError("no port " + g.port + ": plug the glove in, or see `ls /dev/serial/by-id`");
    static constexpr const char* kNames[] = {"thumb", "index", "middle", "ring", "pinky"};
    for (int f = 0; f < kGloveFingers; ++f)
      out.push_back({"glove:" + std::to_string(f), "glove",
                     std::string("OpenGloves glove on ") + g.port + " at " + std::to_string(g.baud) + " baud, " + kNames[f]});
    return out;
  }
  const std::vector<std::string> ports = list_serial_ports_by_id();
  for (std::size_t i = 0; i < ports.size(); ++i)
    out.push_back({"glove:" + std::to_string(i), "glove",
                   "serial port " + ports[i] + " (a glove? probe with --option port=" + ports[i] + ")"});
  return out;
}

std::unique_ptr<Device> make_glove_finger(int index, const DeviceOptions& o) {
  const GloveOptions g = glove_options_from(o);
  const int finger = glove_finger_from(o, index);
  return std::make_unique<GloveFingerDevice>("glove:" + std::to_string(index), glove_link_for(g), finger);
}

void register_glove(Registry& registry) {
  registry.add({"glove",
                "OpenGloves force-feedback glove (LucidGloves and compatible) on a serial port, one device per finger",
                glove_option_infos(),
                [](const DeviceOptions& o) { return describe_gloves(o); },
                [](int index, const DeviceOptions& o) { return make_glove_finger(index, o); }});
}

}  // namespace graspsim::haptics::hw
