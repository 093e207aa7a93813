// Keyframed trajectories: parsing, validation and interpolation.
#include "haptics/trajectory.hpp"
#include "haptics/finite.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "haptics/file_io.hpp"
#include "haptics/numbers.hpp"
#include "haptics/registry.hpp"
#include "haptics/text_parsing.hpp"

namespace graspsim::haptics {

Trajectory::Trajectory(std::vector<Keyframe> keyframes, Interpolation interpolation, bool loop,
                       std::string_view where)
    : keyframes_(std::move(keyframes)), interpolation_(interpolation), loop_(loop) {
  const std::string at(where);
  if (keyframes_.empty()) throw std::invalid_argument(at + ": no keyframes; give at least one");
  for (std::size_t i = 0; i < keyframes_.size(); ++i) {
    const Keyframe& k = keyframes_[i];
    if (!std::isfinite(k.time_s) || !is_finite(k.position_m))
      throw std::invalid_argument(at + ": keyframe " + std::to_string(i) +
                                  " has a time or position that is not a finite number");
    if (k.time_s < 0.0)
      throw std::invalid_argument(at + ": keyframe " + std::to_string(i) + " is at " + std::to_string(k.time_s) +
                                  " s; times are 0 or later");
    if (k.buttons > max_keyframe_buttons)
      throw std::invalid_argument(at + ": keyframe " + std::to_string(i) + " holds buttons " + std::to_string(k.buttons) +
                                  "; a button mask is from 0 to " + std::to_string(max_keyframe_buttons));
    if (i > 0 && !(k.time_s > keyframes_[i - 1].time_s))
      throw std::invalid_argument(at + ": keyframe " + std::to_string(i) +
                                  " does not come after the one before; times must increase");
  }
  if (loop_ && keyframes_.size() < 2)
    throw std::invalid_argument(at + ": a looping trajectory needs at least two keyframes");
}

TrajectoryPoint Trajectory::evaluate(double t_s) const {
  TrajectoryPoint out;
  const KeyframeSpan at = locate(std::span<const Keyframe>(keyframes_), t_s, loop_, [](const Keyframe& k) { return k.time_s; });
  if (at.segment == 0 || at.segment == keyframes_.size()) {  // holding the first or the last
    const Keyframe& k = at.segment == 0 ? keyframes_.front() : keyframes_.back();
    out.position_m = k.position_m;
    out.buttons = k.buttons;
    return out;
  }
  const Keyframe& k1 = keyframes_[at.segment];
  const Keyframe& k0 = keyframes_[at.segment - 1];
  const Blend b = blend(interpolation_, at.fraction);
  const double shape = b.shape, rate = b.slope / at.duration_s;  // position fraction and its time derivative
  for (int a = 0; a < 3; ++a) {
    const double delta = k1.position_m[a] - k0.position_m[a];
    out.position_m[a] = k0.position_m[a] + delta * shape;
    out.velocity_m_per_s[a] = delta * rate;
  }
  out.buttons = k0.buttons;
  return out;
}

Trajectory Trajectory::from_file(const std::string& path) {
  if (!ends_with(path, ".json") && !ends_with(path, ".csv"))
    throw std::invalid_argument("trajectory file '" + path + "': unknown format; use a .json or .csv file");
  const std::string text = read_regular_file(path, max_file_bytes, "trajectory file");
  if (ends_with(path, ".json")) return from_json_text(text, path);
  return from_csv_text(text, path);
}

Trajectory Trajectory::from_json_text(std::string_view text, std::string_view where) {
  const std::string at(where);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number beyond the doubles (found by fuzzing)
    throw std::invalid_argument(at + ": not valid JSON (" + e.what() + ")");
  }
  try {
    if (!j.is_object()) throw std::invalid_argument(at + ": needs an object {\"keyframes\": [...]}");
    expect_keys(j, {"interpolation", "loop", "keyframes"}, at);
    Interpolation interp = Interpolation::linear;
    if (j.contains("interpolation")) {
      const auto& i = j["interpolation"];
      const std::string name = i.is_string() ? i.get<std::string>() : std::string();
      if (name == "minimum_jerk") interp = Interpolation::minimum_jerk;
      else if (name != "linear")
        throw std::invalid_argument(at + ": /interpolation: " + (i.is_string() ? "'" + name + "' is unknown" : "not a string") +
                                    "; use \"linear\" or \"minimum_jerk\"");
    }
    if (j.contains("loop") && !j["loop"].is_boolean())
      throw std::invalid_argument(at + ": /loop: not true or false");
    if (!j.contains("keyframes") || !j["keyframes"].is_array())
      throw std::invalid_argument(at + ": needs a \"keyframes\" array of {\"t\", \"p\"} objects");
    std::vector<Keyframe> keys;
    for (std::size_t i = 0; i < j["keyframes"].size(); ++i) {
      const auto& k = j["keyframes"][i];
      const std::string place = at + ": /keyframes/" + std::to_string(i);
      if (!k.is_object()) throw std::invalid_argument(place + ": not an object {\"t\", \"p\", \"buttons\"}");
      expect_keys(k, {"t", "p", "buttons"}, place);
      if (!k.contains("t") || !k.contains("p") || !k["p"].is_array() || k["p"].size() != 3)
        throw std::invalid_argument(place + ": needs \"t\" (s) and \"p\" ([x, y, z] in m)");
      if (!k["t"].is_number()) throw std::invalid_argument(place + "/t: not a number (seconds, 0 or later)");
      for (int a = 0; a < 3; ++a)
        if (!k["p"][a].is_number()) throw std::invalid_argument(place + "/p: not three numbers (metres)");
      Keyframe key;
      key.time_s = k["t"].get<double>();
      for (int a = 0; a < 3; ++a) key.position_m[a] = k["p"][a].get<double>();
      if (k.contains("buttons")) {
        const auto& b = k["buttons"];
        // a negative or fractional mask was converted silently (-1 held every button)
        if (!b.is_number_unsigned() || b.get<std::uint64_t>() > max_keyframe_buttons)
          throw std::invalid_argument(place + "/buttons: " + b.dump() + " is not a button mask from 0 to " +
                                      std::to_string(max_keyframe_buttons) + " (bit i = button i)");
        key.buttons = b.get<std::uint32_t>();
      }
      keys.push_back(key);
    }
    return Trajectory(std::move(keys), interp, j.value("loop", false), where);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(at + ": wrong type in the trajectory (" + e.what() + ")");
  }
}

Trajectory Trajectory::from_csv_text(std::string_view text, std::string_view where) {
  const std::string at(where);
  std::vector<Keyframe> keys;
  int line_no = 0;
  bool header_seen = false;
  bool with_buttons = false;
  std::size_t offset = 0;
  std::string_view line;
  while (next_line(text, offset, line)) {
    ++line_no;
    const std::string place = at + ":" + std::to_string(line_no);
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      if (line != "t,x,y,z" && line != "t,x,y,z,buttons")
        throw std::invalid_argument(place + ": the first line must be the header t,x,y,z or t,x,y,z,buttons");
      with_buttons = line.size() > 7;
      header_seen = true;
      continue;
    }
    std::string_view cells[5];
    std::size_t count = 0, from = 0;
    for (;;) {
      const std::size_t comma = line.find(',', from);
      if (count < 5) cells[count] = line.substr(from, comma == std::string_view::npos ? std::string_view::npos : comma - from);
      ++count;
      if (comma == std::string_view::npos) break;
      from = comma + 1;
    }
    const std::size_t want = with_buttons ? 5 : 4;
    if (count != want)
      throw std::invalid_argument(place + ": expected " + std::to_string(want) + " comma-separated values, got " +
                                  std::to_string(count));
    const char* names[] = {"t", "x", "y", "z"};
    double values[4];
    for (int c = 0; c < 4; ++c) {
      const ParsedNumber n = parse_number(cells[c]);
      if (n.status != NumberStatus::ok)
        throw std::invalid_argument(place + ": " + names[c] + "='" + std::string(cells[c]) +
                                    "' is not a finite number (seconds and metres, e.g. 0.5)");
      values[c] = n.value;
    }
    Keyframe k;
    k.time_s = values[0];
    k.position_m = {values[1], values[2], values[3]};
    if (with_buttons && (!parse_uint32(cells[4], k.buttons) || k.buttons > max_keyframe_buttons))
      throw std::invalid_argument(place + ": buttons='" + std::string(cells[4]) + "' is not a whole number from 0 to " +
                                  std::to_string(max_keyframe_buttons) + " (bit i = button i)");
    if (values[0] < 0.0)
      throw std::invalid_argument(place + ": t='" + std::string(cells[0]) + "' is negative; times are 0 s or later");
    keys.push_back(k);
  }
  if (!header_seen) throw std::invalid_argument(at + ": empty; needs the header t,x,y,z");
  return Trajectory(std::move(keys), Interpolation::linear, false, where);
}

std::vector<std::string> Trajectory::builtin_names() { return {"still", "press", "square"}; }

Trajectory Trajectory::builtin(std::string_view name) {
  if (name == "still") return Trajectory({{0.0, {0, 0, 0}, 0}}, Interpolation::linear, false, name);
  if (name == "press")
    return Trajectory({{0.0, {0, 0, 0.02}, 0}, {1.0, {0, 0, -0.01}, 1}, {2.0, {0, 0, -0.01}, 1},
                       {3.0, {0, 0, 0.02}, 0}},
                      Interpolation::minimum_jerk, false, name);
  if (name == "square")
    return Trajectory({{0.0, {-0.02, -0.02, 0}, 0}, {1.0, {0.02, -0.02, 0}, 0},
                       {2.0, {0.02, 0.02, 0}, 0}, {3.0, {-0.02, 0.02, 0}, 0},
                       {4.0, {-0.02, -0.02, 0}, 0}},
                      Interpolation::linear, true, name);
  std::string known;
  for (const auto& n : builtin_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("no built-in trajectory '" + std::string(name) + "'; built in: " +
                              known + " (or give a .json/.csv file)");
}

}  // namespace graspsim::haptics
