// Two-finger grasps with sim: a 50 g sphere of radius 2 cm pinched in the air (mu = 0.8) is held
// iff sum(mu F_n) >= m g, and a torque about the grasp axis is held iff it is below
// sum(gamma f_n) (Barbagli et al. 2004). Device points are fixed: the scripted operator holds
// still; the sphere moves under gravity, the proxies' reactions and an applied torque.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <glm/geometric.hpp>

#include "contact/contact.hpp"
#include "sim/sim.hpp"
#include "helpers.hpp"
#include "tests/support/alloc_counter.hpp"

namespace graspsim::contact {
namespace {

constexpr double kMass = 0.05, kRadius = 0.02, kMu = 0.8, kG = 9.81;
constexpr double kFingerRadius = 0.004, kStiffness = 1000.0;
constexpr double kPatchRadius = 0.005;
constexpr double kTorsionStiffness = 0.05;

// m g / (2 mu): the squeeze at which two fingers just hold the sphere's weight.
double pinch_threshold_n() { return kMass * kG / (2.0 * kMu); }

struct Pinch {
  sim::Model sim_model;
  sim::State sim_state;
  std::unique_ptr<ContactModel> model;
  std::unique_ptr<ContactState> state;
  std::unique_ptr<SimContact> bridge;
  glm::dvec3 devices[2];
  double applied_torque_n_m = 0.0;

  // squeeze_n: each finger's normal force k * depth; patch_m: soft-finger patch radius a;
  // simulated_surface: touch the surface contact_settings_from_sim gives the ball (its exact sphere), not a mesh;
  // axis_world: the grasp axis (horizontal; zero: the shape's x axis)
  Pinch(double squeeze_n, double patch_m, bool simulated_surface = false, glm::dvec3 axis_world = glm::dvec3(0.0)) {
    sim_model = test::ball_model(kRadius, kMass, kMu);
    sim_state = sim::make_state(sim_model);

    FingerSettings f;
    f.radius_m = kFingerRadius;
    f.stiffness_n_per_m = kStiffness;
    // critically damped sag: b = sqrt(2 k m) per finger for the pair's 2k on mass m
    f.damping_ns_per_m = std::sqrt(2.0 * kStiffness * kMass);
    f.soft.patch_coefficient = patch_m;
    f.soft.torsional_stiffness_n_m_per_rad = kTorsionStiffness;
    // critical torsional damping for 2 k_r on I = (2/5) m r^2
    f.soft.torsional_damping_n_m_s_per_rad = std::sqrt(2.0 * kTorsionStiffness * 0.4 * kMass * kRadius * kRadius);
    ContactModelSettings settings = contact_settings_from_sim(sim_model, {f, f}, {Material{kMu, kMu}});
    if (!simulated_surface) {
      // a surface with a vertex ring on the equator and vertices on the grasp axis, in the body
      // frame: exact where the fingers press
      TriangleMesh fine = sphere_mesh(kRadius, 32, 64);
      for (glm::dvec3& v : fine.vertices_m) v = sim_model.body(0).shape_in_body.orientation * v;
      settings.meshes[0] = fine;
      settings.round_surfaces.clear();  // that mesh, not the exact sphere
    }
    model = std::make_unique<ContactModel>(settings);
    state = std::make_unique<ContactState>(*model);
    bridge = std::make_unique<SimContact>(*model);

    const double depth = squeeze_n / kStiffness;
    const glm::dvec3 axis = glm::length(axis_world) > 0.0
                                ? glm::normalize(axis_world)
                                : sim_model.body(0).shape_in_body.orientation * glm::dvec3(1, 0, 0);
    devices[0] = axis * (kRadius + kFingerRadius - depth);
    devices[1] = -devices[0];
    // the proxies start just touching, on the grasp axis (clear of the +-0.01 mm band of a
    // tessellated surface, which they drop onto at the first tick)
    const double gap = simulated_surface ? 2e-5 : 1.5e-10;
    state->place_proxy(0, axis * (kRadius + kFingerRadius + gap));
    state->place_proxy(1, -axis * (kRadius + kFingerRadius + gap));
  }

  void tick() {
    ASSERT_EQ(bridge->update(sim_model, sim_state, devices, 1e-3, *state), ContactStatus::ok);
    ASSERT_EQ(bridge->apply(sim_model, sim_state), ContactStatus::ok);
    sim::apply_torque(sim_model, sim_state, 0, glm::dvec3(applied_torque_n_m, 0, 0));
    sim::step(sim_model, sim_state);
  }
  glm::dvec3 ball_relative_to_devices() const { return sim_state.position_m[0] - (devices[0] + devices[1]) * 0.5; }
  // the ball's rotation about the grasp axis (x), unwrapped by the caller's accumulation
  double twist_rate() const { return sim_state.angular_velocity_rad_per_s[0].x; }
  void print_hashes(const std::string& run) const {
    test::print_state_hash((run + ", contact").c_str(), state->hash());
    test::print_state_hash((run + ", sim").c_str(), sim::hash_state(sim_state));
  }
};

// Held: after 1.5 s the ball is still within 5 mm of where it started (the elastic sag is
// m g / (2 k) = 0.25 mm); slipped: it has dropped further. The weight is taken up over the first
// 0.5 s (a support under the ball that fades out), so the pinch is loaded quasi-statically: the
// friction limit decides, not the overshoot of a sudden load (which no compliant contact that
// keeps |F_t| <= mu F_n can catch near the threshold).
bool pinch_holds(double factor) {
  Pinch p(factor * pinch_threshold_n(), 0.0);
  for (int i = 0; i < 1500; ++i) {
    const double support = kMass * kG * std::max(0.0, 1.0 - i / 500.0);
    sim::apply_force(p.sim_model, p.sim_state, 0, glm::dvec3(0.0, 0.0, support));
    p.tick();
  }
  return p.ball_relative_to_devices().z > -0.005;
}

// The bridge refuses a sim state with another body count, or a vanished device, and says which.
// (A state of another model with the same count cannot be told apart: sim::State does not name
// its model.) apply() refuses a model or state of another size without writing.
TEST(Pinch, BridgeExplainsWhatItRefuses) {
  Pinch p(1.0, 0.0);
  EXPECT_EQ(p.bridge->explain_bad_input(p.sim_state, p.devices, 1e-3, *p.state), "");
  EXPECT_EQ(p.bridge->update(p.sim_model, p.sim_state, p.devices, 1e-3, *p.state), ContactStatus::ok);
  glm::dvec3 lost[2] = {p.devices[0], p.devices[1]};
  lost[0].x = NAN;
  EXPECT_EQ(p.bridge->update(p.sim_model, p.sim_state, lost, 1e-3, *p.state), ContactStatus::bad_input);
  EXPECT_NE(p.bridge->explain_bad_input(p.sim_state, lost, 1e-3, *p.state).find("finger 0's device point (nan"), std::string::npos);
  sim::State other = p.sim_state;
  other.position_m.push_back(glm::dvec3(0.0));
  EXPECT_EQ(p.bridge->update(p.sim_model, other, p.devices, 1e-3, *p.state), ContactStatus::bad_input);
  EXPECT_NE(p.bridge->explain_bad_input(other, p.devices, 1e-3, *p.state).find("the sim state holds 2 bodies and the contact model 1"),
            std::string::npos);
  // apply() with a state or model of another size writes nothing (it wrote past the end before);
  // finger 0 pressed 0.2 mm deeper than finger 1, so the ball has a net force to receive
  const glm::dvec3 pushed[2] = {p.devices[0] * (1.0 - 0.0002 / glm::length(p.devices[0])), p.devices[1]};
  ASSERT_EQ(p.bridge->update(p.sim_model, p.sim_state, pushed, 1e-3, *p.state), ContactStatus::ok);
  sim::State bigger = p.sim_state;
  bigger.position_m.push_back(glm::dvec3(0.0));
  bigger.external_force_n.push_back(glm::dvec3(0.0));
  bigger.external_torque_n_m.push_back(glm::dvec3(0.0));
  EXPECT_EQ(p.bridge->apply(p.sim_model, bigger), ContactStatus::bad_input);
  EXPECT_EQ(glm::length(bigger.external_force_n[0]), 0.0);
  sim::ModelBuilder two;
  sim::BodySettings ball;
  ball.shape = sim::SphereSettings{kRadius};
  two.add_body(ball);
  two.add_body(ball);
  const sim::Model other_model = two.build();
  sim::State other_state = sim::make_state(other_model);
  EXPECT_EQ(p.bridge->apply(other_model, other_state), ContactStatus::bad_input);
  EXPECT_EQ(glm::length(other_state.external_force_n[0]), 0.0);
  EXPECT_EQ(p.bridge->apply(p.sim_model, p.sim_state), ContactStatus::ok);
  // the reactions of both fingers: minus the forces they felt (solved with the ball's response,
  // less than the explicit k * 0.2 mm + b * 0.2 m/s = 2.2 N)
  const glm::dvec3 felt = p.state->proxies[0].record.force_n + p.state->proxies[1].record.force_n;
  EXPECT_GT(glm::length(felt), 0.1);
  EXPECT_NEAR(glm::length(p.sim_state.external_force_n[0] + felt), 0.0, 1e-12);
}

// sim's ground (a half-space, drawn as one square) is a closed slab for contact: a device that
// starts below the table top waits instead of trapping its proxy under an open sheet (-10 N
// pulling the operator down from 1 cm above).
TEST(Pinch, TheGroundHasAnInsideForContact) {
  sim::ModelBuilder builder;
  sim::BodySettings ground;
  ground.shape = sim::HalfSpaceSettings{};
  ground.motion = sim::MotionType::static_body;
  ground.pose.position_m = {0.0, 0.0, 0.7};  // a table top at 0.7 m, its solid below
  builder.add_body(ground);
  const sim::Model sim_model = builder.build();
  const sim::State sim_state = sim::make_state(sim_model);
  FingerSettings f;
  f.stiffness_n_per_m = kStiffness;
  const ContactModel model(contact_settings_from_sim(sim_model, {f}, {Material{0.5, 0.5}}));
  EXPECT_TRUE(model.proximity().closed(0));
  ContactState state(model);
  SimContact bridge(model);
  const glm::dvec3 below(0.1, 0.2, 0.69);
  ASSERT_EQ(bridge.update(sim_model, sim_state, std::span(&below, 1), 1e-3, state), ContactStatus::ok);
  EXPECT_TRUE(state.proxies[0].record.waiting_outside);
  for (int i = 1; i <= 20; ++i) {
    const glm::dvec3 device = below + glm::dvec3(0.0, 0.0, 0.001 * i);  // up to 1 cm above the top
    ASSERT_EQ(bridge.update(sim_model, sim_state, std::span(&device, 1), 1e-3, state), ContactStatus::ok);
  }
  EXPECT_FALSE(state.proxies[0].record.in_contact);
  EXPECT_EQ(glm::length(state.proxies[0].record.force_n), 0.0);
  // and it is a surface: pressed 2 mm in, the proxy rests on it with k * 2 mm
  for (int i = 0; i <= 12; ++i) {
    const glm::dvec3 device(0.1, 0.2, 0.71 - 0.012 * i / 12.0);
    ASSERT_EQ(bridge.update(sim_model, sim_state, std::span(&device, 1), 1e-3, state), ContactStatus::ok);
  }
  EXPECT_TRUE(state.proxies[0].record.in_contact);
  EXPECT_NEAR(state.proxies[0].record.normal_force_n, kStiffness * 0.002, 1e-6 * kStiffness * 0.002);
}

// The combined tick through the bridge (contact update, apply, sim step) allocates nothing after
// warm-up, with the ball held and twisted.
TEST(Pinch, TheBridgedTickAllocatesNothingAfterWarmUp) {
  Pinch p(1.1 * pinch_threshold_n(), kPatchRadius);
  p.applied_torque_n_m = 1e-4;
  for (int i = 0; i < 100; ++i) p.tick();
  const graspsim::test::AllocationScope scope;
  for (int i = 0; i < 1000; ++i) p.tick();
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_TRUE(p.state->proxies[0].record.in_contact);
}

// sim's and contact's states copied mid-run are a save: restored (without allocating), the same
// 1000 ticks give the same hashes as the run that was not interrupted.
TEST(Pinch, SimAndContactCopiedMidRunRestoreToTheSameHashes) {
  Pinch p(1.1 * pinch_threshold_n(), kPatchRadius);
  p.applied_torque_n_m = 0.5 * 2.0 * (2.0 / 3.0) * kMu * kPatchRadius * 1.1 * pinch_threshold_n();
  for (int i = 0; i < 500; ++i) p.tick();
  const sim::State saved_sim = p.sim_state;
  const ContactState saved = *p.state;
  for (int i = 0; i < 1000; ++i) p.tick();
  const std::uint64_t contact_hash = p.state->hash(), sim_hash = sim::hash_state(p.sim_state);
  EXPECT_NE(contact_hash, saved.hash());
  EXPECT_NE(sim_hash, sim::hash_state(saved_sim));
  {
    const graspsim::test::AllocationScope scope;
    p.sim_state = saved_sim;
    *p.state = saved;
    EXPECT_EQ(scope.count(), 0u);
  }
  EXPECT_EQ(p.state->hash(), saved.hash());
  for (int i = 0; i < 1000; ++i) p.tick();
  EXPECT_EQ(p.state->hash(), contact_hash);
  EXPECT_EQ(sim::hash_state(p.sim_state), sim_hash);
  EXPECT_TRUE(p.state->proxies[0].record.in_contact);
  p.print_hashes("pinch copied at 0.5 s, restored, 1 s more");
}

TEST(Pinch, TenPercentAboveHoldsTenSecondsWithoutCreep) {
  Pinch p(1.1 * pinch_threshold_n(), 0.0);
  glm::dvec3 settled(0.0);
  double creep = 0.0;
  for (int i = 1; i <= 10000; ++i) {
    p.tick();
    if (i == 500) settled = p.ball_relative_to_devices();
    if (i > 500) creep = std::max(creep, glm::length(p.ball_relative_to_devices() - settled));
    if (i % 1000 == 0) {
      for (int f = 0; f < 2; ++f) {
        const ProxyRecord& rec = p.state->proxies[f].record;
        ASSERT_TRUE(rec.in_contact);
        EXPECT_FALSE(rec.slipping);
        EXPECT_EQ(rec.body, 0u);
      }
    }
  }
  std::printf("pinch 1.10: sag %.6f mm (m g / 2k = %.6f mm), creep after 0.5 s %.3e mm\n", -settled.z * 1e3,
              kMass * kG / (2 * kStiffness) * 1e3, creep * 1e3);
  EXPECT_LT(creep, 1e-5);
  EXPECT_NEAR(-settled.z, kMass * kG / (2 * kStiffness), 2e-5);
  p.print_hashes("pinch 1.10 after 10 s");
}

TEST(Pinch, TenPercentBelowSlipsOut) {
  Pinch p(0.9 * pinch_threshold_n(), 0.0);
  bool slipped = false;
  for (int i = 0; i < 1000; ++i) {
    p.tick();
    slipped = slipped || p.state->proxies[0].record.slipping;
  }
  EXPECT_TRUE(slipped);
  // out of the grasp: the ball's centre fell below the fingers by more than its radius
  std::printf("pinch 0.90: ball %.1f mm below the devices after 1 s\n", -p.ball_relative_to_devices().z * 1e3);
  EXPECT_LT(p.ball_relative_to_devices().z, -kRadius);
  p.print_hashes("pinch 0.90 after 1 s");
}

// On the surface contact_settings_from_sim gives sim's ball (its radial error within 0.01 mm),
// the pinch feels its squeeze: at 1.5 times the slip force the ball is held, at 0.9 times it
// slips out. Pressed through the middle of a facet of sim's 320-triangle drawing mesh, which lies
// there about 0.3 mm inside the sphere, the fingers at 1.5 times felt less than the slip force and
// the ball fell.
// The horizontal direction in which sim's drawing mesh of the ball lies deepest inside the
// sphere (through the middle of a facet), to the nearest 0.1 degree.
glm::dvec3 deepest_horizontal_facet() {
  const Pinch p(1.0, 0.0);
  const TriangleMesh& mesh = p.sim_model.body(0).mesh;
  const BodyPose pose = p.sim_state.pose(0);
  glm::dvec3 best(1, 0, 0);
  double least = 1.0;
  for (int k = 0; k < 3600; ++k) {
    const double a = 2.0 * std::acos(-1.0) * k / 3600.0;
    const glm::dvec3 d(std::cos(a), std::sin(a), 0.0);
    for (const auto& t : mesh.triangles) {
      const double s = segment_triangle_intersection(pose.position_m, d * (2.0 * kRadius),
                                                     to_world(pose, mesh.vertices_m[t[0]]),
                                                     to_world(pose, mesh.vertices_m[t[1]]),
                                                     to_world(pose, mesh.vertices_m[t[2]]));
      if (s >= 0.0 && 2.0 * kRadius * s < least) {
        least = 2.0 * kRadius * s;
        best = d;
      }
    }
  }
  return best;
}

TEST(Pinch, OnTheSimulatedSurfaceOneAndAHalfTimesTheSlipForceHolds) {
  Pinch p(1.5 * pinch_threshold_n(), 0.0, true, deepest_horizontal_facet());
  for (int i = 0; i < 1500; ++i) p.tick();
  for (int f = 0; f < 2; ++f) {
    const ProxyRecord& rec = p.state->proxies[f].record;
    ASSERT_TRUE(rec.in_contact);
    // the squeeze as set, within k * 0.05 mm (the ball has sagged m g / 2k and turned a little)
    EXPECT_NEAR(std::abs(glm::dot(rec.force_n, glm::normalize(p.devices[f]))), 1.5 * pinch_threshold_n(), kStiffness * 5e-5);
  }
  std::printf("pinch 1.50 on the simulated surface (%s): ball %.4f mm below the devices after 1.5 s\n",
              p.model->proximity().round_surface(0) != nullptr ? "the exact sphere" : "a mesh",
              -p.ball_relative_to_devices().z * 1e3);
  EXPECT_GT(p.ball_relative_to_devices().z, -0.005);
}

TEST(Pinch, OnTheSimulatedSurfaceNineTenthsOfTheSlipForceSlips) {
  Pinch p(0.9 * pinch_threshold_n(), 0.0, true, deepest_horizontal_facet());
  for (int i = 0; i < 1000; ++i) p.tick();
  EXPECT_LT(p.ball_relative_to_devices().z, -kRadius);
}

TEST(Pinch, SweepFindsTheThresholdWithinTwoPercent) {
  const double found = test::bisect_threshold(pinch_holds);
  std::printf("pinch threshold: %.4f x m g / (2 mu) = %.5f N\n", found, found * pinch_threshold_n());
  EXPECT_NEAR(found, 1.0, 0.02);
}

// The torque about the grasp axis that two soft fingers hold: sum(gamma f_n), with
// gamma = (2/3) mu a (uniform pressure) and f_n = k depth.
constexpr double kTorsionSqueeze = 1.0;  // N per finger, 3.3 x the pinch threshold
double torsion_threshold_n_m(double patch_m) { return 2.0 * (2.0 / 3.0) * kMu * patch_m * kTorsionSqueeze; }

// Ramps the torque to its value over 0.3 s, holds it 0.7 s more; returns the turned angle.
// hash_run: prints the state hashes at the end under that name.
double turned_angle(double torque_n_m, double patch_m, const char* hash_run = nullptr) {
  Pinch p(kTorsionSqueeze, patch_m);
  double angle = 0.0;
  for (int i = 0; i < 1000; ++i) {
    p.applied_torque_n_m = torque_n_m * std::min(1.0, i / 300.0);
    p.tick();
    angle += p.twist_rate() * 1e-3;
  }
  if (hash_run != nullptr) p.print_hashes(hash_run);
  return angle;
}

TEST(Torsion, HeldBelowSumOfGammaFnTurnsAbove) {
  const double t_max = torsion_threshold_n_m(kPatchRadius);
  const double held = turned_angle(0.9 * t_max, kPatchRadius, "torsion 0.9");
  const double turned = turned_angle(1.1 * t_max, kPatchRadius, "torsion 1.1");
  std::printf("torsion: 0.9 x sum(gamma f_n) turns %.4f rad (elastic %.4f), 1.1 x turns %.2f rad\n", held,
              0.9 * t_max / (2 * kTorsionStiffness), turned);
  EXPECT_NEAR(held, 0.9 * t_max / (2 * kTorsionStiffness), 0.01);  // the torsional springs' twist only
  EXPECT_GT(turned, 1.0);
}

TEST(Torsion, SweepFindsTheThresholdWithinTwoPercent) {
  const double t_max = torsion_threshold_n_m(kPatchRadius);
  // a larger torque turns it: sweep over 2 - factor so that "holds" grows with the argument
  const auto holds = [&](double f) { return turned_angle((2.0 - f) * t_max, kPatchRadius) < 0.5; };
  const double found = 2.0 - test::bisect_threshold(holds);
  std::printf("torsion threshold: %.4f x sum(gamma f_n) = %.6f N m\n", found, found * t_max);
  EXPECT_NEAR(found, 1.0, 0.02);
}

TEST(Torsion, WithoutTorsionalFrictionAnyTorqueSpinsIt) {
  // gamma = 0 (no patch): a torque 1 % of the soft finger's limit still spins the ball
  const double torque = 0.01 * torsion_threshold_n_m(kPatchRadius);
  const double angle = turned_angle(torque, 0.0, "torsion without a patch");
  const double inertia = 0.4 * kMass * kRadius * kRadius;
  // free spin under the ramp: theta = T/I (t_r^2 / 6 + t_r / 2 (t - t_r) + (t - t_r)^2 / 2)
  const double expected = torque / inertia * (0.3 * 0.3 / 6.0 + 0.15 * 0.7 + 0.7 * 0.7 / 2.0);
  std::printf("gamma = 0: torque %.2e N m turns %.3f rad (free spin %.3f rad)\n", torque, angle, expected);
  EXPECT_NEAR(angle, expected, 0.01 * expected);
}

}  // namespace
}  // namespace graspsim::contact
