// graspsim bench: the combined tick timed offline, and how it grows with the scene.
//   graspsim bench [SCENE] [--ticks N] [--warmup N] [--json] [--allow-outside-paths]
//   graspsim bench --sweep [--only NAME,...] [--ticks N] [--out DIR] [--json]
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "haptics/clock.hpp"
#include "haptics/file_io.hpp"
#include "scenes/bench/bench.hpp"
#include "scenes/program/bench_cli.hpp"
#include "scenes/bench/bench_scenes.hpp"
#include "scenes/bench/bench_sweep.hpp"
#include "scenes/program/cli.hpp"
#include "scenes/render/process.hpp"
#include "scenes/program/program_registry.hpp"
#include "scenes/format/scene_loader.hpp"
#include "tests/support/alloc_counter.hpp"

namespace graspsim::cli {
namespace {

using namespace graspsim::scenes;
using json = nlohmann::ordered_json;

constexpr std::uint64_t kDefaultTicks = 10000;
constexpr std::uint64_t kDefaultSweepTicks = 3000;
constexpr std::uint64_t kSceneWarmupTicks = 1000;
constexpr std::uint64_t kMaxTicks = 1000000;

struct BenchArgs {
  std::string scene;
  std::optional<std::uint64_t> ticks, warmup;
  bool json = false;
  bool sweep = false;
  std::vector<std::string> only;
  std::string out = "out/bench";
  bool realtime_priority = false;
  LoadOptions load;  // --allow-outside-paths
};

// SCHED_FIFO 80 for the measuring thread, as the real-time haptic loop runs its tick: the
// scheduler then preempts it for nothing but higher real-time work, and the tails are the
// tick's own. Best effort; what it got is reported.
std::string set_scheduling(bool want) {
  if (!want) return "default";
  haptics::RealtimeSetup setup;
  haptics::set_thread_realtime(setup, true, 80);
  if (!setup.warning.empty()) std::fprintf(stderr, "graspsim: bench: %s\n", setup.warning.c_str());
  return setup.realtime_priority ? "SCHED_FIFO 80" : "default";
}

std::size_t allocations() { return graspsim::test::allocation_count(); }

// The counter must be live for "zero allocations" to mean anything: one allocation it must see.
// (a call of operator new, which the compiler may not elide as it may a new-expression)
void check_counter() {
  static void* volatile probe = nullptr;
  const std::size_t before = allocations();
  probe = ::operator new(16);
  ::operator delete(probe);
  if (allocations() == before) throw CommandFailed("the allocation counter saw no allocation: the program was linked without it");
}

BenchOptions options_of(const BenchArgs& a, const haptics::Registry& registry, std::uint64_t warmup, std::uint64_t ticks) {
  BenchOptions o;
  o.compile.data_dir = data_dir();
  o.registry = &registry;
  o.warmup_ticks = a.warmup.value_or(warmup);
  o.ticks = a.ticks.value_or(ticks);
  o.allocation_count = &allocations;
  return o;
}

json stats_json(const TimeStats& s) { return {{"median", s.median}, {"p99", s.p99}, {"p999", s.p999}, {"max", s.max}}; }

json result_json(const BenchResult& r, const std::string& scheduling) {
  json stages = json::object(), means = json::object(), p99s = json::object();
  for (std::size_t i = 0; i < kStageCount; ++i) {
    stages[std::string(kStageNames[i])] = r.stage_us[i].median;
    means[std::string(kStageNames[i])] = r.stage_us[i].mean;
    p99s[std::string(kStageNames[i])] = r.stage_us[i].p99;
  }
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(r.state_hash));
  return {{"scene", r.scene},
          {"fingers", r.fingers},
          {"objects", r.objects},
          {"warmup_ticks", r.warmup_ticks},
          {"ticks", r.ticks},
          {"tick_us", stats_json(r.tick_us)},
          {"tick_mean_us", r.tick_us.mean},
          {"stages_us", stages},
          {"stages_mean_us", means},
          {"stages_p99_us", p99s},
          {"allocations_per_tick", r.allocations_per_tick},
          {"allocations", r.allocations},
          {"ticks_per_second", r.ticks_per_second},
          {"state_hash", hash},
          {"scheduling", scheduling},
          {"error", r.error}};
}

void print_result(const BenchResult& r, const std::string& scheduling) {
  std::printf("%s: %llu ticks measured after %llu warm-up ticks (%zu fingers, %zu objects)\n", r.scene.c_str(),
              static_cast<unsigned long long>(r.ticks), static_cast<unsigned long long>(r.warmup_ticks), r.fingers, r.objects);
  const TimeStats& t = r.tick_us;
  std::printf("  tick (us):   median %.2f  p99 %.2f  p99.9 %.2f  max %.1f  mean %.2f\n", t.median, t.p99, t.p999, t.max, t.mean);
  std::printf("  stages (us, median / mean):");
  for (std::size_t i = 0; i < kStageCount; ++i)
    std::printf("  %s %.2f / %.2f", std::string(kStageNames[i]).c_str(), r.stage_us[i].median, r.stage_us[i].mean);
  std::printf("\n  allocations per tick: %g (%llu in %llu ticks)\n", r.allocations_per_tick,
              static_cast<unsigned long long>(r.allocations), static_cast<unsigned long long>(r.ticks));
  std::printf("  ticks per second, one core, the tick alone: %.0f (scheduling: %s)\n", r.ticks_per_second, scheduling.c_str());
  if (!r.error.empty()) std::printf("  ERROR: %s\n", r.error.c_str());
}

SceneDescription scene_of(const BenchArgs& a) {
  if (a.scene.empty()) return pinch_scene();
  return load_scene(a.scene, a.load);
}

void bench_command(const BenchArgs& a) {
  if (!a.only.empty()) throw CliError("--only picks sweeps; add --sweep");
  if (a.out != "out/bench") throw CliError("--out is where --sweep writes its tables; add --sweep");
  if (a.ticks && (*a.ticks < 1 || *a.ticks > kMaxTicks)) throw CliError("--ticks must be 1 to " + std::to_string(kMaxTicks));
  check_counter();
  const std::string scheduling = set_scheduling(a.realtime_priority);
  const haptics::Registry registry = program_registry();
  const std::uint64_t warmup = a.scene.empty() ? kPinchWarmupTicks : kSceneWarmupTicks;
  const BenchResult r = bench_scene(scene_of(a), options_of(a, registry, warmup, kDefaultTicks));
  if (a.json) std::fputs((result_json(r, scheduling).dump(2) + "\n").c_str(), stdout);
  else print_result(r, scheduling);
  if (!r.error.empty()) throw CommandFailed("the benchmark did not run as measured: " + r.error);
}

// The output folder is made (and shown writable) before the work, not after it.
void prepare_out_dir(const std::string& dir) {
  try {
    haptics::prepare_output_dir(dir, "--out");
  } catch (const std::runtime_error& e) {
    throw CliError(e.what());
  }
}

void write_table(const std::string& dir, const SweepTable& t) {
  namespace fs = std::filesystem;
  const std::string csv = (fs::path(dir) / (t.name + ".csv")).string();
  const std::string gp = (fs::path(dir) / (t.name + ".gp")).string();
  const std::string png = (fs::path(dir) / (t.name + ".png")).string();
  try {
    if (!write_and_plot(csv, sweep_csv(t), gp, sweep_plot_script(t), png, "--out")) return;
  } catch (const std::runtime_error& e) {
    throw CommandFailed(e.what());
  }
  std::fprintf(stderr, "graspsim: wrote %s and %s\n", csv.c_str(), png.c_str());
}

void print_table(const SweepTable& t) {
  std::printf("\n%s\n%10s %5s %6s %9s %9s %9s %9s %11s %11s %9s %9s %9s %7s\n", t.title.c_str(), t.x_name.c_str(), "slide", "r_mm", "median",
              "p99", "p99.9", "max", "contact/f50", "contact/fmn", "avatar", "sim", "tick/s", "alloc");
  for (const SweepRow& row : t.rows) {
    const BenchResult& r = row.result;
    const TimeStats& c = r.stage_us[static_cast<std::size_t>(Stage::contact)];
    const double f = static_cast<double>(r.fingers);
    std::printf("%10.0f %5s %6.1f %9.2f %9.2f %9.2f %9.1f %11.2f %11.2f %9.2f %9.2f %9.0f %7g%s\n", row.x, row.sliding ? "yes" : "", row.finger_radius_m * 1e3,
                r.tick_us.median, r.tick_us.p99, r.tick_us.p999, r.tick_us.max, c.median / f, c.mean / f,
                r.stage_us[static_cast<std::size_t>(Stage::avatar)].median, r.stage_us[static_cast<std::size_t>(Stage::sim)].median,
                r.ticks_per_second, r.allocations_per_tick, r.error.empty() ? "" : ("  ERROR " + r.error).c_str());
  }
}

void sweep_command(const BenchArgs& a) {
  if (!a.scene.empty()) throw CliError("--sweep builds its own scenes; drop the scene " + a.scene);
  if (a.warmup) throw CliError("--sweep warms each scene up until its fingers hold; drop --warmup");
  if (a.ticks && (*a.ticks < 1 || *a.ticks > kMaxTicks)) throw CliError("--ticks must be 1 to " + std::to_string(kMaxTicks));
  for (const std::string& n : a.only) {
    bool known = false;
    for (const std::string& k : kSweepNames) known = known || k == n;
    if (!known) throw CliError("--only " + n + ": no such sweep; the sweeps: mesh, objects, fingers, synergies");
  }
  check_counter();
  prepare_out_dir(a.out);
  const std::string scheduling = set_scheduling(a.realtime_priority);
  const haptics::Registry registry = program_registry();
  const bool terminal = ::isatty(STDERR_FILENO) == 1;
  const auto progress = [&](const std::string& what) {
    if (terminal) std::fprintf(stderr, "graspsim: bench %s\n", what.c_str());
  };
  const std::vector<SweepTable> tables = run_sweeps(options_of(a, registry, kPinchWarmupTicks, kDefaultSweepTicks), a.only, progress);
  json out = json::array();
  std::size_t allocating = 0, failed = 0;
  for (const SweepTable& t : tables) {
    write_table(a.out, t);
    json rows = json::array();
    for (const SweepRow& row : t.rows) {
      json js = result_json(row.result, scheduling);
      js[t.x_name] = row.x;
      js["finger_radius_m"] = row.finger_radius_m;
      js["sliding"] = row.sliding;
      rows.push_back(js);
      if (row.result.allocations > 0) ++allocating;
      if (!row.result.error.empty()) ++failed;
    }
    out.push_back({{"sweep", t.name}, {"rows", rows}});
    if (!a.json) print_table(t);
  }
  if (a.json) std::fputs((out.dump(2) + "\n").c_str(), stdout);
  else std::printf("\n%zu scenes allocated in their ticks; tables and plots in %s\n", allocating, a.out.c_str());
  if (failed > 0) throw CommandFailed(std::to_string(failed) + " sweep scenes did not run as measured (see their error)");
}

}  // namespace

void add_bench_commands(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* bench = app.add_subcommand("bench", "time the combined tick offline (default: the paper demo's pinch), or sweep scene sizes");
  bench->add_option("scene", args->scene, "a scene file (.json); none: the built-in pinch of the paper demo")->check(non_empty());
  bench->add_option("--ticks", args->ticks, "ticks measured after the warm-up (default 10000; 3000 per sweep scene)")
      ->check(non_empty());
  bench->add_option("--warmup", args->warmup, "ticks run before measuring (default: 2300 for the pinch, until it holds; 1000 for a scene file)")
      ->check(non_empty())
      ->check(CLI::Range(std::uint64_t{0}, kMaxTicks));
  bench->add_flag("--json", args->json, "print the results as JSON");
  add_allow_outside_paths(*bench, args->load.allow_outside_paths);
  bench->add_flag("--realtime-priority", args->realtime_priority,
                  "measure at SCHED_FIFO 80, as the real-time loop runs the tick (if the system permits)");
  bench->add_flag("--sweep", args->sweep, "sweep mesh size, objects, fingers and synergies; a table and a plot each");
  bench->add_option("--only", args->only, "with --sweep: only these sweeps (mesh, objects, fingers, synergies)")->delimiter(',');
  bench->add_option("--out", args->out, "with --sweep: the folder for the tables (.csv) and plots (.png) (default out/bench)")
      ->check(non_empty());
  bench->callback([args] {
    if (args->sweep) sweep_command(*args);
    else bench_command(*args);
  });
}

}  // namespace graspsim::cli
