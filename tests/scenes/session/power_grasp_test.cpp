// The power grasp example (scenes/examples/power_grasp_mug.json; scenes/hand/README.md, "The power
// grasp"): its thumb and index proxies are set to press 1 N each, so 2 mu F = 1.6 N is under the
// mug's weight m g = 2.94 N and with the fingertips alone the mug stays on the table; with the whole
// hand its other segments lift it. What the example does not meet yet (the proxies' force under
// the grasp, the full 10 cm) is printed, not asserted; so is where the weight share's row-to-row
// swing comes from (the segments' friction, not their normal forces: scenes/hand/README.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "scenes/format/scene_loader.hpp"
#include "scenes/session/run.hpp"
#include "tests/scenes/session/offline_options.hpp"

namespace graspsim::scenes {
namespace {

const std::string kScene = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/examples/power_grasp_mug.json";
constexpr double kMu = 0.8;                    // the pads' plastic on skin, the pair's mu_s
constexpr double kWeight = 0.3 * 9.81;         // the mug's m g, N
constexpr double kHoldFromS = 3.0;             // the devices stop rising

struct Measured {
  double lift_max_m = 0.0;       // over the run
  double lift_hold_min_m = 0.0;  // over the hold
  double tip_force_max_n[2] = {0.0, 0.0};
  // over the hold, the upward forces on the mug (N): each row's sum of the segments' and the
  // proxies' (their mean), and the segments' normal and friction parts' row-to-row change (RMS)
  double up_mean_n = 0.0;
  double normal_step_rms_n = 0.0, friction_step_rms_n = 0.0;
};

Measured run(bool whole) {
  SceneDescription s = load_scene(kScene);
  s.expectations.clear();  // some name hand.<segment> columns, which the fingertips' run has not
  s.expect_hash.reset();
  s.hand->whole_hand_contact = whole;
  const RunResult r = run_scene(s, test::offline());
  EXPECT_TRUE(r.session_error.empty()) << r.session_error;
  const Recording& rec = r.recording;
  const auto col = [&](const char* name) { return static_cast<std::size_t>(rec.column(name)); };
  const double z0 = rec.at(0, col("mug.z_m"));
  // each segment's summed normal force and its force-weighted normal (from the mug towards it)
  std::vector<std::pair<std::size_t, std::size_t>> segments;
  const std::string tail = ".normal_force_n";
  for (const std::string& name : rec.column_names()) {
    if (!whole || name.rfind("hand.", 0) != 0 || name.size() < tail.size() || name.compare(name.size() - tail.size(), tail.size(), tail) != 0)
      continue;
    segments.emplace_back(col(name.c_str()), col((name.substr(0, name.size() - tail.size()) + ".normal_z").c_str()));
  }
  Measured m;
  m.lift_hold_min_m = 1.0;
  double up_sum = 0.0, normal_steps = 0.0, friction_steps = 0.0, last_normal = 0.0, last_friction = 0.0;
  std::size_t hold_rows = 0;
  for (std::size_t row = 0; row < rec.rows(); ++row) {
    const double lift = rec.at(row, col("mug.z_m")) - z0;
    m.lift_max_m = std::max(m.lift_max_m, lift);
    m.tip_force_max_n[0] = std::max(m.tip_force_max_n[0], rec.at(row, col("thumb.normal_force_n")));
    m.tip_force_max_n[1] = std::max(m.tip_force_max_n[1], rec.at(row, col("index.normal_force_n")));
    if (rec.at(row, col("t_s")) < kHoldFromS) continue;
    m.lift_hold_min_m = std::min(m.lift_hold_min_m, lift);
    if (!whole) continue;
    double normal = 0.0;  // the segments' push on the mug is -f n
    for (const auto& [force, normal_z] : segments) normal -= rec.at(row, force) * rec.at(row, normal_z);
    const double segments_up = kWeight * rec.at(row, col("mug.hand_weight_share"));
    const double friction = segments_up - normal;
    // the proxies' force columns are the force to the device: the mug gets the opposite
    up_sum += segments_up - rec.at(row, col("thumb.force_z_n")) - rec.at(row, col("index.force_z_n"));
    if (hold_rows > 0) {
      normal_steps += (normal - last_normal) * (normal - last_normal);
      friction_steps += (friction - last_friction) * (friction - last_friction);
    }
    last_normal = normal, last_friction = friction;
    ++hold_rows;
  }
  if (hold_rows > 1) {
    m.up_mean_n = up_sum / static_cast<double>(hold_rows);
    m.normal_step_rms_n = std::sqrt(normal_steps / static_cast<double>(hold_rows - 1));
    m.friction_step_rms_n = std::sqrt(friction_steps / static_cast<double>(hold_rows - 1));
  }
  return m;
}

TEST(PowerGraspMug, TheFingertipsAloneLeaveItOnTheTable) {
  const Measured tips = run(false);
  std::printf("[ measured ] fingertips alone: lift at most %.2f mm, thumb %.3f N, index %.3f N at most\n", 1e3 * tips.lift_max_m,
              tips.tip_force_max_n[0], tips.tip_force_max_n[1]);
  // the proxies press as set, and two of them cannot carry the weight by friction
  EXPECT_LT(kMu * (tips.tip_force_max_n[0] + tips.tip_force_max_n[1]), kWeight);
  EXPECT_LT(tips.lift_max_m, 0.002);
}

TEST(PowerGraspMug, TheWholeHandLiftsIt) {
  const Measured whole = run(true);
  std::printf("[ measured ] whole hand: lift %.2f cm over the hold (of the devices' 10), thumb %.3f N, index %.3f N at most\n",
              1e2 * whole.lift_hold_min_m, whole.tip_force_max_n[0], whole.tip_force_max_n[1]);
  EXPECT_GT(whole.lift_hold_min_m, 0.06);
}

// Held still in the air, the mug's upward forces (the segments' normal and friction forces as
// hand_weight_share counts them, and the two proxies') average to its weight, but for its momentum's
// change over the 2 s (m |dv|, 0.3 kg at mm/s: about 1e-3 N; 1 % of m g allowed). Without the
// friction in the share the mean would be 1.2 N short, with the proxies' sign turned 3.1 N. The
// share's row-to-row swing is its friction part's; the normal part hardly moves (printed).
TEST(PowerGraspMug, HeldItsUpwardForcesAverageToItsWeight) {
  const Measured whole = run(true);
  std::printf("[ measured ] hold: upward forces' mean %.4f N (m g %.4f N); row-to-row change (RMS) of the segments' "
              "normal part %.4f N, of their friction part %.4f N\n",
              whole.up_mean_n, kWeight, whole.normal_step_rms_n, whole.friction_step_rms_n);
  EXPECT_NEAR(whole.up_mean_n, kWeight, 0.01 * kWeight);
}

// A start that overlaps the mug (the palm 2.5 cm nearer its axis than the example's, the thumb's
// segments 13 mm in it): the wrist's yield takes the hand out at most the contacts' margin, 5 mm,
// a tick (avatar/wrist_yield.hpp), and the couplings bring it back to the devices. Unbounded, the
// first tick's yield threw the hand 159 m (thumb.hand_error_m 159.18 m at t = 0).
TEST(PowerGraspMug, AStartOverlappingTheMugDoesNotThrowTheHand) {
  SceneDescription s = load_scene(kScene);
  s.expectations.clear();
  s.expect_hash.reset();
  s.duration_s = 0.05;
  s.hand->wrist.position_m.x = -0.025;
  const RunResult r = run_scene(s, test::offline());
  ASSERT_TRUE(r.session_error.empty()) << r.session_error;
  const Recording& rec = r.recording;
  const auto err = static_cast<std::size_t>(rec.column("thumb.hand_error_m"));
  const auto depth = static_cast<std::size_t>(rec.column("hand.thumb.mc.depth_m"));
  double worst = 0.0, deepest = 0.0;
  for (std::size_t row = 0; row < rec.rows(); ++row) {
    worst = std::max(worst, rec.at(row, err));
    deepest = std::max(deepest, rec.at(row, depth));
  }
  std::printf("[ measured ] overlapping start: thumb's tracking error at most %.1f mm, its metacarpal %.1f mm in at most\n", 1e3 * worst,
              1e3 * deepest);
  EXPECT_GT(deepest, 0.005);  // the start does overlap, deeper than one bounded step
  EXPECT_LT(worst, 0.02);     // the hand stays by its devices: 14 mm at the first tick, then less
  EXPECT_LT(rec.at(rec.rows() - 1, err), 0.005);
}

}  // namespace
}  // namespace graspsim::scenes
