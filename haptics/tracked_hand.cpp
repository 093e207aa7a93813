// Tracked-hand recordings: the OpenXR joint layout, the CSV and JSON readers and the CSV writer.
#include "haptics/tracked_hand.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "haptics/file_io.hpp"
#include "haptics/numbers.hpp"
#include "haptics/text_parsing.hpp"

namespace graspsim::haptics {
namespace {

constexpr std::array<std::string_view, kTrackedHandJoints> kNames = {
    "palm",              "wrist",             "thumb_metacarpal",  "thumb_proximal",      "thumb_distal",
    "thumb_tip",         "index_metacarpal",  "index_proximal",    "index_intermediate",  "index_distal",
    "index_tip",         "middle_metacarpal", "middle_proximal",   "middle_intermediate", "middle_distal",
    "middle_tip",        "ring_metacarpal",   "ring_proximal",     "ring_intermediate",   "ring_distal",
    "ring_tip",          "little_metacarpal", "little_proximal",   "little_intermediate", "little_distal",
    "little_tip"};

// Per joint: position, quaternion in OpenXR's (x, y, z, w) order, radius.
constexpr int kValuesPerJoint = 8;
constexpr std::array<std::string_view, kValuesPerJoint> kFields = {"px", "py", "pz", "qx", "qy", "qz", "qw", "radius"};
constexpr std::size_t kCsvColumns = 1 + kTrackedHandJoints * kValuesPerJoint;

std::string column_name(std::size_t column) {
  if (column == 0) return "t";
  const std::size_t j = (column - 1) / kValuesPerJoint, v = (column - 1) % kValuesPerJoint;
  return std::string(kNames[j]) + "_" + std::string(kFields[v]);
}

// One joint from its 8 values; `place` names the frame (and the joint is named here).
TrackedJointSample joint_of(const double* v, int joint, const std::string& place) {
  TrackedJointSample s;
  s.position_m = {v[0], v[1], v[2]};
  const glm::dquat q(v[6], v[3], v[4], v[5]);
  const double norm = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  const std::string name(kNames[static_cast<std::size_t>(joint)]);
  if (!(std::abs(norm - 1.0) <= TrackedHandRecording::quaternion_norm_tolerance))
    throw std::invalid_argument(place + ": " + name + "'s quaternion has norm " + format_number(norm) +
                                "; give a unit quaternion in the order qx, qy, qz, qw");
  s.orientation = q / norm;
  if (!(v[7] >= 0.0))
    throw std::invalid_argument(place + ": " + name + "_radius is " + format_number(v[7]) + "; a joint radius is 0 m or more");
  s.radius_m = v[7];
  return s;
}

void check_times(const TrackedHandRecording& r) {
  if (r.frames.empty()) throw std::invalid_argument(r.source + ": no frames; give at least one");
  for (std::size_t i = 0; i < r.frames.size(); ++i) {
    const double t = r.frames[i].time_s;
    if (t < 0.0)
      throw std::invalid_argument(r.source + ": frame " + std::to_string(i) + " is at " + format_number(t) +
                                  " s; times are 0 s or later");
    if (i > 0 && !(t > r.frames[i - 1].time_s))
      throw std::invalid_argument(r.source + ": frame " + std::to_string(i) + " at " + format_number(t) +
                                  " s does not come after the one before; times must increase");
  }
}

std::string checked_side(const std::string& side, const std::string& place) {
  if (side != "right" && side != "left")
    throw std::invalid_argument(place + ": side '" + side + "' is unknown; use \"right\" or \"left\"");
  return side;
}

}  // namespace

std::string_view tracked_hand_joint_name(int joint) { return kNames[static_cast<std::size_t>(joint)]; }

int tracked_hand_joint(std::string_view name) {
  for (int j = 0; j < kTrackedHandJoints; ++j)
    if (kNames[static_cast<std::size_t>(j)] == name) return j;
  return -1;
}

std::string tracked_hand_csv_header() {
  std::string h;
  for (std::size_t c = 0; c < kCsvColumns; ++c) {
    if (c > 0) h += ',';
    h += column_name(c);
  }
  return h;
}

TrackedHandRecording read_tracked_hand_file(const std::string& path) {
  if (!ends_with(path, ".json") && !ends_with(path, ".csv"))
    throw std::invalid_argument("tracked-hand file '" + path + "': unknown format; use a .csv or .json file");
  const std::string text = read_regular_file(path, TrackedHandRecording::max_file_bytes, "tracked-hand file");
  return ends_with(path, ".json") ? parse_tracked_hand_json(text, path) : parse_tracked_hand_csv(text, path);
}

TrackedHandRecording parse_tracked_hand_csv(std::string_view text, std::string_view where) {
  TrackedHandRecording r;
  r.source = std::string(where);
  // count the data lines first: the frame limit is refused before anything is allocated for them
  std::size_t lines = 0, at = 0;
  std::string_view line;
  while (next_line(text, at, line))
    if (!line.empty() && line[0] != '#') ++lines;
  if (lines > TrackedHandRecording::max_frames + 1)
    throw std::invalid_argument(r.source + ": " + std::to_string(lines - 1) + " frames, more than the limit of " +
                                std::to_string(TrackedHandRecording::max_frames) + "; split the recording");
  if (lines > 0) r.frames.reserve(lines - 1);
  const std::string header = tracked_hand_csv_header();
  bool header_seen = false;
  int line_no = 0;
  at = 0;
  std::array<double, kCsvColumns> values{};
  while (next_line(text, at, line)) {
    ++line_no;
    const std::string place = r.source + ":" + std::to_string(line_no);
    if (line.rfind("# side:", 0) == 0) {
      std::string_view s = line.substr(7);
      while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
      r.side = checked_side(std::string(s), place);
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      if (line != header)
        throw std::invalid_argument(place + ": the first line must be the header t,palm_px,palm_py,...,little_tip_radius (" +
                                    std::to_string(kCsvColumns) + " columns: t, then px,py,pz,qx,qy,qz,qw,radius for each "
                                    "of the 26 OpenXR joints in order)");
      header_seen = true;
      continue;
    }
    std::size_t count = 0, from = 0;
    for (;;) {
      const std::size_t comma = line.find(',', from);
      const std::string_view cell = line.substr(from, comma == std::string_view::npos ? std::string_view::npos : comma - from);
      if (count < kCsvColumns) {
        const ParsedNumber n = parse_number(cell);
        if (n.status != NumberStatus::ok)
          throw std::invalid_argument(place + ": " + column_name(count) + "='" + std::string(cell) +
                                      "' is not a finite number (seconds, metres, quaternion components)");
        values[count] = n.value;
      }
      ++count;
      if (comma == std::string_view::npos) break;
      from = comma + 1;
    }
    if (count != kCsvColumns)
      throw std::invalid_argument(place + ": expected " + std::to_string(kCsvColumns) + " comma-separated values, got " +
                                  std::to_string(count));
    TrackedHandFrame f;
    f.time_s = values[0];
    for (int j = 0; j < kTrackedHandJoints; ++j) f.joints[static_cast<std::size_t>(j)] = joint_of(&values[1 + j * kValuesPerJoint], j, place);
    r.frames.push_back(f);
  }
  if (!header_seen) throw std::invalid_argument(r.source + ": empty; needs the header line t,palm_px,...");
  check_times(r);
  return r;
}

TrackedHandRecording parse_tracked_hand_json(std::string_view text, std::string_view where) {
  TrackedHandRecording r;
  r.source = std::string(where);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(r.source + ": not valid JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw std::invalid_argument(r.source + ": needs an object {\"side\": ..., \"frames\": [...]}");
  expect_keys(j, {"side", "frames"}, r.source);
  if (j.contains("side")) {
    if (!j["side"].is_string()) throw std::invalid_argument(r.source + ": /side: not a string; use \"right\" or \"left\"");
    r.side = checked_side(j["side"].get<std::string>(), r.source + ": /side");
  }
  if (!j.contains("frames") || !j["frames"].is_array())
    throw std::invalid_argument(r.source + ": needs a \"frames\" array of {\"t\", \"joints\"} objects");
  const auto& frames = j["frames"];
  if (frames.size() > TrackedHandRecording::max_frames)
    throw std::invalid_argument(r.source + ": " + std::to_string(frames.size()) + " frames, more than the limit of " +
                                std::to_string(TrackedHandRecording::max_frames) + "; split the recording");
  r.frames.reserve(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& f = frames[i];
    const std::string place = r.source + ": /frames/" + std::to_string(i);
    if (!f.is_object()) throw std::invalid_argument(place + ": not an object {\"t\", \"joints\"}");
    expect_keys(f, {"t", "joints"}, place);
    if (!f.contains("t") || !f["t"].is_number()) throw std::invalid_argument(place + "/t: missing or not a number (seconds)");
    if (!f.contains("joints") || !f["joints"].is_array() || f["joints"].size() != kTrackedHandJoints)
      throw std::invalid_argument(place + "/joints: needs 26 arrays [px, py, pz, qx, qy, qz, qw, radius], in OpenXR's joint order");
    TrackedHandFrame frame;
    frame.time_s = f["t"].get<double>();
    for (int jt = 0; jt < kTrackedHandJoints; ++jt) {
      const auto& v = f["joints"][static_cast<std::size_t>(jt)];
      const std::string at_joint = place + "/joints/" + std::to_string(jt) + " (" + std::string(kNames[static_cast<std::size_t>(jt)]) + ")";
      if (!v.is_array() || v.size() != kValuesPerJoint)
        throw std::invalid_argument(at_joint + ": needs [px, py, pz, qx, qy, qz, qw, radius] (m, unit quaternion, m)");
      double values[kValuesPerJoint];
      for (int k = 0; k < kValuesPerJoint; ++k) {
        // JSON has no NaN or infinity, but a number beyond the doubles parses as one
        if (!v[static_cast<std::size_t>(k)].is_number() || !std::isfinite(v[static_cast<std::size_t>(k)].get<double>()))
          throw std::invalid_argument(at_joint + "/" + std::to_string(k) + ": not a finite number");
        values[k] = v[static_cast<std::size_t>(k)].get<double>();
      }
      frame.joints[static_cast<std::size_t>(jt)] = joint_of(values, jt, place);
    }
    r.frames.push_back(frame);
  }
  check_times(r);
  return r;
}

Trajectory tracked_joint_trajectory(const TrackedHandRecording& recording, int joint) {
  if (joint < 0 || joint >= kTrackedHandJoints)
    throw std::invalid_argument(recording.source + ": joint " + std::to_string(joint) + " is not one of the 26 tracked joints");
  std::vector<Keyframe> keys;
  keys.reserve(recording.frames.size());
  for (const TrackedHandFrame& f : recording.frames) keys.push_back({f.time_s, f.joints[static_cast<std::size_t>(joint)].position_m, 0});
  return Trajectory(std::move(keys), Interpolation::linear, false, recording.source);
}

std::string tracked_hand_csv(const TrackedHandRecording& recording, int digits) {
  std::string out = "# graspsim tracked-hand recording: OpenXR XR_EXT_hand_tracking joints, m, s\n";
  if (recording.side) out += "# side: " + *recording.side + "\n";
  out += tracked_hand_csv_header() + "\n";
  char cell[40];
  const auto put = [&](double v, bool first) {
    std::snprintf(cell, sizeof cell, "%s%.*g", first ? "" : ",", digits, v);
    out += cell;
  };
  for (const TrackedHandFrame& f : recording.frames) {
    put(f.time_s, true);
    for (const TrackedJointSample& s : f.joints) {
      for (int a = 0; a < 3; ++a) put(s.position_m[a], false);
      put(s.orientation.x, false);
      put(s.orientation.y, false);
      put(s.orientation.z, false);
      put(s.orientation.w, false);
      put(s.radius_m, false);
    }
    out += '\n';
  }
  return out;
}

}  // namespace graspsim::haptics
