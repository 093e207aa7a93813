// The MuJoCo comparison (built when libmujoco-dev is installed), not timed: both simulators run
// on the same scripted targets, MuJoCo's fingertips follow them, and the pinch each simulates
// lifts the ball as the targets do; MuJoCo's model carries the settings against slip.
#include <gtest/gtest.h>

#include <string>

#include "bench/mujoco/pinch_peer.hpp"
#include "haptics/registry.hpp"

namespace graspsim::peer {
namespace {

TEST(MujocoPeer, TheModelCarriesTheSettingsAgainstSlip) {
  const std::string xml = pinch_mjcf(MujocoSettings{});
  for (const char* want : {"cone=\"elliptic\"", "impratio=\"10\"", "noslip_iterations=\"3\"", "solver=\"Newton\"",
                           "tolerance=\"1e-10\"", "timestep=\"0.001\""})
    EXPECT_NE(xml.find(want), std::string::npos) << want;
  // both finger pairs have torsional friction (condim 4), the table pairs none
  std::size_t condim4 = 0;
  for (std::size_t at = xml.find("condim=\"4\""); at != std::string::npos; at = xml.find("condim=\"4\"", at + 1)) ++condim4;
  EXPECT_EQ(condim4, 2u);
  EXPECT_NO_THROW(MujocoPinch{});
}

TEST(MujocoPeer, BothSimulatorsPinchOnTheSameTargets) {
  static const haptics::Registry registry = haptics::default_registry();
  PeerOptions o;
  o.data_dir = GRASPSIM_DATA_DIR;
  o.registry = &registry;
  o.ticks = 4100;       // the lift ends at 3.5 s
  o.hold_from_s = 3.6;  // "hold" from here: what was lifted
  const PeerResult r = run_side_by_side(o);
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(r.target_mismatches, 0u);
  // free springs of 1000 N/m on 10 g fingertips track minimum-jerk targets within 0.2 mm
  EXPECT_LT(r.mujoco_free_tracking_error_m, 2e-4);
  EXPECT_GT(r.mujoco_free_tracking_error_m, 0.0);
  ASSERT_EQ(r.mujoco.size(), 2u);
  // graspsim, with and without the hand, and MuJoCo with stiff contacts lift the ball the 10 cm
  for (const PeerSide* s : {&r.ours, &r.ours_no_hand, &r.mujoco[1]}) {
    EXPECT_NEAR(s->hold.lift_m, 0.1, 1e-3) << s->name;
    EXPECT_EQ(s->tick_ns.size(), o.ticks - o.warmup_ticks) << s->name;
  }
  // MuJoCo's default contact softness takes up most of the 1 mm squeeze: the ball slips back
  EXPECT_LT(r.mujoco[0].hold.lift_m, 0.05) << r.mujoco[0].name;
  std::printf("[ measured ] lift: graspsim %.2f mm, bare %.2f mm, %s %.2f mm, %s %.2f mm\n", r.ours.hold.lift_m * 1e3,
              r.ours_no_hand.hold.lift_m * 1e3, r.mujoco[0].name.c_str(), r.mujoco[0].hold.lift_m * 1e3, r.mujoco[1].name.c_str(),
              r.mujoco[1].hold.lift_m * 1e3);
}

}  // namespace
}  // namespace graspsim::peer
