// A scene's "simulation" settings reach sim's world and contact's tessellation when the scene is
// compiled (the static-friction speed decides whether a slow box sticks), and the cost check
// counts the triangles of the tessellation the scene asks for.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include <glm/geometric.hpp>

#include "scenes/format/json_reader.hpp"
#include "scenes/format/scene_loader.hpp"
#include "contact/primitive_meshes.hpp"
#include "contact/proximity.hpp"
#include "scenes/session/run.hpp"
#include "scenes/session/session.hpp"
#include "tests/scenes/session/offline_options.hpp"

namespace graspsim::scenes {
namespace {

std::unique_ptr<SessionModel> compiled(const std::string& simulation) {
  const std::string text = R"({"objects": [{"name": "table", "shape": {"type": "plane"}},
      {"name": "ball", "shape": {"type": "sphere", "radius_m": 0.01}, "pose": {"position_m": [0, 0, 0.01]}}],
      "simulation": )" + simulation + "}";
  return compile_session(parse_scene(text, "s.json", ""), test::offline().compile);
}

// the ball's mesh as contact touches it (its body frame: centred on the ball)
const contact::TriangleMesh& ball_mesh(const SessionModel& m) { return *m.contact->proximity().body_mesh(1); }
std::size_t ball_triangles(const SessionModel& m) { return ball_mesh(m).triangles.size(); }

TEST(SimulationSettings, TheyReachSimsWorld) {
  const auto rigid = compiled(R"({"velocity_iterations": 25, "position_iterations": 0, "static_friction_speed_m_per_s": 0.02})");
  EXPECT_EQ(rigid->sim.settings.contact_solver, sim::ContactSolver::rigid);
  EXPECT_EQ(rigid->sim.settings.velocity_iterations, 25);
  EXPECT_EQ(rigid->sim.settings.position_iterations, 0);
  EXPECT_EQ(rigid->sim.settings.static_friction_speed_m_per_s, 0.02);
  const auto soft = compiled(R"({"contact_solver": "soft_step", "substeps": 6, "soft_iterations": 3, "relax_iterations": 2})");
  EXPECT_EQ(soft->sim.settings.contact_solver, sim::ContactSolver::soft_step);
  EXPECT_EQ(soft->sim.settings.substeps, 6);
  EXPECT_EQ(soft->sim.settings.soft_iterations, 3);
  EXPECT_EQ(soft->sim.settings.relax_iterations, 2);
  // what is not given stays sim's default
  EXPECT_EQ(soft->sim.settings.velocity_iterations, sim::WorldSettings{}.velocity_iterations);
}

// A box started down a 30 degree slope at 5 mm/s, mu_s 0.7 > tan 30 > mu_d 0.3: sliding faster than
// the static-friction speed it takes mu_d and keeps going (faster: tan 30 > mu_d); with the speed
// raised to 1 cm/s it starts below it, takes mu_s, and stops: decelerated at g (mu_s cos - sin)
// = 1.04 m/s^2, within 5 ms and 12 um.
RunResult slope_run(const std::string& simulation) {
  const std::string text = R"({"duration_s": 0.3,
    "materials": {"grippy": {"static_friction": 0.7, "dynamic_friction": 0.3}},
    "objects": [{"name": "slope", "shape": {"type": "plane"}, "material": "grippy",
                 "pose": {"orientation": {"axis": [1, 0, 0], "angle_deg": 30}}},
                {"name": "box", "shape": {"type": "box", "size_m": [0.04, 0.04, 0.04]}, "mass_kg": 0.2, "material": "grippy",
                 "pose": {"position_m": [0, -0.01, 0.017320508075688773], "orientation": {"axis": [1, 0, 0], "angle_deg": 30}},
                 "velocity_m_per_s": [0, -0.0043301270189221933, -0.0025]}],
    "outputs": {"contacts": [["slope", "box"]]}, "simulation": )" + simulation + "}";
  return run_scene(parse_scene(text, "slope.json", ""), test::offline());
}

TEST(SimulationSettings, TheStaticFrictionSpeedDecidesMuSOrMuD) {
  const RunResult sliding = slope_run("{}");
  const RunResult stopping = slope_run(R"({"static_friction_speed_m_per_s": 0.01})");
  const auto last = [](const RunResult& r, const std::string& q) {
    return r.recording.at(r.recording.rows() - 1, static_cast<std::size_t>(r.recording.column(q)));
  };
  EXPECT_EQ(last(sliding, "slope/box.slipping"), 1.0);
  EXPECT_LT(last(sliding, "box.z_m"), 0.0173 - 0.01);  // a = g (sin - mu_d cos) = 2.4 m/s^2: 5 cm down the slope
  EXPECT_EQ(last(stopping, "slope/box.slipping"), 0.0);
  EXPECT_GT(last(stopping, "box.z_m"), 0.0173 - 1e-4);  // 12 um along the slope: 6 um down
}

TEST(SimulationSettings, TheTessellationErrorSetsTheRoundMeshes) {
  // a 1 cm ball: 0.01 mm by default, 0.1 mm asked (both above 0.05 % of its radius, 5 um)
  const std::size_t fine = ball_triangles(*compiled("{}"));
  const std::size_t coarse = ball_triangles(*compiled(R"({"tessellation_error_m": 1e-4})"));
  std::printf("[ measured ] 1 cm ball: %zu triangles at 1e-5 m, %zu at 1e-4 m\n", fine, coarse);
  EXPECT_EQ(fine, ball_triangles(*compiled(R"({"tessellation_error_m": 1e-5})")));
  // the error of a tessellation goes as the square of its edge: ten times the error, about a tenth
  EXPECT_LT(coarse * 5, fine);
  // no vertex of the coarse mesh is farther than 1e-4 m from the sphere (vertices lie on it, faces inside)
  const auto m = compiled(R"({"tessellation_error_m": 1e-4})");
  const contact::TriangleMesh& mesh = ball_mesh(*m);
  for (const glm::dvec3& v : mesh.vertices_m) EXPECT_LE(std::abs(glm::length(v) - 0.01), 1e-4);
}

TEST(SimulationSettings, TheCostCheckCountsTheAskedTessellation) {
  // balls of 1 cm, just enough that at the finest error allowed, 1e-6 m (where 0.05 % of the
  // radius, 5e-6 m, is the floor), they pass the 8 million triangles; at the default 1e-5 m the
  // same balls are within it
  const auto triangles = [](double error_m) { return contact::sphere_surface_mesh(0.01, error_m).triangles.size(); };
  const std::size_t n = kMaxContactTriangles / triangles(5e-6) + 1;
  ASSERT_LE(n * triangles(1e-5), kMaxContactTriangles);
  std::printf("[ measured ] %zu balls of 1 cm: %zu triangles at 1e-6 m, %zu at 1e-5 m\n", n, n * triangles(5e-6), n * triangles(1e-5));
  std::string objects = R"([{"name": "table", "shape": {"type": "plane"}})";
  for (std::size_t i = 0; i < n; ++i) {
    objects += R"(, {"name": "b)" + std::to_string(i) + R"(", "shape": {"type": "sphere", "radius_m": 0.01}, "pose": {"position_m": [)" +
               std::to_string(0.03 * static_cast<double>(i % 50)) + ", " + std::to_string(0.03 * static_cast<double>(i / 50)) + ", 0.01]}}";
  }
  const auto cost = [&](const std::string& simulation) {
    SceneDescription d = parse_scene(R"({"duration_s": 0.01, "objects": )" + objects + "], \"simulation\": " + simulation + "}", "s.json", "");
    try {
      check_scene_cost(d);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(cost("{}"), "");
  EXPECT_NE(cost(R"({"tessellation_error_m": 1e-6})").find("triangles"), std::string::npos);
}

}  // namespace
}  // namespace graspsim::scenes
