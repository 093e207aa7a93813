// libFuzzer harness: the tracked-hand readers (CSV when the input starts with '#' or 't', JSON
// otherwise). An accepted recording has finite positions and radii, unit quaternions and times
// that increase from 0.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "haptics/finite.hpp"
#include "haptics/tracked_hand.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace graspsim::haptics;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const bool csv = !text.empty() && (text[0] == '#' || text[0] == 't');
    const TrackedHandRecording r = csv ? parse_tracked_hand_csv(text, "fuzz.csv") : parse_tracked_hand_json(text, "fuzz.json");
    double last = -1.0;
    for (const TrackedHandFrame& f : r.frames) {
      if (!(f.time_s > last) || f.time_s < 0.0) __builtin_trap();
      last = f.time_s;
      for (const TrackedJointSample& j : f.joints) {
        const double n = std::sqrt(j.orientation.w * j.orientation.w + j.orientation.x * j.orientation.x +
                                   j.orientation.y * j.orientation.y + j.orientation.z * j.orientation.z);
        if (!is_finite(j.position_m) || !(j.radius_m >= 0.0) || !std::isfinite(j.radius_m) || std::abs(n - 1.0) > 1e-12)
          __builtin_trap();
      }
    }
  } catch (const std::invalid_argument&) {
    // a refused file is the expected answer to most inputs
  }
  return 0;
}
