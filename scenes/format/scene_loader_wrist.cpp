// "hand": {"wrist_from": {"tracked_hand": FILE, "map": {...}}}: the palm driven each tick by a
// recording's wrist joint (scenes/session/tracked_wrist.hpp). The recording is read here, with
// the scene, so that a missing or malformed file is the scene's error before anything runs.
// "wrist_from": {"device": {...}}: by a second device's sample (scenes/session/device_wrist.hpp).
#include <algorithm>
#include <iterator>

#include "haptics/tracked_hand.hpp"
#include "scenes/format/scene_loader_parts.hpp"

namespace graspsim::scenes::loader {

namespace {

// The backends whose sample can be a palm: a point (falcon), six axes (spacemouse), and the
// offline ones the tests drive it with. A glove's points are fingertips in the palm's own frame,
// a tracked hand's wrist is {"tracked_hand": FILE}, an operator is a finger feeling a force.
constexpr std::string_view kWristBackends[] = {"falcon", "spacemouse", "scripted", "replay"};

// "wrist_from": {"device": {...}}: the palm from one more device's sample (scenes/session/device_wrist.hpp)
void read_wrist_device(const Context& c, const JsonValue& v, HandDescription& h) {
  v.expect_keys({"device"});
  const JsonValue d = v.at("device", "");
  WristFromDescription w;
  w.device = read_device(c, d);
  const std::string& backend = w.device->backend;
  if (std::find(std::begin(kWristBackends), std::end(kWristBackends), backend) == std::end(kWristBackends)) {
    d.at("backend", "").fail_with("a " + backend + " device cannot be the wrist: give \"falcon\" (its point) or \"spacemouse\" "
                                  "(its six axes), or \"scripted\" or \"replay\" offline" +
                                  (backend == "tracked_hand" ? "; a recording's wrist is {\"tracked_hand\": FILE}" : ""));
  }
  // the wrist pushes nothing back: its command is always zero
  if (const auto m = d.find("map"); m && m->has("force_scale"))
    m->at("force_scale", "").fail_with("the wrist device gets no force (its command is always zero): remove \"force_scale\"");
  h.wrist_from = std::move(w);
}

}  // namespace

void read_wrist_from(const Context& c, const JsonValue& v, HandDescription& h) {
  if (v.has("device")) {
    if (v.has("tracked_hand")) v.fail_with("give \"tracked_hand\" (a recording's wrist) or \"device\" (a second device), not both");
    read_wrist_device(c, v, h);
    return;
  }
  v.expect_keys({"tracked_hand", "map"});
  const JsonValue file = v.at("tracked_hand", "the tracked-hand recording (.csv or .json) whose wrist joint sets the palm");
  WristFromDescription w;
  w.file = c.resolve(file, file.string("a tracked-hand recording file name"));
  haptics::TrackedHandRecording rec;
  try {
    rec = haptics::read_tracked_hand_file(w.file);
  } catch (const std::exception& e) {
    file.fail_with(e.what());
  }
  const char* side = h.side == HandDescription::Side::left ? "left" : "right";
  if (rec.side && *rec.side != side) {
    file.fail_with(w.file + " records a " + *rec.side + " hand but the scene's hand is " + side + ": give \"side\": \"" +
                   *rec.side + "\"");
  }
  const auto wrist = static_cast<std::size_t>(haptics::tracked_hand_joint("wrist"));
  for (const haptics::TrackedHandFrame& f : rec.frames)
    w.keys.push_back({f.time_s, f.joints[wrist].position_m, f.joints[wrist].orientation});
  if (const auto m = v.find("map")) {
    m->expect_keys({"scale", "orientation", "offset_m"});
    w.map = read_map(*m);
  }
  h.wrist_from = std::move(w);
}

}  // namespace graspsim::scenes::loader
