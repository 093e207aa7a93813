// The renderer on the paper's demo (issue 16): one 640x480 frame of the left hand pinching the
// sphere (2.3 s into the demo), drawn by llvmpipe through OSMesa: the default, 4x
// multisampling, with markers, and 1280x720; and the PNG and JPEG encodings of that frame. Target: 100 frames
// per second or more (MuJoCo 2.2.2's renderer draws its pinch scene at about 98 in the same
// OSMesa setting). llvmpipe draws on worker threads: the CPU column is the whole process's
// (every thread's), which a machine shared with other work does not inflate as it does real time.
#include <benchmark/benchmark.h>

#include "bench/render/demo_session.hpp"
#include "scenes/render/image.hpp"
#include "scenes/render/renderer.hpp"

namespace {

using namespace graspsim;

void BM_Frame(benchmark::State& bench) {
  const bench_render::DemoSession& demo = bench_render::demo();
  render::RenderSettings settings;
  settings.width = static_cast<int>(bench.range(0));
  settings.height = static_cast<int>(bench.range(1));
  settings.samples = static_cast<int>(bench.range(2));
  settings.markers = bench.range(3) != 0;
  render::Renderer renderer(*demo.run.model, settings);
  renderer.draw(demo.pinch);  // first use compiles llvmpipe's shaders
  for (auto _ : bench) {
    const render::Image& image = renderer.draw(demo.pinch);
    benchmark::DoNotOptimize(image.rgb.data());
  }
  bench.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(bench.iterations()), benchmark::Counter::kIsRate);
  bench.SetLabel(renderer.description());
}
BENCHMARK(BM_Frame)
    ->ArgNames({"w", "h", "samples", "markers"})
    ->Args({640, 480, 1, 0})  // the default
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

}  // namespace
