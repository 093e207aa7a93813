// Proxy update time per proxy per tick against spheres of 1k, 100k and 1M triangles, resting
// (the device 2 mm inside, still) and sliding (mu = 0.3, the device circling the equator at
// 0.1 m/s, 2 mm deep), for a point god-object (r = 0) and a 5 mm finger proxy.
// Each update is timed on its own; p50, p99 and p99.9 are reported as counters (seconds).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "bench/contact/sphere_scene.hpp"
#include "contact/contact_state.hpp"

namespace graspsim::contact {
namespace {

const ContactModel& model_for(int index, double radius_m) {
  static std::unique_ptr<ContactModel> cache[4][2];
  const int r = radius_m > 0.0 ? 1 : 0;
  if (!cache[index][r]) cache[index][r] = std::make_unique<ContactModel>(sphere_bench::sphere_scene(index, radius_m));
  return *cache[index][r];
}

void proxy_update(benchmark::State& bench, bool sliding) {
  const int index = static_cast<int>(bench.range(0));
  const double radius = static_cast<double>(bench.range(1)) * 1e-3;
  const ContactModel& model = model_for(index, radius);
  ContactState state(model);
  const std::vector<BodyPose> poses(1);
  std::vector<BodyWrench> wrenches(1);
  const auto device_at = [&](long tick) { return sphere_bench::device_at(tick, radius, sliding); };
  state.place_proxy(0, sphere_bench::proxy_start(radius, sliding));
  long tick = 0;
  const auto one = [&] {
    for (BodyWrench& w : wrenches) w = BodyWrench{};
    const glm::dvec3 device = device_at(tick++);
    update(model, poses, std::span(&device, 1), 1e-3, state, wrenches);
  };
  for (int i = 0; i < 200; ++i) one();  // reach the surface and settle (and slide, if sliding)
  std::vector<double> times;
  times.reserve(1 << 22);
  for (auto _ : bench) {
    const auto t0 = std::chrono::steady_clock::now();
    one();
    const auto t1 = std::chrono::steady_clock::now();
    if (times.size() < times.capacity()) times.push_back(std::chrono::duration<double>(t1 - t0).count());
  }
  if (!state.proxies[0].record.in_contact) bench.SkipWithError("the proxy lost contact");
  if (sliding != state.proxies[0].record.slipping) bench.SkipWithError("unexpected stick/slip state");
  std::sort(times.begin(), times.end());
  const auto pct = [&](double p) { return times.empty() ? 0.0 : times[static_cast<std::size_t>(p * (times.size() - 1))]; };
  bench.counters["p50_s"] = pct(0.5);
  bench.counters["p99_s"] = pct(0.99);
  bench.counters["p999_s"] = pct(0.999);
  bench.counters["triangles"] = static_cast<double>(model.proximity().body_mesh(0)->triangles.size());
}

void BM_ProxyResting(benchmark::State& s) { proxy_update(s, false); }
void BM_ProxySliding(benchmark::State& s) { proxy_update(s, true); }

// args: mesh (0: 1k, 1: 100k, 2: 1M triangles, 3: the sphere within 0.01 mm,
// sphere_surface_mesh), finger radius in mm
BENCHMARK(BM_ProxyResting)->ArgsProduct({{0, 1, 2, 3}, {0, 5}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ProxySliding)->ArgsProduct({{0, 1, 2, 3}, {0, 5}})->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace graspsim::contact
