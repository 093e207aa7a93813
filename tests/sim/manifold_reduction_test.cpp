// A patch of many corners reduced to 4 points: a 16-sided prism stacked on another stays put
// (the reduction keeps its points from step to step, so their warm-start impulses), and one on
// an incline tips at the angle its base edge gives (the reduction keeps both ends of the edge
// it is pressed onto).
#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "tests/sim/measured.hpp"
#include "tests/sim/sim_scenes.hpp"

namespace graspsim::sim {
namespace {

constexpr int kSides = 16;
constexpr double kRadius = 0.04;

// A 16-sided prism of the given height, base on z = 0, an edge facing +x and one facing -x.
ConvexHullSettings prism(double height) {
  ConvexHullSettings p;
  for (int k = 0; k < kSides; ++k) {
    const double a = 2.0 * std::numbers::pi * (k + 0.5) / kSides;
    for (const double z : {0.0, height}) p.points_m.emplace_back(kRadius * std::cos(a), kRadius * std::sin(a), z);
  }
  return p;
}

TEST(ManifoldReduction, APrismStackedOnAnotherStaysPut) {
  ModelBuilder builder;
  builder.add_body(scenes::ground());
  BodySettings lower;
  lower.shape = prism(0.05);
  builder.add_body(lower);
  BodySettings upper = lower;
  upper.shape = prism(0.12);
  upper.pose.position_m = glm::dvec3(0.003, 0.0, 0.05);  // off centre, so the load is uneven
  upper.pose.orientation = glm::angleAxis(0.1, glm::dvec3(0.0, 0.0, 1.0));
  const BodyId top = builder.add_body(upper);
  const Model model = builder.build();
  State state = make_state(model);
  const glm::dvec3 start = state.position_m[top];
  scenes::run(model, state, 500);  // settles within the penetration slop
  const glm::dvec3 settled = state.position_m[top];
  scenes::run(model, state, 2500);
  print_measured("16-sided prism on another: settling m", glm::length(settled - start));
  print_measured("16-sided prism on another: creep over the next 2.5 s m", glm::length(state.position_m[top] - settled));
  EXPECT_LT(glm::length(settled - start), model.settings.penetration_slop_m);
  EXPECT_LT(glm::length(state.position_m[top] - settled), 1e-8);
  EXPECT_LT(glm::length(state.angular_velocity_rad_per_s[top]), 1e-9);
}

TEST(ManifoldReduction, APrismOnAnInclineTipsWhereItsCentreOfMassPassesTheBaseEdge) {
  const double height = 0.1;
  const double apothem = kRadius * std::cos(std::numbers::pi / kSides);
  const double critical = std::atan(apothem / (0.5 * height));
  for (const double offset : {-0.01, 0.01}) {
    const double tilt = critical + offset;
    SCOPED_TRACE(tilt);
    const glm::dquat q = glm::angleAxis(tilt, glm::dvec3(0.0, 1.0, 0.0));
    const Material grip{1.5, 1.5, 0.0};
    ModelBuilder builder;
    BodySettings plane = scenes::ground(grip, q);
    builder.add_body(plane);
    BodySettings s;
    s.shape = prism(height);
    s.material = grip;
    s.pose.orientation = q;
    const BodyId id = builder.add_body(s);
    const Model model = builder.build();
    State state = make_state(model);
    scenes::run(model, state, 1500);
    const glm::dquat d = glm::conjugate(q) * state.orientation[id];
    const double turned = 2.0 * std::atan2(glm::length(glm::dvec3(d.x, d.y, d.z)), std::abs(d.w));
    print_measured("prism at the tipping angle " + std::string(offset < 0 ? "- 0.01" : "+ 0.01") + ": turned rad", turned);
    if (offset < 0.0) EXPECT_LT(turned, 1e-3);
    else EXPECT_GT(turned, 0.3);
  }
}

}  // namespace
}  // namespace graspsim::sim
