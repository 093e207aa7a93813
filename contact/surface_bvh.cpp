#include "contact/surface_bvh.hpp"

#include <embree3/rtcore.h>

#include <limits>
#include <stdexcept>
#include <string>

namespace graspsim::contact {
namespace {

// What Embree's builder hands back, in memory its thread-local allocators own; flattened into
// SurfaceBvh::nodes_ and released.
struct BuildNode {
  bool leaf = false;
  BuildNode* child[2] = {nullptr, nullptr};
  unsigned count = 0;
  unsigned ids[SurfaceBvh::kMaxLeafSize] = {};
};

void* create_node(RTCThreadLocalAllocator alloc, unsigned int child_count, void*) {
  if (child_count != 2) return nullptr;  // maxBranchingFactor is 2
  return new (rtcThreadLocalAlloc(alloc, sizeof(BuildNode), alignof(BuildNode))) BuildNode{};
}

void set_children(void* node, void** children, unsigned int count, void*) {
  auto* n = static_cast<BuildNode*>(node);
  for (unsigned i = 0; i < count && i < 2; ++i) n->child[i] = static_cast<BuildNode*>(children[i]);
}

void set_bounds(void*, const RTCBounds**, unsigned int, void*) {}  // ours are computed in double

void* create_leaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, size_t count, void*) {
  auto* n = new (rtcThreadLocalAlloc(alloc, sizeof(BuildNode), alignof(BuildNode))) BuildNode{};
  n->leaf = true;
  n->count = static_cast<unsigned>(std::min<size_t>(count, SurfaceBvh::kMaxLeafSize));
  for (unsigned i = 0; i < n->count; ++i) n->ids[i] = prims[i].primID;
  return n;
}

// A relative hair on every bound, so that rounding never makes a bound too small.
double widen(double x, double scale) { return x * (1.0 + 1e-12) + 1e-15 + 1e-14 * scale; }

}  // namespace

SurfaceBvh::SurfaceBvh(RTCDeviceTy* device, const TriangleMesh& mesh) {
  const std::size_t n_tri = mesh.triangles.size();
  std::vector<RTCBuildPrimitive> prims(n_tri);
  for (std::size_t t = 0; t < n_tri; ++t) {
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (int k = 0; k < 3; ++k) {
      lo = glm::min(lo, mesh.vertices_m[mesh.triangles[t][k]]);
      hi = glm::max(hi, mesh.vertices_m[mesh.triangles[t][k]]);
    }
    // the builder only partitions by these boxes; rounding them to float moves no bound of ours
    prims[t] = RTCBuildPrimitive{static_cast<float>(lo.x), static_cast<float>(lo.y), static_cast<float>(lo.z), 0,
                                 static_cast<float>(hi.x), static_cast<float>(hi.y), static_cast<float>(hi.z),
                                 static_cast<unsigned>(t)};
  }
  RTCBVH bvh = rtcNewBVH(device);
  RTCBuildArguments args = rtcDefaultBuildArguments();
  args.buildQuality = RTC_BUILD_QUALITY_MEDIUM;  // binned SAH, no spatial splits: each triangle in one leaf
  args.maxBranchingFactor = 2;
  args.maxDepth = kMaxDepth;
  args.minLeafSize = 1;
  args.maxLeafSize = kMaxLeafSize;
  args.bvh = bvh;
  args.primitives = prims.data();
  args.primitiveCount = n_tri;
  args.primitiveArrayCapacity = n_tri;
  args.createNode = create_node;
  args.setNodeChildren = set_children;
  args.setNodeBounds = set_bounds;
  args.createLeaf = create_leaf;
  const auto* root = static_cast<const BuildNode*>(rtcBuildBVH(&args));
  if (root == nullptr || rtcGetDeviceError(device) != RTC_ERROR_NONE) {
    rtcReleaseBVH(bvh);
    throw std::runtime_error("contact: Embree failed to build a gather hierarchy over " + std::to_string(n_tri) +
                             " triangles");
  }

  // flatten depth first: the first child follows its parent and a subtree's slots are contiguous
  nodes_.reserve(2 * n_tri);
  triangle_.reserve(n_tri);
  std::vector<std::array<std::uint32_t, 2>> range;  // per node: its slots [begin, end)
  range.reserve(2 * n_tri);
  struct Flatten {
    SurfaceBvh& self;
    std::vector<std::array<std::uint32_t, 2>>& range;
    bool ok = true;
    std::uint32_t operator()(const BuildNode* b, unsigned depth) {
      const auto index = static_cast<std::uint32_t>(self.nodes_.size());
      self.nodes_.emplace_back();
      range.push_back({0, 0});
      self.depth_ = std::max(self.depth_, depth);
      if (b == nullptr || depth > kMaxDepth) {
        ok = false;
        return index;
      }
      if (b->leaf) {
        // the order inside a leaf may depend on the build's threads: sort it
        const unsigned count = std::min(b->count, kMaxLeafSize);
        std::array<unsigned, kMaxLeafSize> ids{};
        std::copy(b->ids, b->ids + count, ids.begin());
        for (unsigned i = 1; i < count; ++i) {  // insertion sort of at most kMaxLeafSize ids
          for (unsigned j = i; j > 0 && ids[j - 1] > ids[j]; --j) std::swap(ids[j - 1], ids[j]);
        }
        const auto first = static_cast<std::uint32_t>(self.triangle_.size());
        for (unsigned i = 0; i < count; ++i) self.triangle_.push_back(ids[i]);
        self.nodes_[index].first = first;
        self.nodes_[index].count = count;
        range[index] = {first, first + count};
        return index;
      }
      const std::uint32_t left = (*this)(b->child[0], depth + 1);
      const std::uint32_t right = (*this)(b->child[1], depth + 1);
      self.nodes_[index].first = right;
      self.nodes_[index].count = 0;
      range[index] = {range[left][0], range[right][1]};
      return index;
    }
  };
  Flatten flatten{*this, range};
  flatten(root, 1);
  rtcReleaseBVH(bvh);
  if (!flatten.ok || triangle_.size() != n_tri) {
    throw std::runtime_error("contact: the gather hierarchy over " + std::to_string(n_tri) + " triangles came out " +
                             (depth_ > kMaxDepth ? "deeper than " + std::to_string(kMaxDepth) + " levels"
                                                 : std::string("incomplete")));
  }

  // each triangle's own disc: its plane and its bounding radius about the centroid
  const auto vertex = [&](std::uint32_t slot, int k) -> const glm::dvec3& {
    return mesh.vertices_m[mesh.triangles[triangle_[slot]][k]];
  };
  triangle_disc_.resize(n_tri);
  double scale = 0.0;
  for (const glm::dvec3& v : mesh.vertices_m) scale = std::max({scale, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  for (std::uint32_t s = 0; s < n_tri; ++s) {
    const glm::dvec3 &a = vertex(s, 0), &b = vertex(s, 1), &c = vertex(s, 2);
    DiscBound& d = triangle_disc_[s];
    d.centre = (a + b + c) / 3.0;
    d.radius_m = widen(std::max({glm::length(a - d.centre), glm::length(b - d.centre), glm::length(c - d.centre)}), scale);
    const glm::dvec3 cr = glm::cross(b - a, c - a);
    const double len = glm::length(cr);
    // the computed plane of a sliver is off by rounding over its sine, so the slab is as thick as
    // its vertices are off it (a degenerate triangle keeps its bounding sphere)
    if (len > 0.0 && std::isfinite(len)) {
      d.normal = cr / len;
      const double off = std::max({std::abs(glm::dot(a - d.centre, d.normal)), std::abs(glm::dot(b - d.centre, d.normal)),
                                   std::abs(glm::dot(c - d.centre, d.normal))});
      d.half_thickness_m = widen(off, scale);
    }
  }

  // each node's box and disc slab, from the vertices of its slots
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    Node& node = nodes_[i];
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    glm::dvec3 normal_sum(0.0);
    double area_sum = 0.0;
    for (std::uint32_t s = range[i][0]; s < range[i][1]; ++s) {
      for (int k = 0; k < 3; ++k) {
        lo = glm::min(lo, vertex(s, k));
        hi = glm::max(hi, vertex(s, k));
      }
      const glm::dvec3 cr = glm::cross(vertex(s, 1) - vertex(s, 0), vertex(s, 2) - vertex(s, 0));
      normal_sum += cr;
      area_sum += glm::length(cr);
    }
    node.lo = lo;
    node.hi = hi;
    node.size = range[i][1] - range[i][0];
    DiscBound& d = node.disc;
    d.centre = (lo + hi) * 0.5;
    const double mean = glm::length(normal_sum);
    // a patch whose normals do not roughly agree (a closed part, a sharp fold) gets a sphere
    d.normal = mean > 0.5 * area_sum && mean > 0.0 ? normal_sum / mean : glm::dvec3(0.0);
    double h = 0.0, r2 = 0.0;
    for (std::uint32_t s = range[i][0]; s < range[i][1]; ++s) {
      for (int k = 0; k < 3; ++k) {
        const glm::dvec3 u = vertex(s, k) - d.centre;
        const double eta = glm::dot(u, d.normal);
        const glm::dvec3 w = u - d.normal * eta;
        h = std::max(h, std::abs(eta));
        r2 = std::max(r2, glm::dot(w, w));
      }
    }
    // a triangle lies in its vertices' hull, and the slab (with its disc) is convex
    d.half_thickness_m = widen(h, scale);
    d.radius_m = widen(std::sqrt(r2), scale);
  }
}

}  // namespace graspsim::contact
