// Mass properties of a union of convex parts, counting each overlap once. Part i contributes
// what lies outside parts 0..i-1: a convex piece minus a convex part Q is the disjoint union of
// the slices outside each of Q's face planes in turn (each slice a convex piece clipped by
// planes), and the slices are subtracted from the next parts the same way. Parts that only
// touch (a shared face) cost one clip each; parts apart cost a box test. Build time only.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/mass_properties.hpp"
#include "sim/math.hpp"
#include "sim/shape_mesh.hpp"

namespace graspsim::sim {
namespace {

// A convex polyhedron as its faces, each a polygon counter-clockwise seen from outside.
using Piece = std::vector<std::vector<glm::dvec3>>;

struct Plane {
  glm::dvec3 normal;
  double offset;  // dot(normal, x) = offset
};

// The part of `piece` with dot(n, x) <= d. Vertices within eps of the plane count as on it, so a
// piece that only touches the plane is kept whole or dropped whole, not cut into a sliver.
Piece clip(const Piece& piece, const Plane& plane, double eps) {
  double lowest = INFINITY, highest = -INFINITY;
  for (const auto& face : piece)
    for (const glm::dvec3& v : face) {
      const double d = glm::dot(plane.normal, v) - plane.offset;
      lowest = std::min(lowest, d), highest = std::max(highest, d);
    }
  if (highest <= eps) return piece;
  if (lowest >= -eps) return {};
  Piece out;
  std::vector<glm::dvec3> cut;  // where the faces cross the plane: the new face's corners
  for (const auto& face : piece) {
    std::vector<glm::dvec3> kept;
    for (std::size_t i = 0; i < face.size(); ++i) {
      const glm::dvec3& p = face[i];
      const glm::dvec3& q = face[(i + 1) % face.size()];
      const double dp = glm::dot(plane.normal, p) - plane.offset, dq = glm::dot(plane.normal, q) - plane.offset;
      if (dp <= 0.0) kept.push_back(p);
      if (std::abs(dp) <= eps) cut.push_back(p);
      if ((dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0)) {
        const glm::dvec3 x = p + dp / (dp - dq) * (q - p);
        kept.push_back(x);
        cut.push_back(x);
      }
    }
    if (kept.size() >= 3) out.push_back(std::move(kept));
  }
  // the cap: the cut points around their centre, counter-clockwise about the plane's normal
  glm::dvec3 centre(0.0);
  for (const glm::dvec3& x : cut) centre += x;
  centre /= static_cast<double>(std::max<std::size_t>(cut.size(), 1));
  glm::dvec3 t1, t2;
  tangent_basis(plane.normal, t1, t2);
  if (glm::dot(glm::cross(t1, t2), plane.normal) < 0.0) std::swap(t1, t2);
  auto angle = [&](const glm::dvec3& x) { return std::atan2(glm::dot(x - centre, t2), glm::dot(x - centre, t1)); };
  std::sort(cut.begin(), cut.end(), [&](const glm::dvec3& a, const glm::dvec3& b) { return angle(a) < angle(b); });
  std::vector<glm::dvec3> cap;
  for (const glm::dvec3& x : cut)
    if (cap.empty() || glm::length(x - cap.back()) > eps) cap.push_back(x);
  while (cap.size() > 1 && glm::length(cap.front() - cap.back()) <= eps) cap.pop_back();
  if (cap.size() >= 3) out.push_back(std::move(cap));
  return out;
}

// Fan triangles of every face, for mesh_mass_properties (which needs only a closed surface).
TriangleMesh triangles(const Piece& piece) {
  TriangleMesh m;
  for (const auto& face : piece) {
    const auto first = static_cast<std::uint32_t>(m.vertices_m.size());
    m.vertices_m.insert(m.vertices_m.end(), face.begin(), face.end());
    for (std::uint32_t k = 1; k + 1 < face.size(); ++k) m.triangles.push_back({first, first + k, first + k + 1});
  }
  return m;
}

void bounds(const Piece& piece, glm::dvec3& lo, glm::dvec3& hi) {
  lo = glm::dvec3(INFINITY), hi = glm::dvec3(-INFINITY);
  for (const auto& face : piece)
    for (const glm::dvec3& v : face) lo = glm::min(lo, v), hi = glm::max(hi, v);
}

struct Convex {
  std::vector<Plane> planes;
  glm::dvec3 lo, hi;
};

// piece minus q, appended to out as disjoint convex pieces; `clips` counts the work
void subtract(const Piece& piece, const Convex& q, double eps, std::vector<Piece>& out, std::size_t& clips) {
  glm::dvec3 lo, hi;
  bounds(piece, lo, hi);
  if (glm::any(glm::greaterThan(lo, q.hi - eps)) || glm::any(glm::lessThan(hi, q.lo + eps))) {
    out.push_back(piece);
    return;
  }
  Piece inside = piece;
  for (const Plane& p : q.planes) {
    clips += 2;
    Piece outside = clip(inside, Plane{-p.normal, -p.offset}, eps);
    if (!outside.empty()) out.push_back(std::move(outside));
    inside = clip(inside, p, eps);
    if (inside.empty()) return;
  }
}

}  // namespace

MassProperties union_mass_properties(const std::vector<TriangleMesh>& parts) {
  double size = 0.0;
  for (const TriangleMesh& m : parts)
    for (const glm::dvec3& v : m.vertices_m) size = std::max(size, glm::length(v));
  const double eps = 1e-12 * std::max(size, 1e-300);
  std::vector<Piece> pieces;
  std::vector<Convex> done;
  std::size_t clips = 0;
  for (std::size_t index = 0; index < parts.size(); ++index) {
    const TriangleMesh& m = parts[index];
    Piece part;
    for (const auto& t : m.triangles) part.push_back({m.vertices_m[t[0]], m.vertices_m[t[1]], m.vertices_m[t[2]]});
    std::vector<Piece> left{part}, next;
    for (const Convex& q : done) {
      next.clear();
      for (const Piece& p : left) subtract(p, q, eps, next, clips);
      std::swap(left, next);
      // parts that overlap many others multiply the slices (each cut of a piece by a part can
      // leave one slice per face): refuse before the work runs away, rather than after hours
      if (clips > kMaxUnionClips) {
        throw std::invalid_argument("the union of the convex parts needs more than " + std::to_string(kMaxUnionClips) +
                                    " polygon clips (" + std::to_string(clips) + " by part " + std::to_string(index) + " of " +
                                    std::to_string(parts.size()) + "): give fewer or less overlapping parts");
      }
    }
    pieces.insert(pieces.end(), left.begin(), left.end());
    Convex c;
    for (const ConvexPolytope::Face& f : polytope_from_convex_mesh(m).faces) c.planes.push_back({f.normal, f.offset_m});
    bounds(part, c.lo, c.hi);
    done.push_back(std::move(c));
  }
  // sum the pieces: volumes, first moments, and inertias moved to the common centre
  double volume = 0.0;
  glm::dvec3 moment(0.0);
  std::vector<MassProperties> each;
  for (const Piece& p : pieces) {
    const MassProperties mp = mesh_mass_properties(triangles(p));
    if (!(mp.volume_m3 > 0.0)) continue;  // a sliver of rounding
    each.push_back(mp);
    volume += mp.volume_m3;
    moment += mp.volume_m3 * mp.center_m;
  }
  MassProperties out;
  out.volume_m3 = volume;
  out.center_m = moment / volume;
  for (const MassProperties& mp : each) {
    const glm::dvec3 d = mp.center_m - out.center_m;
    // parallel axis: I + V (|d|^2 Id - d d^T)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        out.inertia_about_center[j][i] +=
            mp.inertia_about_center[j][i] + mp.volume_m3 * ((i == j ? glm::dot(d, d) : 0.0) - d[i] * d[j]);
  }
  return out;
}

}  // namespace graspsim::sim
