// Building the proximity model: per mesh an Embree BVH, a gather hierarchy, a bounding sphere
// and whether it is closed (proximity.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "contact/proximity_detail.hpp"
#include "sim/finite.hpp"

namespace graspsim::contact {
namespace {

void check_device(RTCDevice device, const char* what) {
  const RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE) {
    throw std::runtime_error(std::string("contact: Embree failed while ") + what + " (error " +
                             std::to_string(static_cast<int>(err)) + ")");
  }
}

// A round surface must be the one its mesh tessellates: a mesh put in place of a sphere's
// (settings.meshes[m] replaced, its round surface left) would otherwise be felt as the sphere.
void check_round(const RoundSurface& s, const TriangleMesh& mesh, std::size_t m) {
  if (s.radius_m == 0.0) return;
  const std::string where = "contact: round surface " + std::to_string(m);
  if (!(s.radius_m > 0.0) || !std::isfinite(s.radius_m) || !sim::is_finite(s.a_m) || !sim::is_finite(s.b_m)) {
    throw std::invalid_argument(where + " needs a positive, finite radius and finite ends");
  }
  for (const glm::dvec3& v : mesh.vertices_m) {
    if (std::abs(round_distance(s, v)) > 0.25 * s.radius_m) {
      throw std::invalid_argument(where + " is not the surface contact mesh " + std::to_string(m) +
                                  " tessellates (a vertex lies " + std::to_string(round_distance(s, v)) +
                                  " m off it): clear round_surfaces[" + std::to_string(m) +
                                  "] when replacing a sphere's or capsule's mesh");
    }
  }
}

}  // namespace

ProximityModel::ProximityModel(std::vector<TriangleMesh> meshes, std::vector<std::uint32_t> body_mesh,
                               std::vector<RoundSurface> round_surfaces)
    : meshes_(std::move(meshes)), body_mesh_(std::move(body_mesh)), round_(std::move(round_surfaces)),
      bvhs_(std::make_unique<MeshBvhs>()) {
  for (std::size_t m = 0; m < meshes_.size(); ++m) validate_mesh(meshes_[m], "contact mesh " + std::to_string(m));
  if (round_.size() > meshes_.size()) {
    throw std::invalid_argument("contact: " + std::to_string(round_.size()) + " round surfaces for " +
                                std::to_string(meshes_.size()) + " meshes; give at most one per mesh");
  }
  round_.resize(meshes_.size());
  for (std::size_t m = 0; m < meshes_.size(); ++m) check_round(round_[m], meshes_[m], m);
  for (std::size_t b = 0; b < body_mesh_.size(); ++b) {
    if (body_mesh_[b] != kNoMesh && body_mesh_[b] >= meshes_.size()) {
      throw std::invalid_argument("contact: body " + std::to_string(b) + " names mesh " +
                                  std::to_string(body_mesh_[b]) + " but there are " +
                                  std::to_string(meshes_.size()) + " meshes");
    }
  }
  bvhs_->device = rtcNewDevice("verbose=0");
  if (bvhs_->device == nullptr) throw std::runtime_error("contact: could not create an Embree device");
  for (const TriangleMesh& mesh : meshes_) {
    RTCScene scene = rtcNewScene(bvhs_->device);
    // no spatial splits (HIGH would add them): they help rays, but a point query then visits a
    // split triangle once per leaf it sits in, and the gathers are most of the tick
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
    RTCGeometry geom = rtcNewGeometry(bvhs_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), mesh.vertices_m.size()));
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (std::size_t i = 0; i < mesh.vertices_m.size(); ++i) {
      v[3 * i + 0] = static_cast<float>(mesh.vertices_m[i].x);
      v[3 * i + 1] = static_cast<float>(mesh.vertices_m[i].y);
      v[3 * i + 2] = static_cast<float>(mesh.vertices_m[i].z);
      lo = glm::min(lo, mesh.vertices_m[i]);
      hi = glm::max(hi, mesh.vertices_m[i]);
    }
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), mesh.triangles.size()));
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      for (int k = 0; k < 3; ++k) idx[3 * t + k] = mesh.triangles[t][k];
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene);
    check_device(bvhs_->device, "building a mesh BVH");
    bvhs_->mesh_scenes.push_back(scene);
    const glm::dvec3 centre = (lo + hi) * 0.5;
    double radius = 0.0;
    for (const glm::dvec3& p : mesh.vertices_m) radius = std::max(radius, glm::length(p - centre));
    const RoundSurface& round = round_[bvhs_->bound_centre.size()];
    if (round.exists()) {  // the queries see the round surface alone: bound it, closed and convex
      bvhs_->bound_centre.push_back((round.a_m + round.b_m) * 0.5);
      bvhs_->bound_radius_m.push_back(0.5 * glm::length(round.b_m - round.a_m) + round.radius_m);
    } else {
      bvhs_->bound_centre.push_back(centre);
      bvhs_->bound_radius_m.push_back(radius);
    }
    bvhs_->closed.push_back(round.exists() || closed_surface(mesh) ? 1 : 0);  // mesh.cpp
    bvhs_->convex.push_back(round.exists() || convex_surface(mesh) ? 1 : 0);
    bvhs_->gather_bvh.emplace_back(bvhs_->device, mesh);
  }
}

ProximityModel::~ProximityModel() {
  for (RTCScene s : bvhs_->mesh_scenes) rtcReleaseScene(s);
  if (bvhs_->device != nullptr) rtcReleaseDevice(bvhs_->device);
}

const SurfaceBvh& ProximityModel::gather_hierarchy(std::uint32_t mesh) const { return bvhs_->gather_bvh.at(mesh); }

bool ProximityModel::closed(std::uint32_t mesh) const { return bvhs_->closed.at(mesh) != 0; }

bool ProximityModel::convex(std::uint32_t mesh) const { return bvhs_->convex.at(mesh) != 0; }

const TriangleMesh* ProximityModel::body_mesh(std::uint32_t body) const {
  if (body >= body_mesh_.size() || body_mesh_[body] == kNoMesh) return nullptr;
  return &meshes_[body_mesh_[body]];
}

}  // namespace graspsim::contact
