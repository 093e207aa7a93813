#pragma once
// What the renderer draws, as plain triangle lists in float (no GL here): each object's surface
// in its shape frame (the frame of the snapshot's poses), the table square, and the unit marker
// shapes. Built once when a renderer is made.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "scenes/format/scene.hpp"
#include "sim/model.hpp"

namespace graspsim::render {

struct DrawMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  ///< unit, per vertex
  std::vector<std::uint32_t> indices;  ///< 3 per triangle, counter-clockwise from outside
};

/// A triangle mesh with vertex normals: corners whose faces meet at less than `crease_deg` share
/// one area-weighted normal (a sphere looks round), sharper edges keep each face's own (a box
/// keeps its edges).
DrawMesh shade_mesh(const std::vector<glm::dvec3>& vertices, const std::vector<std::array<std::uint32_t, 3>>& triangles,
                    double crease_deg);

/// The surface of one object in its shape frame: spheres and capsules finely tessellated on
/// their true surface, planes as the touchable square (z = 0), every other shape as the
/// triangles sim built for it.
DrawMesh object_mesh(const scenes::SceneObject& object, const sim::Body& body);

/// The part of a table square (its plane z = 0 of the frame at `origin`, `orientation`, within
/// +-half_size_m) whose image under the orthographic `light_matrix` falls inside the shadow
/// map's box [lo, hi] (uv in 0..1): the only part a shadow can reach. A convex polygon in the
/// world, counter-clockwise about the plane's normal; empty when the box misses the square.
std::vector<glm::dvec3> shadowed_patch(const glm::dvec3& origin, const glm::dquat& orientation, double half_size_m,
                                       const glm::dmat4& light_matrix, const glm::dvec2& lo, const glm::dvec2& hi);

/// Unit shapes for the markers: a sphere of radius 1, a cylinder of radius 1 from z = 0 to 1, a
/// cone of base radius 1 from z = 0 to its tip at z = 1.
DrawMesh unit_sphere();
DrawMesh unit_cylinder();
DrawMesh unit_cone();

}  // namespace graspsim::render
