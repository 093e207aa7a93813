// "hand": {"wrist_from": {"tracked_hand": FILE, "map": {...}}}: the palm driven each tick by a
// recording's wrist joint (scenes/session/tracked_wrist.hpp). The recording is read here, with
// the scene, so that a missing or malformed file is the scene's error before anything runs.
#include "haptics/tracked_hand.hpp"
#include "scenes/format/scene_loader_parts.hpp"

namespace graspsim::scenes::loader {

void read_wrist_from(const Context& c, const JsonValue& v, HandDescription& h) {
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
