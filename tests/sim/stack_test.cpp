// Towers (issue 27) on the soft step: 20 boxes of 4 cm, 100 g, mu 0.6, and 6 boxes
// alternating 10 g and 1 kg, stand for 10 s with no box moving more than 1 mm from where it was
// placed. The rigid solver lets the first lean over 2 cm and drops the second within a second.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "tests/sim/measured.hpp"
#include "tests/sim/sim_scenes.hpp"

namespace graspsim::sim {
namespace {

// A tower of 4 cm boxes (tests/sim/sim_scenes.hpp) on the given solver.
Model tower(int n, const std::function<double(int)>& mass, ContactSolver solver = ContactSolver::soft_step) {
  WorldSettings world;
  world.contact_solver = solver;
  return scenes::tower(n, mass, world);
}

// The largest distance any box gets from its start over `steps` steps (sampled every 10).
double max_drift(const Model& model, int steps) {
  State state = make_state(model);
  return scenes::largest_drift(model, state, steps, [](const Model& m, State& s) { step(m, s); });
}

double hundred_grams(int) { return 0.1; }
double ten_grams_then_a_kilogram(int i) { return i % 2 == 0 ? 0.01 : 1.0; }

// The tower stands 10 s on the soft step: no box gets 1 mm from where it was placed.
void expect_stands(const std::string& name, int n, double (*mass)(int)) {
  const double drift = max_drift(tower(n, mass), 10000);
  print_measured(name + ": largest box drift over 10 s m", drift);
  EXPECT_LT(drift, 1e-3);
}

TEST(Tower, TwentyBoxesStandTenSecondsWithinAMillimetre) { expect_stands("tower of 20", 20, hundred_grams); }

TEST(Tower, SixBoxesAlternatingTenGramsAndOneKilogramStand) {
  expect_stands("tower of 6, 10 g / 1 kg", 6, ten_grams_then_a_kilogram);
}

TEST(Tower, TenBoxesStand) { expect_stands("tower of 10", 10, hundred_grams); }

TEST(Tower, TheRigidSolverDoesNotHoldThem) {
  // what the soft step is for: the same towers on the rigid solver (so the tests above can fail)
  const double twenty = max_drift(tower(20, hundred_grams, ContactSolver::rigid), 10000);
  const double ratio = max_drift(tower(6, ten_grams_then_a_kilogram, ContactSolver::rigid), 2000);
  print_measured("rigid tower of 20: largest box drift over 10 s m", twenty);
  print_measured("rigid tower of 6, 10 g / 1 kg: largest box drift over 2 s m", ratio);
  EXPECT_GT(twenty, 1e-2);
  EXPECT_GT(ratio, 1e-2);
}

}  // namespace
}  // namespace graspsim::sim
