// Compound bodies (a union of convex parts): the mass properties of the union against the closed
// form (overlaps counted once), an L-shaped prism resting on each of its faces at the height of
// its centre of mass, a cup with a handle that tips at the angle its centre of mass gives, warm
// starting part by part, determinism.
#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "sim/mass_properties.hpp"
#include "sim/math.hpp"
#include "tests/sim/measured.hpp"
#include "tests/sim/sim_scenes.hpp"

namespace graspsim::sim {
namespace {

constexpr double g = 9.81;

std::vector<glm::dvec3> box_points(const glm::dvec3& lo, const glm::dvec3& hi) {
  std::vector<glm::dvec3> p;
  for (int i = 0; i < 8; ++i) p.emplace_back(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
  return p;
}

// The L: a foot [0, 0.24] x [0, 0.05] and a leg [0, 0.07] x [0.05, 0.2] in x-z, 0.08 thick in y.
// With `overlapping`, the leg reaches down through the foot to z = 0.
CompoundSettings l_shape(bool overlapping) {
  const double t = 0.04;
  return CompoundSettings{{ConvexHullSettings{box_points({0.0, -t, 0.0}, {0.24, t, 0.05})},
                           ConvexHullSettings{box_points({0.0, -t, overlapping ? 0.0 : 0.05}, {0.07, t, 0.2})}}};
}

// Closed form of the L from its two disjoint boxes at unit density.
struct Closed {
  double volume = 0.0;
  glm::dvec3 center{0.0};
  glm::dmat3 inertia{0.0};
};

Closed l_closed_form() {
  const glm::dvec3 lo[2] = {{0.0, -0.04, 0.0}, {0.0, -0.04, 0.05}}, hi[2] = {{0.24, 0.04, 0.05}, {0.07, 0.04, 0.2}};
  Closed c;
  glm::dvec3 moment(0.0);
  for (int k = 0; k < 2; ++k) {
    const glm::dvec3 l = hi[k] - lo[k];
    c.volume += l.x * l.y * l.z;
    moment += l.x * l.y * l.z * 0.5 * (lo[k] + hi[k]);
  }
  c.center = moment / c.volume;
  for (int k = 0; k < 2; ++k) {
    const glm::dvec3 l = hi[k] - lo[k];
    const double v = l.x * l.y * l.z;
    const glm::dvec3 d = 0.5 * (lo[k] + hi[k]) - c.center;
    const double own[3] = {v / 12.0 * (l.y * l.y + l.z * l.z), v / 12.0 * (l.x * l.x + l.z * l.z),
                           v / 12.0 * (l.x * l.x + l.y * l.y)};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) c.inertia[j][i] += (i == j ? own[i] + v * glm::dot(d, d) : 0.0) - v * d[i] * d[j];
  }
  return c;
}

TEST(Compound, MassPropertiesOfTheUnionMatchTheClosedFormWithTouchingAndOverlappingParts) {
  const Closed c = l_closed_form();
  for (const bool overlapping : {false, true}) {
    SCOPED_TRACE(overlapping);
    ModelBuilder builder;
    BodySettings s;
    s.shape = l_shape(overlapping);
    s.density_kg_per_m3 = 1.0;
    builder.add_body(s);
    const Model model = builder.build();
    const Body& b = model.bodies[0];
    // the shape frame is at the world origin: the body pose is the centre and principal axes
    const glm::dmat3 inertia = rotate_diagonal(b.initial_pose.orientation, b.principal_inertia_kg_m2);
    double worst = 0.0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) worst = std::max(worst, std::abs(inertia[j][i] - c.inertia[j][i]) / c.inertia[1][1]);
    print_measured(std::string("L ") + (overlapping ? "overlapping" : "touching") + " parts: mass / closed form - 1",
                   b.mass_kg / c.volume - 1.0);
    print_measured(std::string("L ") + (overlapping ? "overlapping" : "touching") + " parts: worst inertia error / I_yy",
                   worst);
    EXPECT_NEAR(b.mass_kg, c.volume, 1e-12 * c.volume);
    EXPECT_NEAR(glm::length(b.initial_pose.position_m - c.center), 0.0, 1e-13);
    EXPECT_LT(worst, 1e-11);
    EXPECT_GT(std::abs(c.inertia[2][0]), 1e-3 * c.inertia[1][1]);  // the L has a product of inertia
    ASSERT_EQ(b.parts.size(), 2u);
    EXPECT_EQ(b.mesh.triangles.size(), 24u);  // the parts' meshes side by side
  }
}

// The rotation taking the unit vector n onto -z.
glm::dquat face_down(const glm::dvec3& n) {
  const glm::dvec3 down(0.0, 0.0, -1.0);
  const glm::dvec3 axis = glm::cross(n, down);
  const double s = glm::length(axis), c = glm::dot(n, down);
  if (s < 1e-12) return c > 0.0 ? glm::dquat(1.0, 0.0, 0.0, 0.0) : glm::angleAxis(std::numbers::pi, glm::dvec3(1.0, 0.0, 0.0));
  return glm::angleAxis(std::atan2(s, c), axis / s);
}

struct Rested {
  double height_m = 0.0;    ///< of the centre of mass
  double rotation_rad = 0.0;
  std::size_t manifolds = 0;
};

// The L with the face (outward normal n, plane n.x = d in the shape frame) on the ground.
Rested rest_l_on(const glm::dvec3& n, double d, int steps) {
  ModelBuilder builder;
  builder.add_body(scenes::ground(Material{0.8, 0.8, 0.0}));
  BodySettings s;
  s.shape = l_shape(false);
  s.material = Material{0.8, 0.8, 0.0};
  s.pose.orientation = face_down(n);
  s.pose.position_m = glm::dvec3(0.0, 0.0, d);  // the face plane lands on z = 0
  const BodyId id = builder.add_body(s);
  const Model model = builder.build();
  State state = make_state(model);
  const glm::dquat start = state.orientation[id];
  scenes::run(model, state, steps);
  const glm::dquat q = glm::conjugate(start) * state.orientation[id];
  return {state.position_m[id].z, 2.0 * std::atan2(glm::length(glm::dvec3(q.x, q.y, q.z)), std::abs(q.w)),
          state.manifold_count};
}

TEST(Compound, AnLRestsOnEachStableFaceAtTheHeightOfItsCentreOfMass) {
  const glm::dvec3 com = l_closed_form().center;
  const glm::dvec3 diagonal = glm::normalize(glm::dvec3(0.15, 0.0, 0.17));  // from (0.07, 0.2) to (0.24, 0.05)
  const struct {
    const char* name;
    glm::dvec3 n;
    double d;
    std::size_t manifolds;  // part by part
  } faces[] = {
      {"foot's bottom", {0.0, 0.0, -1.0}, 0.0, 1},
      {"back", {-1.0, 0.0, 0.0}, 0.0, 2},
      {"diagonal (two edges, one per part)", diagonal, glm::dot(diagonal, glm::dvec3(0.24, 0.0, 0.05)), 2},
      {"side +y", {0.0, 1.0, 0.0}, 0.04, 2},
      {"side -y", {0.0, -1.0, 0.0}, 0.04, 2},
  };
  for (const auto& f : faces) {
    SCOPED_TRACE(f.name);
    const Rested r = rest_l_on(f.n, f.d, 2000);
    const double expected = f.d - glm::dot(f.n, com);
    print_measured(std::string("L on its ") + f.name + ": centre height - closed form m", r.height_m - expected);
    EXPECT_NEAR(r.height_m, expected, 1e-6);
    EXPECT_LT(r.rotation_rad, 1e-5);
    EXPECT_EQ(r.manifolds, f.manifolds);
  }
  // the centre of mass lies outside the short faces: the L falls off them
  for (const auto& [n, d] : {std::pair{glm::dvec3(1.0, 0.0, 0.0), 0.24}, std::pair{glm::dvec3(0.0, 0.0, 1.0), 0.2}}) {
    const Rested r = rest_l_on(n, d, 1500);
    EXPECT_GT(r.rotation_rad, 0.3);
  }
}

// A cup of radius 4 cm and height 10 cm: a 16-sided base, 16 wall segments, and a handle of
// three bars at +x that cut into the wall. The base polygon has an edge facing -x and +x.
constexpr int kSides = 16;
constexpr double kRadius = 0.04, kWall = 0.005, kBase = 0.008, kHeight = 0.1;

CompoundSettings cup() {
  CompoundSettings c;
  auto corner = [](int k, double r, double z) {
    const double a = 2.0 * std::numbers::pi * (k + 0.5) / kSides;
    return glm::dvec3(r * std::cos(a), r * std::sin(a), z);
  };
  ConvexHullSettings base;
  for (int k = 0; k < kSides; ++k)
    for (const double z : {0.0, kBase}) base.points_m.push_back(corner(k, kRadius, z));
  c.parts.push_back(base);
  for (int k = 0; k < kSides; ++k) {
    ConvexHullSettings segment;
    for (const int e : {k, k + 1})
      for (const double r : {kRadius - kWall, kRadius})
        for (const double z : {kBase, kHeight}) segment.points_m.push_back(corner(e, r, z));
    c.parts.push_back(segment);
  }
  const double y = 0.006;
  c.parts.push_back({box_points({0.035, -y, 0.075}, {0.065, y, 0.085})});  // top bar, into the wall
  c.parts.push_back({box_points({0.055, -y, 0.025}, {0.065, y, 0.085})});  // grip, overlapping both bars
  c.parts.push_back({box_points({0.035, -y, 0.025}, {0.065, y, 0.035})});  // bottom bar
  return c;
}

struct CupRun {
  Model model;
  State state;
  BodyId id = 1;
};

// The cup on a plane tilted by `tilt_rad` about y (positive: downhill towards +x, the handle).
CupRun cup_on_incline(double tilt_rad) {
  const glm::dquat tilt = glm::angleAxis(tilt_rad, glm::dvec3(0.0, 1.0, 0.0));
  const Material grip{1.5, 1.5, 0.0};
  ModelBuilder builder;
  BodySettings plane = scenes::ground(grip, tilt);
  builder.add_body(plane);
  BodySettings s;
  s.shape = cup();
  s.material = grip;
  s.density_kg_per_m3 = 1200.0;
  s.pose.orientation = tilt;
  CupRun run{};
  run.id = builder.add_body(s);
  run.model = builder.build();
  run.state = make_state(run.model);
  return run;
}

double turned(const CupRun& r) {
  const glm::dquat q = glm::conjugate(r.model.bodies[r.id].initial_pose.orientation) * r.state.orientation[r.id];
  return 2.0 * std::atan2(glm::length(glm::dvec3(q.x, q.y, q.z)), std::abs(q.w));
}

TEST(Compound, ACupRestsOnItsBaseAndTipsWhereItsCentreOfMassPassesTheBaseEdge) {
  CupRun flat = cup_on_incline(0.0);
  const Body& b = flat.model.bodies[flat.id];
  ASSERT_EQ(b.parts.size(), 1u + kSides + 3u);
  const glm::dvec3 com = b.initial_pose.position_m;  // the shape frame is at the origin
  EXPECT_GT(com.x, 1e-3);  // the handle pulls the centre of mass towards +x
  scenes::run(flat.model, flat.state, 2000);
  double lowest = INFINITY;
  for (const glm::dvec3& v : b.mesh.vertices_m) lowest = std::min(lowest, (flat.state.pose(flat.id).orientation * v).z + flat.state.position_m[flat.id].z);
  print_measured("cup at rest: lowest vertex height m", lowest);
  print_measured("cup at rest: centre drift m", glm::length(flat.state.position_m[flat.id] - com));
  EXPECT_NEAR(lowest, 0.0, 1e-6);
  EXPECT_LT(glm::length(flat.state.position_m[flat.id] - com), 1e-6);
  EXPECT_NEAR(flat.state.contact_force_n[flat.id].z, b.mass_kg * g, 1e-6 * b.mass_kg * g);
  // tipping about the base edge at the apothem a: tan = (a -+ com.x) / com.z
  const double apothem = kRadius * std::cos(std::numbers::pi / kSides);
  const double towards_handle = std::atan((apothem - com.x) / com.z);
  const double away = std::atan((apothem + com.x) / com.z);
  print_measured("cup tipping angle towards the handle rad", towards_handle);
  print_measured("cup tipping angle away from the handle rad", away);
  for (const double critical : {towards_handle, -away}) {
    // 0.01 rad either side: the base's 4-point manifold (of 32 corners) rocks the cup by up to
    // 4e-3 rad before the base edge carries it, which tips it within 3e-3 rad of the angle
    for (const double offset : {-0.01, 0.01}) {
      const double tilt = critical + (critical > 0.0 ? offset : -offset);
      SCOPED_TRACE("tilt " + std::to_string(tilt));
      CupRun r = cup_on_incline(tilt);
      scenes::run(r.model, r.state, 1500);
      print_measured("cup on tilt " + std::to_string(tilt) + " turned rad", turned(r));
      if (offset < 0.0) EXPECT_LT(turned(r), 1e-2);
      else EXPECT_GT(turned(r), 0.3);
    }
  }
}

TEST(Compound, ABallRestsInTheCupAndACupRestsOnAnotherCupsRim) {
  // compound against a sphere (on the base, inside the wall) and against a compound (the
  // upper cup's base on the 16 wall tops of the lower one)
  for (const bool ball_inside : {true, false}) {
    SCOPED_TRACE(ball_inside ? "ball" : "cup on cup");
    ModelBuilder builder;
    builder.add_body(scenes::ground());
    BodySettings lower;
    lower.shape = cup();
    const BodyId lower_id = builder.add_body(lower);
    BodySettings top = lower;
    if (ball_inside) {
      top.shape = SphereSettings{0.02};
      top.pose.position_m = glm::dvec3(0.0, 0.0, kBase + 0.02);
    } else {
      top.pose.position_m = glm::dvec3(0.0, 0.0, kHeight);
    }
    const BodyId top_id = builder.add_body(top);
    const Model model = builder.build();
    State state = make_state(model);
    const State start = state;
    scenes::run(model, state, 1000);
    const double weight = model.bodies[top_id].mass_kg * g;
    EXPECT_NEAR(state.contact_force_n[top_id].z, weight, 1e-6 * weight);
    EXPECT_LT(glm::length(state.position_m[lower_id] - start.position_m[lower_id]), 1e-5);
    std::size_t touching = 0;
    for (const ContactManifold& m : state.contacts()) {
      if (m.body_a != lower_id || m.body_b != top_id) continue;
      ++touching;
      if (ball_inside) {
        EXPECT_EQ(m.parts, 0u);  // the base only
      } else {
        EXPECT_EQ(m.parts & 0xffffu, 0u);  // the upper cup's base on the wall tops
      }
    }
    if (ball_inside) {
      // a ball on a flat base rolls at the least touch: its height is the answer
      print_measured("ball in the cup: height - (base + r) m", state.position_m[top_id].z - (kBase + 0.02));
      EXPECT_NEAR(state.position_m[top_id].z, kBase + 0.02, 1e-5);
      EXPECT_EQ(touching, 1u);
    } else {
      print_measured("cup on a cup: drift m", glm::length(state.position_m[top_id] - start.position_m[top_id]));
      EXPECT_LT(glm::length(state.position_m[top_id] - start.position_m[top_id]), 1e-5);
      EXPECT_EQ(touching, static_cast<std::size_t>(kSides));  // on every wall segment
    }
  }
}

TEST(Compound, WarmStartsPartByPartAndIsDeterministic) {
  // a cup and an L dropped together onto the ground, twice, and restored from halfway
  ModelBuilder builder;
  builder.add_body(scenes::ground());
  BodySettings c;
  c.shape = cup();
  c.pose.position_m = glm::dvec3(0.0, 0.0, 0.05);
  c.pose.orientation = glm::normalize(glm::dquat(1.0, 0.2, -0.1, 0.3));
  builder.add_body(c);
  BodySettings l;
  l.shape = l_shape(true);
  l.pose.position_m = glm::dvec3(0.02, -0.05, 0.3);
  l.pose.orientation = glm::normalize(glm::dquat(0.7, 0.1, 0.5, -0.2));
  builder.add_body(l);
  const Model model = builder.build();
  State a = make_state(model), b = make_state(model);
  scenes::run(model, a, 1500);
  std::vector<std::uint8_t> bytes;
  save_state(a, bytes);
  scenes::run(model, a, 1500);
  scenes::run(model, b, 3000);
  EXPECT_EQ(hash_state(a), hash_state(b));
  State restored = make_state(model);
  restore_state(model, bytes, restored);
  scenes::run(model, restored, 1500);
  EXPECT_EQ(hash_state(restored), hash_state(a));
  // at rest: the same part pairs and feature ids from step to step, with their impulses kept
  ASSERT_GT(a.manifold_count, 2u);
  const State before = a;
  step(model, a);
  ASSERT_EQ(a.manifold_count, before.manifold_count);
  bool several_parts = false;
  for (std::size_t m = 0; m < a.manifold_count; ++m) {
    const ContactManifold &now = a.manifolds[m], &then = before.manifolds[m];
    EXPECT_TRUE(now.same_pair(then));
    several_parts = several_parts || now.parts != a.manifolds[0].parts;
    ASSERT_EQ(now.point_count, then.point_count);
    for (std::uint32_t k = 0; k < now.point_count; ++k) {
      EXPECT_EQ(now.points[k].id, then.points[k].id);
      EXPECT_NEAR(now.points[k].normal_impulse_n_s, then.points[k].normal_impulse_n_s,
                  1e-6 * std::max(then.points[k].normal_impulse_n_s, 1e-9));
    }
  }
  EXPECT_TRUE(several_parts);
}

TEST(Compound, BadPartsAreNamed) {
  ModelBuilder builder;
  BodySettings s;
  s.name = "mug";
  s.shape = CompoundSettings{};
  try {
    builder.add_body(s);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'mug': a compound needs at least one part"), std::string::npos) << e.what();
  }
  s.shape = CompoundSettings{{ConvexHullSettings{box_points(glm::dvec3(0.0), glm::dvec3(0.1))},
                              ConvexHullSettings{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}}}};
  try {
    builder.add_body(s);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("compound part 1"), std::string::npos) << e.what();
  }
}

// Cubes about one centre, each turned a little further: every part cuts every piece the earlier
// ones left, so the slices multiply with the parts. The scene format's maximum (256 parts) used
// to run for hours in union_mass_properties; the work is now counted and refused at its limit.
TEST(Compound, OverlappingPartsPastTheWorkLimitAreRefusedNamingIt) {
  CompoundSettings many;
  const glm::dvec3 axis = glm::normalize(glm::dvec3(1.0, 2.0, 3.0));
  for (int k = 0; k < 256; ++k) {
    const glm::dquat turn = glm::angleAxis(0.37 * k, axis) * glm::angleAxis(0.11 * k, glm::dvec3(1.0, 0.0, 0.0));
    std::vector<glm::dvec3> p = box_points(glm::dvec3(-0.05), glm::dvec3(0.05));
    for (glm::dvec3& v : p) v = turn * v;
    many.parts.push_back(ConvexHullSettings{p});
  }
  ModelBuilder builder;
  BodySettings s;
  s.name = "mug";
  s.shape = many;
  try {
    builder.add_body(s);
    ADD_FAILURE() << "256 overlapping parts were accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'mug'"), std::string::npos) << m;
    EXPECT_NE(m.find("more than " + std::to_string(kMaxUnionClips) + " polygon clips"), std::string::npos) << m;
    EXPECT_NE(m.find("of 256"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace graspsim::sim
