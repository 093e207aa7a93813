// The convex hull of points in 6-D with CGAL's d-dimensional triangulation, isolated in this file
// because CGAL compiles slowly. Epick_d's predicates are exact, so the hull's facets are right
// however flat or symmetric the points (a regular cone's edges put many on one hyperplane); the
// distances and volumes are then computed here in double from each facet's and cell's vertices.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <CGAL/Epick_d.h>
#include <CGAL/Triangulation.h>

#include "contact/grasp_quality.hpp"

namespace graspsim::contact {
namespace {

constexpr int kDim = 6;
using Kernel = CGAL::Epick_d<CGAL::Dimension_tag<kDim>>;
using Triangulation = CGAL::Triangulation<Kernel>;
using Point = Triangulation::Point;
using Vec = std::array<double, kDim>;

// A facet nearer the origin than this (in units of the wrenches, which are of order 1) is taken
// as passing through it: the origin is then not strictly inside.
constexpr double kOnFacet = 1e-12;

// Determinant of an n x n matrix (row-major, n <= 6) by Gaussian elimination with partial pivoting.
double determinant(std::array<double, kDim * kDim> a, int n) {
  double det = 1.0;
  for (int col = 0; col < n; ++col) {
    int pivot = col;
    for (int r = col + 1; r < n; ++r) {
      if (std::abs(a[r * n + col]) > std::abs(a[pivot * n + col])) pivot = r;
    }
    if (a[pivot * n + col] == 0.0) return 0.0;
    if (pivot != col) {
      for (int k = 0; k < n; ++k) std::swap(a[col * n + k], a[pivot * n + k]);
      det = -det;
    }
    det *= a[col * n + col];
    for (int r = col + 1; r < n; ++r) {
      const double f = a[r * n + col] / a[col * n + col];
      for (int k = col; k < n; ++k) a[r * n + k] -= f * a[col * n + k];
    }
  }
  return det;
}

Vec coordinates(const Point& p) {
  Vec v{};
  for (int i = 0; i < kDim; ++i) v[static_cast<std::size_t>(i)] = p[i];
  return v;
}

// The outward unit normal of the hull facet through these 6 vertices (pointing away from
// `inside`), by cofactors of the 5 x 6 matrix of edge vectors v_i - v_0. The vertices are sorted
// first, so that the same facet gives the same bits whatever order CGAL lists them in. A sliver
// facet (nearly dependent vertices: a cone edge's rounding lifts it 1e-17 off its neighbours'
// hyperplane) gives an inaccurate normal: the caller measures each normal's support over all the
// points, which an inaccurate normal can only raise.
Vec outward_normal(std::array<Vec, kDim> v, const Vec& inside) {
  std::sort(v.begin(), v.end());
  Vec n{};
  for (int skip = 0; skip < kDim; ++skip) {
    std::array<double, kDim * kDim> m{};
    for (std::size_t r = 0; r + 1 < kDim; ++r) {
      std::size_t k = 0;
      for (std::size_t c = 0; c < kDim; ++c) {
        if (static_cast<int>(c) != skip) m[r * (kDim - 1) + k++] = v[r + 1][c] - v[0][c];
      }
    }
    n[static_cast<std::size_t>(skip)] = (skip % 2 == 0 ? 1.0 : -1.0) * determinant(m, kDim - 1);
  }
  double length = 0.0, side = 0.0;
  for (std::size_t c = 0; c < kDim; ++c) {
    length += n[c] * n[c];
    side += n[c] * (v[0][c] - inside[c]);
  }
  length = std::sqrt(length);
  if (!(length > 0.0)) return Vec{};
  for (double& x : n) x *= (side >= 0.0 ? 1.0 : -1.0) / length;
  return n;
}

// h(u) = max_i u . p_i, the support of the points in the unit direction u.
double support(const Vec& u, std::span<const double> points) {
  double h = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); i += kDim) {
    double d = 0.0;
    for (std::size_t c = 0; c < kDim; ++c) d += u[c] * points[i + c];
    h = std::max(h, d);
  }
  return h;
}

double simplex_volume(const std::array<Vec, kDim + 1>& v) {
  std::array<double, kDim * kDim> m{};
  for (std::size_t r = 0; r < kDim; ++r) {
    for (std::size_t c = 0; c < kDim; ++c) m[r * kDim + c] = v[r + 1][c] - v[0][c];
  }
  return std::abs(determinant(m, kDim)) / 720.0;  // 6!
}

}  // namespace

HullMeasures hull_measures_6d(std::span<const double> points) {
  const std::size_t count = points.size() / kDim;
  std::vector<Point> pts;
  pts.reserve(count);
  Vec centroid{};
  for (std::size_t i = 0; i < count; ++i) {
    const double* p = points.data() + i * kDim;
    pts.emplace_back(p, p + kDim);
    for (std::size_t c = 0; c < kDim; ++c) centroid[c] += p[c] / static_cast<double>(count);
  }
  Triangulation t(kDim);
  t.insert(pts.begin(), pts.end());
  if (t.current_dimension() < kDim) return {};  // flat: no wrench space in some direction
  HullMeasures out;
  std::vector<Vec> normals;
  for (auto cell = t.full_cells_begin(); cell != t.full_cells_end(); ++cell) {
    if (t.is_infinite(cell)) {
      std::array<Vec, kDim> facet{};
      std::size_t k = 0;
      for (int i = 0; i <= kDim; ++i) {
        const auto vertex = cell->vertex(i);
        if (!t.is_infinite(vertex)) facet[k++] = coordinates(vertex->point());
      }
      const Vec n = outward_normal(facet, centroid);
      if (n != Vec{}) normals.push_back(n);
    } else {
      std::array<Vec, kDim + 1> simplex{};
      for (int i = 0; i <= kDim; ++i) simplex[static_cast<std::size_t>(i)] = coordinates(cell->vertex(i)->point());
      out.volume += simplex_volume(simplex);
    }
  }
  // The inradius is the least support over the facets' normals: h(u) >= epsilon in every direction,
  // with equality along the nearest facet's normal (Ferrari & Canny's epsilon); the origin is
  // outside or on the hull exactly when some facet's support is not positive.
  double nearest = std::numeric_limits<double>::infinity();
  for (const Vec& n : normals) nearest = std::min(nearest, support(n, points));
  out.epsilon = nearest > kOnFacet ? nearest : 0.0;
  return out;
}

}  // namespace graspsim::contact
