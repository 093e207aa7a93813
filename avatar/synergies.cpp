// Synergy data loading and the convention mapping (seed paper eq. 3 and Table 2).
//
// Data (SynGrasp paradigmatic hand) to skeleton, q_skel = sign * q_data + offset:
// - Long-finger flexions (MCP, PIP, DIP): identical (both close the hand toward -z).
// - Long-finger abduction: the data measures it relative to the middle finger (its middle row is
//   all zero), positive toward the thumb; the skeleton measures it about the finger's own
//   metacarpal, also positive toward the thumb (rotation about the dorsal +z). A finger whose
//   metacarpal already points theta_f - theta_M away from the middle one needs
//   q_skel = q_data - (theta_f - theta_M). With the base angles of skeleton.cpp that is
//   -15.74 deg (index), 0 (middle), +12.52 deg (ring), +24.47 deg (pinky), and brings the data's
//   mean abductions (26.0, 0, -12.8, -30.3 deg) to 10.2, 0, -0.3, -5.8 deg: inside Table 2.
// - Thumb: the data's angles belong to the paradigmatic hand's TM frames, which differ from the
//   paper's thumb rows (Table 1) by a half turn about the TM flexion axis and a reflection. The
//   mapping (-q0, q1 - 180 deg, -q2, -q3) was chosen as the one (of all 16 sign flips, with 0, +-90 or +-180 deg
//   added to either TM angle) whose metacarpal and tip directions best match the paradigmatic thumb's over the
//   mean and +-1.5 of synergies 1 and 2 (mean mismatch 0.16 rad; the unmapped angles are off by
//   3 rad and put the thumb on the back of the hand). With it, positive MCP and IP flexion
//   close the thumb toward the fingers.
//
// Table 2 to skeleton: Table 2 lists, per finger, the 2-DoF joint's flexion first and its
// abduction second; its thumb flexions are negative, as in the data, so Table 2 is read in the
// data's convention with columns (flexion, abduction, flexion, flexion) for the long fingers and
// (TM flexion, TM abduction, MCP, IP) for the thumb, except that the long fingers' abduction
// ranges are symmetric about each finger's own axis and apply to the skeleton's abduction
// directly. The ranges go through the same map (a sign flip swaps the bounds). The long fingers'
// means then lie inside Table 2 as written. The thumb's do not (TM abduction: mean 56.3 deg vs
// [0, 55]; TM flexion: -79.2 vs [-190, -100]; IP: -5.2 vs [0, 40]): the thumb's convention
// differs from the paper's by an unknown zero, so each thumb range keeps Table 2's width (its
// range of motion) and slides until the mean lies at least 15 deg inside it (the synergies move
// the thumb by about that much per unit of z): TM abduction [16.3, 71.3], TM flexion
// [-154.2, -64.2], MCP [0, 55], IP [-20.2, 19.8] deg. No other range changes.
#include "avatar/synergies.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace graspsim::avatar {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kThumbMeanMarginRad = 15.0 * kDeg;

[[noreturn]] void fail(const std::string& path, int line, const std::string& what) {
  throw std::invalid_argument(path + ":" + std::to_string(line) + ": " + what +
                              " (expected the 17-column santello_synergies.csv of data/hand/)");
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// std::from_chars, as every reader of numbers in graspsim: it does not depend on the locale.
double parse_number(const std::string& cell, const std::string& path, int line) {
  std::size_t end = cell.size();
  while (end > 0 && (cell[end - 1] == ' ' || cell[end - 1] == '\r')) --end;
  std::size_t begin = 0;
  while (begin < end && cell[begin] == ' ') ++begin;
  double v = 0.0;
  const char* last = cell.data() + end;
  const auto [stop, ec] = std::from_chars(cell.data() + begin, last, v, std::chars_format::general);
  if (ec == std::errc::invalid_argument || stop != last || begin == end) fail(path, line, "'" + cell + "' is not a number");
  if (ec != std::errc{} || !std::isfinite(v)) fail(path, line, "'" + cell + "' is not a finite number");
  return v;
}

}  // namespace

SynergyData parse_synergy_csv(std::string_view text, const std::string& path) {
  std::istringstream in{std::string(text)};
  SynergyData data;
  std::string line;
  int line_no = 0;
  int row = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line_no == 1) {
      if (line.rfind("joint,mean_rad,pc1", 0) != 0) fail(path, 1, "missing header joint,mean_rad,pc1,...");
      continue;
    }
    if (line.empty() || line == "\r") continue;
    const auto cells = split_csv(line);
    if (cells.size() != 2 + kMaxSynergies) fail(path, line_no, "wrong number of columns");
    if (row >= kJointCount) fail(path, line_no, "more than 20 joint rows");
    data.mean_rad[row] = parse_number(cells[1], path, line_no);
    for (int c = 0; c < kMaxSynergies; ++c) data.components(row, c) = parse_number(cells[2 + static_cast<std::size_t>(c)], path, line_no);
    ++row;
  }
  if (row != kJointCount) fail(path, line_no, "found " + std::to_string(row) + " joint rows, need 20");
  return data;
}

JointMapping data_to_skeleton(const Skeleton& skeleton) {
  JointMapping m;
  const double middle_angle = skeleton.chains[finger_index(Finger::middle)].fixed.theta_offset_rad;
  for (Finger f : {Finger::index, Finger::middle, Finger::ring, Finger::pinky}) {
    const double base_angle = skeleton.chains[finger_index(f)].fixed.theta_offset_rad;
    m.offset_rad[joint_index(f, 0)] = -(base_angle - middle_angle);
  }
  // Thumb: (-q0, q1 - 180 deg, -q2, -q3), see the file comment.
  m.sign[joint_index(Finger::thumb, 0)] = -1.0;
  m.offset_rad[joint_index(Finger::thumb, 1)] = -std::numbers::pi;
  m.sign[joint_index(Finger::thumb, 2)] = -1.0;
  m.sign[joint_index(Finger::thumb, 3)] = -1.0;
  return m;
}

JointLimits table2_limits_data_convention() {
  // Seed paper, Table 2 (degrees), rows per finger as [abduction-type, flexion, flexion, flexion]
  // in the data's joint order.
  struct Range {
    double lo, hi;
  };
  const std::array<std::array<Range, kJointsPerFinger>, kFingerCount> table = {{
      {{{-55, 0}, {-10, 80}, {-55, 0}, {-40, 0}}},  // thumb: TM abd (Table 2 q2), TM flex (q1), MCP, IP
      {{{-15, 15}, {0, 90}, {0, 110}, {0, 90}}},    // index
      {{{-12, 12}, {0, 90}, {0, 110}, {0, 90}}},    // middle
      {{{-10, 10}, {0, 90}, {0, 110}, {0, 90}}},    // ring
      {{{-12, 12}, {0, 90}, {0, 110}, {0, 90}}},    // pinky
  }};
  JointLimits l;
  for (int f = 0; f < kFingerCount; ++f)
    for (int k = 0; k < kJointsPerFinger; ++k) {
      l.lower_rad[f * kJointsPerFinger + k] = table[static_cast<std::size_t>(f)][static_cast<std::size_t>(k)].lo * kDeg;
      l.upper_rad[f * kJointsPerFinger + k] = table[static_cast<std::size_t>(f)][static_cast<std::size_t>(k)].hi * kDeg;
    }
  return l;
}

JointLimits table2_limits(const JointMapping& mapping) {
  const JointLimits data = table2_limits_data_convention();
  JointLimits l;
  for (int j = 0; j < kJointCount; ++j) {
    const bool own_axis_abduction = j >= kJointsPerFinger && j % kJointsPerFinger == 0;
    double a = data.lower_rad[j], b = data.upper_rad[j];
    if (!own_axis_abduction) {
      a = mapping.sign[j] * a + mapping.offset_rad[j];
      b = mapping.sign[j] * b + mapping.offset_rad[j];
    }
    l.lower_rad[j] = std::min(a, b);
    l.upper_rad[j] = std::max(a, b);
  }
  return l;
}

JointLimits reconciled_limits(const JointMapping& mapping, const JointVector& mean_skeleton_rad) {
  JointLimits l = table2_limits(mapping);
  for (int j = 0; j < kJointsPerFinger; ++j) {
    // thumb: slide the range (keeping Table 2's width) until the mean is the margin inside
    double lo = l.lower_rad[j], hi = l.upper_rad[j];
    const double mean = mean_skeleton_rad[j];
    if (mean > hi - kThumbMeanMarginRad) {
      const double shift = mean + kThumbMeanMarginRad - hi;
      lo += shift;
      hi += shift;
    } else if (mean < lo + kThumbMeanMarginRad) {
      const double shift = lo - (mean - kThumbMeanMarginRad);
      lo -= shift;
      hi -= shift;
    }
    l.lower_rad[j] = lo;
    l.upper_rad[j] = hi;
  }
  return l;
}

}  // namespace graspsim::avatar
