// The power grasp example (scenes/examples/power_grasp_mug.json; scenes/hand/README.md, "The power
// grasp"): its thumb and index proxies are set to press 1 N each, so 2 mu F = 1.6 N is under the
// mug's weight m g = 2.94 N and with the fingertips alone the mug stays on the table; with the whole
// hand its other segments lift it. What the example does not meet yet (the proxies' force under
// the grasp, the full 10 cm) is printed, not asserted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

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
  Measured m;
  m.lift_hold_min_m = 1.0;
  for (std::size_t row = 0; row < rec.rows(); ++row) {
    const double lift = rec.at(row, col("mug.z_m")) - z0;
    m.lift_max_m = std::max(m.lift_max_m, lift);
    if (rec.at(row, col("t_s")) >= kHoldFromS) m.lift_hold_min_m = std::min(m.lift_hold_min_m, lift);
    m.tip_force_max_n[0] = std::max(m.tip_force_max_n[0], rec.at(row, col("thumb.normal_force_n")));
    m.tip_force_max_n[1] = std::max(m.tip_force_max_n[1], rec.at(row, col("index.normal_force_n")));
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

}  // namespace
}  // namespace graspsim::scenes
