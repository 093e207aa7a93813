#pragma once
// Scenes shared by the sim tests and benchmarks (header-only, built inline like MuJoCo's
// test models).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "sim/sim.hpp"

namespace graspsim::sim::scenes {

/// Static ground half-space through the origin, normal +z turned by `orientation` (an incline).
inline BodySettings ground(const Material& material = {}, const glm::dquat& orientation = glm::dquat(1.0, 0.0, 0.0, 0.0)) {
  BodySettings g;
  g.shape = HalfSpaceSettings{};
  g.motion = MotionType::static_body;
  g.material = material;
  g.pose.orientation = orientation;
  g.name = "ground";
  return g;
}

/// Deterministic pseudo-random numbers in [0, 1) (SplitMix64), so scenes are the same everywhere.
class Random {
 public:
  explicit Random(std::uint64_t seed) : s_(seed) {}
  double next() {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t s_;
};

/// n points uniformly on a sphere of the given radius (a hull with n vertices).
inline std::vector<glm::dvec3> sphere_points(int n, double radius, std::uint64_t seed) {
  Random rng(seed);
  std::vector<glm::dvec3> p;
  for (int i = 0; i < n; ++i) {
    const double z = 2.0 * rng.next() - 1.0, a = 2.0 * std::numbers::pi * rng.next();
    const double rho = std::sqrt(1.0 - z * z);
    p.emplace_back(radius * rho * std::cos(a), radius * rho * std::sin(a), radius * z);
  }
  return p;
}

/// A table (ground half-space) with n boxes of 10 cm resting on it in a grid, 5 cm apart.
inline Model resting_boxes(int n, const WorldSettings& world = {}) {
  ModelBuilder builder(world);
  builder.add_body(ground());
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  for (int i = 0; i < n; ++i) {
    BodySettings b;
    b.shape = BoxSettings{glm::dvec3(0.05)};
    b.pose.position_m = glm::dvec3(0.15 * (i % side), 0.15 * (i / side), 0.05);
    b.name = "box";
    builder.add_body(b);
  }
  return builder.build();
}

/// A hull with a flat base on z = 0: `top` points on the upper half of a sphere of the given
/// radius and a ring of `ring` points where it meets the base.
inline std::vector<glm::dvec3> dome_points(int top, int ring, double radius, std::uint64_t seed) {
  Random rng(seed);
  std::vector<glm::dvec3> p;
  for (int i = 0; i < top; ++i) {
    const double z = 0.2 + 0.8 * rng.next(), a = 2.0 * std::numbers::pi * rng.next();
    const double rho = std::sqrt(1.0 - z * z);
    p.emplace_back(radius * rho * std::cos(a), radius * rho * std::sin(a), radius * z);
  }
  for (int i = 0; i < ring; ++i) {
    const double a = 2.0 * std::numbers::pi * (i + 0.5 * rng.next()) / ring;
    p.emplace_back(radius * std::cos(a), radius * std::sin(a), 0.0);
  }
  return p;
}

/// A table (ground half-space) with n objects resting on it in a grid 15 cm apart, a third
/// each boxes, spheres and 18-point domed hulls, every one at its resting height, turned about
/// the vertical. The benchmark's 100-objects-on-the-table scene (issue 17).
inline Model resting_mixed(int n) {
  ModelBuilder builder;
  builder.add_body(ground());
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  Random rng(23);
  for (int i = 0; i < n; ++i) {
    BodySettings b;
    const glm::dvec3 at(0.15 * (i % side), 0.15 * (i / side), 0.0);
    switch (i % 3) {
      case 0: b.shape = BoxSettings{glm::dvec3(0.03, 0.04, 0.025)}; b.pose.position_m = at + glm::dvec3(0.0, 0.0, 0.025); break;
      case 1: b.shape = SphereSettings{0.035}; b.pose.position_m = at + glm::dvec3(0.0, 0.0, 0.035); break;
      default: b.shape = ConvexHullSettings{dome_points(12, 6, 0.045, 100 + static_cast<std::uint64_t>(i))}; b.pose.position_m = at; break;
    }
    b.pose.orientation = glm::angleAxis(2.0 * std::numbers::pi * rng.next(), glm::dvec3(0.0, 0.0, 1.0));
    b.name = "object";
    builder.add_body(b);
  }
  return builder.build();
}

/// n mixed shapes (box, sphere, capsule, 12-point hull) dropped in a column onto the ground.
inline Model falling_pile(int n, std::uint64_t seed = 7) {
  ModelBuilder builder;
  builder.add_body(ground());
  Random rng(seed);
  for (int i = 0; i < n; ++i) {
    BodySettings b;
    switch (i % 4) {
      case 0: b.shape = BoxSettings{glm::dvec3(0.03, 0.04, 0.05)}; break;
      case 1: b.shape = SphereSettings{0.04}; break;
      case 2: b.shape = CapsuleSettings{0.025, 0.04}; break;
      default: b.shape = ConvexHullSettings{sphere_points(12, 0.045, seed + static_cast<std::uint64_t>(i))}; break;
    }
    const int layer = i / 9, cell = i % 9;
    b.pose.position_m = glm::dvec3(0.11 * (cell % 3) + 0.01 * rng.next(), 0.11 * (cell / 3) + 0.01 * rng.next(),
                                   0.1 + 0.12 * layer);
    b.pose.orientation = glm::normalize(glm::dquat(1.0, rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5));
    b.material.restitution = 0.2;
    builder.add_body(b);
  }
  return builder.build();
}

/// A tower of n boxes of 4 cm (mu 0.6) resting face on face on the ground, box i of mass
/// mass_kg(i) (issue 27's towers; tests/sim/stack_test.cpp).
template <class Mass>
Model tower(int n, Mass&& mass_kg, const WorldSettings& world = {}) {
  ModelBuilder builder(world);
  const Material material{0.6, 0.6, 0.0};
  builder.add_body(ground(material));
  const double h = 0.02;
  for (int i = 0; i < n; ++i) {
    BodySettings b;
    b.shape = BoxSettings{glm::dvec3(h)};
    b.mass_kg = mass_kg(i);
    b.material = material;
    b.pose.position_m = glm::dvec3(0.0, 0.0, h + 2.0 * h * i);
    b.name = "box " + std::to_string(i);
    builder.add_body(b);
  }
  return builder.build();
}

/// Runs `steps` steps, each by step_fn(model, state), and returns the largest distance any body
/// but body 0 (the ground) got from where it was when the run began, sampled every 10 steps.
template <class StepFn>
double largest_drift(const Model& model, State& state, long steps, StepFn&& step_fn) {
  const State start = state;
  double drift = 0.0;
  for (long i = 1; i <= steps; ++i) {
    step_fn(model, state);
    if (i % 10 != 0) continue;
    for (BodyId id = 1; id < model.body_count(); ++id)
      drift = std::max(drift, glm::length(state.position_m[id] - start.position_m[id]));
  }
  return drift;
}

/// Runs n steps.
inline void run(const Model& model, State& state, int n) {
  for (int i = 0; i < n; ++i) step(model, state);
}

}  // namespace graspsim::sim::scenes
