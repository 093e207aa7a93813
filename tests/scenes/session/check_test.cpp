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
#include "scenes/session/check_variants.hpp"
#include "scenes/session/outputs.hpp"
#include "scenes/session/run.hpp"
#include "tests/scenes/session/offline_options.hpp"

namespace graspsim::scenes {
namespace {

using test::offline;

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

// A ball falling freely from rest: sim's semi-implicit Euler gives z_n = z_0 - g dt^2 n (n + 1) / 2
// exactly, a parabola in t = n dt with second derivative -g, so a least-squares parabola through
// any interval's rows finds -g (to rounding) and a line through the velocities finds it as a slope.
constexpr const char* kFalling = R"({"duration_s": 0.5,
  "objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}, "mass_kg": 0.05, "pose": {"position_m": [0, 0, 1]}}],
  "expect": [{"quantity": "ball.z_m", "over_s": [0.1, 0.4], "statistic": "acceleration", "at_least": -9.8100001, "at_most": -9.8099999},
             {"quantity": "ball.position_m", "axis": [0, 0, 1], "over_s": [0.1, 0.4], "statistic": "acceleration", "at_most": -10},
             {"quantity": "ball.position_m", "axis": [1, 0, 1], "over_s": [0.1, 0.4], "statistic": "acceleration", "at_most": 0},
             {"quantity": "ball.z_m", "between_s": [0.1, 0.3], "at_least": -0.3},
             {"quantity": "ball.velocity_m_per_s", "axis": [0, 0, -1], "over_s": [0.1, 0.4], "statistic": "slope", "at_least": 0},
             {"quantity": "ball.position_m", "over_s": [0.1, 0.4], "statistic": "acceleration", "at_least": 0}]})";

TEST(Check, FittedAccelerationSlopeProjectionAndDifference) {
  const RunResult r = run_scene(parse_scene(kFalling, "fall.json", ""), offline());
  const std::vector<ExpectationResult> e = evaluate_expectations(*r.model, r.recording);
  ASSERT_EQ(e.size(), 6u);
  EXPECT_NEAR(e[0].measured, -9.81, 1e-8);
  EXPECT_TRUE(e[0].passed) << e[0].detail;
  EXPECT_NEAR(e[1].measured, -9.81, 1e-8);
  EXPECT_FALSE(e[1].passed);  // built to fail: not below -10 m/s^2
  EXPECT_NEAR(e[2].measured, -9.81 / std::sqrt(2.0), 1e-8);  // projected on a 45 degree axis
  // z(0.3) - z(0.1) = -g dt^2 (300 * 301 - 100 * 101) / 2
  EXPECT_NEAR(e[3].measured, -9.81e-6 * (300.0 * 301.0 - 100.0 * 101.0) / 2.0, 1e-12);
  EXPECT_FALSE(e[3].passed);  // it fell 0.393 m, more than 0.3
  EXPECT_NEAR(e[4].measured, 9.81, 1e-8);
  EXPECT_TRUE(e[4].passed);
  EXPECT_NEAR(e[5].measured, 9.81, 1e-8);  // a vector's fitted acceleration by its length
}

// The contact normal and the reaction's point of application, per finger: a finger pressing a
// table from above touches it at its top (z = 0) with the normal +z.
TEST(Check, TheNormalAndThePointOfApplicationAreRecorded) {
  std::string scene = kFrictionless;
  scene.replace(scene.find("\"expect\""), std::string::npos, R"("expect": [
    {"quantity": "index.normal", "axis": [0, 0, 1], "at_s": 0.19, "at_least": 0.999999},
    {"quantity": "index.contact_m", "at_s": 0.19, "at_most": 1e-9},
    {"quantity": "index.normal_z", "at_s": 0.001, "at_most": 0}]})");
  const RunResult r = run_scene(parse_scene(scene, "ice.json", ""), offline());
  const std::size_t last = r.recording.rows() - 1;
  const auto at = [&](const char* c) { return r.recording.at(last, static_cast<std::size_t>(r.recording.column(c))); };
  EXPECT_EQ(at("index.normal_x"), 0.0);
  EXPECT_EQ(at("index.normal_y"), 0.0);
  EXPECT_NEAR(at("index.normal_z"), 1.0, 1e-12);
  EXPECT_NEAR(at("index.contact_z_m"), 0.0, 1e-9);
  EXPECT_NEAR(at("index.contact_x_m"), 0.0, 1e-12);
  const std::vector<ExpectationResult> e = evaluate_expectations(*r.model, r.recording);
  EXPECT_TRUE(e[0].passed) << e[0].measured;
  EXPECT_TRUE(e[1].passed) << e[1].measured;
  EXPECT_TRUE(e[2].passed) << e[2].measured;  // free at 1 ms: zero, not a stale normal
}

// A box sliding on a table, launched at 1.5 m/s along x, decelerates by mu_d g (0.5 g) whatever its heading:
// its speed at 0.2 s is the same turned about gravity by 30, 90 and 225 degrees (within 1e-9 m/s),
// while its x is not (an expectation built to fail: the spread is 0.1 m of 0.1 m).
constexpr const char* kSliding = R"({"duration_s": 0.3,
  "objects": [{"name": "table", "shape": {"type": "plane"}},
              {"name": "box", "shape": {"type": "box", "half_extents_m": [0.02, 0.02, 0.02]}, "mass_kg": 0.1,
               "pose": {"position_m": [0.05, 0, 0.02]}, "velocity_m_per_s": [1.5, 0, 0]}],
  "expect": [{"quantity": "box.speed_m_per_s", "at_s": 0.2, "at_least": 0, "turned_about_gravity_deg": [30, 90, 225], "within": 1e-9},
             {"quantity": "box.x_m", "at_s": 0.2, "at_least": -1, "turned_about_gravity_deg": [90], "within": 1e-3},
             {"quantity": "box.velocity_m_per_s", "axis": [1, 0, 0], "at_s": 0.2, "at_least": 0,
              "turned_about_gravity_deg": [30, 90, 225], "within": 1e-9}]})";

TEST(Check, ATurnAboutGravityGivesTheSameMeasure) {
  const SceneDescription scene = parse_scene(kSliding, "slide.json", "");
  const RunResult r = run_scene(scene, offline());
  std::vector<ExpectationResult> e = evaluate_expectations(*r.model, r.recording);
  const double speed = e[0].measured, x = e[1].measured;
  EXPECT_NEAR(speed, 1.5 - 0.5 * 9.81 * 0.2, 2e-2);  // still sliding at 0.2 s
  check_variants(scene, offline(), e);
  EXPECT_TRUE(e[0].passed) << e[0].detail;
  EXPECT_EQ(e[0].measured, speed);  // the measure stays the scene's own; the spread is in the detail
  EXPECT_FALSE(e[1].passed) << e[1].detail;  // x turns into y: x(90 deg) = -y(0) ~ 0
  EXPECT_EQ(e[1].measured, x);
  EXPECT_TRUE(e[2].passed) << e[2].detail;  // the axis turns with the scene
  // the turned scene itself: the box starts at q (0.05, 0, 0.02), moving along q (1.5, 0, 0)
  const SceneDescription quarter = turned_about_gravity(scene, std::acos(-1.0) / 2.0);
  EXPECT_NEAR(quarter.objects[1].pose.position_m.y, 0.05, 1e-15);
  EXPECT_NEAR(quarter.objects[1].velocity_m_per_s.y, 1.5, 1e-15);
  EXPECT_NEAR(quarter.expectations[2].axis.y, 1.0, 1e-15);
}

}  // namespace
}  // namespace graspsim::scenes
