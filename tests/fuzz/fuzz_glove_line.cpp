// libFuzzer harness: the glove's byte stream (GloveLineAssembler, parse_glove_line). Any bytes:
// no crash, and every reading accepted is in range and re-parses to itself.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "haptics/hw/glove_serial.hpp"
#include "haptics/hw/opengloves_protocol.hpp"

namespace hw = graspsim::haptics::hw;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hw::GloveLineAssembler lines;
  const std::span<const char> bytes(reinterpret_cast<const char*>(data), size);
  lines.feed(
      bytes,
      [](std::string_view line) {
        hw::GloveReading r;
        if (hw::parse_glove_line(line, 4095, r) != hw::GloveLine::ok) return;
        for (std::size_t f = 0; f < 5; ++f) {
          if (!(r.curl[f] >= 0.0 && r.curl[f] <= 1.0) || !(r.splay[f] >= -1.0 && r.splay[f] <= 1.0)) __builtin_trap();
          for (const double j : r.joint_curl[f])
            if (!(j >= 0.0 && j <= 1.0)) __builtin_trap();
        }
        hw::GloveReading again;
        if (hw::parse_glove_line(line, 4095, again) != hw::GloveLine::ok || again.curl != r.curl) __builtin_trap();
      },
      [] {});
  // the command encoder, from the first bytes as brake values
  std::array<int, 5> brakes{};
  for (std::size_t i = 0; i < 5 && 2 * i + 1 < size; ++i) brakes[i] = (data[2 * i] << 8 | data[2 * i + 1]) - 20000;
  std::array<char, hw::kGloveCommandMaxBytes> out{};
  const std::size_t n = hw::encode_glove_command(brakes, out);
  if (n < 11 || n > out.size() || out[n - 1] != '\n') __builtin_trap();
  return 0;
}
