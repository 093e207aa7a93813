#pragma once
// The fingers' coupling solved with the touched body's response (contact/README.md, "Coupling"):
// what update() takes for it, and the scratch it works in (sized once, never hashed).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "sim/mobility.hpp"

namespace graspsim::contact {

/// A body's response over the coming step (sim::mobility): the velocities it ends the step with
/// under what already acts on it, and how an impulse changes them. A body with zero inverse mass
/// (static, kinematic) does not answer the fingers: they keep the explicit coupling on it.
using BodyResponse = sim::Mobility;

/// Where one finger's reaction goes this tick: -share F at each point, on each body.
struct ReactionSplit {
  static constexpr std::size_t kMaxPoints = 8;  ///< one per plane of the move (kMaxConstraints)
  std::array<std::uint32_t, kMaxPoints> body{};
  std::array<double, kMaxPoints> share{};
  std::array<glm::dvec3, kMaxPoints> point{};
  std::size_t count = 0;
  glm::dvec3 device_velocity_m_per_s{0.0};  ///< v_d, what the coupling's damper damps
  glm::dvec3 proxy_velocity_m_per_s{0.0};   ///< v_p over the last tick (its move, or carried)
  bool solved = false;  ///< the touched body answers: the force is solved with its response
};

/// One finger of the body being solved: how its unknown force is written, where it acts, and
/// its row's right-hand side (coupling_solve.cpp).
struct SolveMember {
  std::uint32_t finger = 0;
  std::uint8_t mode = 0;              ///< stuck (3 unknowns), on the cone's rim (1), released (0)
  glm::dvec3 rim{0.0};                ///< on the rim: F = f (n + mu t)
  std::size_t offset = 0;             ///< its first unknown
  glm::dvec3 arm{0.0};                ///< the proxy centre from the body's centre of mass
  double share = 0.0;                 ///< of its reaction on this body
  glm::dvec3 moment_arm{0.0};         ///< sum of share (point - centre of mass) on this body
  glm::dvec3 target{0.0};             ///< the force were the body not to answer it
  double gain_ns_per_m = 0.0;         ///< k dt + b: force per m/s of the proxy's velocity
};

/// What the last solve predicted for a body: its velocities at the start of the step and at the
/// end under the forces the solve knew of (so that the next tick sees what the others, sim's
/// contacts, did: the part of the step's velocity change the prediction did not have).
struct BodyPrediction {
  glm::dvec3 start_linear_m_per_s{0.0}, start_angular_rad_per_s{0.0};
  glm::dvec3 end_linear_m_per_s{0.0}, end_angular_rad_per_s{0.0};
  bool valid = false;  ///< the body answered at the last update
};

/// The solve's scratch for every finger of a model: one split each, and room for the linear
/// system of all of them on one body (3 unknowns a finger).
struct CouplingScratch {
  CouplingScratch(std::size_t fingers, std::size_t bodies)
      : splits(fingers), members(fingers), forces(fingers), matrix(9 * fingers * fingers), rhs(3 * fingers),
        unpredicted_linear(bodies), unpredicted_angular(bodies), solved(bodies) {}
  std::vector<ReactionSplit> splits;  ///< per finger
  std::vector<SolveMember> members;   ///< the fingers on the body being solved
  std::vector<glm::dvec3> forces;     ///< and their forces
  std::vector<double> matrix, rhs;    ///< its system, row-major
  /// per body: what the last prediction missed (the velocity change to carry on), whether solved
  std::vector<glm::dvec3> unpredicted_linear, unpredicted_angular;
  std::vector<std::uint8_t> solved;
};

}  // namespace graspsim::contact
