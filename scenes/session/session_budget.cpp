// What a scene will cost, from its description alone, checked before compile_session builds
// anything: the recording's memory (every tick is held in memory) and the triangles contact
// touches (each takes its share of the BVHs; 10,000 spheres asked 5.7 GB). A scene past a limit
// is refused naming the limit and the estimate, not ended by bad_alloc or the OOM killer.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "contact/primitive_meshes.hpp"
#include "contact/sim_bridge.hpp"
#include "haptics/numbers.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/format/quantities.hpp"
#include "scenes/session/session.hpp"

namespace graspsim::scenes {
namespace {

std::string mib(double bytes) { return haptics::format_number(std::round(bytes / (1 << 20))) + " MiB"; }

// The triangles contact tessellates a round body with: the rule of contact_settings_from_sim
// (the scene's tessellation error, or kMaxRelativeRadialError of the radius), one tessellation per distinct
// size, kept only as its count.
class RoundTriangles {
 public:
  explicit RoundTriangles(double radial_error_m) : radial_error_m_(radial_error_m) {}
  double of(double radius_m, double half_height_m) {
    const auto key = std::make_pair(radius_m, half_height_m);
    if (const auto it = counts_.find(key); it != counts_.end()) return it->second;
    const double error_m = std::max(radial_error_m_, contact::kMaxRelativeRadialError * radius_m);
    const contact::TriangleMesh mesh = half_height_m > 0.0 ? contact::capsule_surface_mesh(radius_m, half_height_m, error_m)
                                                           : contact::sphere_surface_mesh(radius_m, error_m);
    return counts_[key] = static_cast<double>(mesh.triangles.size());
  }

 private:
  double radial_error_m_;  // the scene's tessellation_error_m
  std::map<std::pair<double, double>, double> counts_;
};

// A convex hull of n points has at most 2n - 4 triangles (Euler's formula).
double hull_triangles(std::size_t points) { return 2.0 * static_cast<double>(points) - 4.0; }

double shape_triangles(const SceneShape& shape, RoundTriangles& round) {
  if (const auto* s = std::get_if<SphereShape>(&shape)) return round.of(s->radius_m, 0.0);
  if (const auto* c = std::get_if<CapsuleShape>(&shape)) return round.of(c->radius_m, c->half_height_m);
  if (const auto* h = std::get_if<HullShape>(&shape)) return hull_triangles(h->points_m.size());
  if (const auto* m = std::get_if<MeshShape>(&shape)) return static_cast<double>(m->triangles.size());
  return 12.0;  // a box, or a plane's slab
}

}  // namespace

double recording_bytes(const SceneDescription& scene) {
  const double ticks = std::round(scene.duration_s / scene.time_step_s) + 1.0;
  return ticks * static_cast<double>(recording_columns(scene)) * static_cast<double>(sizeof(double));
}

std::size_t recording_columns(const SceneDescription& scene) {
  return 1 + scene.fingers.size() * kFingerQuantities.size() + scene.objects.size() * kObjectQuantities.size() +
         scene.outputs.contacts.size() * kContactQuantities.size();
}

void check_scene_cost(const SceneDescription& scene) {
  const double bytes = recording_bytes(scene);
  if (!(bytes <= static_cast<double>(kMaxRecordingBytes))) {
    const double ticks = std::round(scene.duration_s / scene.time_step_s) + 1.0;
    throw SceneError(scene.file + ": the run's recording would take " + mib(bytes) + " (" + haptics::format_number(ticks) +
                     " ticks x " + std::to_string(recording_columns(scene)) + " columns of 8 bytes), more than the limit of " +
                     mib(static_cast<double>(kMaxRecordingBytes)) + ": shorten duration_s, lengthen time_step_s or use fewer objects");
  }
  RoundTriangles round(scene.simulation.tessellation_error_m);
  double triangles = 0.0;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    triangles += shape_triangles(scene.objects[i].shape, round);
    if (triangles > static_cast<double>(kMaxContactTriangles)) {
      throw SceneError(scene.file + ": contact would touch more than " + std::to_string(kMaxContactTriangles) +
                       " triangles (the limit) by /objects/" + std::to_string(i) + " of " + std::to_string(scene.objects.size()) +
                       " (" + haptics::format_number(triangles) + " so far; a sphere or capsule is tessellated to the scene's tessellation_error_m, default 0.01 mm): " +
                       "use fewer round objects or meshes of fewer triangles");
    }
  }
}

}  // namespace graspsim::scenes
