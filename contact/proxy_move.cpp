// The proxy's move in a tick: where it starts, how bodies carry it, and the god-object move
// against every surface (Zilles & Salisbury 1995; Ruspini, Kolarov & Khatib 1997), every piece
// of it a swept sphere so that it never passes through one, with the friction cone (Harwin &
// Melder 2002) deciding the target of each contact pass.
#include <algorithm>

#include <glm/geometric.hpp>

#include "contact/cone_projection.hpp"
#include "contact/friction_cone.hpp"
#include "contact/round_surface.hpp"
#include "contact/triangle_queries.hpp"
#include "contact/update_stages.hpp"

namespace graspsim::contact {
namespace {

constexpr int kMaxPasses = 8;    // 3 planes, plus slides that leave a convex surface
constexpr int kMaxPushOuts = 4;  // depenetration steps when a body moves into a proxy
// Normals closer than 4.5e-8 rad (1 - cos) merge into one plane. It must stay below the sweep's
// approach tolerance (1e-7, triangle_queries.cpp), so that sliding along a merged plane never
// counts as approaching its partner.
constexpr double kParallel = 1e-15;
// A slide that ends at most this far off the surface it slid on needs no drop back this tick:
// the next tick starts from there (1 um, a tenth of the 0.01 mm a proxy may float).
constexpr double kSlideGap = 1e-6;

// Beyond the touching band, how far a face the proxy is over may lie and still count as one it
// rests on (rest_on_faces): a proxy in a concave crease is nanometres off one of the two faces
// after a push-out or a slide along the other, and a reaction taken from the nearer face alone
// acted up to r sin(half the crease angle) off the crease. A tenth of the kSlideGap below.
constexpr double kRestBand = 1e-7;
// How far in front of such a face the tangent point of a touched face of the same body must be
// for the pair to be a concave crease: a convex neighbour's shared edge lies on its plane (to
// rounding), and a proxy sliding over a convex facet's edge rests on that edge alone.
constexpr double kConcaveMargin = 1e-9;

// The faces a gather found just beyond the touching band (or, at the end of a move, outside the
// last pass's planes) whose closest point lies inside them: candidates for rest_on_faces.
struct NearFaces {
  std::array<Candidate, kMaxConstraints> items;
  std::size_t count = 0;
  glm::dvec3 at{0.0};  // where the gather was
  bool valid = false;
};

// Adds the plane to the set: a parallel one merges into the first (the lowest body and
// triangle id), the nearest kMaxConstraints are kept.
void add_plane(const Constraint& item, ConstraintSet& out) {
  for (std::size_t k = 0; k < out.count; ++k) {
    if (glm::dot(out.items[k].normal, item.normal) > 1.0 - kParallel) {
      out.items[k].distance_m = std::min(out.items[k].distance_m, item.distance_m);
      return;
    }
  }
  if (out.count < kMaxConstraints) {
    out.items[out.count++] = item;
    return;
  }
  std::size_t far = 0;
  for (std::size_t k = 1; k < out.count; ++k) {
    if (out.items[k].distance_m > out.items[far].distance_m) far = k;
  }
  if (item.distance_m < out.items[far].distance_m) out.items[far] = item;
}

// The planes a sphere at x touches: every triangle within reach_m, as unit normals (add_plane),
// and a round body's exact surface, its outward normal. The gather reaches kRestBand further,
// and what it finds there inside a face goes to near (a round surface is smooth and convex: no
// crease to rest in).
void collect_constraints(ProximityScene& scene, std::size_t finger, const glm::dvec3& x, double reach_m,
                         ConstraintSet& out, NearFaces& near) {
  out.count = 0;
  near = NearFaces{};
  near.at = x;
  near.valid = scene.gather(x, x, reach_m + kRestBand, finger);  // on overflow the gathered ones are still the right kind
  const ProximityModel& model = scene.model();
  for (const Candidate& c : scene.gathered()) {
    const BodyPose& pose = scene.pose(c.body);
    const glm::dvec3 p = to_body(pose, x);
    glm::dvec3 n(0.0);
    if (const RoundSurface* round = model.round_surface(c.body)) {
      glm::dvec3 on_surface;
      if (c.distance_m > reach_m || !closest_on_round(*round, p, on_surface, n)) continue;
    } else {
      glm::dvec3 a, b, cc;
      model.triangle_in_body(c.body, c.triangle, a, b, cc);
      const ClosestOnTriangle closest = closest_point_on_triangle(p, a, b, cc);
      if (c.distance_m > reach_m) {
        if (closest.on_face_interior && near.count < near.items.size()) near.items[near.count++] = c;
        continue;
      }
      if (!contact_normal(p, closest, a, b, cc, n)) continue;
    }
    add_plane(Constraint{glm::normalize(pose.orientation * n), c.body, c.triangle, c.distance_m}, out);
  }
  for (std::size_t k = 0; k < out.count; ++k) out.normals[k] = out.items[k].normal;
}

// Whether any of the constraints' triangles (or round surfaces) is still within reach of a
// sphere at x.
bool still_touching(const ProximityScene& scene, const ConstraintSet& cs, const glm::dvec3& x, double reach_m) {
  for (std::size_t k = 0; k < cs.count; ++k) {
    const glm::dvec3 p = to_body(scene.pose(cs.items[k].body), x);
    if (const RoundSurface* round = scene.model().round_surface(cs.items[k].body)) {
      if (round_distance(*round, p) <= reach_m) return true;
      continue;
    }
    glm::dvec3 a, b, c;
    scene.model().triangle_in_body(cs.items[k].body, cs.items[k].triangle, a, b, c);
    if (point_triangle_distance(p, a, b, c) <= reach_m) return true;
  }
  return false;
}

// The plane a body moved into the sphere through (or rounding ate the skin): the deepest one
// nearer than limit_m, or cs.count if none is.
std::size_t deepest_overlap(const ConstraintSet& cs, double limit_m) {
  std::size_t deepest = cs.count;
  for (std::size_t k = 0; k < cs.count; ++k) {
    if (cs.items[k].distance_m < limit_m &&
        (deepest == cs.count || cs.items[k].distance_m < cs.items[deepest].distance_m)) {
      deepest = k;
    }
  }
  return deepest;
}

// Where a contact pass aims: the frictionless goal (the device point projected onto the cone of
// the planes), moved by the friction cone; out gets the goal, depth, normal and touched body.
// The first contact pass of a tick updates the stick-slip state (decided), later ones keep it.
glm::dvec3 pass_target(const ContactModel& model, std::size_t finger, const glm::dvec3& x, const glm::dvec3& xd,
                       const ConstraintSet& cs, ProxyState& ps, bool& decided, ProxyOutcome& out) {
  const ConeProjection proj = project_onto_cone({cs.normals.data(), cs.count}, xd - x);
  out.goal = x + proj.z;
  out.active_count = proj.active_count;
  out.depth_m = proj.active_count > 0 ? glm::length(out.goal - xd) : 0.0;
  out.in_contact = out.depth_m > 0.0;
  if (!out.in_contact) {
    out.body = kNoBody;
    return out.goal;
  }
  out.normal = (out.goal - xd) / out.depth_m;
  // the touched body: the plane the device pushes into hardest (lowest id on a tie)
  double push = -1.0;
  for (std::size_t k = 0; k < cs.count; ++k) {
    const double p = -glm::dot(cs.items[k].normal, xd - x);
    if (p > push) {
      push = p;
      out.body = cs.items[k].body;
    }
  }
  const FrictionConeStep step = friction_cone_step(x, out.goal, out.depth_m, model.friction(finger, out.body),
                                                   model.finger(finger).hysteresis, ps.slipping, !decided);
  decided = true;
  ps.slipping = step.slipping;
  return step.target;
}

// The point u / r below the proxy at which planes with these unit normals, each r from the
// proxy centre, meet: n_k . u = 1 for each, u in their span (the minimum-norm solution, from the
// Gram matrix). One plane: its normal; two: their crease's nearest point, (n1 + n2) / (1 + n1.n2);
// three: their corner. False where the planes are too near parallel (or, for two, opposite) for
// the point to be well placed.
bool planes_meet(const glm::dvec3* n, std::size_t count, glm::dvec3& u) {
  if (count == 1) {
    u = n[0];
    return true;
  }
  if (count == 2) {
    const double c = glm::dot(n[0], n[1]);
    if (!(1.0 + c > 1e-3 && 1.0 - c > 1e-9)) return false;
    u = (n[0] + n[1]) / (1.0 + c);
    return true;
  }
  // G lambda = (1, 1, 1), u = sum lambda_k n_k, by Cramer's rule on the symmetric Gram matrix
  const double g01 = glm::dot(n[0], n[1]), g02 = glm::dot(n[0], n[2]), g12 = glm::dot(n[1], n[2]);
  const double det = 1.0 + 2.0 * g01 * g02 * g12 - g01 * g01 - g02 * g02 - g12 * g12;
  if (!(det > 1e-6)) return false;
  const double l0 = (1.0 - g12 * g12) - (g01 - g02 * g12) + (g01 * g12 - g02);
  const double l1 = (1.0 - g02 * g02) - (g01 - g12 * g02) + (g01 * g02 - g12);
  const double l2 = (1.0 - g01 * g01) - (g02 - g01 * g12) + (g02 * g01 - g12);
  u = (n[0] * l0 + n[1] * l1 + n[2] * l2) / det;
  return true;
}

// Whether the face (a, b, c) with unit normal n (body frame, towards the proxy at p) has in
// front of it, by kConcaveMargin, the point nearest p of one of the first `count` planes of
// `body`: the two make a concave crease.
bool concave_with(const ProximityModel& model, const ConstraintSet& cs, std::size_t count, std::uint32_t body,
                  const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& n) {
  for (std::size_t k = 0; k < count; ++k) {
    if (cs.items[k].body != body) continue;
    glm::dvec3 ta, tb, tc;
    model.triangle_in_body(body, cs.items[k].triangle, ta, tb, tc);
    if (glm::dot(n, closest_point_on_triangle(p, ta, tb, tc).point - a) > kConcaveMargin) return true;
  }
  return false;
}

// The faces the proxy rests on where it stopped: the last pass's planes, and any face it is over
// within kRestBand beyond the touching band that makes a concave crease with one of them (from
// the last pass's gather if that was here, else gathered again: the move's casts keep what that
// needs); then where each plane's share of the reaction acts.
// On one face of a body, its tangent point; on several (a concave crease or corner), the point
// where their planes, r from the proxy centre, meet nearest to it, for all of them: their normal
// forces all pass through the centre, so a push into the crease acts on it, not at one face's
// tangent point beside it. The planes are those the device pushes into, the three it pushes
// hardest at most.
void rest_on_faces(ProximityScene& scene, std::size_t finger, double r, double reach, const glm::dvec3& xd,
                   ConstraintSet& cs, NearFaces& near, ProxyOutcome& out) {
  const glm::dvec3 x = out.position;
  const ProximityModel& model = scene.model();
  // a crease is two faces of one body: none on bodies that are convex (the common case)
  bool creases = false;
  for (std::size_t k = 0; k < cs.count && !creases; ++k) creases = !model.convex(model.mesh_index_of(cs.items[k].body));
  if (!creases) {
    near.count = 0;
  } else if (!near.valid || near.at != x) {
    near = NearFaces{};
    near.valid = scene.gather(x, x, reach + kRestBand, finger);
    for (const Candidate& c : scene.gathered()) {
      bool known = false;
      for (std::size_t k = 0; k < cs.count && !known; ++k) known = cs.items[k].body == c.body && cs.items[k].triangle == c.triangle;
      const bool face = model.round_surface(c.body) == nullptr;  // a round surface has no crease
      if (!known && face && near.count < near.items.size()) near.items[near.count++] = c;
    }
  }
  const std::size_t touched = cs.count;
  for (std::size_t i = 0; i < near.count; ++i) {
    const Candidate& c = near.items[i];
    glm::dvec3 a, b, cc;
    model.triangle_in_body(c.body, c.triangle, a, b, cc);
    const BodyPose& pose = scene.pose(c.body);
    const glm::dvec3 p = to_body(pose, x);
    const ClosestOnTriangle closest = closest_point_on_triangle(p, a, b, cc);
    glm::dvec3 n(0.0);
    if (!closest.on_face_interior || !contact_normal(p, closest, a, b, cc, n)) continue;
    if (!concave_with(model, cs, touched, c.body, p, a, n)) continue;
    add_plane(Constraint{glm::normalize(pose.orientation * n), c.body, c.triangle, c.distance_m}, cs);
  }
  for (std::size_t k = 0; k < cs.count; ++k) {
    cs.normals[k] = cs.items[k].normal;
    cs.items[k].point = x - cs.items[k].normal * r;
  }
  for (std::size_t k = 0; k < cs.count; ++k) {
    // the first plane of each body decides for all of its planes
    bool seen = false;
    for (std::size_t j = 0; j < k && !seen; ++j) seen = cs.items[j].body == cs.items[k].body;
    if (seen) continue;
    std::array<glm::dvec3, 3> pushed;
    std::array<double, 3> push{};
    std::size_t count = 0;
    for (std::size_t j = k; j < cs.count; ++j) {
      const double p = -glm::dot(cs.items[j].normal, xd - x);
      if (cs.items[j].body != cs.items[k].body || !(p > 0.0)) continue;
      // keep the three pushed hardest, in order
      std::size_t at = std::min<std::size_t>(count, 2);
      if (count == 3 && !(p > push[2])) continue;
      while (at > 0 && p > push[at - 1]) {
        push[at] = push[at - 1];
        pushed[at] = pushed[at - 1];
        --at;
      }
      push[at] = p;
      pushed[at] = cs.items[j].normal;
      count = std::min<std::size_t>(count + 1, 3);
    }
    if (count < 2) continue;
    glm::dvec3 u(0.0);
    if (!planes_meet(pushed.data(), count, u) && (count == 2 || !planes_meet(pushed.data(), 2, u))) continue;
    const glm::dvec3 point = x - u * r;
    for (std::size_t j = k; j < cs.count; ++j) {
      if (cs.items[j].body == cs.items[k].body) cs.items[j].point = point;
    }
    if (cs.items[k].body == out.body) out.contact_point = point;
  }
}

}  // namespace

void move_bodies(std::span<const BodyPose> poses_in, ContactState& state) {
  // unit quaternions (set_poses normalises them): a proxy carried into a body's frame and back
  // must land where it was; only the top level changes
  for (std::uint32_t b = 0; b < state.last_poses.size(); ++b) state.last_poses[b] = state.scene.pose(b);
  state.scene.set_poses(poses_in);
}

bool start_proxy(const ContactModel& model, std::size_t finger, const glm::dvec3& xd, ContactState& state) {
  ProxyState& ps = state.proxies[finger];
  // placed inside a body a proxy would be held there from within and pull the device in, and one
  // placed on a surface has no side to leave by
  if (!ps.has_velocity) {
    const glm::dvec3 at = ps.placed ? ps.position_m : xd;
    const std::uint32_t inside =
        state.scene.inside_body(at, model.finger(finger).radius_m + 0.5 * model.settings().skin_m);
    if (inside != kNoBody) {
      ps = ProxyState{};  // not placed: the next update tries again at its device point
      ps.record.device_point_m = xd;
      ps.record.proxy_point_m = xd;
      ps.record.contact_point_m = xd;
      ps.record.body = inside;
      ps.record.waiting_outside = true;
      return false;
    }
  }
  if (!ps.placed) state.place_proxy(finger, xd);
  return true;
}

// A body other than the one the proxy rides on that moved since the last tick may have moved
// into the proxy: its motion relative to the proxy is a sweep in its frame, from where the proxy
// was in its last pose to where it is in this one, here done in world at this pose. Where that
// meets the surface, the body has pushed the proxy there, whatever its speed. Bodies that did
// not move cost one comparison. A proxy placed this tick had no place among last tick's poses.
glm::dvec3 carry_proxy(const ContactModel& model, std::size_t finger, ContactState& state) {
  const ProxyState& ps = state.proxies[finger];
  const glm::dvec3 ridden =
      ps.anchor_body == kNoBody ? ps.position_m : to_world(state.scene.pose(ps.anchor_body), ps.position_m);
  if (!state.have_last_poses || !ps.has_velocity) return ridden;
  glm::dvec3 start = ridden;
  const double radius = model.finger(finger).radius_m + model.settings().skin_m;
  for (std::uint32_t b = 0; b < state.last_poses.size(); ++b) {
    const BodyPose& now = state.scene.pose(b);
    const BodyPose& last = state.last_poses[b];
    if (b == ps.anchor_body || (now.position_m == last.position_m && now.orientation == last.orientation)) continue;
    const glm::dvec3 from = to_world(now, to_body(last, ps.last_proxy_world_m));
    if (from == start) continue;
    const CastHit hit =
        state.scene.sphere_cast({.start_m = from, .end_m = start, .radius_m = radius, .cache = finger, .only_body = b});
    if (hit.hit()) start = from + (start - from) * hit.fraction;
  }
  return start;
}

ProxyOutcome move_proxy(const ContactModel& model, std::size_t finger, const glm::dvec3& start, const glm::dvec3& xd,
                        ProximityScene& scene, ProxyState& ps, ConstraintSet& cs) {
  const double r = model.finger(finger).radius_m, skin = model.settings().skin_m;
  const double radius = r + skin;
  const double reach = radius + skin;  // touching band: the skin plus as much again
  const double keep = reach + kRestBand;  // what the next gather asks for (collect_constraints)
  NearFaces near;
  ProxyOutcome out;
  glm::dvec3 x = start;
  out.visit(x);
  bool decided = false, settled = false;
  int push_outs = 0;
  // the last contact normal, this tick's or the last tick's: where to look first when the proxy
  // has lifted off a surface it slid over
  glm::dvec3 last_normal = ps.record.in_contact ? ps.record.normal : glm::dvec3(0.0);
  for (int pass = 0; pass <= kMaxPasses && !settled; ++pass) {
    collect_constraints(scene, finger, x, reach, cs, near);
    const bool last = pass == kMaxPasses;  // out of passes: only describe where the proxy is
    // a body moved into the sphere (or rounding ate the skin): push out along the deepest normal
    const std::size_t deepest = deepest_overlap(cs, r + 0.5 * skin);
    if (deepest < cs.count && push_outs < kMaxPushOuts && !last) {
      ++push_outs;
      const glm::dvec3 out_to = x + cs.items[deepest].normal * (radius - cs.items[deepest].distance_m);
      const CastHit block =
          scene.sphere_cast({.start_m = x, .end_m = out_to, .radius_m = r, .cache = finger, .keep_m = keep});
      x = block.hit() ? x + (out_to - x) * block.fraction : out_to;
      out.visit(x);
      --pass;
      continue;
    }
    const glm::dvec3 target = pass_target(model, finger, x, xd, cs, ps, decided, out);
    if (target == x || last) break;
    // a proxy that slid off a facet floats at most kSlideGap above the next one: look there
    // first (a few micrometres of a motion millimetres long)
    double first_window = 0.0;
    if (cs.count == 0) {
      const double down = -glm::dot(last_normal, glm::normalize(target - x));
      if (down > 0.05) first_window = 4.0 * (kSlideGap + reach - r) / down;
    }
    if (out.in_contact) last_normal = out.normal;
    // it keeps what the next pass's constraints will need where it stops
    const CastHit hit = scene.sphere_cast({.start_m = x, .end_m = target, .radius_m = radius, .cache = finger,
                                           .keep_m = keep, .first_window_m = first_window});
    if (!hit.hit()) {
      x = target;
      out.visit(x);
      // sliding along a plane can leave a convex surface (the tangent plane of an edge or a
      // facet): if no touched triangle is within reach any more, drop back onto the surface
      // and slide again. Without passes left for both, end on this slide: the cone holds
      // exactly and the gap is the square of a slide that shrinks with every round.
      settled = !out.in_contact || still_touching(scene, cs, x, reach + kSlideGap) || pass + 2 >= kMaxPasses;
      continue;
    }
    x = x + (target - x) * hit.fraction;
    out.visit(x);
  }
  if (!out.in_contact) ps.slipping = false;
  out.position = x;
  out.contact_point = x - out.normal * r;
  if (out.in_contact) rest_on_faces(scene, finger, r, reach, xd, cs, near, out);
  return out;
}

}  // namespace graspsim::contact
