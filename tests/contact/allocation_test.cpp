// The proxy update allocates nothing after warm-up (docs/architecture.md: nothing allocates in the tick).
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"
#include "tests/support/alloc_counter.hpp"

namespace graspsim::contact {
namespace {

TEST(ContactAllocation, UpdateAllocatesNothingAfterWarmUp) {
  FingerSettings thumb = test::finger(0.006, 800.0, 1.0);
  thumb.soft.patch_coefficient = 0.004;
  thumb.soft.torsional_stiffness_n_m_per_rad = 0.05;
  const FingerSettings index = test::finger(0.0, 1200.0);
  const ContactModel model(
      test::settings_for({sphere_mesh(0.03, 24, 32), box_mesh({0.04, 0.04, 0.01}, 3)}, {thumb, index}, 0.7, 0.5));
  test::Driver d(model);
  d.poses[1].position_m = {0.0, 0.0, -0.05};
  int waited = 0;
  const auto run = [&](int from, int to) {
    for (int i = from; i < to; ++i) {
      const double t = i * 1e-3;
      d.poses[0].position_m = {0.0, 0.002 * std::sin(t), 0.0};
      d.poses[0].orientation = glm::angleAxis(0.5 * t, glm::dvec3(0, 0, 1));
      // in and out of contact, sliding, across both bodies
      const glm::dvec3 devices[2] = {{0.04 * std::cos(3 * t), 0.04 * std::sin(3 * t), 0.01 * std::sin(11 * t)},
                                     {0.02 * std::sin(5 * t), 0.0, -0.035 - 0.01 * std::sin(7 * t)}};
      // re-placed inside the box: it waits for the device to come out, then starts again
      if (i == 1600) d.state.place_proxy(1, glm::dvec3(0.0, 0.0, -0.05));
      ASSERT_EQ(d.tick(devices), ContactStatus::ok);
      waited += d.record(1).waiting_outside;
    }
  };
  run(0, 100);
  const graspsim::test::AllocationScope scope;
  run(100, 3100);
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_GT(waited, 0);  // the waiting path ran inside the scope
  test::print_state_hash("allocation run", d.state.hash());
}

}  // namespace
}  // namespace graspsim::contact
