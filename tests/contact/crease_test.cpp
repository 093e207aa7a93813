// Where a proxy rests on more than one triangle: on the shared edge of coplanar neighbours (the
// diagonal of a flat quad) it feels the face.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "helpers.hpp"

namespace graspsim::contact {
namespace {

// A flat 10 cm square at z = 0.05 of its body, as two triangles sharing the diagonal v0 v2.
TriangleMesh flat_quad() {
  TriangleMesh m;
  m.vertices_m = {{-0.05, -0.05, 0.05}, {0.05, -0.05, 0.05}, {0.05, 0.05, 0.05}, {-0.05, 0.05, 0.05}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

// A point proxy pressed 2 mm into a frictionless flat quad on its diagonal feels no sideways
// force: both triangles give the face normal (world z; the body turns about z). From the 1e-10 m
// difference vector to the diagonal the normal was tilted by rounding, up to 9e-6 N sideways.
TEST(CoplanarNeighbours, APointOnTheDiagonalOfAFlatQuadFeelsTheFaceNormal) {
  const double k = 1000.0;
  const ContactModel model(test::settings_for({flat_quad()}, {test::finger(0.0, k)}));
  double worst = 0.0;
  for (int j = 0; j < 16; ++j) {
    test::Driver d(model);
    d.poses[0].position_m = glm::dvec3(0.0312, -0.0207, 0.0113);
    d.poses[0].orientation = glm::angleAxis(0.1 + 0.37 * j, glm::dvec3(0, 0, 1));
    const double s = -0.04 + 0.0053 * j;  // along the diagonal
    const glm::dvec3 on = to_world(d.poses[0], glm::dvec3(s, s, 0.05));
    for (int i = 0; i <= 20; ++i) d.tick(on + glm::dvec3(0, 0, 0.01 - 0.012 * i / 20.0));
    for (int i = 0; i < 5; ++i) {
      ASSERT_EQ(d.tick(on - glm::dvec3(0, 0, 0.002)), ContactStatus::ok);
      const ProxyRecord& rec = d.record();
      ASSERT_TRUE(rec.in_contact);
      EXPECT_NEAR(rec.force_n.z, k * 0.002, 1e-6 * k * 0.002);
      worst = std::max({worst, std::hypot(rec.force_n.x, rec.force_n.y),
                        std::hypot(d.wrenches[0].force_n.x, d.wrenches[0].force_n.y)});
    }
  }
  std::printf("flat quad's diagonal: sideways force at most %.3e N at 2 N\n", worst);
  EXPECT_LT(worst, 1e-12);
}

}  // namespace
}  // namespace graspsim::contact
