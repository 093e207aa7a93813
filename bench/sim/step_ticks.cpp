// A fixed run of bench/sim's scenes for counting instructions: timings on a shared machine are
// noisy, an instruction count of the same binary and inputs is not. count_instructions.sh runs
// it under callgrind.
//
//   step_ticks SCENE [STEPS]   SCENE: mixed (100 resting boxes, spheres, hulls), boxes (100
//                              resting boxes), pile (100 falling shapes, from the start)
// Prints the state hash after the run (the same for the same binary and inputs).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tests/sim/sim_scenes.hpp"

namespace graspsim::sim {

// Every step of the counted part goes through here, so callgrind can count just these
// (--toggle-collect=graspsim::sim::timed_step*).
[[gnu::noinline]] StepReport timed_step(const Model& model, State& state) { return step(model, state); }

}  // namespace graspsim::sim

int main(int argc, char** argv) {
  using namespace graspsim::sim;
  const std::string scene = argc > 1 ? argv[1] : "";
  const long steps = argc > 2 ? std::atol(argv[2]) : 1000;
  if ((scene != "mixed" && scene != "boxes" && scene != "pile") || steps <= 0) {
    std::fprintf(stderr, "usage: step_ticks mixed|boxes|pile [STEPS > 0]\n");
    return 2;
  }
  const Model model = scene == "mixed" ? scenes::resting_mixed(100)
                      : scene == "boxes" ? scenes::resting_boxes(100)
                                         : scenes::falling_pile(100);
  State state = make_state(model);
  // the benchmarks' warm-up: 1 s of settling for the mixed table, 100 steps for the boxes
  scenes::run(model, state, scene == "mixed" ? 1000 : scene == "boxes" ? 100 : 0);
  for (long i = 0; i < steps; ++i) timed_step(model, state);
  std::printf("%s, %ld steps: %zu manifolds, hash %016llx\n", scene.c_str(), steps, state.manifold_count,
              static_cast<unsigned long long>(hash_state(state)));
  return 0;
}
