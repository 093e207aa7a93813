// A paced run whose renderer falls behind the clock: every frame slot still gets a file (the last
// drawn one again), so the video at the frame rate keeps the run's duration.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include "scenes/session/session.hpp"
#include "scenes/format/default_scene.hpp"
#include "scenes/render/watcher.hpp"
#include "scenes/format/scene_loader.hpp"

namespace graspsim::render {
namespace {

template <typename Done>
bool wait_for(Done done) {
  for (int i = 0; i < 30000 && !done(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return done();
}

TEST(Watcher, FramesTheRendererMissedAreTheLastOneRepeated) {
  const auto model = scenes::compile_session(scenes::parse_scene(scenes::default_scene_json(true), "<paper demo>", ""),
                                             {GRASPSIM_DATA_DIR});
  const std::string dir = testing::TempDir() + "/graspsim_behind_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  WatcherOptions w;
  w.frames_dir = dir;
  w.render.width = 64;
  w.render.height = 48;
  w.frame_rate_hz = 30.0;
  Watcher watcher(w);
  watcher.begin(*model, true);
  scenes::SnapshotBuffer snapshots;
  scenes::size_snapshots(*model, snapshots);
  std::atomic<bool> ready{false}, stop{false};
  std::thread watching([&] { watcher.watch(snapshots, ready, stop); });
  ASSERT_TRUE(wait_for([&] { return ready.load(); }));
  snapshots.back().time_s = 0.0;
  snapshots.publish();
  ASSERT_TRUE(wait_for([&] { return watcher.frames() == 1; }));
  // the next snapshot it sees is half a second later: 14 slots went by undrawn
  snapshots.back().time_s = 0.5;
  snapshots.publish();
  ASSERT_TRUE(wait_for([&] { return watcher.frames() == 2; }));
  stop = true;
  watching.join();
  watcher.finish();
  EXPECT_EQ(watcher.skipped(), 14u);
  EXPECT_EQ(watcher.frame_files(), 16u);  // frames 0..15: 0.5 s at 30 per second, and the one at 0.5 s
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 16u);
  const auto size_of = [&](int i) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%06d.png", i);
    return std::filesystem::file_size(dir + name);
  };
  for (int i = 1; i <= 14; ++i) EXPECT_EQ(size_of(i), size_of(0)) << i;  // the first frame again
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace graspsim::render
