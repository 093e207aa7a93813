// Coulomb friction at the segment contacts with stick anchors (segment_friction.hpp).
#include "scenes/hand/segment_friction.hpp"

#include <algorithm>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace graspsim::scenes {
namespace {

// sweeps of the sequential impulses over a body's contacts: a wrap of a dozen contacts settles
// within them to well under the cone's rounding (SegmentFriction tests)
constexpr int kFrictionSweeps = 12;

// 1 / (1/m + (r x u)^T I^-1 (r x u)): the mass the body shows at r (from its centre of mass)
// along unit u, with I^-1 = R diag(1/I) R^T
double effective_mass(const sim::Body& body, const glm::dquat& orientation, const glm::dvec3& r, const glm::dvec3& u) {
  const glm::dvec3 arm = glm::conjugate(orientation) * glm::cross(r, u);  // in the principal frame
  const double k = body.inverse_mass_per_kg + glm::dot(arm, body.inverse_inertia_per_kg_m2 * arm);
  return k > 0.0 ? 1.0 / k : 0.0;
}

// whether a contact of sim's pushed the body in the last step (the manifolds are few: a scan)
bool supported(const sim::State& sim, sim::BodyId body) {
  for (const sim::ContactManifold& m : sim.contacts()) {
    if (m.body_a != body && m.body_b != body) continue;
    for (std::uint32_t k = 0; k < m.point_count; ++k)
      if (m.points[k].normal_impulse_n_s > 0.0) return true;
  }
  return false;
}

// last tick's anchor of the same part and body nearest `point`, not yet taken; -1: none
int match(const FrictionAnchors& last, const std::array<bool, avatar::kMaxSegmentContacts>& taken, const FrictionContact& c,
          const sim::State& sim) {
  int best = -1;
  double nearest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < last.count; ++k) {
    const FrictionAnchors::Anchor& a = last.anchors[static_cast<std::size_t>(k)];
    if (taken[static_cast<std::size_t>(k)] || a.part != c.part || a.body != c.body) continue;
    const glm::dvec3 at = sim.position_m[c.body] + sim.orientation[c.body] * a.in_body_m;
    const double d = glm::length(at - c.point_m);
    if (d < nearest) nearest = d, best = k;
  }
  return best;
}

}  // namespace

void segment_friction(const sim::Model& world, const sim::State& sim, double mu, std::span<const FrictionContact> contacts,
                      FrictionAnchors& anchors, std::span<glm::dvec3> force_out) {
  const int n = static_cast<int>(std::min({contacts.size(), force_out.size(), static_cast<std::size_t>(avatar::kMaxSegmentContacts)}));
  const double dt = world.settings.dt_s;
  const FrictionAnchors last = anchors;
  std::array<bool, avatar::kMaxSegmentContacts> taken{};
  struct Row {
    glm::dvec3 arm{0.0}, drift{0.0}, impulse{0.0};
    double limit = 0.0;
    int group = -1;  ///< the first row on the same body: its velocity change is the body's
    bool on_cone = false;
  };
  std::array<Row, avatar::kMaxSegmentContacts> rows{};
  // the body's velocity change over the step from what is known, where nothing of sim's
  // carries the body (no contact of its pushed in the last step): gravity and the wrench already
  // on it for this step (the proxies' reactions, scheduled forces), then the friction's. Gravity
  // alone asked the friction for the whole weight where the proxies carry most of it: on its
  // cone, its direction following each tick's velocity, it rang every other tick (a pinched
  // 60 g cube by 7 um). Where sim's contacts (the table's) carry the body, neither: the step
  // holds it. The segments' normal pushes are left out: where sim's contacts stop them, their
  // part along another contact's surface would be a friction force nothing resists (a hard push
  // on an object standing on the table would throw it), and in a hollow (a ball cradled on the
  // palm's spring) each contact's friction would chase the others' spring forces: the weight
  // the hand carries swung between 0.71 and 1.15 of the ball's.
  std::array<glm::dvec3, avatar::kMaxSegmentContacts> dv{}, dw{};
  const auto push = [&](int g, const glm::dvec3& arm, const glm::dvec3& impulse) {
    const sim::Body& body = world.body(contacts[static_cast<std::size_t>(g)].body);
    const glm::dquat turn = sim.orientation[contacts[static_cast<std::size_t>(g)].body];
    dv[static_cast<std::size_t>(g)] += body.inverse_mass_per_kg * impulse;
    dw[static_cast<std::size_t>(g)] += turn * (body.inverse_inertia_per_kg_m2 * (glm::conjugate(turn) * glm::cross(arm, impulse)));
  };
  for (int i = 0; i < n; ++i) {
    const FrictionContact& c = contacts[static_cast<std::size_t>(i)];
    force_out[static_cast<std::size_t>(i)] = glm::dvec3(0.0);
    Row& row = rows[static_cast<std::size_t>(i)];
    if (!(c.normal_force_n > 0.0) || world.body(c.body).motion != sim::MotionType::dynamic) continue;  // not pushing: no anchor kept
    row.group = i;
    for (int k = 0; k < i && row.group == i; ++k)
      if (rows[static_cast<std::size_t>(k)].group >= 0 && contacts[static_cast<std::size_t>(k)].body == c.body) row.group = rows[static_cast<std::size_t>(k)].group;
    row.arm = c.point_m - sim.position_m[c.body];
    const auto g = static_cast<std::size_t>(row.group);
    if (row.group == i && !supported(sim, c.body)) {
      const glm::dquat turn = sim.orientation[c.body];
      const sim::Body& body = world.body(c.body);
      dv[g] = (world.settings.gravity_m_per_s2 + body.inverse_mass_per_kg * sim.external_force_n[c.body]) * dt;
      dw[g] = turn * (body.inverse_inertia_per_kg_m2 * (glm::conjugate(turn) * (sim.external_torque_n_m[c.body] * dt)));
    }
    row.limit = mu * c.normal_force_n * dt;
    const int k = match(last, taken, c, sim);
    if (k >= 0) {
      taken[static_cast<std::size_t>(k)] = true;
      const glm::dvec3 anchor = sim.position_m[c.body] + sim.orientation[c.body] * last.anchors[static_cast<std::size_t>(k)].in_body_m;
      row.drift = anchor - c.point_m;  // a new contact sticks where it was made: no drift
    }
  }
  // sequential impulses on each body's contacts together (Catto 2005): each row in turn takes
  // the tangential impulse that stops its point's sliding and closes its drift over the step,
  // given the others', accumulated and kept in its cone
  for (int sweep = 0; sweep < kFrictionSweeps; ++sweep) {
    for (int i = 0; i < n; ++i) {
      Row& row = rows[static_cast<std::size_t>(i)];
      if (row.group < 0) continue;
      const FrictionContact& c = contacts[static_cast<std::size_t>(i)];
      const auto g = static_cast<std::size_t>(row.group);
      const auto tangential = [&](const glm::dvec3& x) { return x - c.normal * glm::dot(x, c.normal); };
      const glm::dvec3 slide = tangential(sim.point_velocity(c.body, c.point_m) + dv[g] + glm::cross(dw[g], row.arm) + row.drift / dt);
      const double speed = glm::length(slide);
      if (!(speed > 0.0)) continue;
      const double m = effective_mass(world.body(c.body), sim.orientation[c.body], row.arm, slide / speed);
      const glm::dvec3 before = row.impulse;
      row.impulse -= m * slide;
      const double p = glm::length(row.impulse);
      row.on_cone = p > row.limit;
      if (row.on_cone) row.impulse *= row.limit / p;
      push(row.group, row.arm, row.impulse - before);
    }
  }
  anchors.count = 0;
  for (int i = 0; i < n; ++i) {
    const Row& row = rows[static_cast<std::size_t>(i)];
    if (row.group < 0) continue;
    const FrictionContact& c = contacts[static_cast<std::size_t>(i)];
    force_out[static_cast<std::size_t>(i)] = row.impulse / dt;
    // on the cone it slides, and the anchor goes with the segment
    const glm::dvec3 anchor = row.on_cone ? c.point_m : c.point_m + row.drift;
    anchors.anchors[static_cast<std::size_t>(anchors.count++)] = {c.part, c.body, glm::conjugate(sim.orientation[c.body]) * (anchor - sim.position_m[c.body])};
  }
}

}  // namespace graspsim::scenes
