#pragma once
// The OpenGloves serial protocol (LucidGloves and compatible DIY force-feedback gloves; the
// facts used are written out in haptics/README.md "The glove"): one input line per glove
// sample, keys of one or more capital letters each followed by its decimal value, ended by a
// newline; one output line per force-feedback command. Pure functions, no allocation: the
// tick parses and encodes with them.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace graspsim::haptics::hw {

inline constexpr int kGloveFingers = 5;  ///< thumb, index, middle, ring, pinky (keys A to E)
inline constexpr int kGloveJoints = 4;   ///< per-joint curls "(XAA)".."(XAD)" per finger
/// A line longer than this (newline not counted) is dropped whole: the longest well-formed
/// line (every key sent, 10-digit values) is under 300 bytes, a real glove's about 40.
inline constexpr std::size_t kGloveMaxLineBytes = 512;
/// The force-feedback values go from 0 (the finger is free) to this (the brake is fully on).
inline constexpr int kGloveBrakeMax = 1000;
/// Longest output line: "A1000B1000C1000D1000E1000\n".
inline constexpr std::size_t kGloveCommandMaxBytes = 26;

/// Button bits of GloveReading::buttons, in key order H..O (bit i is key 'H' + i).
enum GloveButton : std::uint32_t {
  glove_joystick_click = 1u << 0,  ///< H
  glove_trigger = 1u << 1,         ///< I
  glove_a = 1u << 2,               ///< J
  glove_b = 1u << 3,               ///< K
  glove_grab = 1u << 4,            ///< L (a gesture the firmware detected)
  glove_pinch = 1u << 5,           ///< M
  glove_menu = 1u << 6,            ///< N
  glove_calibrate = 1u << 7,       ///< O
};
/// The letters of the button bits, bit i at index i.
inline constexpr std::string_view kGloveButtonLetters = "HIJKLMNO";

/// One decoded line. Analog values are divided by the glove's max value (its ADC's top count).
struct GloveReading {
  std::array<double, kGloveFingers> curl{};  ///< whole-finger curl, 0 open .. 1 closed (A..E)
  /// Per joint: the joint's own value where sent ("(BAC)" is index joint 2), else the finger's
  /// whole curl.
  std::array<std::array<double, kGloveJoints>, kGloveFingers> joint_curl{};
  std::array<double, kGloveFingers> splay{};  ///< -1 .. 1, 0 where not sent ("(AB)".."(EB)")
  double joystick_x = 0.0, joystick_y = 0.0;  ///< -1 .. 1 (F, G); 0 where not sent
  double trigger = 0.0;                       ///< analog trigger 0 .. 1 (P)
  std::uint32_t buttons = 0;                  ///< GloveButton bits
  std::uint8_t curls_sent = 0;                ///< bit f: key A + f was in the line
  std::uint8_t splay_sent = 0;                ///< bit f: splay of finger f was in the line
  std::array<std::uint8_t, kGloveFingers> joints_sent{};  ///< bit j: joint j of the finger was sent
};

/// What parse_glove_line made of a line.
enum class GloveLine : std::uint8_t {
  ok = 0,
  info,          ///< a "Z" info line (firmware version, hand): not a sample, not an error
  empty,         ///< nothing but an optional '\r'
  unknown_key,   ///< a key the protocol has no meaning for, e.g. "Q" or "(AC)"
  bad_value,     ///< a scalar key without digits, a button key with digits, a key sent twice
  out_of_range,  ///< a value above the max value (or too many digits to be one)
  garbage,       ///< a byte that is neither a key nor a digit
  too_long,      ///< longer than kGloveMaxLineBytes (found by the line assembler)
};
std::string_view to_string(GloveLine status);

/// Parses one line, without its '\n' (a trailing '\r' is allowed). max_value > 0 is the count
/// of a fully closed finger (4095 for a 12-bit ADC). `out` is written only when the status is ok.
GloveLine parse_glove_line(std::string_view line, int max_value, GloveReading& out);

/// Writes "A<thumb>B<index>C<middle>D<ring>E<pinky>\n" into out (at least
/// kGloveCommandMaxBytes), each value clamped to 0..kGloveBrakeMax; returns the bytes written.
std::size_t encode_glove_command(const std::array<int, kGloveFingers>& brakes, std::span<char> out);

/// The brake value for a finger's force: 0 when free (|F| <= 0), rising linearly with the
/// force's norm to kGloveBrakeMax at full_force_n and saturating there; rounded to nearest.
int glove_brake_for_force(double force_norm_n, double full_force_n);

}  // namespace graspsim::haptics::hw
