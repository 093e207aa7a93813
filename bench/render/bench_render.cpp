// The renderer on the paper's demo (issue 16): one frame of the left hand pinching the sphere
// (2.3 s into the demo), drawn by llvmpipe through OSMesa: 640x480 as `graspsim run` draws it,
// with 4x multisampling, with markers, and 1280x720; the PNG and JPEG encodings of that frame;
// and the tick's cost with the renderer's thread on and off, side by side in one run.
// Target: 100 frames per second or more (MuJoCo 2.2.2's renderer draws its pinch scene at about
// 98 in the same OSMesa setting). llvmpipe draws on worker threads: the CPU column is the whole
// process's (every thread's), which a machine shared with other work does not inflate as it
// does real time. Figures: scenes/render/README.md.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <vector>

#include "bench/render/demo_session.hpp"
#include "scenes/render/image.hpp"
#include "scenes/render/renderer.hpp"

namespace {

using namespace graspsim;

// quantile q of `v` (sorted here), nearest rank
double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}

void BM_Frame(benchmark::State& bench) {
  const bench_render::DemoSession& demo = bench_render::demo();
  render::RenderSettings settings;
  settings.width = static_cast<int>(bench.range(0));
  settings.height = static_cast<int>(bench.range(1));
  settings.samples = static_cast<int>(bench.range(2));
  settings.markers = bench.range(3) != 0;
  render::Renderer renderer(*demo.run.model, settings);
  renderer.draw(demo.pinch);  // first use compiles llvmpipe's shaders
  std::vector<double> ms;
  for (auto _ : bench) {
    const auto t0 = std::chrono::steady_clock::now();
    const render::Image& image = renderer.draw(demo.pinch);
    benchmark::DoNotOptimize(image.rgb.data());
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  bench.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(bench.iterations()), benchmark::Counter::kIsRate);
  bench.counters["p50_ms"] = quantile(ms, 0.5);
  bench.counters["p99_ms"] = quantile(ms, 0.99);
  bench.counters["max_ms"] = ms.empty() ? 0.0 : ms.back();
  bench.SetLabel(renderer.description());
}
BENCHMARK(BM_Frame)
    ->ArgNames({"w", "h", "samples", "markers"})
    ->Args({640, 480, 1, 0})  // what graspsim run draws
    ->Args({640, 480, 4, 0})
    ->Args({640, 480, 1, 1})
    ->Args({1280, 720, 1, 0})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_EncodeFrame(benchmark::State& bench) {
  const bench_render::DemoSession& demo = bench_render::demo();
  render::Renderer renderer(*demo.run.model, render::RenderSettings{});
  const render::Image image = renderer.draw(demo.pinch);
  std::size_t bytes = 0;
  for (auto _ : bench) {
    const std::string out = bench.range(0) == 0 ? render::encode_png(image) : render::encode_jpeg(image, 85);
    bytes = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  bench.counters["bytes"] = static_cast<double>(bytes);
  bench.SetLabel(bench.range(0) == 0 ? "png" : "jpeg q85");
}
BENCHMARK(BM_EncodeFrame)->ArgName("jpeg")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The demo's first seconds on the 1 kHz clock, alternately without and with the renderer's thread writing 30 PNG frames a
// second, twice each; the ticks of both runs of a kind pooled. Rendering must not move the
// tick's tail. realtime 0: offline devices at real-time pace, as `run --view` runs them (the
// loop's thread at normal priority); 1: as `run --realtime` (SCHED_FIFO and locked memory when
// permitted). tick: the session's tick alone; wake: how late the loop woke after a deadline
// (the worst of the runs' p99.9); missed: deadlines passed without their tick.
void BM_TickTail(benchmark::State& bench) {
  static const haptics::Registry registry = haptics::default_registry();
  const double seconds = static_cast<double>(bench.range(0));
  const bool realtime = bench.range(1) != 0;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("graspsim_bench_tick_tail_" + std::to_string(::getpid()));
  scenes::TickTimeHistogram tick[2];  // each run's tick costs, pooled by kind
  std::vector<double> wake_p999[2];
  std::uint64_t missed[2] = {0, 0}, frames = 0, skipped = 0, stopped_early = 0;
  bool fifo = false;
  for (auto _ : bench) {
    for (int round = 0; round < 4; ++round) {
      const int rendering = round % 2;
      scenes::SceneDescription scene = scenes::parse_scene(scenes::default_scene_json(true), "<paper demo>", "");
      scene.duration_s = seconds;
      render::WatcherOptions w;
      w.frames_dir = (dir / "frames").string();
      w.frame_rate_hz = 30.0;
      render::Watcher watcher(w);
      scenes::RunOptions o = bench_render::offline_options(registry);
      o.realtime = realtime;
      o.paced = !realtime;
      o.safety.watchdog_timeout_s = 1.0;  // a stall on this shared machine is measured, not a stop
      if (rendering) o.watcher = &watcher;
      const scenes::RunResult run = scenes::run_scene(std::move(scene), o);
      if (rendering) {
        watcher.finish();
        frames += watcher.frames();
        skipped += watcher.skipped();
      }
      tick[rendering].merge(run.tick_histogram);
      wake_p999[rendering].push_back(run.loop.stats.latency_quantile_s(0.999) * 1e6);
      missed[rendering] += run.loop.stats.missed_deadlines;
      if (run.loop.reason != haptics::StopReason::requested) ++stopped_early;
      fifo = run.loop.realtime.realtime_priority;
    }
  }
  std::filesystem::remove_all(dir);
  for (int r = 0; r < 2; ++r) {
    const std::string k = r ? "on_" : "off_";
    const scenes::TickTimes t = tick[r].summary();
    bench.counters[k + "tick_p50_us"] = t.median_us;
    bench.counters[k + "tick_p99_us"] = t.p99_us;
    bench.counters[k + "tick_p999_us"] = t.p999_us;
    bench.counters[k + "tick_max_us"] = t.max_us;
    bench.counters[k + "wake_p999_us"] = *std::max_element(wake_p999[r].begin(), wake_p999[r].end());
    bench.counters[k + "missed"] = static_cast<double>(missed[r]);
  }
  bench.counters["frames"] = static_cast<double>(frames);
  bench.counters["frames_skipped"] = static_cast<double>(skipped);
  bench.counters["stopped_early"] = static_cast<double>(stopped_early);
  bench.SetLabel(realtime ? (fifo ? "run --realtime, SCHED_FIFO" : "run --realtime, no SCHED_FIFO") : "paced (run --view)");
}
BENCHMARK(BM_TickTail)->ArgNames({"seconds", "realtime"})->Args({4, 0})->Args({4, 1})->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
