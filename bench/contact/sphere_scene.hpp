#pragma once
// The proxy benchmarks' scene, shared by proxy_update_bench.cpp (timings) and proxy_ticks.cpp
// (instruction counts): one finger on a 5 cm sphere of about 1k, 100k or 1M triangles (or, mesh 3,
// the sphere tessellated within 0.01 mm by sphere_surface_mesh), mu = 0.3, the device
// point 2 mm inside the surface, still or circling the equator at 0.1 m/s.
#include <cmath>

#include <glm/vec3.hpp>

#include "contact/contact_model.hpp"
#include "contact/primitive_meshes.hpp"

namespace graspsim::contact::sphere_bench {

inline constexpr double kSphereRadius = 0.05;

// rings chosen for about 1k, 100k, 1M triangles (4 rings (rings - 1)): 960, 99,224, 998,000
inline int rings_for(int index) { return index == 0 ? 16 : index == 1 ? 158 : 500; }

inline ContactModelSettings sphere_scene(int index, double finger_radius_m) {
  ContactModelSettings s;
  s.meshes = {index == 3 ? sphere_surface_mesh(kSphereRadius, 1e-5)
                         : sphere_mesh(kSphereRadius, rings_for(index), 2 * rings_for(index))};
  s.body_mesh = {0};
  s.body_material = {0};
  s.materials = {Material{0.3, 0.3}};
  FingerSettings f;
  f.radius_m = finger_radius_m;
  f.stiffness_n_per_m = 1000.0;
  f.damping_ns_per_m = 1.0;
  f.soft.patch_coefficient = 0.005;
  f.soft.torsional_stiffness_n_m_per_rad = 0.05;
  s.fingers = {f};
  return s;
}

/// The device point at a tick: the finger centre 2 mm closer than touching, slightly off the
/// vertex rings; still, or moving along the equator at 0.1 m/s.
inline glm::dvec3 device_at(long tick, double finger_radius_m, bool sliding) {
  const double orbit = kSphereRadius + finger_radius_m - 0.002;
  const double tilt = 0.013;
  const double phi = sliding ? 0.1 * 1e-3 * static_cast<double>(tick) / orbit : 0.0123;
  return glm::dvec3(orbit * std::cos(tilt) * std::cos(phi), orbit * std::cos(tilt) * std::sin(phi),
                    orbit * std::sin(tilt));
}

/// Where the proxy starts: 1 cm outside the surface, above the first device point.
inline glm::dvec3 proxy_start(double finger_radius_m, bool sliding) {
  const glm::dvec3 d = device_at(0, finger_radius_m, sliding);
  return d * ((kSphereRadius + finger_radius_m + 0.01) / (kSphereRadius + finger_radius_m - 0.002));
}

}  // namespace graspsim::contact::sphere_bench
