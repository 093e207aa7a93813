// A fixed run of bench/sim's scenes for counting instructions: timings on a shared machine are
// noisy, an instruction count of the same binary and inputs is not. count_instructions.sh runs
// it under callgrind.
//
//   step_ticks SCENE [STEPS]   SCENE: mixed (100 resting boxes, spheres, hulls), boxes (100
//                              resting boxes), pile (100 falling shapes, from the start);
//                              on the soft step: boxes_soft (the 100 boxes), tower20 (20 boxes
//                              of 100 g), tower6 (6 boxes alternating 10 g and 1 kg)
//   step_ticks SCENE STEPS SUBSTEPS SOFT RELAX   the soft step with these settings
//                              (WorldSettings::substeps, soft_iterations, relax_iterations)
// Prints the state hash after the run (the same for the same binary and inputs); for a tower,
// also the largest distance a box got from where it was placed (sampled every 10 steps, as
// tests/sim/stack_test.cpp does), which must stay under 1 mm over 10 000 steps.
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
  WorldSettings soft;
  soft.contact_solver = ContactSolver::soft_step;
  if (argc > 5) {
    soft.substeps = std::atoi(argv[3]);
    soft.soft_iterations = std::atoi(argv[4]);
    soft.relax_iterations = std::atoi(argv[5]);
  }
  const bool settings_ok = (argc == 6 && soft.substeps > 0 && soft.soft_iterations > 0 && soft.relax_iterations >= 0) || argc <= 3;
  auto ten_grams_then_a_kilogram = [](int i) { return i % 2 == 0 ? 0.01 : 1.0; };
  Model model;
  if (scene == "mixed") model = scenes::resting_mixed(100);
  else if (scene == "boxes") model = scenes::resting_boxes(100);
  else if (scene == "pile") model = scenes::falling_pile(100);
  else if (scene == "boxes_soft") model = scenes::resting_boxes(100, soft);
  else if (scene == "tower20") model = scenes::tower(20, [](int) { return 0.1; }, soft);
  else if (scene == "tower6") model = scenes::tower(6, ten_grams_then_a_kilogram, soft);
  if (model.body_count() == 0 || steps <= 0 || !settings_ok) {
    std::fprintf(stderr, "usage: step_ticks mixed|boxes|pile|boxes_soft|tower20|tower6 [STEPS > 0 [SUBSTEPS > 0 SOFT > 0 RELAX >= 0]]\n");
    return 2;
  }
  State state = make_state(model);
  // the benchmarks' warm-up: 1 s of settling for the mixed table, 100 steps for the boxes
  const bool boxes = scene == "boxes" || scene == "boxes_soft";
  scenes::run(model, state, scene == "mixed" ? 1000 : boxes ? 100 : 0);
  const double drift = scenes::largest_drift(model, state, steps, [](const Model& m, State& s) { timed_step(m, s); });
  if (scene.starts_with("tower")) std::printf("largest box drift %.6f mm; ", drift * 1e3);
  std::printf("%s, %ld steps: %zu manifolds, hash %016llx\n", scene.c_str(), steps, state.manifold_count,
              static_cast<unsigned long long>(hash_state(state)));
  return 0;
}
