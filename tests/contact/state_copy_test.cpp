// A contact state copied mid-run is a save: restored, it runs the same ticks to the same bits, and
// copying it into a state of the same model allocates nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "helpers.hpp"
#include "tests/support/alloc_counter.hpp"

namespace graspsim::contact {
namespace {

// Two fingers on a sphere that moves and turns under them (carried, pushed, sliding, twisting)
// and a box they cross: every part of the state changes from tick to tick.
struct MovingRun {
  ContactModel model;
  test::Driver d;
  static FingerSettings soft_finger() {
    FingerSettings f = test::finger(0.005, 1000.0, 0.5);
    f.soft.patch_coefficient = 0.004;
    f.soft.torsional_stiffness_n_m_per_rad = 0.05;
    f.soft.torsional_damping_n_m_s_per_rad = 1e-4;
    return f;
  }
  MovingRun()
      : model(test::settings_for({sphere_mesh(0.03, 24, 32), box_mesh({0.04, 0.04, 0.01}, 3)},
                                 {soft_finger(), test::finger(0.0, 1200.0)}, 0.6, 0.5)),
        d(model) {
    d.poses[1].position_m = {0.0, 0.0, -0.05};
  }
  void run(int from, int to) {
    for (int i = from; i < to; ++i) {
      const double t = i * 1e-3;
      d.poses[0].position_m = {0.003 * std::sin(2.0 * t), 0.002 * std::sin(t), 0.0};
      d.poses[0].orientation = glm::angleAxis(0.8 * t, glm::normalize(glm::dvec3(0.2, 0.1, 1.0)));
      // finger 0 starts 1 mm clear of the sphere and presses up to 3 mm in as it circles
      const double orbit = 0.036 - 0.003 * std::sin(2 * t);
      const glm::dvec3 devices[2] = {{orbit * std::cos(3 * t), orbit * std::sin(3 * t), 0.01 * std::sin(11 * t)},
                                     {0.02 * std::sin(5 * t), 0.0, -0.035 - 0.01 * std::sin(7 * t)}};
      ASSERT_EQ(d.tick(devices), ContactStatus::ok);
    }
  }
};

TEST(ContactStateCopy, RestoredMidRunTheSameTicksGiveTheSameHash) {
  MovingRun r;
  r.run(0, 500);
  ASSERT_TRUE(r.d.record(0).in_contact);
  const ContactState saved = r.d.state;
  EXPECT_EQ(saved.hash(), r.d.state.hash());
  r.run(500, 1500);
  const std::uint64_t uninterrupted = r.d.state.hash();
  EXPECT_NE(uninterrupted, saved.hash());  // the run moved the state on
  r.d.state = saved;
  EXPECT_EQ(r.d.state.hash(), saved.hash());
  r.run(500, 1500);
  EXPECT_EQ(r.d.state.hash(), uninterrupted);
  test::print_state_hash("copy restored after 500 ticks, 1000 more", r.d.state.hash());
}

TEST(ContactStateCopy, CopyingIntoAStateOfTheSameModelAllocatesNothing) {
  MovingRun r;
  r.run(0, 300);
  ContactState saved(r.model);  // the first copy may size what the constructor did not
  saved = r.d.state;
  r.run(300, 400);
  const graspsim::test::AllocationScope scope;
  saved = r.d.state;  // save
  r.run(400, 500);
  r.d.state = saved;  // restore
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(r.d.state.hash(), saved.hash());
}

// The byte form restores into the state of another model built from the same settings (as another
// process would build it) and runs on to the same bits as the uninterrupted run.
TEST(ContactStateBytes, RestoredIntoAnotherModelsStateTheSameTicksGiveTheSameHash) {
  MovingRun r;
  r.run(0, 500);
  ASSERT_TRUE(r.d.record(0).in_contact);
  std::vector<std::uint8_t> bytes;
  r.d.state.append_bytes(bytes);
  const std::uint64_t at_save = r.d.state.hash();
  r.run(500, 1500);
  MovingRun other;  // its own model, meshes and BVHs
  other.d.state.restore_bytes(bytes);
  EXPECT_EQ(other.d.state.hash(), at_save);
  other.run(500, 1500);
  EXPECT_EQ(other.d.state.hash(), r.d.state.hash());
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(other.d.record(i).force_n, r.d.record(i).force_n) << "finger " << i;
    EXPECT_EQ(other.d.record(i).proxy_point_m, r.d.record(i).proxy_point_m) << "finger " << i;
  }
}

TEST(ContactStateBytes, BytesThatDoNotFitAreRefusedAndTheStateIsLeftAsItWas) {
  MovingRun r;
  r.run(0, 200);
  std::vector<std::uint8_t> bytes;
  r.d.state.append_bytes(bytes);
  MovingRun other;
  const std::uint64_t before = other.d.state.hash();
  const std::vector<std::uint8_t> cut(bytes.begin(), bytes.end() - 1);
  EXPECT_THROW(other.d.state.restore_bytes(cut), std::invalid_argument);
  std::vector<std::uint8_t> wrong = bytes;
  wrong[0] ^= 0xff;  // the magic
  EXPECT_THROW(other.d.state.restore_bytes(wrong), std::invalid_argument);
  const ContactModel one_finger(test::settings_for({sphere_mesh(0.03, 24, 32), box_mesh({0.04, 0.04, 0.01}, 3)},
                                                   {test::finger(0.0, 1200.0)}, 0.6, 0.5));
  ContactState small(one_finger);
  try {
    small.restore_bytes(bytes);
    ADD_FAILURE() << "bytes of two fingers restored into a state of one";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("2 fingers"), std::string::npos) << e.what();
  }
  EXPECT_EQ(other.d.state.hash(), before);
}

// The hash covers everything the next update reads: a change to any of it changes the hash.
TEST(ContactStateCopy, TheHashSeesEverythingTheNextUpdateReads) {
  MovingRun r;
  r.run(0, 500);
  const ContactState& s = r.d.state;
  ASSERT_TRUE(s.proxies[0].record.in_contact);
  const std::vector<void (*)(ContactState&)> changes = {
      [](ContactState& c) { c.proxies[0].position_m.y = std::nextafter(c.proxies[0].position_m.y, 1.0); },
      [](ContactState& c) { c.proxies[1].anchor_body ^= 1u; },
      [](ContactState& c) { c.proxies[0].placed = !c.proxies[0].placed; },
      [](ContactState& c) { c.proxies[0].has_velocity = !c.proxies[0].has_velocity; },
      [](ContactState& c) { c.proxies[0].slipping = !c.proxies[0].slipping; },
      [](ContactState& c) { c.proxies[0].torsion_slipping = !c.proxies[0].torsion_slipping; },
      [](ContactState& c) { c.proxies[1].last_proxy_world_m.z += 1e-12; },
      [](ContactState& c) { c.proxies[1].last_device_m.x += 1e-12; },
      [](ContactState& c) { c.proxies[0].torsion_proxy_rad += 1e-12; },
      [](ContactState& c) { c.proxies[0].torsion_relative_rad += 1e-12; },
      [](ContactState& c) { c.proxies[0].torsion_rate_rad_per_s += 1e-12; },
      [](ContactState& c) { c.proxies[0].last_anchor_orientation.x += 1e-12; },
      [](ContactState& c) { c.proxies[0].record.in_contact = !c.proxies[0].record.in_contact; },
      [](ContactState& c) { c.proxies[0].record.normal.z += 1e-12; },
      [](ContactState& c) { c.have_last_poses = !c.have_last_poses; },
      [](ContactState& c) {
        std::vector<BodyPose> poses = {c.scene.pose(0), c.scene.pose(1)};
        poses[1].position_m.x += 1e-12;
        c.scene.set_poses(poses);
      },
  };
  for (std::size_t i = 0; i < changes.size(); ++i) {
    ContactState changed = s;
    EXPECT_EQ(changed.hash(), s.hash());
    changes[i](changed);
    EXPECT_NE(changed.hash(), s.hash()) << "change " << i;
  }
}

// The copy shares the constant part: the same model, so the same meshes and BVHs.
TEST(ContactStateCopy, ACopySharesTheModel) {
  MovingRun r;
  r.run(0, 10);
  const ContactState copy = r.d.state;
  EXPECT_EQ(copy.model, &r.model);
  EXPECT_EQ(&copy.scene.model(), &r.model.proximity());
  EXPECT_EQ(copy.proxies.size(), 2u);
}

}  // namespace
}  // namespace graspsim::contact
