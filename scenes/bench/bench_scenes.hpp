#pragma once
// The scenes `graspsim bench` measures when none is given, built in code: the default scene's
// pinch, and the sweeps' variations of it (more objects, more fingers, more synergies, a ball
// felt as a mesh of a chosen triangle count).
#include <cstdint>

#include <string>

#include "scenes/session/session.hpp"

namespace graspsim::scenes {

/// Hand and finger time after which the pinch's fingers hold the ball (the squeeze is done).
inline constexpr std::uint64_t kPinchWarmupTicks = 2300;

/// The default scene's pinch: the paper demo (left hand) up to the end of its first hold: the
/// thumb and index close on the 4 cm ball, lift it 10 cm and hold it there from 3.5 s on for
/// as long as the run lasts. The cube stays on the table.
SceneDescription pinch_scene();

/// The pinch with `objects` on the table: the ball and objects - 1 boxes of 4 cm resting in a
/// grid beside it (10 to a row, 6 cm apart); no cube.
SceneDescription objects_scene(int objects);

/// The pinch with `fingers` haptic fingers (2 to 5, thumb first in the avatar's order), their
/// devices evenly spaced around the ball so that their squeezes balance.
SceneDescription fingers_scene(int fingers);

/// The pinch with a hand of `synergies` (n_z, 1 to 15) from its mean posture.
SceneDescription synergies_scene(int synergies);

/// The pinch of the ball alone (no cube) by fingers of radius finger_radius_m (0: point
/// proxies), their devices squeezed 1 mm into it.
SceneDescription mesh_pinch_scene(double finger_radius_m);

/// The ball made static, the thumb and index (of radius finger_radius_m) pressing 1 mm into it
/// from either side and, from 1.5 s until `duration_s`, sliding +-0.4 rad back and forth along
/// its equator every 2 s: contact's hardest case, a moving contact.
SceneDescription mesh_slide_scene(double finger_radius_m, double duration_s);

/// Makes a compiled session feel its sphere `object` as a latitude-longitude mesh of 4 rings
/// (rings - 1) triangles (2 rings segments, vertices on the sphere, the mesh turned 0.3 rad
/// about (1, 2, 3) so that no vertex ring meets the scenes' contacts) instead of the fine
/// tessellation of sim's sphere; sim still collides the sphere itself, so only contact's cost
/// follows the mesh. Throws std::invalid_argument when the object is not a sphere.
void feel_sphere_as_mesh(SessionModel& model, const std::string& object, int rings);

/// Rings of feel_sphere_as_mesh's sphere for about 1k, 10k, 100k and 1M triangles: 960 to 998,000.
inline constexpr int kMeshRings[4] = {16, 50, 158, 500};

}  // namespace graspsim::scenes
