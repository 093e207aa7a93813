// The limits a scene can reach, each refused before anything is built and named with the
// estimate that passed it: the recording's memory (every tick is held) and the triangles contact
// touches. Each test reaches its limit in bounded time and memory: the refusal comes first.
#include <gtest/gtest.h>

#include <string>

#include "haptics/registry.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/format/scene_loader.hpp"
#include "scenes/session/outputs.hpp"
#include "scenes/session/run.hpp"
#include "scenes/session/session.hpp"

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
// which compile_session used to accept and make_recording to die of (bad_alloc, or 15.8 GB).
TEST(Limits, ARecordingPastItsLimitIsRefusedWithTheEstimate) {
  const std::string m = refusal(one_sphere(1e-5, 600.0));
  EXPECT_NE(m.find("long.json: the run's recording would take 3662 MiB (60000001 ticks x 8 columns of 8 bytes), "
                   "more than the limit of 2048 MiB"),
            std::string::npos)
      << m;
  // the estimate is the recording's real size, and a run under the limit compiles
  const SceneDescription under = one_sphere(1e-5, 300.0);  // 30,000,001 x 8 x 8 = 1831 MiB
  EXPECT_EQ(recording_bytes(under), 30'000'001.0 * 8 * 8);
  EXPECT_EQ(refusal(under), "compiled");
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

// A full recording counts the ticks it could not hold; summary.json and the text say so.
TEST(Limits, DroppedRowsAreReported) {
  static const haptics::Registry registry = haptics::default_registry();
  RunOptions o;
  o.compile.data_dir = GRASPSIM_DATA_DIR;
  o.registry = &registry;
  RunResult r = run_scene(one_sphere(0.001, 0.003), o);
  ASSERT_EQ(r.recording.rows(), 3u);
  ASSERT_EQ(r.recording.capacity(), 4u);
  ASSERT_FALSE(r.recording.next_row().empty());  // the last row there is room for
  r.recording.commit_row();
  EXPECT_TRUE(r.recording.next_row().empty());  // full: counted
  EXPECT_TRUE(r.recording.next_row().empty());
  const std::string json = summary_json(r, {});
  EXPECT_NE(json.find("\"dropped_rows\": 2"), std::string::npos) << json;
  const std::string text = summary_text(r, {});
  EXPECT_NE(text.find("recording full: 2 ticks after the first 4 are missing from forces.csv"), std::string::npos) << text;
}

}  // namespace
}  // namespace graspsim::scenes
