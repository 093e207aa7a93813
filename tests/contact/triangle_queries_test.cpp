// Exact triangle queries against brute force.
#include <gtest/gtest.h>

#include <random>

#include <glm/geometric.hpp>

#include "contact/triangle_queries.hpp"

namespace graspsim::contact {
namespace {

glm::dvec3 random_point(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

double brute_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  double best = 1e300;
  const int n = 200;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; i + j <= n; ++j) {
      const glm::dvec3 s = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
      best = std::min(best, glm::length(p - s));
    }
  }
  return best;
}

TEST(TriangleQueries, ClosestPointIsNoFartherThanAnySample) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const glm::dvec3 a = random_point(rng, 1), b = random_point(rng, 1), c = random_point(rng, 1);
    const glm::dvec3 p = random_point(rng, 2);
    const double d = glm::length(p - closest_point_on_triangle(p, a, b, c).point);
    const double brute = brute_distance(p, a, b, c);
    EXPECT_LE(d, brute + 1e-12);
    EXPECT_GE(d, brute - 0.02);  // the sampling grid is 1/200 of the triangle
  }
}

TEST(TriangleQueries, SweptSphereMatchesBisectionOfTheDistance) {
  std::mt19937_64 rng(11);
  int hits = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const glm::dvec3 a = random_point(rng, 1), b = random_point(rng, 1), c = random_point(rng, 1);
    const glm::dvec3 start = random_point(rng, 2.5);
    // half the motions aim at the triangle, so that many of them hit
    const glm::dvec3 aim = (a + b + c) / 3.0 + random_point(rng, 0.5) - start;
    const glm::dvec3 motion = trial % 2 == 0 ? aim * 1.5 : random_point(rng, 3);
    const double r = std::uniform_real_distribution<double>(0.0, 0.5)(rng);
    const auto dist = [&](double t) {
      const glm::dvec3 p = start + motion * t;
      return glm::length(p - closest_point_on_triangle(p, a, b, c).point);
    };
    if (dist(0.0) <= r) continue;
    const double t = sweep_sphere_triangle(start, motion, r, a, b, c);
    // reference: first sample below r among 4000, refined by bisection
    double ref = -1.0;
    const int n = 4000;
    for (int i = 1; i <= n; ++i) {
      if (dist(double(i) / n) <= r) {
        double lo = double(i - 1) / n, hi = double(i) / n;
        for (int k = 0; k < 60; ++k) {
          const double mid = 0.5 * (lo + hi);
          (dist(mid) <= r ? hi : lo) = mid;
        }
        ref = hi;
        break;
      }
    }
    if (ref < 0.0) {
      // a miss, or a graze thinner than the sampling: the sweep must not report an early hit
      if (t >= 0.0) {
        EXPECT_NEAR(dist(t), r, 1e-9);
      }
      continue;
    }
    ++hits;
    ASSERT_GE(t, 0.0) << "trial " << trial;
    EXPECT_NEAR(t, ref, 1e-9) << "trial " << trial;
    EXPECT_NEAR(dist(t), r, 1e-9);
  }
  EXPECT_GT(hits, 1000);
}

// A sweep asked only for touches up to t_max (a cast that already has a nearer hit, or searches a
// first window) returns the same bits as the full sweep where that touch is at or before t_max,
// and a miss where it is later; t_max = 1 is the full sweep. Motions aimed at the triangle, so
// that most hit, with t_max around the hit and at the roundings of it.
TEST(TriangleQueries, ASweepUpToTMaxIsTheFullSweepCutThere) {
  std::mt19937_64 rng(23);
  int hits = 0, cut = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const glm::dvec3 a = random_point(rng, 1), b = random_point(rng, 1), c = random_point(rng, 1);
    const glm::dvec3 start = random_point(rng, 2.5);
    const glm::dvec3 motion = ((a + b + c) / 3.0 + random_point(rng, 0.7) - start) * 1.5;
    const double r = std::uniform_real_distribution<double>(0.0, 0.5)(rng);
    const double full = sweep_sphere_triangle(start, motion, r, a, b, c);
    ASSERT_EQ(sweep_sphere_triangle(start, motion, r, a, b, c, 1.0), full);
    if (full < 0.0) {
      EXPECT_LT(sweep_sphere_triangle(start, motion, r, a, b, c, 0.5), 0.0) << "trial " << trial;
      continue;
    }
    ++hits;
    for (const double t_max : {full, std::nextafter(full, 2.0), full + 1e-3, std::min(1.0, full * 2.0 + 0.01)}) {
      EXPECT_EQ(sweep_sphere_triangle(start, motion, r, a, b, c, t_max), full) << "trial " << trial;
    }
    if (full > 0.0) {
      ++cut;
      for (const double t_max : {std::nextafter(full, -1.0), full * 0.999, full * 0.5, 0.0}) {
        EXPECT_LT(sweep_sphere_triangle(start, motion, r, a, b, c, t_max), 0.0) << "trial " << trial;
      }
    }
  }
  EXPECT_GT(hits, 1500);
  EXPECT_GT(cut, 1500);
}

TEST(TriangleQueries, TouchingSphereMovesTangentiallyButNotInwards) {
  const glm::dvec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  const glm::dvec3 start(0.2, 0.2, 0.1);
  EXPECT_LT(sweep_sphere_triangle(start, {0.1, 0.0, 0.0}, 0.1, a, b, c), 0.0);   // along
  EXPECT_LT(sweep_sphere_triangle(start, {0.0, 0.0, 0.1}, 0.1, a, b, c), 0.0);   // away
  EXPECT_EQ(sweep_sphere_triangle(start, {0.0, 0.0, -0.1}, 0.1, a, b, c), 0.0);  // into
}

// A 1e-10 m skin swept 13 mm past an edge, 5e-11 m outside the triangle: only the edge is touched,
// where the centre is 1e-10 m from the edge line. Through the discriminant beta^2 - alpha gamma
// (both about 2.4e-8, their difference 1.3e-24) this was lost to rounding.
TEST(TriangleQueries, ThinSphereOnALongMotionFindsTheEdgeItSkims) {
  const glm::dvec3 a(-0.01, 0.0, 0.0), b(0.01, 0.0, 0.0), c(0.0, 0.01, 0.0);
  const double r = 1e-10, y = -5e-11;
  const glm::dvec3 start(0.003, y, 0.012), motion(0.0, 0.0, -0.013);
  const double z_touch = std::sqrt(r * r - y * y);  // centre's height when 1e-10 m from the edge
  const double expected = (0.012 - z_touch) / 0.013;
  const double t = sweep_sphere_triangle(start, motion, r, a, b, c);
  std::printf("thin sphere over an edge: t = %.17g, expected %.17g\n", t, expected);
  ASSERT_GE(t, 0.0);
  EXPECT_NEAR(t, expected, 1e-12);
}

// A sphere sliding in the plane it touches reaches the coplanar triangle next to the one it is
// on: a graze, not a hit (it would stop every slide at every shared edge); the same motion tilted
// into the plane by 1e-3 is a hit where the sphere reaches the plane, and one tilted away is free.
TEST(TriangleQueries, GrazingTheNextCoplanarTriangleIsNotAHit) {
  // two triangles of the square [0, 1]^2 at z = 0, sharing the edge x = 1 - y ... here x = 0.5
  const glm::dvec3 p(0.5, 0.0, 0.0), q(1.0, 0.0, 0.0), s(0.5, 1.0, 0.0);
  const double r = 0.05;
  const glm::dvec3 start(0.3, 0.5, r + 1e-13);  // over the neighbour at x < 0.5, touching its plane
  EXPECT_LT(sweep_sphere_triangle(start, {0.4, 0.0, 0.0}, r, p, q, s), 0.0);
  const double t_in = sweep_sphere_triangle(start, {0.4, 0.0, -4e-4}, r, p, q, s);
  EXPECT_GT(t_in, 0.0);
  EXPECT_LT(t_in, 1.0);
  EXPECT_LT(sweep_sphere_triangle(start, {0.4, 0.0, 4e-4}, r, p, q, s), 0.0);
  // the edge of a triangle that is not coplanar is hit when the motion approaches it
  const glm::dvec3 up(0.5, 0.0, 0.0), up2(0.5, 1.0, 0.0), up3(1.0, 0.5, 0.1);  // tilted up from x = 0.5
  EXPECT_GE(sweep_sphere_triangle(start, {0.4, 0.0, 0.0}, r, up, up3, up2), 0.0);
}

// A graze may sink only 4e-11 m, however long the motion: a 20 mm slide 2e-10 m above a plane
// that rises by 5e-8 rad (inside the band the proxy merges as parallel) reaches it with a slope
// of 5e-8 of the motion, which over the rest of the slide would sink 1e-9 m: that is a hit.
TEST(TriangleQueries, ALongSlideOntoAGentleRiseIsAHit) {
  const double slope = 5e-8;
  const glm::dvec3 b0(0.001, -0.01, 0.0), b1(0.05, -0.01, slope * 0.049), b2(0.001, 0.01, 0.0);
  for (const double r : {1e-10, 5e-3}) {
    const glm::dvec3 start(0.0, 0.0, r + 2e-10), motion(0.02, 0.0, 0.0);
    const double t = sweep_sphere_triangle(start, motion, r, b0, b1, b2);
    ASSERT_GT(t, 0.0) << "r " << r;
    ASSERT_LT(t, 1.0);
    const glm::dvec3 n = glm::normalize(glm::cross(b1 - b0, b2 - b0));
    const double clearance = glm::dot(start + motion * t - b0, n) * (n.z > 0 ? 1.0 : -1.0) - r;
    std::printf("gentle rise, r = %g m: hit at t = %.6f, clearance %.2e m\n", r, t, clearance);
    EXPECT_GT(clearance, -1e-12);
  }
}

TEST(TriangleQueries, SegmentDistanceAndIntersection) {
  const glm::dvec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_DOUBLE_EQ(segment_triangle_intersection({0.2, 0.2, 1.0}, {0, 0, -2.0}, a, b, c), 0.5);
  EXPECT_LT(segment_triangle_intersection({2.0, 2.0, 1.0}, {0, 0, -2.0}, a, b, c), 0.0);
  EXPECT_DOUBLE_EQ(segment_triangle_distance({0.2, 0.2, 1.0}, {0.2, 0.2, 3.0}, a, b, c), 1.0);
  EXPECT_DOUBLE_EQ(segment_triangle_distance({2.0, -1.0, 0.0}, {2.0, 1.0, 0.0}, a, b, c), 1.0);
}

// A segment in a triangle's plane up to rounding, 1.5 mm beside it, in random orientations: the
// distance is 1.5 mm (an intersection test whose determinant was rounding-sized once read 0 in
// 74 of 10,000); one in the plane passing over it is at distance 0.
TEST(TriangleQueries, ASegmentInTheTrianglesPlaneIsNotAnIntersection) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 10000; ++i) {
    const glm::dvec3 e = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
    const glm::dvec3 f = glm::normalize(glm::cross(e, glm::dvec3(u(rng), u(rng), u(rng))));
    const glm::dvec3 o = random_point(rng, 0.01);
    const glm::dvec3 p = o - e * 1e-3, q = o + e * 1e-3;
    const glm::dvec3 a = o + f * 1.5e-3 - e * 4e-3, b = o + f * 1.5e-3 + e * 4e-3, c = o + f * 2.5e-3;
    ASSERT_LT(segment_triangle_intersection(p, q - p, a, b, c), 0.0) << "trial " << i;
    ASSERT_NEAR(segment_triangle_distance(p, q, a, b, c), 1.5e-3, 1e-12) << "trial " << i;
    const glm::dvec3 over = f * 2e-3;  // the same segment moved into the triangle
    ASSERT_LT(segment_triangle_distance(p + over, q + over, a, b, c), 1e-12) << "trial " << i;
  }
}

}  // namespace
}  // namespace graspsim::contact
