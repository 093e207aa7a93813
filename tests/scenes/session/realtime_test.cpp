// Ctrl-C during a real-time run: the haptic loop stops with zero force, the run reports why, and
// everything recorded up to the stop is written out.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "haptics/file_io.hpp"
#include "haptics/registry.hpp"
#include "scenes/format/default_scene.hpp"
#include "scenes/session/outputs.hpp"
#include "scenes/session/run.hpp"
#include "scenes/format/scene_loader.hpp"

namespace graspsim::scenes {
namespace {

std::atomic<int> early_signals{0};
void count_early(int) { early_signals.fetch_add(1); }

// Says when the real-time loop has ticked: the Ctrl-C must come after the first ticks, not
// during the compile or the set-up (a loaded machine can take longer than any fixed wait).
class FirstTicks : public RunWatcher {
 public:
  std::atomic<bool> ticking{false};
  void begin(const SessionModel&, bool) override {}
  bool wants(std::uint64_t) override { return false; }
  void see(const Snapshot&) override {}
  void watch(SnapshotBuffer& snapshots, std::atomic<bool>& ready, const std::atomic<bool>& stop) override {
    Snapshot seen;
    ready.store(true);
    while (!stop.load()) {
      if (snapshots.take(seen) && seen.tick >= 10) ticking.store(true);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
};

TEST(RealtimeRun, CtrlCStopsWithZeroForceAndKeepsWhatWasRecorded) {
  static const haptics::Registry registry = haptics::default_registry();
  RunOptions o;
  o.compile.data_dir = GRASPSIM_DATA_DIR;
  o.registry = &registry;
  o.realtime = true;
  // a shared machine can hold the tick off for tens of milliseconds: the watchdog is not under test
  o.safety.watchdog_timeout_s = 0.5;

  // Until the loop installs its own handler, a SIGINT lands here instead of ending the test; the
  // sender starts once the loop has ticked and repeats it every 20 ms until the run returns.
  struct sigaction mine {}, old {};
  mine.sa_handler = count_early;
  sigemptyset(&mine.sa_mask);
  ASSERT_EQ(sigaction(SIGINT, &mine, &old), 0);
  FirstTicks first_ticks;
  o.watcher = &first_ticks;
  // forces.csv streamed into the folder as the run goes, as `graspsim run --realtime` does
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "realtime_ctrl_c";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  o.forces_csv_path = (dir / "forces.csv").string();
  o.recording_dir = dir.string();
  std::atomic<bool> done{false};
  std::thread sender([&] {
    while (!first_ticks.ticking.load() && !done.load()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    while (!done.load()) {
      std::raise(SIGINT);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  const RunResult r = run_scene(parse_scene(default_scene_json(true), "<paper demo>", ""), o);
  done = true;
  sender.join();
  sigaction(SIGINT, &old, nullptr);

  EXPECT_EQ(r.loop.reason, haptics::StopReason::sigint) << r.loop.message;
  EXPECT_NE(r.loop.message.find("interrupted by SIGINT; zero force was sent to every device"), std::string::npos)
      << r.loop.message;
  const auto scheduled = static_cast<std::uint64_t>(r.model->ticks);
  EXPECT_GT(r.loop.ticks, 0u);
  EXPECT_LT(r.loop.ticks, scheduled / 2);  // 17.5 s scheduled; stopped within seconds
  ASSERT_GT(r.recording.rows(), 0u);

  EXPECT_EQ(r.recording.dropped_rows(), 0u);
  EXPECT_EQ(r.recording_error, "");
  write_outputs(dir.string(), r, {}, 1);  // summary.json; forces.csv is the streamed one
  const std::string csv = haptics::read_regular_file((dir / "forces.csv").string(), 1u << 28, "forces.csv");
  std::size_t lines = 0;
  for (char c : csv) lines += c == '\n' ? 1 : 0;
  EXPECT_EQ(lines, r.recording.rows() + 1);  // a header, then every tick recorded before the stop
  const auto summary = nlohmann::json::parse(haptics::read_regular_file((dir / "summary.json").string(), 1u << 20, "summary.json"));
  EXPECT_EQ(summary["stopped"]["reason"], "sigint");
}

}  // namespace
}  // namespace graspsim::scenes
