// Building the proximity model: per mesh an Embree BVH, a gather hierarchy, a bounding sphere
// and whether it is closed (proximity.hpp).
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "contact/proximity_detail.hpp"

namespace graspsim::contact {
namespace {

void check_device(RTCDevice device, const char* what) {
  const RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE) {
    throw std::runtime_error(std::string("contact: Embree failed while ") + what + " (error " +
                             std::to_string(static_cast<int>(err)) + ")");
  }
}

}  // namespace

ProximityModel::ProximityModel(std::vector<TriangleMesh> meshes, std::vector<std::uint32_t> body_mesh)
    : meshes_(std::move(meshes)), body_mesh_(std::move(body_mesh)), bvhs_(std::make_unique<MeshBvhs>()) {
  for (std::size_t m = 0; m < meshes_.size(); ++m) validate_mesh(meshes_[m], "contact mesh " + std::to_string(m));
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
    bvhs_->bound_centre.push_back(centre);
    bvhs_->bound_radius_m.push_back(radius);
    bvhs_->closed.push_back(closed_surface(mesh) ? 1 : 0);  // mesh.cpp
    bvhs_->convex.push_back(convex_surface(mesh) ? 1 : 0);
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
