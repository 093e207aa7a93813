// The MuJoCo comparison (built when libmujoco-dev is installed), not timed: both simulators run
// on the same scripted targets, MuJoCo's fingertips follow them, and the pinch each simulates
// lifts and holds the ball as the targets do; MuJoCo's model carries the settings against slip;
// the ratios graspsim / MuJoCo are reported.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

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
  // and those that lift it hold it without creep (under 0.1 mm over the 0.5 s hold here)
  for (const PeerSide* s : {&r.ours, &r.ours_no_hand, &r.mujoco[1]}) EXPECT_TRUE(s->hold.held()) << s->name << " crept " << s->hold.drift_m;
  EXPECT_FALSE(r.mujoco[0].hold.held());
  // each graspsim side against each MuJoCo, from the sides' own statistics, in the report
  const std::vector<PeerRatio> q = peer_ratios(r);
  ASSERT_EQ(q.size(), 4u);
  EXPECT_EQ(q[1].ours, &r.ours_no_hand);
  EXPECT_EQ(q[2].mujoco, &r.mujoco[1]);
  EXPECT_DOUBLE_EQ(q[3].median, r.ours_no_hand.stats.median / r.mujoco[1].stats.median);
  EXPECT_GT(q[3].median, 0.0);
  const std::string report = peer_report(r);
  char line[200];
  std::snprintf(line, sizeof line, "graspsim tick, bare proxies / MuJoCo, anti-slip, solref 0.002: median %.3f, p99 %.3f,", q[3].median, q[3].p99);
  EXPECT_NE(report.find(line), std::string::npos) << report;
  std::printf("[ measured ] lift: graspsim %.2f mm, bare %.2f mm, %s %.2f mm, %s %.2f mm\n", r.ours.hold.lift_m * 1e3,
              r.ours_no_hand.hold.lift_m * 1e3, r.mujoco[0].name.c_str(), r.mujoco[0].hold.lift_m * 1e3, r.mujoco[1].name.c_str(),
              r.mujoco[1].hold.lift_m * 1e3);
}

// Known statistics for the graspsim sides (with the hand named `hand`, and bare) and one MuJoCo side.
PeerResult known_sides(const std::string& hand) {
  PeerResult r;
  r.ours.name = hand;
  r.ours.stats = {2.0, 4.0, 10.0, 30.0, 2.5};
  r.ours_no_hand.name = "bare";
  r.ours_no_hand.stats = {1.0, 2.0, 5.0, 12.0, 1.2};
  r.mujoco.resize(1);
  r.mujoco[0].name = "MuJoCo";
  r.mujoco[0].stats = {4.0, 5.0, 20.0, 60.0, 4.1};
  return r;
}

// The ratios and their report and CSV from known statistics.
TEST(MujocoPeer, TheRatiosAreOursOverMujocosStatisticByStatistic) {
  PeerResult r = known_sides("graspsim tick, with the hand");
  r.mujoco[0].hold = {0.1, 2e-4, 0.12};  // lifted, crept 0.2 mm: not held
  const std::vector<PeerRatio> q = peer_ratios(r);
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q[0].median, 0.5);
  EXPECT_EQ(q[0].p99, 0.8);
  EXPECT_EQ(q[0].p999, 0.5);
  EXPECT_EQ(q[0].max, 0.5);
  EXPECT_EQ(q[1].median, 0.25);
  EXPECT_EQ(q[1].p999, 0.25);
  EXPECT_NE(peer_report(r).find("bare / MuJoCo: median 0.250, p99 0.400, p99.9 0.250, max 0.200\n"), std::string::npos);
  // names holding commas are quoted
  EXPECT_EQ(peer_ratios_csv(r),
            "graspsim,mujoco,median_ratio,p99_ratio,p999_ratio,max_ratio\n"
            "\"graspsim tick, with the hand\",MuJoCo,0.5,0.8,0.5,0.5\nbare,MuJoCo,0.25,0.4,0.25,0.2\n");
  EXPECT_NE(peer_sides_csv(r).find("\nMuJoCo,4,5,20,60,4.1,0.1,0.0002,0.12,0\n"), std::string::npos) << peer_sides_csv(r);
}

// The whole hand's side, when it ran (it has ticks), is a third graspsim side: its row in the
// table and the CSV and its ratio over each MuJoCo side, after the bare one.
TEST(MujocoPeer, TheWholeHandSideIsReportedOnlyWhenItRan) {
  PeerResult r = known_sides("hand");
  r.ours_whole_hand.name = "whole";
  r.ours_whole_hand.stats = {6.0, 10.0, 40.0, 90.0, 7.0};
  EXPECT_EQ(peer_ratios(r).size(), 2u);
  EXPECT_EQ(peer_sides_csv(r).find("\nwhole,"), std::string::npos);
  r.ours_whole_hand.tick_ns = {6000};
  const std::vector<PeerRatio> q = peer_ratios(r);
  ASSERT_EQ(q.size(), 3u);
  EXPECT_EQ(q[2].ours, &r.ours_whole_hand);
  EXPECT_EQ(q[2].median, 1.5);
  EXPECT_EQ(q[2].p99, 2.0);
  EXPECT_EQ(q[2].p999, 2.0);
  EXPECT_EQ(q[2].max, 1.5);
  EXPECT_NE(peer_report(r).find("whole / MuJoCo: median 1.500, p99 2.000, p99.9 2.000, max 1.500\n"), std::string::npos) << peer_report(r);
  EXPECT_NE(peer_sides_csv(r).find("\nwhole,6,10,40,90,7,"), std::string::npos) << peer_sides_csv(r);
}

}  // namespace
}  // namespace graspsim::peer
