// Step time of the sim scenes (tests/sim/sim_scenes.hpp, shared with the tests). Each
// iteration is one step, timed alone; the counters give the median, p99 and p99.9 of the
// per-step times in microseconds (step_timing.hpp).
#include <benchmark/benchmark.h>

#include <chrono>
#include <vector>

#include "bench/sim/step_timing.hpp"
#include "tests/sim/sim_scenes.hpp"

namespace graspsim::sim {
namespace {

using timing::report_tails;
using timing::run_steps;

void BM_RestingBoxes(benchmark::State& bench) {
  const Model model = scenes::resting_boxes(static_cast<int>(bench.range(0)));
  State state = make_state(model);
  scenes::run(model, state, 100);  // warm: contacts found, impulses settled
  run_steps(bench, model, state);
}
BENCHMARK(BM_RestingBoxes)->Arg(1)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

// The same on the soft step (WorldSettings::contact_solver), to compare with the rigid solver's.
void BM_RestingBoxesSoftStep(benchmark::State& bench) {
  WorldSettings world;
  world.contact_solver = ContactSolver::soft_step;
  const Model model = scenes::resting_boxes(static_cast<int>(bench.range(0)), world);
  State state = make_state(model);
  scenes::run(model, state, 100);
  run_steps(bench, model, state);
}
BENCHMARK(BM_RestingBoxesSoftStep)->Arg(100)->Unit(benchmark::kMicrosecond);

// The same with other soft-step settings: /N/SUBSTEPS/SOFT/RELAX (bench/sim/README.md's table).
void BM_RestingBoxesSoftSettings(benchmark::State& bench) {
  WorldSettings world;
  world.contact_solver = ContactSolver::soft_step;
  world.substeps = static_cast<int>(bench.range(1));
  world.soft_iterations = static_cast<int>(bench.range(2));
  world.relax_iterations = static_cast<int>(bench.range(3));
  const Model model = scenes::resting_boxes(static_cast<int>(bench.range(0)), world);
  State state = make_state(model);
  scenes::run(model, state, 100);
  run_steps(bench, model, state);
}
BENCHMARK(BM_RestingBoxesSoftSettings)
    ->Args({100, 3, 2, 1})
    ->Args({100, 2, 2, 1})
    ->Args({100, 2, 3, 0})
    ->Unit(benchmark::kMicrosecond);

// 100 boxes, spheres and domed hulls resting on the table (issue 17's scene), timed after 1 s
// of settling.
void BM_RestingMixed(benchmark::State& bench) {
  const Model model = scenes::resting_mixed(static_cast<int>(bench.range(0)));
  State state = make_state(model);
  scenes::run(model, state, 1000);
  run_steps(bench, model, state);
}
BENCHMARK(BM_RestingMixed)->Arg(100)->Unit(benchmark::kMicrosecond);

// A pile of 100 mixed shapes falling onto the ground: each benchmark run restarts the fall and
// times steps 0..3000 (the drop, the impacts, the settling heap), so the numbers cover it all.
void BM_FallingPile(benchmark::State& bench) {
  const Model model = scenes::falling_pile(100);
  State state = make_state(model);
  const State start = state;
  std::vector<double> us;
  us.reserve(1 << 20);
  int steps = 0;
  for (auto _ : bench) {
    if (steps++ % 3000 == 0) {
      bench.PauseTiming();
      state = start;
      bench.ResumeTiming();
    }
    const auto t0 = std::chrono::steady_clock::now();
    step(model, state);
    const auto t1 = std::chrono::steady_clock::now();
    if (us.size() < us.capacity()) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  report_tails(bench, us, state);
}
BENCHMARK(BM_FallingPile)->Iterations(6000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace graspsim::sim
