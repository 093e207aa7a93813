#pragma once
// A run as an animated glTF 2.0 scene (Khronos glTF 2.0 specification, sections 3.7 skins and
// 3.11 animations), for Blender, three.js or any glTF viewer to play back:
// - each object a node with its surface (the renderer's triangles) and colour, animated in
//   translation and rotation when it moves;
// - the hand a skinned mesh (the fitted WebXR hand, its vertices at rest in the palm frame)
//   with one joint per skinning slot: the palm (translation and rotation of the palm frame in
//   the world) and under it each finger's bones in chain order, each animated by its pose
//   relative to its parent bone, so that joint b's world matrix times its inverse bind matrix
//   H_b(rest)^-1 is the slot matrix K_b(q) of avatar::skin_hand;
// - one keyframe per frame snapshot, linear interpolation.
// Numbers are float32 as glTF stores them.
#include <string>
#include <vector>

#include "scenes/session/recording.hpp"
#include "scenes/session/session.hpp"

namespace graspsim::render {

/// The document: binary glTF (.glb) when `binary`, else JSON (.gltf) with its buffer inside as
/// a data URI. `snapshots` in time order (those not after the one before are left out); throws
/// RenderError when none is left.
std::string gltf_document(const scenes::SessionModel& model, const std::vector<scenes::Snapshot>& snapshots, bool binary);

}  // namespace graspsim::render
