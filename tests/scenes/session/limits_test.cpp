// The limits a scene can reach, each refused before anything is built and named with the
// estimate that passed it: the disk the streamed recording takes and the triangles contact
// touches. Each test reaches its limit in bounded time and memory: the refusal comes first.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "haptics/registry.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/format/scene_loader.hpp"
#include "scenes/session/outputs.hpp"
#include "scenes/session/run.hpp"
#include "scenes/session/session.hpp"
#include "tests/scenes/session/offline_options.hpp"

namespace graspsim::scenes {
namespace {

std::string refusal(const SceneDescription& scene) {
  try {
    compile_session(scene, {GRASPSIM_DATA_DIR});
  } catch (const SceneError& e) {
    return e.what();
  }
  return "compiled";
}

SceneDescription one_sphere(double dt_s, double duration_s) {
  return parse_scene(R"({"time_step_s": )" + std::to_string(dt_s) + R"(, "duration_s": )" + std::to_string(duration_s) +
                         R"(, "objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}}]})",
                     "long.json", "");
}

// 1e-5 s for 600 s: 60,000,001 ticks x 8 columns (t_s, 7 for the ball) x 8 bytes = 3662 MiB,
// which compile_session refused when every tick was held in memory (past 2 GiB). The recording
// streams to disk now: it compiles, and its estimate is the row file's real size.
TEST(Limits, ALongRecordingCompilesItsEstimateIsItsSize) {
  EXPECT_EQ(refusal(one_sphere(1e-5, 600.0)), "compiled");
  EXPECT_EQ(recording_bytes(one_sphere(1e-5, 300.0)), 30'000'001.0 * 8 * 8);
  // forces.csv: at most 25 bytes a number (the longest shortest-exact double and its comma)
  EXPECT_EQ(forces_csv_bytes(one_sphere(1e-3, 1.0), 2), 64.0 * 8 + 501.0 * 8 * 25);
}

// The disk is the recording's limit: a run whose row file and forces.csv would not fit in the
// free space of their folder is refused before anything is built, naming the estimate and the
// free space (1e9 s: far past any disk).
TEST(Limits, ARecordingPastTheFreeDiskIsRefusedWithTheEstimate) {
  SceneDescription s = one_sphere(1e-3, 1.0);
  s.duration_s = 1e9;  // past the scene file's own cap: a description built in code
  RunOptions o = test::offline();
  o.recording_dir = ::testing::TempDir();
  o.forces_csv_path = ::testing::TempDir() + "/limits_forces.csv";
  std::string m;
  try {
    run_scene(s, o);
  } catch (const SceneError& e) {
    m = e.what();
  }
  EXPECT_NE(m.find("long.json: the run's recording would take "), std::string::npos) << m;
  EXPECT_NE(m.find(" on disk (1000000000001 ticks x 8 columns: 61035156 MiB of 8-byte rows and up to "), std::string::npos) << m;
  EXPECT_NE(m.find(" of forces.csv, every 1 tick(s)), more than the "), std::string::npos) << m;
  EXPECT_NE(m.find(" free in '" + ::testing::TempDir()), std::string::npos) << m;
  EXPECT_FALSE(std::filesystem::exists(o.forces_csv_path));  // refused before anything was written
}

// 10,000 spheres (the object limit) asked 5.7 GB of contact meshes and BVHs; the sum of their
// tessellations passes the triangle limit and is refused naming the object where it did, after
// one tessellation (spheres of one size share their count).
TEST(Limits, TenThousandSpheresPassTheTriangleLimitAndAreRefused) {
  std::string objects;
  for (int i = 0; i < 10000; ++i) {
    objects += std::string(i ? "," : "") + R"({"name": "s)" + std::to_string(i) +
               R"(", "shape": {"type": "sphere", "radius_m": 0.02}, "motion": "static", "pose": {"position_m": [)" +
               std::to_string(0.05 * (i % 100)) + ", " + std::to_string(0.05 * (i / 100)) + ", 0.02]}}";
  }
  const SceneDescription s = parse_scene(R"({"duration_s": 0.05, "objects": [)" + objects + "]}", "many.json", "");
  ASSERT_EQ(s.objects.size(), 10000u);
  const std::string m = refusal(s);
  EXPECT_NE(m.find("many.json: contact would touch more than " + std::to_string(kMaxContactTriangles) + " triangles (the limit) by /objects/"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find(" of 10000 "), std::string::npos) << m;
}

// 10,000 boxes (the object limit, 12 triangles each) are cheap: they compile and run.
TEST(Limits, TenThousandBoxesCompile) {
  std::string objects;
  for (int i = 0; i < 10000; ++i) {
    objects += std::string(i ? "," : "") + R"({"name": "b)" + std::to_string(i) +
               R"(", "shape": {"type": "box", "half_extents_m": [0.01, 0.01, 0.01]}, "motion": "static", "pose": {"position_m": [)" +
               std::to_string(0.05 * (i % 100)) + ", " + std::to_string(0.05 * (i / 100)) + ", 0.02]}}";
  }
  const SceneDescription s = parse_scene(R"({"duration_s": 0.002, "objects": [)" + objects + "]}", "boxes.json", "");
  EXPECT_EQ(refusal(s), "compiled");
}

// Ticks that were not recorded (a real-time writer that fell behind: row_ring_test shows the
// count) are reported in summary.json and the text, and fail the expectations' extra check.
TEST(Limits, DroppedRowsAreReported) {
  RunResult r = run_scene(one_sphere(0.001, 0.003), test::offline());
  ASSERT_EQ(r.recording.rows(), 3u);
  EXPECT_EQ(r.recording.dropped_rows(), 0u);
  EXPECT_TRUE(r.recording.next_row().empty());  // read back: full, a row written now is counted
  EXPECT_EQ(r.recording.dropped_rows(), 1u);
  r.recording.add_dropped(1);
  const std::string json = summary_json(r, {});
  EXPECT_NE(json.find("\"dropped_rows\": 2"), std::string::npos) << json;
  const std::string text = summary_text(r, {});
  EXPECT_NE(text.find("recording: 2 ticks were not recorded (3 were): the summary and the expectations measured only those"),
            std::string::npos)
      << text;
  // no expectation: nothing to fail; one: the extra check fails and says why
  EXPECT_TRUE(evaluate_expectations(*r.model, r.recording).empty());
  r.model->scene.expectations.push_back({});
  r.model->scene.expectations.back().quantity = "ball.z_m";
  const std::vector<ExpectationResult> e = evaluate_expectations(*r.model, r.recording);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[1].label, "every tick recorded");
  EXPECT_FALSE(e[1].passed);
  EXPECT_EQ(e[1].measured, 2.0);
  EXPECT_NE(e[1].detail.find("2 ticks were not recorded"), std::string::npos) << e[1].detail;
}

}  // namespace
}  // namespace graspsim::scenes
