// Narrowphase stage: a manifold per touching pair (per touching part pair for compounds), with
// last step's impulses carried over to the points whose feature ids persist, or failing that
// to the nearest old point (warm starting, Catto 2005).
#include <cmath>
#include <utility>

#include "sim/math.hpp"
#include "sim/narrowphase.hpp"
#include "sim/stages.hpp"

namespace graspsim::sim {
namespace {

// World box of a body-frame box at a pose, grown by margin.
void world_box(const Pose& pose, const glm::dvec3& center, const glm::dvec3& half, double margin, glm::dvec3& lo,
               glm::dvec3& hi) {
  const glm::dmat3 r = glm::mat3_cast(pose.orientation);
  const glm::dvec3 c = pose.position_m + r * center;
  glm::dvec3 e;
  for (int k = 0; k < 3; ++k) e[k] = std::abs(r[0][k]) * half.x + std::abs(r[1][k]) * half.y + std::abs(r[2][k]) * half.z + margin;
  lo = c - e, hi = c + e;
}

// The shapes of a pair: a body's own, or each part of a compound whose box reaches the other
// body's box (a half-space has no box: every part may reach it).
struct PartRange {
  std::size_t count = 1;
  bool compound = false;
};

PartRange parts_of(const Body& b) { return b.kind == ShapeKind::compound ? PartRange{b.parts.size(), true} : PartRange{}; }

bool part_reaches(const Body& b, const Pose& pb, std::size_t k, const glm::dvec3& lo, const glm::dvec3& hi, double margin) {
  glm::dvec3 plo, phi;
  world_box(pb, b.parts[k].bounds_center_m, b.parts[k].bounds_half_m, margin, plo, phi);
  return !glm::any(glm::greaterThan(plo, hi)) && !glm::any(glm::lessThan(phi, lo));
}

// Last step's impulses onto the new points: by feature id, else from the nearest old point
// left, within `near`. Where two faces of the same size lie on each other (a tower of equal
// boxes), a corner is an incident vertex one step and a clipped edge the next as the stack
// micro-rocks: its id changes, not its place. Without its warm start the soft step's tower of
// 20 boxes of 4 cm leaned 4.2 mm in 10 s, with it 0.2 mm (issue 27).
void carry_impulses(const ContactManifold& prev, double near, ContactManifold& m) {
  bool used[4] = {false, false, false, false};
  bool found[4] = {false, false, false, false};
  for (std::uint32_t q = 0; q < m.point_count; ++q)
    for (std::uint32_t r = 0; r < prev.point_count; ++r)
      if (!used[r] && prev.points[r].id == m.points[q].id) {
        used[r] = found[q] = true;
        m.points[q].normal_impulse_n_s = prev.points[r].normal_impulse_n_s;
        m.points[q].tangent_impulse_n_s = prev.points[r].tangent_impulse_n_s;
        break;
      }
  for (std::uint32_t q = 0; q < m.point_count; ++q) {
    if (found[q]) continue;
    std::uint32_t best = 4;
    double best_d2 = near * near;
    for (std::uint32_t r = 0; r < prev.point_count; ++r) {
      const glm::dvec3 d = prev.points[r].position_m - m.points[q].position_m;
      if (!used[r] && glm::dot(d, d) <= best_d2) best = r, best_d2 = glm::dot(d, d);
    }
    if (best == 4) continue;
    used[best] = true;
    m.points[q].normal_impulse_n_s = prev.points[best].normal_impulse_n_s;
    m.points[q].tangent_impulse_n_s = prev.points[best].tangent_impulse_n_s;
  }
}

}  // namespace

std::size_t update_contacts(const Model& model, State& s) {
  StepScratch& w = s.scratch;
  const NarrowphaseBuffers buffers{w.vertices_m, w.face_normals, w.edge_arcs, w.clip_in_m, w.clip_out_m, w.clip_in_ids, w.clip_out_ids, w.candidates, w.face_sides};
  const double dt = model.settings.dt_s;
  const double spec = model.settings.speculative_distance_m;
  const double near = 0.25 * spec;
  std::size_t count = 0, old = 0, dropped = 0;
  ContactManifold spare;  // where pairs go once the cache is full, to be counted
  for (std::size_t p = 0; p < w.pair_count; ++p) {
    const auto a = static_cast<BodyId>(w.pairs[p] >> 32);
    const auto b = static_cast<BodyId>(w.pairs[p] & 0xffffffffu);
    // contacts are kept as far out as the pair can close in one step, so none is missed
    const double margin = spec + dt * (speed_bound(model, s, a) + speed_bound(model, s, b));
    const Body& ba = model.bodies[a];
    const Body& bb = model.bodies[b];
    const Pose pa = s.pose(a), pb = s.pose(b);
    const PartRange ra = parts_of(ba), rb = parts_of(bb);
    for (std::size_t i = 0; i < ra.count; ++i) {
      // a part of a must reach b's box (b's broadphase box, which holds every part of b)
      if (ra.compound && bb.kind != ShapeKind::half_space &&
          !part_reaches(ba, pa, i, w.bounds_min_m[b], w.bounds_max_m[b], margin))
        continue;
      glm::dvec3 lo(-INFINITY), hi(INFINITY);
      if (ra.compound && rb.compound) world_box(pa, ba.parts[i].bounds_center_m, ba.parts[i].bounds_half_m, 0.0, lo, hi);
      else if (rb.compound && ba.kind != ShapeKind::half_space) lo = w.bounds_min_m[a], hi = w.bounds_max_m[a];
      for (std::size_t j = 0; j < rb.count; ++j) {
        if (rb.compound && !part_reaches(bb, pb, j, lo, hi, margin)) continue;
        ContactManifold& m = count < w.new_manifolds.size() ? w.new_manifolds[count] : spare;
        m.body_a = a;
        m.body_b = b;
        m.parts = static_cast<std::uint32_t>((i << 16) | j);
        // the old manifolds are in the same order: walk them alongside
        while (old < s.manifold_count && s.manifolds[old].before(m)) ++old;
        const ContactManifold* prev_pair =
            old < s.manifold_count && s.manifolds[old].same_pair(m) ? &s.manifolds[old] : nullptr;
        collide_shapes(ra.compound ? part_of(ba, i) : shape_of(ba), pa, rb.compound ? part_of(bb, j) : shape_of(bb), pb,
                       margin, buffers, prev_pair, m);
        if (m.point_count == 0) continue;
        if (&m == &spare) {
          ++dropped;
          continue;
        }
        m.angular_impulse_n_m_s = glm::dvec3(0.0);
        if (prev_pair) {
          m.angular_impulse_n_m_s = prev_pair->angular_impulse_n_m_s;
          carry_impulses(*prev_pair, near, m);
        }
        ++count;
      }
    }
  }
  std::swap(s.manifolds, w.new_manifolds);
  s.manifold_count = count;
  return dropped;
}

}  // namespace graspsim::sim
