// A scene's "simulation" settings reach sim's world when the scene is compiled (the
// static-friction speed decides whether a slow box sticks); a tessellation error, which would
// change nothing, is refused.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "scenes/format/json_reader.hpp"
#include "scenes/format/scene_loader.hpp"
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

// A tessellation error was a setting until spheres and capsules were felt on their exact
// surfaces; it would now change nothing, so a scene that sets it is told so.
TEST(SimulationSettings, ATessellationErrorIsRefusedAsDoingNothing) {
  try {
    compiled(R"({"tessellation_error_m": 1e-4})");
    FAIL() << "a tessellation error was taken";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("/simulation/tessellation_error_m: spheres and capsules are felt on their exact surfaces"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace graspsim::scenes
