#pragma once
// The proximity world: per mesh, built once (ProximityModel) and shared by every body using it,
// an Embree 3 BVH (segment casts, closest points) and a gather hierarchy built by Embree's
// builder with tighter bounds (gathers and sphere casts; surface_bvh.hpp says why); a top level
// over the bodies at this tick's poses (ProximityScene).
//
// The top level is ours, not an Embree instance scene: Embree 3.13's rtcCommitScene allocates
// on the heap at every commit (a std::string in its builder),
// which the 1 kHz tick must not do, and a grasp scene has tens of bodies, for which a list of
// bounding spheres tested in double is cheaper than rebuilding a top-level BVH. Queries are
// carried into each body's frame in double, so single precision only ever sees body-local
// coordinates. Every answer is decided in double from the mesh (triangle_queries.hpp), and ties
// are broken by (body, triangle) id, so answers do not depend on the order of a walk or on what
// the per-proxy caches hold.
//
// Files: proximity_model.cpp builds the model, proximity_cache.* keeps the per-proxy caches,
// proximity_scene.cpp the poses, proximity_queries.cpp answers the queries.
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "contact/mesh.hpp"
#include "contact/pose.hpp"
#include "contact/round_surface.hpp"

namespace graspsim::contact {

/// No body: a proxy touching nothing, a query over every body.
inline constexpr std::uint32_t kNoBody = 0xffffffffu;
/// A body without a mesh: it cannot be touched.
inline constexpr std::uint32_t kNoMesh = 0xffffffffu;
/// Query without a frontier cache (see ProximityScene).
inline constexpr std::size_t kNoCache = static_cast<std::size_t>(-1);

/// A triangle of a body, with a distance that depends on the query. A body felt on its round
/// surface (ProximityModel::round_surface) has one element, triangle 0: the surface itself, its
/// distance signed (negative inside the solid).
struct Candidate {
  std::uint32_t body = kNoBody;  ///< the body
  std::uint32_t triangle = 0;    ///< index into its mesh's triangles
  double distance_m = 0.0;       ///< from the query
};

/// What a cast hit: the fraction of the motion, the body and triangle, the world contact point
/// and the unit normal pointing from the surface towards the caster.
struct CastHit {
  double fraction = -1.0;        ///< of the motion, in [0, 1]; negative: no hit
  std::uint32_t body = kNoBody;  ///< the body hit
  std::uint32_t triangle = 0;    ///< the triangle hit
  glm::dvec3 point_m{0.0};       ///< the contact point (world)
  glm::dvec3 normal{0.0};        ///< unit, from the surface towards the caster
  /// Whether anything was hit.
  bool hit() const { return fraction >= 0.0; }
};

/// A sphere of radius_m swept from start_m to end_m (world), for ProximityScene::sphere_cast.
struct SphereCast {
  glm::dvec3 start_m{0.0};  ///< the centre at the start (world)
  glm::dvec3 end_m{0.0};    ///< the centre at the end (world)
  /// A negative or NaN radius hits nothing.
  double radius_m = 0.0;
  /// The querying proxy's caches (see ProximityScene), or kNoCache.
  std::size_t cache = kNoCache;
  /// > 0 (with a cache): the cast also keeps every triangle within keep_m of where it stops, and
  /// the next point gather of the same cache at that point (poses unchanged, reach at most keep_m)
  /// is answered from them, with the same result as a fresh one.
  double keep_m = 0.0;
  /// > 0: where the caller expects the hit (a proxy dropping back onto the surface it lifted
  /// off): that much of the motion is searched first, the rest only if nothing is hit there. The
  /// answer is the same either way; a good guess makes a long motion cheap.
  double first_window_m = 0.0;
  /// != kNoBody: only that body is swept (a motion relative to one body).
  std::uint32_t only_body = kNoBody;
};

struct BodyCache;  // proximity_cache.hpp
struct MeshBvhs;   // proximity_detail.hpp
class SurfaceBvh;  // surface_bvh.hpp

/// Constant part: the meshes and their bottom-level BVHs. Build at scene-load time.
class ProximityModel {
 public:
  /// meshes: the distinct meshes; body_mesh[b]: index into meshes of body b's mesh, or kNoMesh
  /// for a body that cannot be touched. round_surfaces[m], where it exists (radius > 0; the list
  /// may be shorter than meshes): the exact sphere or capsule mesh m tessellates, which every
  /// query then answers from instead of the triangles. Throws std::invalid_argument on a bad mesh,
  /// index or round surface (one that mesh m does not tessellate within a quarter of its radius).
  ProximityModel(std::vector<TriangleMesh> meshes, std::vector<std::uint32_t> body_mesh,
                 std::vector<RoundSurface> round_surfaces = {});
  ~ProximityModel();
  ProximityModel(const ProximityModel&) = delete;
  ProximityModel& operator=(const ProximityModel&) = delete;

  /// How many bodies the model has (touchable or not).
  std::size_t body_count() const { return body_mesh_.size(); }
  /// The mesh of a body (body frame), or nullptr if it has none or the id is out of range.
  const TriangleMesh* body_mesh(std::uint32_t body) const;
  /// The exact round surface a body is felt on, or nullptr where its triangles are the surface.
  const RoundSurface* round_surface(std::uint32_t body) const {
    const std::uint32_t m = body_mesh_[body];
    return m != kNoMesh && round_[m].exists() ? &round_[m] : nullptr;
  }
  /// Index of a body's mesh, or kNoMesh.
  std::uint32_t mesh_index_of(std::uint32_t body) const { return body_mesh_[body]; }
  /// The corners of a triangle of body's mesh, in the body frame.
  void triangle_in_body(std::uint32_t body, std::uint32_t triangle, glm::dvec3& a, glm::dvec3& b,
                        glm::dvec3& c) const {
    const TriangleMesh& mesh = meshes_[body_mesh_[body]];
    const auto& tri = mesh.triangles[triangle];
    a = mesh.vertices_m[tri[0]];
    b = mesh.vertices_m[tri[1]];
    c = mesh.vertices_m[tri[2]];
  }

  /// Whether mesh m is a closed, consistently oriented surface (every edge shared by two
  /// triangles, once each way): only such a mesh has an inside (ProximityScene::inside_body).
  bool closed(std::uint32_t mesh) const;
  /// Whether mesh m bounds a convex body (convex_surface): no proxy rests in a crease of it.
  bool convex(std::uint32_t mesh) const;

  /// The gather hierarchy of mesh m (surface_bvh.hpp; for tests and diagnostics).
  const SurfaceBvh& gather_hierarchy(std::uint32_t mesh) const;

 private:
  friend class ProximityScene;  // its queries walk the BVHs
  const MeshBvhs& bvhs() const { return *bvhs_; }
  std::vector<TriangleMesh> meshes_;
  std::vector<std::uint32_t> body_mesh_;
  std::vector<RoundSurface> round_;  // per mesh; radius 0 where the triangles are the surface
  std::unique_ptr<MeshBvhs> bvhs_;
};

/// Mutable part: the body poses (the top level), the per-proxy caches and the query scratch.
/// Sized at construction. A copy shares the model and copies the poses and caches; its scratch is
/// empty (gathered() holds nothing until its next gather).
class ProximityScene {
 public:
  /// candidate_capacity bounds one gather; a gather that would exceed it is split. caches: how
  /// many querying proxies keep a frontier per body (queries name theirs with `cache`): a proxy's
  /// queries near its last ones then skip the hierarchy's upper levels. Answers are the same
  /// with or without a cache.
  explicit ProximityScene(const ProximityModel& model, std::size_t candidate_capacity = 1u << 14,
                          std::size_t caches = 0);
  ~ProximityScene();
  /// Allocates the copy's buffers.
  ProximityScene(const ProximityScene& other);
  /// Allocates nothing when both scenes were made for the same model and sizes.
  ProximityScene& operator=(const ProximityScene& other);
  ProximityScene(ProximityScene&&) noexcept;
  ProximityScene& operator=(ProximityScene&&) noexcept;

  /// Moves every body to its pose, its quaternion normalised (pose() returns the unit one); the
  /// meshes' BVHs never change. poses.size() must equal the model's body count. Allocates nothing.
  void set_poses(std::span<const BodyPose> poses);
  /// A body's pose as set_poses() left it.
  const BodyPose& pose(std::uint32_t body) const { return poses_[body]; }

  /// Every triangle within radius_m of the segment [a, b] (exact, double), sorted by
  /// (body, triangle), into the scene's scratch; returns false if it did not fit.
  bool gather(const glm::dvec3& a, const glm::dvec3& b, double radius_m, std::size_t cache = kNoCache);
  /// What the last gather found (valid until the next query).
  std::span<const Candidate> gathered() const { return {candidates_.data(), candidate_count_}; }

  /// First hit of the segment from start to end (two-sided triangles).
  CastHit segment_cast(const glm::dvec3& start, const glm::dvec3& end);

  /// First contact of the swept sphere q. A sphere already touching a triangle hits it at
  /// fraction 0 only if the motion approaches it. Allocates nothing, whatever the length of the
  /// motion.
  CastHit sphere_cast(const SphereCast& q);

  /// Whether a proxy could start at the world point p: of the bodies whose surface comes within
  /// clearance_m of p or within the float rounding of the inside test (the body's float margin,
  /// about 1e-7 m for a 10 cm body near its origin), the nearest; else the lowest-numbered body
  /// whose closed mesh holds p inside (by the parity of three rays' crossings); else kNoBody.
  /// Allocates nothing.
  std::uint32_t inside_body(const glm::dvec3& p, double clearance_m = 0.0);

  /// Closest surface point to p within max_distance_m (fraction 0 in the result, distance in
  /// point_m - p); no hit if nothing is that close. only_body != kNoBody: that body only.
  CastHit closest_point(const glm::dvec3& p, double max_distance_m, std::uint32_t only_body = kNoBody);

  /// The model the scene was made for.
  const ProximityModel& model() const { return *model_; }

  /// The scene's state as bytes (contact_state_bytes.cpp): the poses, their rotations and the
  /// per-proxy caches, appended to `out`; read_bytes() puts them into a scene of a model with as
  /// many bodies and caches (the caller has checked that byte_size() bytes are there).
  std::size_t byte_size() const;
  void append_bytes(std::vector<std::uint8_t>& out) const;
  void read_bytes(const std::uint8_t* bytes);

  /// How the queries of one cache were answered, for diagnostics and tests: from a neighbourhood
  /// (a list of the triangles about the proxy, proximity_cache.hpp), by a walk of the hierarchy,
  /// and how often a neighbourhood was built. Zero for a query without a cache.
  struct CacheStats {
    std::uint64_t served = 0, walks = 0, builds = 0;  ///< queries served, walks, builds
  };
  /// The sums over every body of cache `cache`.
  CacheStats cache_stats(std::size_t cache) const;

 private:
  struct Impl;  // proximity_detail.hpp
  BodyCache* cache_of(std::size_t cache, std::uint32_t body);
  const ProximityModel* model_;  // shared: a copy of the scene uses the same one
  std::unique_ptr<Impl> impl_;
  std::vector<BodyPose> poses_;
  std::vector<Candidate> candidates_;
  std::size_t candidate_count_ = 0;
};

}  // namespace graspsim::contact
