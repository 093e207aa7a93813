// What a run records beyond the fingers' clamped forces, each against a closed form: the coupling
// force before contact clamped it to the friction cone (cone_excess_n, which friction_cone checks),
// and the contacts between objects (sim's impulses over dt): a box resting on the table presses
// m g, one sliding down a slope rubs mu_d m g cos(slope) while slipping.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "scenes/format/scene_loader.hpp"
#include "scenes/session/check.hpp"
#include "scenes/session/run.hpp"
#include "tests/scenes/session/offline_options.hpp"

namespace graspsim::scenes {
namespace {

using test::offline;

std::size_t column(const Recording& rec, const std::string& name) {
  const int c = rec.column(name);
  EXPECT_GE(c, 0) << name;
  return static_cast<std::size_t>(std::max(c, 0));
}

double max_of(const Recording& rec, const std::string& name, std::size_t from = 0) {
  double m = 0.0;
  for (std::size_t r = from; r < rec.rows(); ++r) m = std::max(m, rec.at(r, column(rec, name)));
  return m;
}

// The index (a 5 mm proxy, k 1000 N/m, b 20 N s/m) presses 2 mm into a static table (mu 0.5), then
// its device is dragged 1 cm sideways at 5 cm/s. While the proxy sticks (its spring inside the cone:
// k s < mu k d, s < 1 mm), the damper adds b v = 1 N across the normal, at rest on a static table
// nothing answers: the coupling force k s + b v leaves the cone mu k d = 1 N once s > mu d - b v / k,
// and contact clamps it. Its excess just before the slip is b v less at most one tick's spring, k v dt.
constexpr double kK = 1000.0, kB = 20.0, kV = 0.05, kDt = 1e-3;
constexpr const char* kDragged = R"({"duration_s": 0.45,
  "materials": {"wood": {"static_friction": 0.5, "dynamic_friction": 0.5}},
  "objects": [{"name": "table", "shape": {"type": "plane"}, "material": "wood"}],
  "fingers": [{"finger": "index", "radius_m": 0.005, "stiffness_n_per_m": 1000, "damping_ns_per_m": 20, "material": "wood",
    "device": {"backend": "scripted", "trajectory": {"interpolation": "linear", "keyframes": [
      {"t_s": 0, "position_m": [0, 0, 0.015]}, {"t_s": 0.1, "position_m": [0, 0, 0.003]},
      {"t_s": 0.2, "position_m": [0, 0, 0.003]}, {"t_s": 0.4, "position_m": [0.01, 0, 0.003]}]}}}],
  "expect": [{"friction_cone": "index"}, {"friction_cone": "index", "before_clamp": false},
             {"quantity": "index.cone_excess_n", "over_s": [0, 0.45], "statistic": "max", "at_most": 1e-9}]})";

TEST(ConeExcess, ADampedDragLeavesTheConeAndFrictionConeSaysSo) {
  const RunResult r = run_scene(parse_scene(kDragged, "drag.json", ""), offline());
  const Recording& rec = r.recording;
  // the excess: b v less at most one tick of the spring (the slip starts the tick after s > mu d)
  const double excess = max_of(rec, "index.cone_excess_n");
  EXPECT_LE(excess, kB * kV + 1e-9);
  EXPECT_GE(excess, kB * kV - kK * kV * kDt - 1e-9);
  // pressing down (0 to 0.2 s) stays inside the cone: only the drag's damper leaves it
  const std::size_t c = column(rec, "index.cone_excess_n");
  for (std::size_t row = 0; row < 200; ++row) EXPECT_EQ(rec.at(row, c), 0.0) << row;
  // the recorded (clamped) force keeps to the cone, so only the check before the clamp fails
  const std::vector<ExpectationResult> e = evaluate_expectations(*r.model, rec);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_FALSE(e[0].passed) << e[0].detail;  // before cone_excess_n: it read the clamped force, passed
  EXPECT_GT(e[0].measured, 1.5);             // (|F_t| + excess) / |F_t|, |F_t| = mu k d = 1 N
  EXPECT_TRUE(e[1].passed) << e[1].measured;
  EXPECT_LE(e[1].measured, 1.0 + 1e-9);
  EXPECT_FALSE(e[2].passed);  // the column works as any quantity does
  EXPECT_EQ(e[2].measured, excess);
}

TEST(ConeExcess, ARatioOfTheUnclampedForce) {
  EXPECT_EQ(unclamped_ratio(1.0, 0.5, 1e-9), 1.5);
  EXPECT_EQ(unclamped_ratio(1.0, 1e-12, 1e-9), 0.0);  // rounding on the rim
  EXPECT_EQ(unclamped_ratio(0.0, 1e-3, 1e-9), std::numeric_limits<double>::infinity());  // mu = 0
}

// A 100 g box of 4 cm resting on the table (rigid solver: its rows converge to 1e-12 m/s of
// effective mass a step, so the normal impulse is m g dt to some 1e-10 N).
constexpr const char* kResting = R"({"duration_s": 0.5,
  "objects": [{"name": "table", "shape": {"type": "plane"}},
              {"name": "box", "shape": {"type": "box", "size_m": [0.04, 0.04, 0.04]}, "mass_kg": 0.1,
               "pose": {"position_m": [0.1, 0.05, 0.02]}}],
  "outputs": {"contacts": [["box", "table"]]},
  "expect": [{"quantity": "box/table.normal_force_n", "over_s": [0.1, 0.5], "statistic": "min", "at_least": 0.981},
             {"quantity": "box/table.normal_force_n", "over_s": [0.1, 0.5], "statistic": "max", "at_most": 0.9809}]})";

TEST(ContactColumns, ABoxRestingOnTheTablePressesItsWeight) {
  const RunResult r = run_scene(parse_scene(kResting, "rest.json", ""), offline());
  const Recording& rec = r.recording;
  const double mg = 0.1 * 9.81;
  double worst = 0.0;
  for (std::size_t row = 100; row < rec.rows(); ++row) {
    worst = std::max(worst, std::abs(rec.at(row, column(rec, "box/table.normal_force_n")) - mg));
    EXPECT_LE(rec.at(row, column(rec, "box/table.tangential_force_n")), 1e-9);
    EXPECT_EQ(rec.at(row, column(rec, "box/table.slipping")), 0.0);
  }
  std::printf("[ measured ] resting box: largest |F_n - m g| over 0.1-0.5 s = %.3g N\n", worst);
  EXPECT_LE(worst, 1e-6 * mg);
  // an expectation reads the column by name (whether min >= 0.981 holds is rounding's call); max <= 0.9809 fails
  const std::vector<ExpectationResult> e = evaluate_expectations(*r.model, rec);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NEAR(e[0].measured, mg, 1e-6 * mg);
  EXPECT_FALSE(e[1].passed);
  EXPECT_NEAR(e[1].measured, mg, 1e-6 * mg);
}

// A box on a slope of 30 degrees (a plane turned about x), mu_s 0.4 < tan 30 = 0.577, mu_d 0.3:
// it slides from the start, and the slope rubs mu_d m g cos 30 on it (mu_s in the first step only,
// while it starts from rest below the static-friction speed), pressing m g cos 30.
constexpr const char* kSliding = R"({"duration_s": 0.5,
  "materials": {"slick": {"static_friction": 0.4, "dynamic_friction": 0.3}},
  "objects": [{"name": "slope", "shape": {"type": "plane"}, "material": "slick",
               "pose": {"orientation": {"axis": [1, 0, 0], "angle_deg": 30}}},
              {"name": "box", "shape": {"type": "box", "size_m": [0.04, 0.04, 0.04]}, "mass_kg": 0.2, "material": "slick",
               "pose": {"position_m": [0, -0.01, 0.017320508075688773], "orientation": {"axis": [1, 0, 0], "angle_deg": 30}}}],
  "outputs": {"contacts": [["slope", "box"]]}})";

TEST(ContactColumns, ABoxSlidingDownASlopeRubsMuDTimesItsNormalForce) {
  const RunResult r = run_scene(parse_scene(kSliding, "slope.json", ""), offline());
  const Recording& rec = r.recording;
  const double cos30 = std::sqrt(3.0) / 2.0;
  const double fn = 0.2 * 9.81 * cos30;
  double worst_n = 0.0, worst_t = 0.0;
  for (std::size_t row = 20; row < rec.rows(); ++row) {
    worst_n = std::max(worst_n, std::abs(rec.at(row, column(rec, "slope/box.normal_force_n")) - fn));
    worst_t = std::max(worst_t, std::abs(rec.at(row, column(rec, "slope/box.tangential_force_n")) - 0.3 * fn));
    EXPECT_EQ(rec.at(row, column(rec, "slope/box.slipping")), 1.0) << row;
  }
  std::printf("[ measured ] sliding box: largest |F_n - m g cos| = %.3g N, |F_t - mu_d m g cos| = %.3g N\n", worst_n, worst_t);
  EXPECT_LE(worst_n, 1e-6 * fn);
  EXPECT_LE(worst_t, 1e-6 * fn);
  // it does slide: down the slope, a = g (sin 30 - mu_d cos 30)
  EXPECT_LT(rec.at(rec.rows() - 1, column(rec, "box.z_m")), 0.0173 - 0.05);
}

}  // namespace
}  // namespace graspsim::scenes
