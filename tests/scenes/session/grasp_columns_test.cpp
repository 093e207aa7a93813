// The grasp-quality columns and expectation (scenes/session/grasp_columns.hpp): two soft fingers
// squeeze a static 2 cm sphere from +-y, so the recorded epsilon is the antipodal closed form
// (tests/contact/grasp_quality_test.cpp derives it), 0 before they touch; the expectation passes
// on the squeeze and fails on a scene built to violate it; with whole-hand contact a segment on
// the object joins the grasp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "scenes/format/json_reader.hpp"
#include "scenes/format/scene_loader.hpp"
#include "scenes/session/check.hpp"
#include "scenes/session/grasp_columns.hpp"
#include "scenes/session/outputs.hpp"
#include "scenes/session/run.hpp"
#include "tests/scenes/session/offline_options.hpp"

namespace graspsim::scenes {
namespace {

using test::offline;

// mu 0.8 (skin on plastic, both 0.8), gamma = (2/3) mu a with a = 5 mm, rho = R = 2 cm.
constexpr double kMu = 0.8, kPatch = 0.005, kR = 0.02;

std::string squeeze(const std::string& expect, int every = 5) {
  return R"({"duration_s": 0.4,
  "gravity_m_per_s2": [0, 0, 0],
  "materials": {"plastic": {"static_friction": 0.8, "dynamic_friction": 0.7},
                "skin": {"static_friction": 0.8, "dynamic_friction": 0.7, "torsion_patch": {"pressure": "uniform", "radius_m": 0.005}}},
  "objects": [{"name": "ball", "motion": "static", "shape": {"type": "sphere", "radius_m": 0.02}, "material": "plastic",
               "pose": {"position_m": [0, 0, 0.1]}}],
  "fingers": [)" + std::string(R"({"finger": "thumb", "radius_m": 0.005, "material": "skin", "torsion": {"stiffness_n_m_per_rad": 0.05},
     "device": {"backend": "scripted", "trajectory": {"interpolation": "linear", "keyframes": [
       {"t_s": 0, "position_m": [0, -0.04, 0.1]}, {"t_s": 0.2, "position_m": [0, -0.024, 0.1]}, {"t_s": 0.4, "position_m": [0, -0.024, 0.1]}]}}},
   {"finger": "index", "radius_m": 0.005, "material": "skin", "torsion": {"stiffness_n_m_per_rad": 0.05},
     "device": {"backend": "scripted", "trajectory": {"interpolation": "linear", "keyframes": [
       {"t_s": 0, "position_m": [0, 0.04, 0.1]}, {"t_s": 0.2, "position_m": [0, 0.024, 0.1]}, {"t_s": 0.4, "position_m": [0, 0.024, 0.1]}]}}}],
  "outputs": {"grasp_quality": ["ball"], "grasp_quality_edges": 4, "grasp_quality_every": )") +
         std::to_string(every) + R"(},
  "expect": )" + expect + "}";
}

// The antipodal pair's L1 and L-infinity epsilons with 4 edges (grasp_quality_test.cpp).
double k4() { return kMu * std::numbers::sqrt2 * std::cos(std::numbers::pi / 4); }
double g() { return (2.0 / 3.0) * kMu * kPatch / kR; }
double l1() { return 1.0 / std::sqrt(std::max(2.0 / (k4() * k4()) + 1.0 / (g() * g()), 1.0 + 4.0 / (k4() * k4()))); }
double linf() { return 1.0 / std::sqrt(std::max(1.0 + 1.0 / (k4() * k4()), 0.25 + 0.5 / (k4() * k4()) + 0.25 / (g() * g()))); }

TEST(GraspColumns, AnAntipodalSqueezeRecordsTheClosedForm) {
  const RunResult r = run_scene(parse_scene(squeeze(R"([{"grasp_quality": "ball", "at_least": 0.1, "over_s": [0.3, 0.4]},
      {"grasp_quality": "ball", "at_least": 0.1, "over_s": [0.0, 0.05]}])"), "squeeze.json", ""), offline());
  const Recording& rec = r.recording;
  const int eps = rec.column("ball.grasp_epsilon"), eps_inf = rec.column("ball.grasp_epsilon_linf"), vol = rec.column("ball.grasp_volume");
  ASSERT_GE(eps, 0);
  ASSERT_GE(eps_inf, 0);
  ASSERT_GE(vol, 0);
  EXPECT_EQ(rec.at(10, static_cast<std::size_t>(eps)), 0.0);  // not touching yet: no grasp
  const std::size_t held = 350;  // evaluated (every 5th row)
  EXPECT_NEAR(rec.at(held, static_cast<std::size_t>(eps)), l1(), 1e-6);
  EXPECT_NEAR(rec.at(held, static_cast<std::size_t>(eps_inf)), linf(), 1e-6);
  EXPECT_GT(rec.at(held, static_cast<std::size_t>(vol)), 0.0);
  const std::vector<ExpectationResult> e = evaluate_expectations(*r.model, rec);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_TRUE(e[0].passed) << e[0].detail;
  EXPECT_NEAR(e[0].measured, l1(), 1e-6);
  EXPECT_FALSE(e[1].passed) << "before the fingers touch, the grasp resists nothing";
  EXPECT_EQ(e[1].measured, 0.0);
  // summary.json: the least and median over the rows with a grasp
  const nlohmann::json s = nlohmann::json::parse(summary_json(r, e));
  EXPECT_NEAR(s["grasp_quality"]["ball"]["grasp_epsilon_median"].get<double>(), l1(), 1e-6);
  EXPECT_GT(s["grasp_quality"]["ball"]["rows_with_grasp"].get<int>(), 100);
}

TEST(GraspColumns, EveryNthRowIsEvaluatedAndTheRowsBetweenRepeatIt) {
  const RunResult r = run_scene(parse_scene(squeeze("[]", 7), "squeeze.json", ""), offline());
  const auto eps = static_cast<std::size_t>(r.recording.column("ball.grasp_epsilon"));
  const auto thumb = static_cast<std::size_t>(r.recording.column("thumb.in_contact"));
  const auto index = static_cast<std::size_t>(r.recording.column("index.in_contact"));
  std::size_t evaluated = 0;  // the last row evaluated: every 7th, and where the touching fingers change
  for (std::size_t row = 0; row < r.recording.rows(); ++row) {
    const auto touching = [&](std::size_t k) { return r.recording.at(k, thumb) + r.recording.at(k, index); };
    if (row % 7 == 0 || touching(row) != touching(row - (row > 0 ? 1 : 0))) evaluated = row;
    EXPECT_EQ(r.recording.at(row, eps), r.recording.at(evaluated, eps)) << row;
    EXPECT_EQ(r.recording.at(row, eps) > 0.0, touching(row) == 2.0) << "a grasp exactly where both touch, row " << row;
  }
  EXPECT_NEAR(r.recording.at(350, eps), l1(), 1e-6);
}

TEST(GraspColumns, AnUnknownObjectOrAnUngradedOneIsRefused) {
  std::string text = squeeze("[]");
  const std::string asked = R"("grasp_quality": ["ball"])";
  text.replace(text.find(asked), asked.size(), R"("grasp_quality": ["bal"])");
  EXPECT_THROW(parse_scene(text, "squeeze.json", ""), SceneError);
  EXPECT_THROW(parse_scene(squeeze(R"([{"grasp_quality": "cube", "at_least": 0.1, "over_s": [0, 0.1]}])"), "squeeze.json", ""), SceneError);
  // 64 edges: (64 + 3)^2 = 4489 Minkowski points, above the limit of 1024, refused naming it
  std::string wide = squeeze("[]");
  const std::string edges = R"("grasp_quality_edges": 4)";
  wide.replace(wide.find(edges), edges.size(), R"("grasp_quality_edges": 64)");
  try {
    run_scene(parse_scene(wide, "squeeze.json", ""), offline());
    ADD_FAILURE() << "a Minkowski sum above its limit was not refused";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("limit of 1024"), std::string::npos) << e.what();
  }
}

// A real-time writer more than half a ring behind defers the hulls (recording_stream.cpp): the
// deferred row repeats the last value, and the next row it may evaluate does, due or not.
TEST(GraspColumns, ADeferredEvaluationIsMadeOnTheNextRowAllowed) {
  const RunResult r = run_scene(parse_scene(squeeze("[]", 5), "squeeze.json", ""), offline());
  const Recording& rec = r.recording;
  const std::size_t eps = r.model->grasp.first_column;
  const auto thumb = static_cast<std::size_t>(rec.column("thumb.in_contact")), index = static_cast<std::size_t>(rec.column("index.in_contact"));
  std::size_t made = 0;  // the first row where both fingers touch: the grasp is made
  while (made < rec.rows() && rec.at(made, thumb) + rec.at(made, index) < 2.0) ++made;
  ASSERT_LT(made, rec.rows());
  ASSERT_NE((made + 1) % 5, 0u) << "the row after is not due: only the deferral evaluates it";
  GraspColumnFiller filler(*r.model);
  std::vector<double> row;
  const auto fill = [&](std::size_t k, bool may) {
    row.assign(rec.row(k).begin(), rec.row(k).end());
    const bool deferred = filler.fill(row, may);
    return std::pair(deferred, row[eps]);
  };
  for (std::size_t k = 0; k < made; ++k) EXPECT_FALSE(fill(k, true).first);
  const auto [deferred, value] = fill(made, false);
  EXPECT_TRUE(deferred);
  EXPECT_EQ(value, 0.0) << "the last value, from before the grasp";
  const auto [again, evaluated] = fill(made + 1, true);
  EXPECT_FALSE(again);
  EXPECT_GT(evaluated, 0.1);
  EXPECT_EQ(evaluated, rec.at(made + 1, eps));
}

// With "contact": "whole" the segments pushing the graded object join the fingers' contacts: in
// the regression scene the thumb's proximal phalanx rests on the held cube, and the recorded
// epsilon is that of the three contacts, well above the two fingers' alone (before the segments
// were read the column held the fingers' 0.062 and the scene's expectation failed).
TEST(GraspColumns, TheWholeHandsSegmentsJoinTheGrasp) {
  const RunResult r =
      run_scene(load_scene(std::string(GRASPSIM_SOURCE_DIR) + "/scenes/regression/cube_pinch_whole_hand_grasp_quality.json"), offline());
  ASSERT_TRUE(r.session_error.empty()) << r.session_error;
  const SessionModel& model = *r.model;
  const Recording& rec = r.recording;
  const std::uint32_t cube = 1;  // after the table
  ASSERT_EQ(model.scene.objects[cube].name, "cube");
  const std::size_t held = 4500;  // 4.5 s, an evaluated row (every 50th)
  const std::span<const double> row = rec.row(held);
  std::vector<contact::GraspContact> contacts(max_contacts_in_row(model));
  std::size_t fingers = 0;
  const std::size_t n = object_contacts_of_row(model, row, cube, contacts, &fingers);
  ASSERT_EQ(fingers, 2u);
  ASSERT_EQ(n, 3u) << "the thumb's proximal phalanx on the cube";
  const contact::GraspContact& segment = contacts[2];
  const auto col = [&](const std::string& name) { return rec.at(held, static_cast<std::size_t>(rec.column(name))); };
  EXPECT_GT(col("hand.thumb.pp.normal_force_n"), 0.5);
  EXPECT_EQ(segment.point_m, glm::dvec3(col("hand.thumb.pp.contact_x_m"), col("hand.thumb.pp.contact_y_m"), col("hand.thumb.pp.contact_z_m")));
  EXPECT_NEAR(glm::length(segment.normal), 1.0, 1e-12);
  EXPECT_EQ(segment.mu, 0.6) << "the segments' friction, the default segment_friction";
  EXPECT_EQ(segment.torsion_m, 0.0) << "a hard finger";
  // the recorded value is the three contacts' quality, the object's pose from the row
  const contact::GraspObject object = grasp_object_of_row(model, row, model.grasp.objects[0]);
  const contact::GraspQualitySettings settings{.cone_edges = 4, .max_minkowski_points = 0};
  const double all = contact::grasp_quality(std::span(contacts.data(), 3), object, settings).epsilon_l1;
  const double tips = contact::grasp_quality(std::span(contacts.data(), 2), object, settings).epsilon_l1;
  std::printf("[ measured ] cube's epsilon_L1 at 4.5 s: %.4f with the segment, %.4f the fingers alone\n", all, tips);
  EXPECT_EQ(col("cube.grasp_epsilon"), all);
  EXPECT_GT(all, tips * 1.1) << "the segment widens the wrench space (0.0468 against 0.0389)";
  EXPECT_TRUE(std::isnan(col("cube.grasp_epsilon_linf"))) << "past the fingers' own 49 Minkowski points: not evaluated";
  for (const ExpectationResult& e : evaluate_expectations(model, rec)) EXPECT_TRUE(e.passed) << e.label << ": " << e.detail;
}

}  // namespace
}  // namespace graspsim::scenes
