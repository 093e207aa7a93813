// Polytope pairs. Polytope against sphere or capsule: clip the core segment against the face
// planes (Cyrus & Beck 1978) to tell overlap; when apart, exact closest points; when the
// core overlaps, the face of least penetration. Polytope against polytope: the separating-axis
// test over face normals and Gauss-map-pruned edge pairs, then the incident face clipped
// against the reference face's side planes (Gregorius, GDC 2013 and 2015).
#include <cmath>

#include "sim/closest_points.hpp"
#include "sim/math.hpp"
#include "sim/narrowphase.hpp"

namespace graspsim::sim {
namespace {

using Face = ConvexPolytope::Face;

glm::dvec3 face_vertex(const ConvexPolytope& p, std::span<const glm::dvec3> v, const Face& f, std::uint32_t k) {
  return v[p.face_vertices[f.first + k % f.count]];
}

void add(const NarrowphaseBuffers& buf, std::size_t& count, const glm::dvec3& position, double separation,
         std::uint32_t id) {
  if (count >= buf.candidates.size()) return;
  buf.candidates[count++] = ContactPoint{position, separation, id};
}

// Parameter range [lo, hi] of segment p0 + u (p1 - p0) over the face's side planes; false if empty.
bool clip_segment_to_face(const ConvexPolytope& poly, const Face& f, const glm::dvec3& p0, const glm::dvec3& p1,
                          double& lo, double& hi) {
  lo = 0.0, hi = 1.0;
  for (std::uint32_t k = 0; k < f.count; ++k) {
    const glm::dvec3 a = face_vertex(poly, poly.vertices_m, f, k), b = face_vertex(poly, poly.vertices_m, f, k + 1);
    const glm::dvec3 side = glm::cross(b - a, f.normal);  // outward in the face plane
    const double d0 = glm::dot(side, p0 - a), d1 = glm::dot(side, p1 - a);
    if (d0 > 0.0 && d1 > 0.0) return false;
    if (d0 > 0.0) lo = std::max(lo, d0 / (d0 - d1));
    else if (d1 > 0.0) hi = std::min(hi, d0 / (d0 - d1));
  }
  return lo <= hi;
}

// Points of the core segment over face f, with their separations; appends local candidates.
void face_points(const ConvexPolytope& poly, std::uint32_t fi, const glm::dvec3& p0, const glm::dvec3& p1, double r,
                 double margin, bool single, const NarrowphaseBuffers& buf, std::size_t& count) {
  const Face& f = poly.faces[fi];
  double lo = 0.0, hi = 1.0;
  if (single || !clip_segment_to_face(poly, f, p0, p1, lo, hi)) {
    // one point: the deeper end (the sphere's centre)
    const glm::dvec3 x = single || glm::dot(f.normal, p0) <= glm::dot(f.normal, p1) ? p0 : p1;
    const double h = glm::dot(f.normal, x) - f.offset_m;
    add(buf, count, x - (h - 0.5 * (h - r)) * f.normal, h - r, fi << 1);
    return;
  }
  for (int k = 0; k < 2; ++k) {
    const glm::dvec3 x = p0 + (k == 0 ? lo : hi) * (p1 - p0);
    const double h = glm::dot(f.normal, x) - f.offset_m;
    if (h - r <= margin) add(buf, count, x - (h - 0.5 * (h - r)) * f.normal, h - r, (fi << 1) | static_cast<std::uint32_t>(k));
  }
}

}  // namespace

std::size_t collide_polytope_round(const ConvexShape& a, const Pose& pa, const ConvexShape& b, const Pose& pb, double margin,
                                   const NarrowphaseBuffers& buf, glm::dvec3& normal) {
  const ConvexPolytope& poly = *a.polytope;
  const bool single = b.kind == ShapeKind::sphere;
  const double r = b.radius_m;
  const glm::dvec3 axis = pb.orientation * glm::dvec3(0.0, 0.0, single ? 0.0 : b.half_height_m);
  const glm::dvec3 p0 = inverse_transform(pa, pb.position_m - axis);
  const glm::dvec3 p1 = inverse_transform(pa, pb.position_m + axis);

  // clip the core segment against every face plane; track the face of least penetration
  double enter = 0.0, exit = 1.0;
  bool outside = false;
  std::uint32_t best_face = 0;
  double best_separation = -INFINITY;
  for (std::uint32_t fi = 0; fi < poly.faces.size(); ++fi) {
    const Face& f = poly.faces[fi];
    const double d0 = glm::dot(f.normal, p0) - f.offset_m, d1 = glm::dot(f.normal, p1) - f.offset_m;
    const double separation = std::min(d0, d1) - r;
    if (separation > margin) return 0;  // a separating face
    if (separation > best_separation) best_separation = separation, best_face = fi;
    if (d0 > 0.0 && d1 > 0.0) outside = true;
    else if (d0 > 0.0) enter = std::max(enter, d0 / (d0 - d1));
    else if (d1 > 0.0) exit = std::min(exit, d0 / (d0 - d1));
  }
  std::size_t count = 0;
  glm::dvec3 n_local = poly.faces[best_face].normal;
  if (outside || enter > exit) {
    // apart: exact closest points, from the ends to the faces and from the segment to the edges
    double best_d2 = INFINITY;
    glm::dvec3 on_poly(0.0), on_core(0.0);
    for (const glm::dvec3& e : {p0, p1}) {
      for (const Face& f : poly.faces) {
        if (glm::dot(f.normal, e) - f.offset_m <= 0.0) continue;
        const glm::dvec3 q = closest_on_polygon(e, f.normal, f.offset_m, f.count,
                                                [&](std::uint32_t k) { return face_vertex(poly, poly.vertices_m, f, k); });
        const double d2 = glm::dot(e - q, e - q);
        if (d2 < best_d2) best_d2 = d2, on_poly = q, on_core = e;
      }
      if (single) break;
    }
    if (!single) {
      for (const ConvexPolytope::Edge& edge : poly.edges) {
        double s = 0.0, t = 0.0;
        glm::dvec3 c1, c2;
        closest_segment_segment(p0, p1, poly.vertices_m[edge.v0], poly.vertices_m[edge.v1], s, t, c1, c2);
        const double d2 = glm::dot(c1 - c2, c1 - c2);
        if (d2 < best_d2) best_d2 = d2, on_poly = c2, on_core = c1;
      }
    }
    const double distance = std::sqrt(best_d2);
    if (distance - r > margin) return 0;
    if (distance > 1e-12) {
      n_local = (on_core - on_poly) / distance;
      // resting on a face (closest point inside it): up to two points along the capsule
      std::uint32_t face = 0;
      double align = -2.0;
      for (std::uint32_t fi = 0; fi < poly.faces.size(); ++fi) {
        const double d = glm::dot(poly.faces[fi].normal, n_local);
        if (d > align) align = d, face = fi;
      }
      if (!single && align > 1.0 - 1e-6) {
        n_local = poly.faces[face].normal;
        face_points(poly, face, p0, p1, r, margin, false, buf, count);
      } else {
        add(buf, count, on_poly + 0.5 * (distance - r) * n_local, distance - r, 0x80000000u);
      }
    } else {
      face_points(poly, best_face, p0, p1, r, margin, single, buf, count);
    }
  } else {
    // the core is inside: push out through the face of least penetration
    face_points(poly, best_face, p0, p1, r, margin, single, buf, count);
  }
  for (std::size_t i = 0; i < count; ++i) buf.candidates[i].position_m = transform(pa, buf.candidates[i].position_m);
  normal = rotate(pa.orientation, n_local);
  return count;
}

namespace {

struct FaceQuery {
  double separation = -INFINITY;
  std::uint32_t index = 0;
};

struct EdgeQuery {
  double separation = -INFINITY;
  std::uint32_t edge_a = 0, edge_b = 0;
  glm::dvec3 axis{0.0};
};

// Do the arcs ab and cd of two Gauss maps cross? (a, b: normals of edge A's faces; c, d: the
// negated normals of edge B's faces, given as cba = c . (b x a), dba = d . (b x a), and
// dxc = d x c.) Only crossing pairs give a face of the Minkowski difference. c . x is
// -(n . x) for c = -n, bit for bit (negation is exact, and round to nearest is symmetric).
bool is_minkowski_face(const glm::dvec3& a, const glm::dvec3& b, double cba, double dba, const glm::dvec3& dxc) {
  if (!(cba * dba < 0.0)) return false;
  const double adc = glm::dot(a, dxc), bdc = glm::dot(b, dxc);
  return adc * bdc < 0.0 && cba * bdc > 0.0;
}

// Sutherland-Hodgman clip of polygon `in` against dot(side, x - a) <= 0.
std::size_t clip(std::span<const glm::dvec3> in, std::span<const std::uint32_t> in_ids, std::size_t n,
                 const glm::dvec3& side, const glm::dvec3& a, std::uint32_t plane, std::span<glm::dvec3> out,
                 std::span<std::uint32_t> out_ids) {
  std::size_t m = 0;
  for (std::size_t i = 0; i < n && m + 1 < out.size(); ++i) {
    const glm::dvec3& p = in[i];
    const glm::dvec3& q = in[(i + 1) % n];
    const double dp = glm::dot(side, p - a), dq = glm::dot(side, q - a);
    if (dp <= 0.0) out[m] = p, out_ids[m++] = in_ids[i];
    if ((dp <= 0.0) != (dq <= 0.0)) {
      out[m] = p + dp / (dp - dq) * (q - p);
      out_ids[m++] = 0x10000u | (plane << 8) | (static_cast<std::uint32_t>(i) & 0xffu);
    }
  }
  return m;
}

}  // namespace

std::size_t collide_polytopes(const ConvexShape& a, const Pose& pa, const ConvexShape& b, const Pose& pb, double margin,
                              const NarrowphaseBuffers& buf, glm::dvec3& normal) {
  const ConvexPolytope& A = *a.polytope;
  const ConvexPolytope& B = *b.polytope;
  // everything in a's frame: b's vertices moved there once
  const Pose rel = compose(inverse(pa), pb);
  const std::span<const glm::dvec3> va(A.vertices_m);
  const std::span<glm::dvec3> vb = buf.vertices.first(B.vertices_m.size());
  for (std::size_t i = 0; i < vb.size(); ++i) vb[i] = transform(rel, B.vertices_m[i]);
  const std::span<glm::dvec3> nb = buf.face_normals.first(B.faces.size());
  auto b_normal = [&](std::uint32_t f) { return nb[f]; };
  auto b_offset = [&](std::uint32_t f, const glm::dvec3& n) { return B.faces[f].offset_m + glm::dot(n, rel.position_m); };

  FaceQuery face_a, face_b;
  for (std::uint32_t f = 0; f < A.faces.size(); ++f) {
    double s = INFINITY;
    for (const glm::dvec3& v : vb) s = std::min(s, glm::dot(A.faces[f].normal, v));
    s -= A.faces[f].offset_m;
    if (s > margin) return 0;
    if (s > face_a.separation) face_a = {s, f};
  }
  // b's normals only once a's faces have not told the pair apart
  for (std::size_t f = 0; f < nb.size(); ++f) nb[f] = rotate(rel.orientation, B.faces[f].normal);
  for (std::uint32_t f = 0; f < B.faces.size(); ++f) {
    const glm::dvec3 n = b_normal(f);
    double s = INFINITY;
    for (const glm::dvec3& v : va) s = std::min(s, glm::dot(n, v));
    s -= b_offset(f, n);
    if (s > margin) return 0;
    if (s > face_b.separation) face_b = {s, f};
  }
  // b's edge arcs once per pair: d x c (c, d the negated normals of the edge's faces; the cross
  // product of the two negated is that of the two, bit for bit)
  const std::span<glm::dvec3> arcs = buf.edge_arcs.first(B.edges.size());
  for (std::size_t j = 0; j < B.edges.size(); ++j) arcs[j] = glm::cross(-nb[B.edges[j].face1], -nb[B.edges[j].face0]);
  // the side of each of b's normals of the plane of a's arc, once per edge of a, not twice per
  // edge pair (the half of the Gauss-map test that most pairs fail)
  const std::span<double> side = buf.face_sides.first(B.faces.size());
  EdgeQuery edge;
  for (std::uint32_t i = 0; i < A.edges.size(); ++i) {
    const auto& ea = A.edges[i];
    const glm::dvec3 pa0 = va[ea.v0], da = va[ea.v1] - pa0;
    const glm::dvec3 na0 = A.faces[ea.face0].normal, na1 = A.faces[ea.face1].normal;
    const glm::dvec3 bxa = glm::cross(na1, na0);
    const double parallel_da = 1e-6 * glm::length(da);  // the first factor of the parallel test's bound, once per edge of a
    for (std::size_t f = 0; f < side.size(); ++f) side[f] = glm::dot(nb[f], bxa);
    for (std::uint32_t j = 0; j < B.edges.size(); ++j) {
      const auto& eb = B.edges[j];
      if (!is_minkowski_face(na0, na1, -side[eb.face0], -side[eb.face1], arcs[j])) continue;
      const glm::dvec3 pb0 = vb[eb.v0], db = vb[eb.v1] - pb0;
      glm::dvec3 axis = glm::cross(da, db);
      const double len = glm::length(axis);
      if (len < parallel_da * glm::length(db)) continue;  // parallel edges: a face axis covers it
      axis /= len;
      // outward from a: away from a point inside it (not its frame's origin, which for a
      // compound's part lies outside the part)
      if (glm::dot(axis, pa0 - A.interior_m) < 0.0) axis = -axis;
      const double s = glm::dot(axis, pb0 - pa0);
      if (s > margin) return 0;
      if (s > edge.separation) edge = {s, i, j, axis};
    }
  }

  std::size_t count = 0;
  const double face_best = std::max(face_a.separation, face_b.separation);
  // prefer faces (stable manifolds) unless an edge pair is clearly shallower
  if (edge.separation > face_best + 1e-5 + 0.05 * std::abs(face_best)) {
    const auto& ea = A.edges[edge.edge_a];
    const auto& eb = B.edges[edge.edge_b];
    double s = 0.0, t = 0.0;
    glm::dvec3 c1, c2;
    closest_segment_segment(va[ea.v0], va[ea.v1], vb[eb.v0], vb[eb.v1], s, t, c1, c2);
    add(buf, count, transform(pa, 0.5 * (c1 + c2)), edge.separation, 0x40000000u | (edge.edge_a << 15) | edge.edge_b);
    normal = rotate(pa.orientation, edge.axis);
    return count;
  }

  const bool ref_is_b = face_b.separation > face_a.separation + 1e-6;
  const ConvexPolytope& R = ref_is_b ? B : A;
  const ConvexPolytope& I = ref_is_b ? A : B;
  const std::span<const glm::dvec3> vr = ref_is_b ? std::span<const glm::dvec3>(vb) : va;
  const std::span<const glm::dvec3> vi = ref_is_b ? va : std::span<const glm::dvec3>(vb);
  const std::uint32_t rf = ref_is_b ? face_b.index : face_a.index;
  const glm::dvec3 nr = ref_is_b ? b_normal(rf) : A.faces[rf].normal;
  const double offset_r = ref_is_b ? b_offset(rf, nr) : A.faces[rf].offset_m;
  auto incident_normal = [&](std::uint32_t f) { return ref_is_b ? A.faces[f].normal : b_normal(f); };
  std::uint32_t inc = 0;
  double most_anti = INFINITY;
  for (std::uint32_t f = 0; f < I.faces.size(); ++f) {
    const double d = glm::dot(incident_normal(f), nr);
    if (d < most_anti) most_anti = d, inc = f;
  }
  // incident polygon, clipped by the side planes of the reference face
  const Face& fi = I.faces[inc];
  std::span<glm::dvec3> poly_in = buf.clip_in, poly_out = buf.clip_out;
  std::span<std::uint32_t> ids_in = buf.clip_in_ids, ids_out = buf.clip_out_ids;
  std::size_t n = std::min<std::size_t>(fi.count, poly_in.size());
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t v = I.face_vertices[fi.first + k];
    poly_in[k] = vi[v];
    ids_in[k] = v & 0xffffu;
  }
  const Face& fr = R.faces[rf];
  for (std::uint32_t k = 0; k < fr.count && n > 0; ++k) {
    const glm::dvec3 p = face_vertex(R, vr, fr, k), q = face_vertex(R, vr, fr, k + 1);
    n = clip(poly_in, ids_in, n, glm::cross(q - p, nr), p, k, poly_out, ids_out);
    std::swap(poly_in, poly_out);
    std::swap(ids_in, ids_out);
  }
  const std::uint32_t id_base = (ref_is_b ? 0x80000000u : 0u) | ((rf & 0x3ffu) << 20);
  for (std::size_t k = 0; k < n; ++k) {
    const double s = glm::dot(nr, poly_in[k]) - offset_r;
    if (s <= margin) add(buf, count, transform(pa, poly_in[k] - 0.5 * s * nr), s, id_base | (ids_in[k] & 0xfffffu));
  }
  normal = rotate(pa.orientation, ref_is_b ? -nr : nr);
  return count;
}

}  // namespace graspsim::sim
