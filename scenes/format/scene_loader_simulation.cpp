// The scene's "simulation" settings (sim's solver and its iterations, the static-friction
// speed) and the object pairs whose contacts are recorded.
#include <string>

#include "scenes/format/scene_loader_parts.hpp"

namespace graspsim::scenes::loader {

void read_simulation(Context& c, const JsonValue& v) {
  v.expect_keys({"contact_solver", "velocity_iterations", "position_iterations", "substeps", "soft_iterations",
                 "relax_iterations", "static_friction_speed_m_per_s", "tessellation_error_m"});
  SimulationSettings& s = c.scene.simulation;
  if (const auto x = v.find("contact_solver")) {
    s.contact_solver = x->choice({"rigid", "soft_step"}) == "soft_step" ? sim::ContactSolver::soft_step : sim::ContactSolver::rigid;
  }
  const bool soft = s.contact_solver == sim::ContactSolver::soft_step;
  // a setting of the other solver would do nothing: say so rather than ignore it
  for (const char* key : {"velocity_iterations", "position_iterations"}) {
    if (soft && v.has(key)) v.at(key, "").fail_with(std::string("\"") + key + "\" is the rigid solver's; soft_step takes \"substeps\", \"soft_iterations\" and \"relax_iterations\"");
  }
  for (const char* key : {"substeps", "soft_iterations", "relax_iterations"}) {
    if (!soft && v.has(key)) v.at(key, "").fail_with(std::string("\"") + key + "\" is soft_step's: add \"contact_solver\": \"soft_step\", or use \"velocity_iterations\"");
  }
  if (const auto x = v.find("velocity_iterations")) s.velocity_iterations = x->integer_in(1, 1000, "a count of velocity passes from 1 to 1000 (default 10)");
  if (const auto x = v.find("position_iterations")) s.position_iterations = x->integer_in(0, 1000, "a count of position passes from 0 to 1000 (default 4)");
  if (const auto x = v.find("substeps")) s.substeps = x->integer_in(1, 64, "a count of sub-steps from 1 to 64 (default 4)");
  if (const auto x = v.find("soft_iterations")) s.soft_iterations = x->integer_in(1, 100, "a count of soft passes from 1 to 100 (default 2)");
  if (const auto x = v.find("relax_iterations")) s.relax_iterations = x->integer_in(0, 100, "a count of relax passes from 0 to 100 (default 1)");
  if (const auto x = v.find("static_friction_speed_m_per_s")) {
    s.static_friction_speed_m_per_s = x->number_in(0.0, 1.0, "a sliding speed from 0 to 1 m/s (default 0.001)");
  }
  // spheres and capsules are touched on their exact surfaces, by contact and sim alike: an error
  // for their tessellation would change nothing, and a setting that does nothing is an error
  if (v.has("tessellation_error_m")) {
    v.at("tessellation_error_m", "").fail_with("spheres and capsules are felt on their exact surfaces, by contact and sim alike, "
                                               "so no tessellation error applies: remove the key");
  }
}

void read_recorded_contacts(Context& c, const JsonValue& v) {
  const std::vector<SceneObject>& objects = c.scene.objects;
  for (const JsonValue& p : v.elements("an array of object pairs [[\"ball\", \"table\"], ...]", 0, 1000)) {
    const auto names = p.elements("a pair of object names [\"ball\", \"table\"]", 2, 2);
    const RecordedContact pair{read_object_name(c, names[0], false), read_object_name(c, names[1], false)};
    if (pair.a == pair.b) names[1].fail("another object than the first: an object does not touch itself");
    // sim lets a dynamic object touch anything, a kinematic or static one only dynamic objects
    if (objects[pair.a].motion != Motion::dynamic && objects[pair.b].motion != Motion::dynamic) {
      p.fail_with("neither object is dynamic, and kinematic and static objects never touch each other: name a dynamic object in the pair");
    }
    for (const RecordedContact& q : c.scene.outputs.contacts) {
      if ((q.a == pair.a && q.b == pair.b) || (q.a == pair.b && q.b == pair.a)) p.fail_with("this pair is recorded already: remove one");
    }
    c.scene.outputs.contacts.push_back(pair);
  }
}

}  // namespace graspsim::scenes::loader
