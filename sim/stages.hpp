#pragma once
// The stages of sim::step, in the order step() calls them (internal header). Each says what it
// reads and writes, as Jolt's architecture notes do.
#include <cstddef>

#include "sim/model.hpp"
#include "sim/state.hpp"
#include "sim/step.hpp"

namespace graspsim::sim {

/// Adds a fault to the report: counted always, listed while there is room.
inline void record_fault(StepReport& report, BodyId body, BodyFault fault) {
  if (report.fault_count < StepReport::max_listed_faults) report.faults[report.fault_count] = {body, fault};
  ++report.fault_count;
}

/// A body stopped by the step: counted as reset and listed.
inline void record_stopped(StepReport& report, BodyId body, BodyFault fault) {
  ++report.non_finite_bodies_reset;
  record_fault(report, body, fault);
}

/// Reads poses; writes only the report. False if any pose is not finite or any orientation is
/// not a unit quaternion (|q|^2 within 1e-6 of 1): the step is then refused.
bool check_poses(const Model& model, const State& state, StepReport& report);
/// Writes velocities and external wrenches: a body whose velocity or wrench is not finite is
/// stopped and its wrench cleared before anything reads them, so the NaN reaches no other body.
void stop_non_finite_bodies(const Model& model, State& state, StepReport& report);

/// Reads poses and velocities; writes scratch bounds and the sorted candidate pairs.
/// Returns the pairs dropped for lack of room.
std::size_t find_pairs(const Model& model, State& state);
/// Reads poses and pairs; writes the manifolds, carrying last step's impulses over by id.
/// Returns the touching pairs dropped for lack of room.
std::size_t update_contacts(const Model& model, State& state);
/// Reads manifolds and velocities; writes the solver rows (effective masses, friction choice;
/// a fixed body's part is taken by fixed_speeds, once kinematic velocities are set).
void prepare_contacts(const Model& model, State& state);
/// Writes the velocities of kinematic bodies that have a target (kinematic.cpp).
void kinematic_velocities(const Model& model, State& state);
/// The speed of body i's centre this step, as far as the contacts must look ahead: its speed,
/// or for a kinematic body given a target the faster of that and the speed to the target.
double speed_bound(const Model& model, const State& state, BodyId i);
/// Reads kinematic velocities; writes each fixed (static or kinematic) body's part of its rows'
/// speeds, constant through the step.
void fixed_speeds(const Model& model, State& state);
/// Writes velocities: gravity, external wrench, damping over a sub-step of h seconds (the
/// first half of semi-implicit Euler).
void integrate_velocities(const Model& model, State& state, double h);
/// Writes velocities: applies the sub-step's starting impulses (the last sub-step's, or a share
/// of the last step's); after the first sub-step, adds the last one's impulses to the sums.
void warm_start(const Model& model, State& state, bool first);
/// The passes over the contact rows: the rigid solver's velocity iterations, or within a soft
/// sub-step a soft pass (penetration pushed out by the soft constraint) or a rigid relax pass.
enum class Pass { rigid, soft, relax };
/// Writes velocities and impulses: sequential impulses on friction and non-penetration; rows
/// that have converged (1e-12 m/s) are left, and manifolds with none left skipped.
void solve_contacts(const Model& model, State& state, Pass pass);
/// Writes pseudo velocities only (rigid): split impulses that remove penetration without adding energy.
void solve_positions(const Model& model, State& state);
/// The rotation a constant angular velocity w makes in dt: the unit quaternion exp((dt/2) (0, w)).
glm::dquat rotation_exp(const glm::dvec3& w, double dt);
/// Writes poses from velocities (plus pseudo velocities) over a (sub-)step of h seconds (the
/// second half of semi-implicit Euler) and the moves since the step began; kinematic bodies given a target land on it at
/// the last sub-step. A body whose velocity is not finite is stopped instead and recorded.
void integrate_positions(const Model& model, State& state, StepReport& report, double h, bool last);
/// Writes velocities: bounce at points that were approaching faster than the threshold.
void apply_restitution(const Model& model, State& state);
/// Writes the impulses back into the manifolds and the per-body contact forces.
void store_impulses(const Model& model, State& state);

}  // namespace graspsim::sim
