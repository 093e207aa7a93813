// graspsim bench (issue 17), none of it timed: the documented JSON fields and zero allocations
// per tick from the program; the stage-by-stage tick is tick() to the bit; the order
// statistics; the sweep scenes are grasps that hold; the sweep's table and plot; the errors.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "haptics/registry.hpp"
#include "scenes/bench/bench.hpp"
#include "scenes/bench/bench_scenes.hpp"
#include "scenes/bench/bench_sweep.hpp"
#include "scenes/render/process.hpp"
#include "sim/hash.hpp"
#include "tests/support/run_graspsim.hpp"
#include "tests/support/alloc_counter.hpp"

namespace graspsim::scenes {
namespace {

const haptics::Registry& registry() {
  static const haptics::Registry r = haptics::default_registry();
  return r;
}

std::unique_ptr<SessionModel> compile(SceneDescription s) { return compile_session(std::move(s), {GRASPSIM_DATA_DIR}); }

test::ProgramRun graspsim(std::vector<std::string> args) {
  args.insert(args.begin(), GRASPSIM_EXE);
  return test::run_program(args);
}

TEST(Bench, JsonHasTheDocumentedFieldsAndTheTickAllocatesNothing) {
  const test::ProgramRun run = graspsim({"bench", "--ticks", "200", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto js = nlohmann::json::parse(run.out);
  EXPECT_EQ(js.at("ticks"), 200);
  EXPECT_EQ(js.at("warmup_ticks"), kPinchWarmupTicks);
  EXPECT_EQ(js.at("fingers"), 2);
  const auto& t = js.at("tick_us");
  ASSERT_EQ(t.size(), 4u);
  const double median = t.at("median"), p99 = t.at("p99"), p999 = t.at("p999"), max = t.at("max");
  EXPECT_GT(median, 0.0);
  EXPECT_LE(median, p99);
  EXPECT_LE(p99, p999);
  EXPECT_LE(p999, max);
  const auto& stages = js.at("stages_us");
  ASSERT_EQ(stages.size(), kStageCount);
  for (const std::string_view name : kStageNames) EXPECT_GE(stages.at(std::string(name)).get<double>(), 0.0) << name;
  // contact, avatar and sim do real work on the held ball: each takes time
  for (const char* busy : {"contact", "avatar", "sim"}) EXPECT_GT(stages.at(busy).get<double>(), 0.0) << busy;
  EXPECT_EQ(js.at("allocations_per_tick"), 0.0);
  EXPECT_EQ(js.at("allocations"), 0);
  EXPECT_GT(js.at("ticks_per_second").get<double>(), 0.0);
  EXPECT_EQ(js.at("error"), "");
  std::printf("[ measured ] graspsim bench --ticks 200: median %.2f us, allocations per tick %g\n", median,
              js.at("allocations_per_tick").get<double>());
}

// timed_tick calls what tick() calls: two sessions, one through each, end in the same bits
// (state and published rows) after the squeeze, lift and hold, and each stage's clock reading
// follows the one before.
TEST(Bench, TheStageByStageTickIsTheTickToTheBit) {
  const auto model = compile(pinch_scene());
  BenchSession whole(*model, registry()), staged(*model, registry());
  StageClock clock;
  for (int k = 0; k < 4000; ++k) {
    whole.prepare();
    ASSERT_EQ(whole.tick(), SessionStatus::ok);
    whole.finish();
    staged.prepare();
    ASSERT_EQ(staged.timed_tick(clock), SessionStatus::ok);
    staged.finish();
    for (std::size_t i = 0; i < kStageCount; ++i) ASSERT_LE(clock.at_ns[i], clock.at_ns[i + 1]);
  }
  EXPECT_EQ(hash_session(whole.state()), hash_session(staged.state()));
  const Recording &a = whole.recording(), &b = staged.recording();
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_GT(a.rows(), 0u);
  for (std::size_t c = 0; c < a.columns(); ++c) EXPECT_EQ(a.at(a.rows() - 1, c), b.at(b.rows() - 1, c)) << a.column_names()[c];
  EXPECT_EQ(whole.state().tick, 4000u);
  EXPECT_EQ(staged.state().tick, 4000u);
}

// Nearest rank on 1..1000 ns: the ceil(q n)-th value.
TEST(Bench, OrderStatisticsAreNearestRank) {
  std::vector<std::uint32_t> ns(1000);
  std::iota(ns.begin(), ns.end(), 1u);
  std::reverse(ns.begin(), ns.end());
  const TimeStats s = time_stats(ns);
  EXPECT_DOUBLE_EQ(s.median, 0.5);
  EXPECT_DOUBLE_EQ(s.p99, 0.99);
  EXPECT_DOUBLE_EQ(s.p999, 0.999);
  EXPECT_DOUBLE_EQ(s.max, 1.0);
  EXPECT_DOUBLE_EQ(s.mean, 0.5005);
  std::vector<std::uint32_t> one = {7000};
  const TimeStats t = time_stats(one);
  EXPECT_EQ(t.median, 7.0);
  EXPECT_EQ(t.p999, 7.0);
  EXPECT_EQ(elapsed_ns(10, 3), 0u);
  EXPECT_EQ(elapsed_ns(0, std::int64_t{1} << 40), 0xffffffffu);
}

// The library's count with the test's counter: no allocation in 500 measured ticks, and a
// measurement whose stage-by-stage run agrees with tick().
TEST(Bench, BenchSceneCountsNoAllocationInThePinch) {
  BenchOptions o;
  o.compile.data_dir = GRASPSIM_DATA_DIR;
  o.registry = &registry();
  o.warmup_ticks = kPinchWarmupTicks;
  o.ticks = 500;
  o.allocation_count = &test::allocation_count;
  const BenchResult r = bench_scene(pinch_scene(), o);
  EXPECT_EQ(r.error, "");
  EXPECT_TRUE(r.allocations_counted);
  EXPECT_EQ(r.allocations, 0u);
  EXPECT_EQ(r.ticks, 500u);
}

double ball_z(const SessionModel& model, BenchSession& s) {
  std::size_t b = 0;
  while (model.scene.objects[b].name != "ball") ++b;
  return sim::shape_pose(model.sim.body(static_cast<sim::BodyId>(b)), s.state().body_poses[b]).position_m.z;
}

// Run to 3.6 s: the ball, 2 cm up at the start, is 10 cm higher once lifted.
double lift_after_pinch(const SessionModel& model) {
  BenchSession s(model, registry());
  s.prepare();
  s.tick();
  const double z0 = ball_z(model, s);
  for (int k = 1; k < 3600; ++k) {
    s.prepare();
    EXPECT_EQ(s.tick(), SessionStatus::ok);
    s.finish();
  }
  return ball_z(model, s) - z0;
}

// The sweeps measure grasps that hold: with 2 to 5 fingers around the ball, and with point
// proxies and 5 mm fingers on a ball felt as 960 triangles, the ball goes up the 10 cm the
// devices go (within the 0.3 mm the squeeze leaves it below their mean).
TEST(Bench, SweepScenesLiftTheBall) {
  for (int k = 2; k <= 5; ++k) EXPECT_NEAR(lift_after_pinch(*compile(fingers_scene(k))), 0.1, 3e-4) << k << " fingers";
  for (const double r : {0.0, 0.005}) {
    const auto model = compile(mesh_pinch_scene(r));
    feel_sphere_as_mesh(*model, "ball", kMeshRings[0]);
    EXPECT_EQ(model->contact->proximity().body_mesh(1)->triangles.size(), 960u);
    EXPECT_NEAR(lift_after_pinch(*model), 0.1, 3e-4) << r * 1e3 << " mm fingers";
  }
  EXPECT_NEAR(lift_after_pinch(*compile(objects_scene(20))), 0.1, 3e-4) << "20 objects";
  EXPECT_EQ(objects_scene(100).objects.size(), 101u);  // the table, the ball, 99 boxes
}

TEST(Bench, FeelingASphereAsAMeshRefusesAnythingElse) {
  const auto model = compile(pinch_scene());
  EXPECT_THROW(feel_sphere_as_mesh(*model, "cube", 16), std::invalid_argument);
}

// The fingers sweep from the program: a table of 4 rows, x = the finger count, no allocation,
// and the plot when gnuplot is there.
TEST(Bench, TheSweepWritesATableAndAPlot) {
  const std::string dir = std::filesystem::temp_directory_path() / ("graspsim_bench_sweep_" + std::to_string(::getpid()));
  const test::ProgramRun run = graspsim({"bench", "--sweep", "--only", "fingers", "--ticks", "50", "--out", dir});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::ifstream csv(dir + "/fingers.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("haptic_fingers,finger_radius_mm,sliding,fingers,objects,ticks,tick_median_us,", 0), 0u) << header;
  std::vector<std::string> rows;
  for (std::string line; std::getline(csv, line);) rows.push_back(line);
  ASSERT_EQ(rows.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    std::istringstream fields(rows[static_cast<std::size_t>(k)]);
    std::vector<std::string> f;
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    ASSERT_GE(f.size(), 22u);
    EXPECT_EQ(f[0], std::to_string(k + 2));
    EXPECT_EQ(f[3], std::to_string(k + 2));   // the fingers column agrees
    EXPECT_EQ(f[5], "50");                    // ticks
    EXPECT_EQ(f[20], "0") << rows[static_cast<std::size_t>(k)];  // allocations per tick
  }
  EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/fingers.gp"));
  if (cli::program_on_path("gnuplot")) {
    EXPECT_GT(std::filesystem::file_size(dir + "/fingers.png"), 1000u);
  }
  std::filesystem::remove_all(dir);
}

// Titles with a quote (the synergies sweep's "the hand's n_z") stay one gnuplot string, which
// gnuplot plots; CSV fields with commas or quotes are quoted.
TEST(Bench, PlotTitlesAndCsvFieldsAreQuoted) {
  SweepTable t;
  t.name = "synergies";
  t.x_name = "synergies";
  t.title = "Tick time vs the hand's synergies";
  for (int n = 1; n <= 2; ++n) {
    SweepRow row;
    row.x = n;
    row.result.fingers = 2;
    row.result.tick_us = {2.0 * n, 3.0 * n, 4.0 * n, 5.0 * n, 2.5 * n};
    for (TimeStats& st : row.result.stage_us) st = {0.5 * n, 0.6 * n, 0.7 * n, 0.8 * n, 0.55 * n};
    t.rows.push_back(row);
  }
  t.rows[1].result.error = "said \"no\", twice";
  const std::string script = sweep_plot_script(t);
  EXPECT_NE(script.find("set title 'Tick time vs the hand''s synergies'\n"), std::string::npos) << script;
  const std::string csv = sweep_csv(t);
  EXPECT_NE(csv.find(",\"said \"\"no\"\", twice\"\n"), std::string::npos) << csv;
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("two\nlines"), "\"two lines\"");
  if (!cli::program_on_path("gnuplot")) GTEST_SKIP() << "gnuplot is not installed";
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("graspsim_bench_plot_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "t.csv") << csv;
  std::ofstream(dir / "t.gp") << script;
  EXPECT_NO_THROW(cli::run_program({"gnuplot", "-c", (dir / "t.gp").string(), (dir / "t.png").string(), (dir / "t.csv").string()}, {}, "gnuplot"));
  EXPECT_GT(std::filesystem::file_size(dir / "t.png"), 1000u);
  std::filesystem::remove_all(dir);
}

TEST(Bench, MistakesAreOneLineErrors) {
  const auto fails = [](std::vector<std::string> args, const std::string& says) {
    const test::ProgramRun r = graspsim(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  };
  fails({"bench", "--ticks", "0"}, "--ticks must be 1 to 1000000");
  fails({"bench", "--sweep", "--only", "meshes"}, "--only meshes: no such sweep");
  fails({"bench", "--only", "mesh"}, "add --sweep");
  fails({"bench", "--sweep", "--warmup", "10"}, "drop --warmup");
  fails({"bench", std::string(GRASPSIM_SOURCE_DIR) + "/scenes/examples/realtime_two_falcons.json"},
        "/fingers/0/device/backend: graspsim bench runs offline");
}

}  // namespace
}  // namespace graspsim::scenes
