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

#include "contact/contact_state.hpp"
#include "contact/primitive_meshes.hpp"

namespace graspsim::contact {
namespace {

constexpr double kSphereRadius = 0.05;

// rings chosen for about 1k, 100k, 1M triangles (4 rings (rings - 1)): 960, 99,228, 998,000
int rings_for(int index) { return index == 0 ? 16 : index == 1 ? 158 : 500; }

const ContactModel& model_for(int index, double radius_m) {
  static std::unique_ptr<ContactModel> cache[3][2];
  const int r = radius_m > 0.0 ? 1 : 0;
  if (!cache[index][r]) {
    ContactModelSettings s;
    const int rings = rings_for(index);
    s.meshes = {sphere_mesh(kSphereRadius, rings, 2 * rings)};
    s.body_mesh = {0};
    s.body_material = {0};
    s.materials = {Material{0.3, 0.3}};
    FingerSettings f;
    f.radius_m = radius_m;
    f.stiffness_n_per_m = 1000.0;
    f.damping_ns_per_m = 1.0;
    f.soft.patch_coefficient = 0.005;
    f.soft.torsional_stiffness_nm_per_rad = 0.05;
    s.fingers = {f};
    cache[index][r] = std::make_unique<ContactModel>(s);
  }
  return *cache[index][r];
}

void proxy_update(benchmark::State& bench, bool sliding) {
  const int index = static_cast<int>(bench.range(0));
  const double radius = static_cast<double>(bench.range(1)) * 1e-3;
  const ContactModel& model = model_for(index, radius);
  ContactState state(model);
  const std::vector<BodyPose> poses(1);
  std::vector<BodyWrench> wrenches(1);
  // the device point 2 mm inside the surface (the finger centre 2 mm closer than touching),
  // slightly off the vertex rings so it rests on a facet
  const double orbit = kSphereRadius + radius - 0.002;
  const double tilt = 0.013;
  const auto device_at = [&](long tick) {
    const double phi = sliding ? 0.1 * 1e-3 * static_cast<double>(tick) / orbit : 0.0123;
    return glm::dvec3(orbit * std::cos(tilt) * std::cos(phi), orbit * std::cos(tilt) * std::sin(phi),
                      orbit * std::sin(tilt));
  };
  state.place_proxy(0, device_at(0) * ((kSphereRadius + radius + 0.01) / orbit));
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

// args: mesh (0: 1k, 1: 100k, 2: 1M triangles), finger radius in mm
BENCHMARK(BM_ProxyResting)->ArgsProduct({{0, 1, 2}, {0, 5}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ProxySliding)->ArgsProduct({{0, 1, 2}, {0, 5}})->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace graspsim::contact
