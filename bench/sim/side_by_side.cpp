// One side of bench/sim/side_by_side.sh: bench/sim's resting scenes on the sim of one revision,
// compiled in a namespace of its own (-Dgraspsim=graspsim_SIDE), so that the sims of several
// revisions link into one Google Benchmark program and run interleaved in one process. Not
// built by CMake: the script compiles it once per revision.
#include <benchmark/benchmark.h>

#include "bench/sim/step_timing.hpp"
#include "tests/sim/sim_scenes.hpp"

#define SBS_STR2(x) #x
#define SBS_STR(x) SBS_STR2(x)

namespace graspsim::sim {
namespace {

void mixed(benchmark::State& bench) {
  const Model model = scenes::resting_mixed(100);
  State state = make_state(model);
  scenes::run(model, state, 1000);
  timing::run_steps(bench, model, state);
}

void boxes(benchmark::State& bench) {
  const Model model = scenes::resting_boxes(100);
  State state = make_state(model);
  scenes::run(model, state, 100);
  timing::run_steps(bench, model, state);
}

const int registered = [] {
  benchmark::RegisterBenchmark(SBS_STR(SIDE) "/resting_mixed_100", mixed)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(SBS_STR(SIDE) "/resting_boxes_100", boxes)->Unit(benchmark::kMicrosecond);
  return 0;
}();

}  // namespace
}  // namespace graspsim::sim
