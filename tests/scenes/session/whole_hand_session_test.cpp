// Whole-hand contact in the session (issue 24): the paper demo with "contact": "whole" feels the
// same, bit for bit, until a segment other than the haptic fingertips touches something; the
// segments then rest on the table, no deeper than their joint ranges leave them.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "scenes/format/default_scene.hpp"
#include "scenes/format/scene_loader.hpp"
#include "scenes/session/run.hpp"
#include "tests/scenes/session/offline_options.hpp"

namespace graspsim::scenes {
namespace {

SceneDescription demo(bool whole) {
  SceneDescription s = parse_scene(default_scene_json(true), "<paper demo>", "");
  s.hand->whole_hand_contact = whole;
  s.expect_hash.reset();
  return s;
}

std::vector<int> columns_ending(const Recording& r, const std::string& suffix, const std::string& prefix = "") {
  std::vector<int> out;
  for (std::size_t c = 0; c < r.columns(); ++c) {
    const std::string& n = r.column_names()[c];
    if (n.size() >= suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0 && n.rfind(prefix, 0) == 0)
      out.push_back(static_cast<int>(c));
  }
  return out;
}

TEST(WholeHandSession, TheFingersFeelTheSameUntilASegmentTouches) {
  const RunResult tips = run_scene(demo(false), test::offline());
  const RunResult whole = run_scene(demo(true), test::offline());
  ASSERT_TRUE(whole.session_error.empty()) << whole.session_error;
  const Recording& a = tips.recording;
  const Recording& b = whole.recording;
  const std::vector<int> segments = columns_ending(b, ".normal_force_n", "hand.");
  ASSERT_EQ(segments.size(), 20u);
  std::size_t first_touch = b.rows();
  for (std::size_t r = 0; r < b.rows() && first_touch == b.rows(); ++r)
    for (const int c : segments)
      if (b.at(r, static_cast<std::size_t>(c)) > 0.0) first_touch = r;
  std::printf("[ measured ] first segment contact at row %zu of %zu\n", first_touch, b.rows());
  ASSERT_GT(first_touch, 100u);
  ASSERT_LT(first_touch, b.rows()) << "no segment touched anything: the test measures nothing";
  // every finger column (forces, proxies, normals) of the fingertips-only run, bit for bit
  for (std::size_t c = 1; c < a.columns(); ++c) {
    const int cb = b.column(a.column_names()[c]);
    ASSERT_GE(cb, 0) << a.column_names()[c];
    for (std::size_t r = 0; r < first_touch; ++r)
      ASSERT_EQ(a.at(r, c), b.at(r, static_cast<std::size_t>(cb))) << a.column_names()[c] << " row " << r;
  }
  // afterwards, bounded forces; the segments rest on what they touch
  double largest = 0.0, deepest = 0.0;
  for (std::size_t r = 0; r < b.rows(); ++r) {
    for (const int c : segments) largest = std::max(largest, b.at(r, static_cast<std::size_t>(c)));
    for (const int c : columns_ending(b, ".depth_m", "hand.")) deepest = std::max(deepest, b.at(r, static_cast<std::size_t>(c)));
  }
  std::printf("[ measured ] largest segment force %.3f N, deepest segment %.2f mm\n", largest, 1e3 * deepest);
  EXPECT_GT(largest, 0.0);
  // the ring and little fingers' tips rest on the table top where their joints reach their
  // ranges: before the wrist took what the ranges leave (avatar/wrist_yield.hpp) they stayed up
  // to 3.7 mm in, now under 2 mm
  EXPECT_LT(deepest, 0.002);
}

}  // namespace
}  // namespace graspsim::scenes
