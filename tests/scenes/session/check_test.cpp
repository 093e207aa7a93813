// `graspsim check`'s expectations, each shown to fail on a scene (or a recording) built to
// violate it: held and slipped see a turn, the friction cone's absolute tolerance, and an
// infinite ratio written to summary.json as "inf".
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "haptics/registry.hpp"
#include "scenes/format/quantities.hpp"
#include "scenes/format/scene_loader.hpp"
#include "scenes/session/check.hpp"
#include "scenes/session/outputs.hpp"
#include "scenes/session/run.hpp"

namespace graspsim::scenes {
namespace {

RunOptions offline() {
  static const haptics::Registry registry = haptics::default_registry();
  RunOptions o;
  o.compile.data_dir = GRASPSIM_DATA_DIR;
  o.registry = &registry;
  return o;
}

// A ball spinning in place at 1 rad/s about z, no gravity, a finger standing still far away: its
// position never moves relative to the finger, but it turns 0.999 rad by the last row (t = 0.999 s).
constexpr const char* kSpinning = R"({"duration_s": 1.0, "gravity_m_per_s2": [0, 0, 0],
  "objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}, "mass_kg": 0.05,
               "pose": {"position_m": [0, 0, 0.5]}, "angular_velocity_rad_per_s": [0, 0, 1]}],
  "fingers": [{"finger": "index", "device": {"backend": "scripted", "trajectory": "still"}}],
  "expect": [{"held": "ball", "over_s": [0, 1], "tolerance_m": 1e-6},
             {"held": "ball", "over_s": [0, 1], "tolerance_m": 1e-6, "tolerance_rad": 1.1},
             {"slipped": "ball", "over_s": [0, 1], "tolerance_m": 1e-3},
             {"slipped": "ball", "over_s": [0, 0.05], "tolerance_m": 1e-3}]})";

TEST(Check, HeldAndSlippedSeeTheTurn) {
  const RunResult r = run_scene(parse_scene(kSpinning, "spin.json", ""), offline());
  const std::vector<ExpectationResult> e = evaluate_expectations(*r.model, r.recording);
  ASSERT_EQ(e.size(), 4u);
  // the position stays put: the old, position-only check called this "held"
  EXPECT_LE(e[0].measured, 1e-9);
  ASSERT_TRUE(e[0].measured_rad.has_value());
  EXPECT_NEAR(*e[0].measured_rad, 0.999, 1e-6);
  EXPECT_FALSE(e[0].passed) << e[0].detail;   // turned 0.999 rad > 0.01 rad (the default)
  EXPECT_TRUE(e[1].passed) << e[1].detail;    // within a 1.1 rad tolerance
  EXPECT_TRUE(e[2].passed) << e[2].detail;    // slipped: by its turn, beyond 0.1 rad
  EXPECT_NEAR(*e[3].measured_rad, 0.05, 1e-8);  // row 50, first-order steps: 50 (w dt - (w dt)^3 / 12)
  EXPECT_FALSE(e[3].passed) << e[3].detail;   // 0.05 rad in the first 50 ms: not beyond 0.1
}

// A turn near a half revolution still counts as large (175 degrees is 3.054 rad), and the angle
// is the same whichever sign the recorded quaternion takes.
TEST(Check, HeldSeesATurnOfAlmostHalfARevolution) {
  std::string scene = kSpinning;
  scene.replace(scene.find("[0, 0, 1]}]"), 11, "[0, 0, 3.0543261909900767]}]");  // 175 deg/s
  const RunResult r = run_scene(parse_scene(scene, "spin.json", ""), offline());
  const std::vector<ExpectationResult> e = evaluate_expectations(*r.model, r.recording);
  EXPECT_NEAR(*e[0].measured_rad, 3.0543261909900767 * 0.999, 1e-5);
  EXPECT_FALSE(e[0].passed);
}

// A finger pressing a frictionless table (mu_s = 0, so mu_s F_n = 0), its recording then edited:
// a 1e-14 N tangential force is rounding, within the cone's absolute tolerance (1e-9 N); 1e-3 N
// is outside the cone by an infinite ratio, which summary.json writes as "inf" (JSON has no inf).
constexpr const char* kFrictionless = R"({"duration_s": 0.2,
  "materials": {"ice": {"static_friction": 0, "dynamic_friction": 0}},
  "objects": [{"name": "table", "shape": {"type": "plane"}, "material": "ice"}],
  "fingers": [{"finger": "index", "radius_m": 0.005, "material": "ice", "device": {"backend": "scripted", "trajectory":
    {"keyframes": [{"t_s": 0, "position_m": [0, 0, 0.01]}, {"t_s": 0.1, "position_m": [0, 0, 0.002]}]}}}],
  "expect": [{"friction_cone": "all"}, {"friction_cone": "index", "tolerance_n": 1e-2}]})";

Recording with_tangential_force(const Recording& rec, double ft) {
  Recording out(rec.column_names(), rec.rows());
  const int c = rec.column("index.tangential_force_n");
  for (std::size_t r = 0; r < rec.rows(); ++r) {
    const std::span<double> row = out.next_row();
    std::copy(rec.row(r).begin(), rec.row(r).end(), row.begin());
    if (rec.at(r, static_cast<std::size_t>(rec.column("index.in_contact"))) != 0.0) row[static_cast<std::size_t>(c)] = ft;
    out.commit_row();
  }
  return out;
}

TEST(Check, TheFrictionConeHasAnAbsoluteTolerance) {
  RunResult r = run_scene(parse_scene(kFrictionless, "ice.json", ""), offline());
  ASSERT_GT(r.recording.at(r.recording.rows() - 1, static_cast<std::size_t>(r.recording.column("index.in_contact"))), 0.0);
  const Recording rounding = with_tangential_force(r.recording, 1e-14);
  std::vector<ExpectationResult> e = evaluate_expectations(*r.model, rounding);
  EXPECT_TRUE(e[0].passed) << e[0].measured;  // before: 1e-14 / 0 = inf, FAIL
  EXPECT_EQ(e[0].measured, 0.0);

  r.recording = with_tangential_force(r.recording, 1e-3);
  e = evaluate_expectations(*r.model, r.recording);
  EXPECT_FALSE(e[0].passed);
  EXPECT_EQ(e[0].measured, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(e[1].passed) << e[1].detail;  // 1e-3 N is within a 1e-2 N tolerance
  const nlohmann::json summary = nlohmann::json::parse(summary_json(r, e));
  EXPECT_EQ(summary["expectations"][0]["measured"], "inf");  // before: null
  EXPECT_EQ(summary["fingers"]["index"]["max_friction_ratio"], "inf");
  EXPECT_EQ(friction_ratio(0.5, 1.0, kConeToleranceN), 0.5);
}

}  // namespace
}  // namespace graspsim::scenes
