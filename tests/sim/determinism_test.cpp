// Same scene twice: same hash after 10,000 steps; save at 5,000 and restore: same hash.
// The step allocates nothing after warm-up.
#include <gtest/gtest.h>

#include "tests/support/alloc_counter.hpp"
#include "tests/sim/measured.hpp"
#include "tests/sim/sim_scenes.hpp"

namespace graspsim::sim {
namespace {

// a pushed body too, so the external wrench path is covered
void run_with_push(const Model& model, State& state, int from, int to) {
  for (int i = from; i < to; ++i) {
    if (i % 7 == 0) apply_force_at_point(model, state, 1, glm::dvec3(0.5, 0.0, 0.0), state.position_m[1] + glm::dvec3(0.0, 0.0, 0.01));
    step(model, state);
  }
}

TEST(Determinism, SameSceneSameHashAndSaveRestoreAtHalfway) {
  const Model model = scenes::falling_pile(24);
  State a = make_state(model), b = make_state(model);
  EXPECT_EQ(hash_state(a), hash_state(b));
  run_with_push(model, a, 0, 5000);
  const State copy = a;
  std::vector<std::uint8_t> bytes;
  save_state(a, bytes);
  run_with_push(model, a, 5000, 10000);
  run_with_push(model, b, 0, 10000);
  print_measured("hash at 10000 (run a)", static_cast<double>(hash_state(a) >> 11));
  print_measured("hash at 10000 (run b)", static_cast<double>(hash_state(b) >> 11));
  EXPECT_EQ(hash_state(a), hash_state(b));
  EXPECT_GT(a.manifold_count, 0u);

  State from_bytes = make_state(model);
  restore_state(model, bytes, from_bytes);
  run_with_push(model, from_bytes, 5000, 10000);
  EXPECT_EQ(hash_state(from_bytes), hash_state(a));

  State from_copy = copy;
  run_with_push(model, from_copy, 5000, 10000);
  EXPECT_EQ(hash_state(from_copy), hash_state(a));

  // the hash sees every change
  State changed = a;
  changed.position_m[3].x = std::nextafter(changed.position_m[3].x, 1.0);
  EXPECT_NE(hash_state(changed), hash_state(a));
}

TEST(Determinism, TheSoftStepIsDeterministicAndAllocatesNothing) {
  WorldSettings world;
  world.contact_solver = ContactSolver::soft_step;
  const Model model = scenes::resting_boxes(9, world);
  const Model pile = [&] {
    ModelBuilder builder(world);
    builder.add_body(scenes::ground());
    for (int i = 0; i < 6; ++i) {
      BodySettings b;
      b.shape = BoxSettings{glm::dvec3(0.02, 0.03, 0.025)};
      b.pose.position_m = glm::dvec3(0.01 * i, 0.0, 0.05 + 0.06 * i);
      b.pose.orientation = glm::angleAxis(0.3 * i, glm::normalize(glm::dvec3(1.0, 1.0, 0.5)));
      builder.add_body(b);
    }
    return builder.build();
  }();
  State a = make_state(pile), b = make_state(pile);
  run_with_push(pile, a, 0, 20);
  test::AllocationScope scope;
  run_with_push(pile, a, 20, 2000);
  EXPECT_EQ(scope.count(), 0u);
  run_with_push(pile, b, 0, 2000);
  EXPECT_EQ(hash_state(a), hash_state(b));
  EXPECT_GT(a.manifold_count, 3u);
  State c = make_state(model);
  scenes::run(model, c, 100);
  EXPECT_EQ(c.manifold_count, 9u);
}

TEST(Determinism, RestoreRejectsBytesOfAnotherModel) {
  const Model small = scenes::falling_pile(4), big = scenes::falling_pile(8);
  std::vector<std::uint8_t> bytes;
  save_state(make_state(small), bytes);
  State s = make_state(big);
  EXPECT_THROW(restore_state(big, bytes, s), std::invalid_argument);
  bytes.resize(bytes.size() / 2);
  State t = make_state(small);
  EXPECT_THROW(restore_state(small, bytes, t), std::invalid_argument);
}

TEST(Determinism, StepAllocatesNothingAfterWarmUp) {
  const Model model = scenes::falling_pile(40);
  State state = make_state(model);
  run_with_push(model, state, 0, 20);
  test::AllocationScope scope;
  run_with_push(model, state, 20, 1500);
  const std::size_t allocations = scope.count();
  print_measured("allocations in 1480 steps after warm-up", static_cast<double>(allocations));
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(state.manifold_count, 10u);
  // and neither does copying into an existing state (save/restore in the tick)
  State saved = state;
  run_with_push(model, state, 1500, 1600);
  test::AllocationScope copy_scope;
  state = saved;
  EXPECT_EQ(copy_scope.count(), 0u);
}

}  // namespace
}  // namespace graspsim::sim
