// The words for what contact::update refuses (contact_state.hpp); the check is update's own.
#include <cmath>
#include <cstdio>
#include <string>

#include <glm/gtc/quaternion.hpp>

#include "contact/update_stages.hpp"
#include "sim/finite.hpp"

namespace graspsim::contact {

std::string explain_bad_input(const ContactModel& model, std::span<const BodyPose> poses_in,
                              std::span<const glm::dvec3> device_points_in, double dt_s, const ContactState& state,
                              std::span<const BodyWrench> wrenches_out, std::span<const BodyResponse> responses_in) {
  const InputProblem p = check_inputs(model, poses_in, device_points_in, dt_s, state, wrenches_out, responses_in);
  const std::size_t bodies = model.body_count(), fingers = model.finger_count();
  char text[320] = "";
  switch (p.kind) {
    case InputProblem::Kind::none:
      return "";
    case InputProblem::Kind::state_model:
      std::snprintf(text, sizeof text,
                    "contact update: the contact state was made for %s (%zu fingers) and the model has %zu "
                    "fingers and %zu bodies: make a new ContactState from this model (after a scene reload too)",
                    state.model == &model ? "this model but holds a different number of proxies" : "another model",
                    state.proxies.size(), fingers, bodies);
      break;
    case InputProblem::Kind::pose_count:
    case InputProblem::Kind::device_count:
    case InputProblem::Kind::wrench_count: {
      // a span of the wrong length: what was passed, how many, what the model has, what to pass
      struct Count {
        const char *before, *what;
        std::size_t given, wanted;
        const char *units, *fix;
      };
      const Count c =
          p.kind == InputProblem::Kind::pose_count
              ? Count{"", "body poses", poses_in.size(), bodies, "bodies",
                      "pass one pose per contact body, in body order"}
          : p.kind == InputProblem::Kind::device_count
              ? Count{"", "device points", device_points_in.size(), fingers, "fingers",
                      "pass one device point per finger, in finger order"}
              : Count{"room for ", "wrenches", wrenches_out.size(), bodies, "bodies",
                      "pass one wrench per contact body"};
      std::snprintf(text, sizeof text, "contact update: %s%zu %s for a model of %zu %s: %s", c.before, c.given, c.what,
                    c.wanted, c.units, c.fix);
      break;
    }
    case InputProblem::Kind::response_count:
      std::snprintf(text, sizeof text,
                    "contact update: %zu body responses for a model of %zu bodies: pass none, or one per contact body "
                    "in body order (sim::mobility of each)",
                    responses_in.size(), bodies);
      break;
    case InputProblem::Kind::time_step:
      std::snprintf(text, sizeof text,
                    "contact update: time step %.9g s: it must be positive and finite, in seconds, from %g to %g "
                    "(0.001 at 1 kHz)",
                    dt_s, kMinTimeStep, kMaxTimeStep);
      break;
    case InputProblem::Kind::position:
    case InputProblem::Kind::device: {
      const bool body = p.kind == InputProblem::Kind::position;
      const glm::dvec3& x = body ? poses_in[p.index].position_m : device_points_in[p.index];
      std::snprintf(text, sizeof text, "contact update: %s %zu's %s (%.9g, %.9g, %.9g) is not finite: %s",
                    body ? "body" : "finger", p.index, body ? "position" : "device point", x.x, x.y, x.z,
                    body ? "the simulation state that gave it has diverged; restore or reset the body"
                         : "the device reported garbage or vanished; pass its last good point or stop the session");
      break;
    }
    case InputProblem::Kind::orientation: {
      const glm::dquat& q = poses_in[p.index].orientation;
      std::snprintf(text, sizeof text,
                    "contact update: body %zu's orientation (w, x, y, z) = (%.9g, %.9g, %.9g, %.9g) has |q|^2 = %.9g, "
                    "not 1 within 1e-6: normalise it",
                    p.index, q.w, q.x, q.y, q.z, glm::dot(q, q));
      break;
    }
  }
  return text;
}

}  // namespace graspsim::contact
