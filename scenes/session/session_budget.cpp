// What a scene will cost, from its description alone, checked before anything is built: the
// triangles contact touches (each takes its share of the BVHs; 10,000 spheres asked 5.7 GB),
// checked by compile_session, and the disk the streamed recording takes (row file and
// forces.csv), checked by run_scene against the free space of their folders. A scene past a
// limit is refused naming the limit and the estimate, not ended by bad_alloc, the OOM killer or
// a full disk an hour into a session.
#include <sys/stat.h>
#include <sys/statvfs.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <utility>

#include "contact/primitive_meshes.hpp"
#include "contact/sim_bridge.hpp"
#include "haptics/numbers.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/format/quantities.hpp"
#include "scenes/session/recording_stream.hpp"
#include "scenes/session/session.hpp"

namespace graspsim::scenes {
namespace {

std::string mib(double bytes) { return haptics::format_number(std::round(bytes / (1 << 20))) + " MiB"; }

// The triangles contact tessellates a round body with: the rule of contact_settings_from_sim
// (the scene's tessellation error, or kMaxRelativeRadialError of the radius), one tessellation per distinct
// size, kept only as its count.
// contact_settings_from_sim's tessellation of a sphere or capsule (its default): contact and sim
// touch the exact surface, but the mesh is still built, for the body's bounds
constexpr double kRoundMeshErrorM = 1e-5;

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
  double radial_error_m_;
  std::map<std::pair<double, double>, double> counts_;
};

// A convex hull of n points has at most 2n - 4 triangles (Euler's formula).
double hull_triangles(std::size_t points) { return 2.0 * static_cast<double>(points) - 4.0; }

// Free bytes for an unprivileged writer in `dir`, and its device; false when it cannot be asked.
bool free_bytes(const std::string& dir, double& bytes, dev_t& device) {
  struct statvfs fs {};
  struct stat st {};
  if (::statvfs(dir.c_str(), &fs) != 0 || ::stat(dir.c_str(), &st) != 0) return false;
  bytes = static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize);
  device = st.st_dev;
  return true;
}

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
  const std::size_t segments = scene.hand && scene.hand->whole_hand_contact ? kRecordedSegments : 0;
  return 1 + scene.fingers.size() * kFingerQuantities.size() + scene.objects.size() * kObjectQuantities.size() +
         scene.outputs.contacts.size() * kContactQuantities.size() + scene.outputs.grasp_quality.size() * kGraspQuantities.size() +
         segments * kSegmentQuantities.size() + (segments > 0 ? scene.objects.size() * kHandObjectQuantities.size() : 0);
}

double forces_csv_bytes(const SceneDescription& scene, int every) {
  const double ticks = std::round(scene.duration_s / scene.time_step_s) + 1.0;
  std::size_t longest_name = 0;
  for (const SceneObject& o : scene.objects) longest_name = std::max(longest_name, o.name.size());
  const double per_number = static_cast<double>(std::max(kCsvNumberBytes, longest_name + 1));
  const double header = 64.0 * static_cast<double>(recording_columns(scene));
  return header + std::ceil(ticks / std::max(1, every)) * static_cast<double>(recording_columns(scene)) * per_number;
}

void check_recording_space(const SceneDescription& scene, const StreamFiles& files) {
  std::string rows_dir = files.rows_dir;
  if (rows_dir.empty()) {
    const char* tmp = std::getenv("TMPDIR");
    rows_dir = tmp != nullptr && *tmp != '\0' ? tmp : "/tmp";
  }
  const double rows = recording_bytes(scene);
  const double csv = files.csv_path.empty() ? 0.0 : forces_csv_bytes(scene, files.every);
  double free_rows = 0.0, free_csv = 0.0;
  dev_t rows_dev = 0, csv_dev = 0;
  const bool rows_known = free_bytes(rows_dir, free_rows, rows_dev);
  std::string csv_dir = files.csv_path.empty() ? "" : std::filesystem::path(files.csv_path).parent_path().string();
  if (!files.csv_path.empty() && csv_dir.empty()) csv_dir = ".";
  const bool csv_known = !files.csv_path.empty() && free_bytes(csv_dir, free_csv, csv_dev);
  const bool one_disk = rows_known && csv_known && rows_dev == csv_dev;
  const double ticks = std::round(scene.duration_s / scene.time_step_s) + 1.0;
  std::string estimate = "(";  // built piece by piece: GCC 12 sees a false overlap in one long sum
  estimate += haptics::format_number(ticks);
  estimate += " ticks x " + std::to_string(recording_columns(scene)) + " columns: ";
  estimate += mib(rows) + " of 8-byte rows";
  if (!files.csv_path.empty()) {
    estimate += " and up to " + mib(csv);
    estimate += " of forces.csv, every " + std::to_string(std::max(1, files.every)) + " tick(s)";
  }
  estimate += ")";
  const auto refuse = [&](double bytes, double free, const std::string& dir) {
    std::string m = scene.file;
    m += ": the run's recording would take " + mib(bytes);
    m += " on disk " + estimate;
    m += ", more than the " + mib(free);
    m += " free in '" + dir + "': free space there, shorten the run (duration_s, --duration)";
    if (!files.csv_path.empty()) m += " or write fewer rows to forces.csv (--log-every)";
    throw SceneError(m);
  };
  if (one_disk) {
    if (!(rows + csv <= free_rows)) refuse(rows + csv, free_rows, rows_dir);
    return;
  }
  if (rows_known && !(rows <= free_rows)) refuse(rows, free_rows, rows_dir);
  if (csv_known && !(csv <= free_csv)) refuse(csv, free_csv, csv_dir);
}

void check_scene_cost(const SceneDescription& scene) {
  RoundTriangles round(kRoundMeshErrorM);
  double triangles = 0.0;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    triangles += shape_triangles(scene.objects[i].shape, round);
    if (triangles > static_cast<double>(kMaxContactTriangles)) {
      throw SceneError(scene.file + ": contact would touch more than " + std::to_string(kMaxContactTriangles) +
                       " triangles (the limit) by /objects/" + std::to_string(i) + " of " + std::to_string(scene.objects.size()) +
                       " (" + haptics::format_number(triangles) + " so far; a sphere or capsule is tessellated to 0.01 mm for its bounds): " +
                       "use fewer round objects or meshes of fewer triangles");
    }
  }
}

}  // namespace graspsim::scenes
