#pragma once
// Expectations over variants of a scene: the same scene turned about gravity by a list of angles
// must give the same measure within a tolerance (an incline, a grasp, a stack has no preferred
// heading; a simulator whose answer depends on it has a defect, such as an anisotropic friction).
#include <vector>

#include "scenes/format/scene.hpp"
#include "scenes/session/check.hpp"
#include "scenes/session/run.hpp"

namespace graspsim::scenes {

/// The scene turned by `angle_rad` about the gravity direction through the world origin (about z
/// without gravity): object poses, velocities and paths, device maps, the hand's wrist, scheduled
/// forces and torques, the camera and the expectations' axes; gravity itself is unchanged.
SceneDescription turned_about_gravity(const SceneDescription& scene, double angle_rad);

/// For each expectation of `scene` with variants, runs the turned scenes and folds their
/// measures into `results` (one per expectation, in order, from evaluate_expectations on the
/// scene itself): it passes only if every variant passes and the measures' spread (max - min)
/// is within the expectation's `within`.
void check_variants(const SceneDescription& scene, const RunOptions& options, std::vector<ExpectationResult>& results);

}  // namespace graspsim::scenes
