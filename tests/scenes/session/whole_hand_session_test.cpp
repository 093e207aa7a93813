// Whole-hand contact in the session (issue 24): the paper demo with "contact": "whole" feels the
// same, bit for bit, until a segment other than the haptic fingertips touches something; the
// segments then rest on the table, no deeper than their joint ranges leave them, and their
// friction stays in its cone.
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

// The segments' friction and the weight they carry, as recorded: each segment's friction within
// mu times its normal force every row (the thumb's proximal phalanx presses the ball and the
// cube: it carries something), each object's share of its weight no more than all the segments'
// forces could lift (normal and friction, (1 + mu) sum F_n over m g), and 0 on the static table.
TEST(WholeHandSession, SegmentFrictionStaysInItsConeAndTheWeightShareIsBounded) {
  const SceneDescription scene = demo(true);
  const RunResult whole = run_scene(scene, test::offline());
  ASSERT_TRUE(whole.session_error.empty()) << whole.session_error;
  const Recording& b = whole.recording;
  const std::vector<int> normal = columns_ending(b, ".normal_force_n", "hand.");
  const std::vector<int> tangential = columns_ending(b, ".tangential_force_n", "hand.");
  ASSERT_EQ(tangential.size(), normal.size());
  const double mu = scene.hand->segment_friction;
  double largest_t = 0.0, worst_ratio = 0.0, share_max[2] = {0.0, 0.0}, share_excess = 0.0, table_share = 0.0;
  const char* names[2] = {"ball", "cube"};
  const double masses[2] = {0.05, 0.06};
  for (std::size_t r = 0; r < b.rows(); ++r) {
    double all_normal = 0.0;
    for (std::size_t k = 0; k < normal.size(); ++k) {
      const double fn = b.at(r, static_cast<std::size_t>(normal[k])), ft = b.at(r, static_cast<std::size_t>(tangential[k]));
      all_normal += fn;
      largest_t = std::max(largest_t, ft);
      if (ft > 0.0) worst_ratio = std::max(worst_ratio, ft / (mu * fn));
    }
    for (int o = 0; o < 2; ++o) {
      const double share = b.at(r, static_cast<std::size_t>(b.column(std::string(names[o]) + ".hand_weight_share")));
      share_max[o] = std::max(share_max[o], share);
      share_excess = std::max(share_excess, share - (1.0 + mu) * all_normal / (masses[o] * 9.81));
    }
    table_share = std::max(table_share, std::abs(b.at(r, static_cast<std::size_t>(b.column("table.hand_weight_share")))));
  }
  std::printf("[ measured ] largest segment friction %.3f N, |F_t| / (mu F_n) at most %.6f, weight share at most %.3f (ball) %.3f (cube)\n",
              largest_t, worst_ratio, share_max[0], share_max[1]);
  EXPECT_GT(largest_t, 0.0);
  EXPECT_LE(worst_ratio, 1.0 + 1e-9);
  EXPECT_LE(share_excess, 1e-9);
  EXPECT_EQ(table_share, 0.0);
}

}  // namespace
}  // namespace graspsim::scenes
