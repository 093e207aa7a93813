// The OpenGloves line codec (haptics/README.md "The glove" states the protocol). Stricter than
// the reference driver, which skips bytes it does not know: a line with anything unexpected is
// dropped whole, since a glove that sends bytes nobody defined is more likely noise or a baud
// mismatch than a new key, and a wrong curl would drive a finger.
#include "haptics/hw/opengloves_protocol.hpp"

#include <charconv>
#include <cmath>

namespace graspsim::haptics::hw {
namespace {

bool is_upper(char c) { return c >= 'A' && c <= 'Z'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// What a key means: its kind and, for finger keys, the finger and joint.
enum class Kind : std::uint8_t { none, curl, joint, splay, joystick_x, joystick_y, trigger, button, info };
struct Key {
  Kind kind = Kind::none;
  int finger = 0;  ///< curl, joint, splay; the button bit for buttons
  int joint = 0;
};

Key single_key(char c) {
  if (c >= 'A' && c <= 'E') return {Kind::curl, c - 'A', 0};
  if (c == 'F') return {Kind::joystick_x};
  if (c == 'G') return {Kind::joystick_y};
  if (c >= 'H' && c <= 'O') return {Kind::button, c - 'H', 0};
  if (c == 'P') return {Kind::trigger};
  if (c == 'Z') return {Kind::info};
  return {};
}

// "(XB)": splay of finger X; "(XAJ)": joint J (A..D) of finger X; "(Z..)": info.
Key bracket_key(std::string_view k) {
  if (!k.empty() && k[0] == 'Z') return {Kind::info};
  if (k.size() == 2 && k[0] >= 'A' && k[0] <= 'E' && k[1] == 'B') return {Kind::splay, k[0] - 'A', 0};
  if (k.size() == 3 && k[0] >= 'A' && k[0] <= 'E' && k[1] == 'A' && k[2] >= 'A' && k[2] <= 'D')
    return {Kind::joint, k[0] - 'A', k[2] - 'A'};
  return {};
}

}  // namespace

std::string_view to_string(GloveLine s) {
  switch (s) {
    case GloveLine::ok: return "ok";
    case GloveLine::info: return "info";
    case GloveLine::empty: return "empty";
    case GloveLine::unknown_key: return "unknown_key";
    case GloveLine::bad_value: return "bad_value";
    case GloveLine::out_of_range: return "out_of_range";
    case GloveLine::garbage: return "garbage";
    case GloveLine::too_long: return "too_long";
  }
  return "?";
}

GloveLine parse_glove_line(std::string_view line, int max_value, GloveReading& out) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line.size() > kGloveMaxLineBytes) return GloveLine::too_long;
  if (line.empty()) return GloveLine::empty;
  GloveReading r;
  std::uint32_t seen_single = 0;  // bit per letter, to refuse a key sent twice
  const double top = static_cast<double>(max_value);
  std::size_t i = 0;
  while (i < line.size()) {
    Key key;
    if (line[i] == '(') {
      const std::size_t close = line.find(')', i + 1);
      if (close == std::string_view::npos) return GloveLine::garbage;
      const std::string_view inner = line.substr(i + 1, close - i - 1);
      for (const char c : inner)
        if (!is_upper(c)) return GloveLine::garbage;
      key = bracket_key(inner);
      i = close + 1;
    } else if (is_upper(line[i])) {
      key = single_key(line[i]);
      if (key.kind != Kind::none) {
        const std::uint32_t bit = 1u << (line[i] - 'A');
        if (seen_single & bit) return GloveLine::bad_value;
        seen_single |= bit;
      }
      ++i;
    } else {
      return GloveLine::garbage;
    }
    if (key.kind == Kind::none) return GloveLine::unknown_key;
    if (key.kind == Kind::info) return GloveLine::info;
    std::size_t end = i;
    while (end < line.size() && is_digit(line[end])) ++end;
    if (key.kind == Kind::button) {
      if (end != i) return GloveLine::bad_value;  // a button is pressed by being sent
      r.buttons |= 1u << key.finger;
      continue;
    }
    if (end == i) return GloveLine::bad_value;
    std::uint32_t count = 0;
    const auto [ptr, ec] = std::from_chars(line.data() + i, line.data() + end, count);
    if (ec != std::errc() || ptr != line.data() + end || count > static_cast<std::uint32_t>(max_value))
      return GloveLine::out_of_range;
    i = end;
    const double v = static_cast<double>(count) / top;
    const auto f = static_cast<std::size_t>(key.finger);
    switch (key.kind) {
      case Kind::curl:
        r.curl[f] = v;
        r.curls_sent |= static_cast<std::uint8_t>(1u << f);
        break;
      case Kind::joint: {
        const std::uint8_t bit = static_cast<std::uint8_t>(1u << key.joint);
        if (r.joints_sent[f] & bit) return GloveLine::bad_value;
        r.joints_sent[f] |= bit;
        r.joint_curl[f][static_cast<std::size_t>(key.joint)] = v;
        break;
      }
      case Kind::splay:
        if (r.splay_sent & (1u << f)) return GloveLine::bad_value;
        r.splay[f] = 2.0 * v - 1.0;  // the protocol's splay is centred: half the max is straight
        r.splay_sent |= static_cast<std::uint8_t>(1u << f);
        break;
      case Kind::joystick_x: r.joystick_x = 2.0 * v - 1.0; break;
      case Kind::joystick_y: r.joystick_y = 2.0 * v - 1.0; break;
      case Kind::trigger: r.trigger = v; break;
      default: break;
    }
  }
  for (std::size_t f = 0; f < kGloveFingers; ++f)
    for (std::size_t j = 0; j < kGloveJoints; ++j)
      if (!(r.joints_sent[f] & (1u << j))) r.joint_curl[f][j] = r.curl[f];
  out = r;
  return GloveLine::ok;
}

std::size_t encode_glove_command(const std::array<int, kGloveFingers>& brakes, std::span<char> out) {
  if (out.size() < kGloveCommandMaxBytes) return 0;
  char* p = out.data();
  char* const end = out.data() + out.size();
  for (int f = 0; f < kGloveFingers; ++f) {
    *p++ = static_cast<char>('A' + f);
    int v = brakes[static_cast<std::size_t>(f)];
    v = v < 0 ? 0 : (v > kGloveBrakeMax ? kGloveBrakeMax : v);
    p = std::to_chars(p, end, v).ptr;
  }
  *p++ = '\n';
  return static_cast<std::size_t>(p - out.data());
}

int glove_brake_for_force(double force_norm_n, double full_force_n) {
  if (!(force_norm_n > 0.0) || !(full_force_n > 0.0)) return 0;  // free, or NaN: never brake
  if (force_norm_n >= full_force_n) return kGloveBrakeMax;
  return static_cast<int>(std::lround(force_norm_n / full_force_n * kGloveBrakeMax));
}

}  // namespace graspsim::haptics::hw
