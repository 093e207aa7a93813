// ModelBuilder: validates body settings, builds shapes (CGAL hulls), computes mass properties
// and moves every body into its principal frame.
#include "sim/model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/mass_properties.hpp"
#include "sim/math.hpp"
#include "sim/shape_mesh.hpp"

namespace graspsim::sim {
namespace {

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where + ": " + what);
}

void require_positive(const std::string& where, const char* name, double value, const char* fix) {
  if (!(std::isfinite(value) && value > 0.0))
    fail(where, std::string(name) + " must be a finite number > 0, got " + std::to_string(value) + "; " + fix);
}

void check_world(const WorldSettings& w) {
  const std::string where = "sim::WorldSettings";
  if (!is_finite(w.gravity_m_per_s2)) fail(where, "gravity_m_per_s2 is not finite; give a finite vector in m/s^2");
  require_positive(where, "dt_s", w.dt_s, "the default is 0.001 s");
  if (w.velocity_iterations < 1) fail(where, "velocity_iterations must be >= 1 (default 10)");
  if (w.position_iterations < 0) fail(where, "position_iterations must be >= 0 (default 4)");
  if (w.substeps < 1 || w.substeps > 64) fail(where, "substeps must be from 1 to 64 (default 4)");
  if (w.soft_iterations < 1) fail(where, "soft_iterations must be >= 1 (default 2, per sub-step)");
  if (w.relax_iterations < 0) fail(where, "relax_iterations must be >= 0 (default 1, per sub-step)");
  for (auto [name, v] : {std::pair{"linear_damping_per_s", w.linear_damping_per_s},
                         std::pair{"angular_damping_per_s", w.angular_damping_per_s},
                         std::pair{"speculative_distance_m", w.speculative_distance_m},
                         std::pair{"penetration_slop_m", w.penetration_slop_m},
                         std::pair{"restitution_threshold_m_per_s", w.restitution_threshold_m_per_s},
                         std::pair{"static_friction_speed_m_per_s", w.static_friction_speed_m_per_s}})
    if (!(std::isfinite(v) && v >= 0.0)) fail(where, std::string(name) + " must be finite and >= 0");
  if (!(w.position_correction_rate >= 0.0 && w.position_correction_rate <= 1.0))
    fail(where, "position_correction_rate must be in [0, 1] (default 0.2)");
  require_positive(where, "contact_hertz", w.contact_hertz, "the default is 1000 Hz");
  require_positive(where, "max_push_speed_m_per_s", w.max_push_speed_m_per_s, "the default is 3 m/s");
  if (!(std::isfinite(w.contact_damping_ratio) && w.contact_damping_ratio >= 0.0))
    fail(where, "contact_damping_ratio must be finite and >= 0 (default 10)");
}

void check_material(const std::string& where, const Material& m) {
  if (!(std::isfinite(m.static_friction) && m.static_friction >= 0.0))
    fail(where, "material.static_friction must be finite and >= 0");
  if (!(std::isfinite(m.dynamic_friction) && m.dynamic_friction >= 0.0))
    fail(where, "material.dynamic_friction must be finite and >= 0");
  if (!(m.restitution >= 0.0 && m.restitution <= 1.0)) fail(where, "material.restitution must be in [0, 1]");
  if (!(std::isfinite(m.rolling_friction_m) && m.rolling_friction_m >= 0.0))
    fail(where, "material.rolling_friction_m must be finite and >= 0 (a length in m)");
  if (!(std::isfinite(m.torsional_friction_m) && m.torsional_friction_m >= 0.0))
    fail(where, "material.torsional_friction_m must be finite and >= 0 (a length in m)");
}

// Shape geometry in the shape frame, with its unit-density mass properties (and a compound's
// part meshes).
void build_shape(const std::string& where, const ShapeSettings& shape, Body& b, MassProperties& mp,
                 std::vector<TriangleMesh>& parts) {
  if (const auto* s = std::get_if<SphereSettings>(&shape)) {
    require_positive(where, "sphere radius_m", s->radius_m, "give the radius in metres");
    b.kind = ShapeKind::sphere;
    b.radius_m = s->radius_m;
    b.mesh = sphere_mesh(s->radius_m);
    mp = sphere_mass_properties(s->radius_m);
  } else if (const auto* s = std::get_if<BoxSettings>(&shape)) {
    for (int i = 0; i < 3; ++i)
      require_positive(where, "box half_extents_m component", s->half_extents_m[i], "give half extents in metres");
    b.kind = ShapeKind::box;
    b.half_extents_m = s->half_extents_m;
    b.mesh = box_mesh(s->half_extents_m);
    mp = box_mass_properties(s->half_extents_m);
  } else if (const auto* s = std::get_if<CapsuleSettings>(&shape)) {
    require_positive(where, "capsule radius_m", s->radius_m, "give the radius in metres");
    require_positive(where, "capsule half_height_m", s->half_height_m,
                     "give half the length of the axis segment in metres (use a sphere for 0)");
    b.kind = ShapeKind::capsule;
    b.radius_m = s->radius_m;
    b.half_height_m = s->half_height_m;
    b.mesh = capsule_mesh(s->radius_m, s->half_height_m);
    mp = capsule_mass_properties(s->radius_m, s->half_height_m);
  } else if (const auto* s = std::get_if<ConvexHullSettings>(&shape)) {
    b.kind = ShapeKind::convex_hull;
    b.mesh = convex_hull_mesh(s->points_m, where);
    mp = mesh_mass_properties(b.mesh);
    if (!(mp.volume_m3 > 0.0)) fail(where, "the convex hull has no volume; the points are degenerate");
  } else if (const auto* s = std::get_if<CompoundSettings>(&shape)) {
    if (s->parts.empty()) fail(where, "a compound needs at least one part (a list of convex hulls' points)");
    b.kind = ShapeKind::compound;
    for (std::size_t k = 0; k < s->parts.size(); ++k) {
      parts.push_back(convex_hull_mesh(s->parts[k].points_m, where + " compound part " + std::to_string(k)));
      if (!(mesh_mass_properties(parts.back()).volume_m3 > 0.0))
        fail(where, "compound part " + std::to_string(k) + " has no volume; its points are degenerate");
    }
    // the body's mesh is the parts' meshes side by side
    for (const TriangleMesh& m : parts) {
      const auto first = static_cast<std::uint32_t>(b.mesh.vertices_m.size());
      b.mesh.vertices_m.insert(b.mesh.vertices_m.end(), m.vertices_m.begin(), m.vertices_m.end());
      for (const auto& t : m.triangles) b.mesh.triangles.push_back({first + t[0], first + t[1], first + t[2]});
    }
    try {
      mp = union_mass_properties(parts);
    } catch (const std::invalid_argument& e) {
      fail(where, e.what());
    }
  } else if (const auto* s = std::get_if<HalfSpaceSettings>(&shape)) {
    require_positive(where, "half-space mesh_half_size_m", s->mesh_half_size_m, "give the rendered half size in metres");
    b.kind = ShapeKind::half_space;
    b.mesh = half_space_mesh(s->mesh_half_size_m);
  }
}

// The body-frame box enclosing the vertices.
void enclose(const std::vector<glm::dvec3>& vertices, glm::dvec3& center, glm::dvec3& half) {
  glm::dvec3 lo = vertices[0], hi = vertices[0];
  for (const glm::dvec3& v : vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
  center = 0.5 * (lo + hi);
  half = 0.5 * (hi - lo);
}

// Moves the geometry from the shape frame into the body frame x_body = shape_in_body(x_shape).
void to_body_frame(Body& b, std::vector<TriangleMesh>& parts) {
  for (glm::dvec3& v : b.mesh.vertices_m) v = transform(b.shape_in_body, v);
  if (b.kind == ShapeKind::box || b.kind == ShapeKind::convex_hull) b.polytope = polytope_from_convex_mesh(b.mesh);
  for (TriangleMesh& m : parts) {
    for (glm::dvec3& v : m.vertices_m) v = transform(b.shape_in_body, v);
    Body::Part& part = b.parts.emplace_back();
    part.polytope = polytope_from_convex_mesh(m);
    enclose(m.vertices_m, part.bounds_center_m, part.bounds_half_m);
  }
  glm::dvec3 lo(0.0), hi(0.0);
  if (b.kind == ShapeKind::sphere) {
    lo = glm::dvec3(-b.radius_m), hi = glm::dvec3(b.radius_m);
  } else if (b.kind == ShapeKind::capsule) {
    hi = glm::dvec3(b.radius_m, b.radius_m, b.radius_m + b.half_height_m), lo = -hi;
  } else if (b.kind != ShapeKind::half_space) {
    enclose(b.mesh.vertices_m, b.local_bounds_center_m, b.local_bounds_half_m);
    return;
  }
  b.local_bounds_center_m = 0.5 * (lo + hi);
  b.local_bounds_half_m = 0.5 * (hi - lo);
}

}  // namespace

ModelBuilder::ModelBuilder(const WorldSettings& settings) {
  check_world(settings);
  model_.settings = settings;
}

BodyId ModelBuilder::add_body(const BodySettings& s) {
  const auto id = static_cast<BodyId>(model_.bodies.size());
  const std::string where =
      "sim body " + std::to_string(id) + (s.name.empty() ? std::string() : " '" + s.name + "'");
  if (!is_finite(s.pose.position_m)) fail(where, "pose.position_m is not finite (NaN or infinity)");
  if (!is_finite(s.pose.orientation) || !(glm::length(s.pose.orientation) > 1e-12))
    fail(where, "pose.orientation is not a finite non-zero quaternion; give a unit quaternion (w, x, y, z)");
  if (!is_finite(s.linear_velocity_m_per_s) || !is_finite(s.angular_velocity_rad_per_s))
    fail(where, "the initial velocity is not finite");
  check_material(where, s.material);

  Body b;
  b.name = s.name;
  b.motion = s.motion;
  b.material = s.material;
  MassProperties mp;
  std::vector<TriangleMesh> parts;
  build_shape(where, s.shape, b, mp, parts);
  if (b.kind == ShapeKind::half_space && s.motion != MotionType::static_body)
    fail(where, "a half-space must be static (motion = MotionType::static_body)");

  glm::dquat principal_rotation(1.0, 0.0, 0.0, 0.0);
  if (b.motion == MotionType::dynamic) {
    double density = s.density_kg_per_m3;
    if (s.mass_kg) {
      require_positive(where, "mass_kg", *s.mass_kg, "give the mass in kg, or leave it unset to use the density");
      density = *s.mass_kg / mp.volume_m3;
    } else {
      require_positive(where, "density_kg_per_m3", density, "give the density in kg/m^3 (water is 1000)");
    }
    glm::dvec3 principal;
    principal_axes(mp.inertia_about_center, principal, principal_rotation);
    b.mass_kg = density * mp.volume_m3;
    b.inverse_mass_per_kg = 1.0 / b.mass_kg;
    b.principal_inertia_kg_m2 = density * principal;
    for (int i = 0; i < 3; ++i) {
      if (!(b.principal_inertia_kg_m2[i] > 0.0)) fail(where, "the shape has a zero principal moment of inertia");
      b.inverse_inertia_per_kg_m2[i] = 1.0 / b.principal_inertia_kg_m2[i];
    }
    if (!std::isfinite(b.inverse_mass_per_kg) || !is_finite(b.inverse_inertia_per_kg_m2))
      fail(where, "the mass is too small to invert; give a larger mass or density");
  }
  // body frame = principal frame: x_shape = com + R_principal x_body
  const Pose body_in_shape{mp.center_m, principal_rotation};
  b.shape_in_body = inverse(body_in_shape);
  to_body_frame(b, parts);

  const Pose shape_world{s.pose.position_m, glm::normalize(s.pose.orientation)};
  b.initial_pose = compose(shape_world, body_in_shape);
  b.initial_pose.orientation = glm::normalize(b.initial_pose.orientation);
  if (b.motion != MotionType::static_body) {
    b.initial_linear_velocity_m_per_s = s.linear_velocity_m_per_s;
    b.initial_angular_velocity_rad_per_s = s.angular_velocity_rad_per_s;
  }
  model_.bodies.push_back(std::move(b));
  return id;
}

Model ModelBuilder::build() const {
  Model m = model_;
  const std::size_t n = m.bodies.size();
  std::size_t parts = 0;
  auto room_for = [&](const ConvexPolytope& p) {
    m.max_polytope_vertices = std::max(m.max_polytope_vertices, p.vertices_m.size());
    m.max_polytope_faces = std::max(m.max_polytope_faces, p.faces.size());
    m.max_polytope_edges = std::max(m.max_polytope_edges, p.edges.size());
    for (const ConvexPolytope::Face& f : p.faces) m.max_face_vertices = std::max<std::size_t>(m.max_face_vertices, f.count);
  };
  for (BodyId id = 0; id < n; ++id) {
    const Body& b = m.bodies[id];
    room_for(b.polytope);
    for (const Body::Part& part : b.parts) room_for(part.polytope);
    parts += b.parts.size();
    if (b.kind == ShapeKind::half_space) m.half_spaces.push_back(id);
  }
  // a compound touches part by part: room for 8 manifolds per part as well
  m.max_contact_pairs = m.settings.max_contact_pairs ? m.settings.max_contact_pairs : 8 * (n + parts) + 64;
  return m;
}

Pose shape_pose(const Body& body, const Pose& body_pose) { return compose(body_pose, body.shape_in_body); }

}  // namespace graspsim::sim
