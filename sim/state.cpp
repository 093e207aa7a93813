// State creation, hashing and serialisation. One field visitor drives all three, so the hash
// and the saved bytes always cover the same fields.
#include "sim/state.hpp"

#include "sim/hash.hpp"

#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace graspsim::sim {
namespace {

constexpr std::uint32_t format_magic = 0x53494d33;  // "SIM3": kinematic targets, compound parts

struct Writer {
  std::vector<std::uint8_t>& out;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const std::uint8_t*>(p);
    out.insert(out.end(), c, c + n);
  }
};

struct Reader {
  std::span<const std::uint8_t> in;
  std::size_t at = 0;
  void bytes(void* p, std::size_t n) {
    if (at + n > in.size()) throw std::invalid_argument("sim::restore_state: the saved bytes are truncated");
    std::memcpy(p, in.data() + at, n);
    at += n;
  }
};

// Visits every field the step reads, in a fixed order. Sink::bytes reads or writes raw bits.
template <class Sink, class S>
void visit_fields(Sink& sink, S& state) {
  auto scalar = [&](auto& v) { sink.bytes(&v, sizeof v); };
  auto vec3s = [&](auto& vs) {
    for (auto& v : vs) sink.bytes(&v[0], 3 * sizeof(double));
  };
  std::uint32_t magic = format_magic;
  auto bodies = static_cast<std::uint64_t>(state.position_m.size());
  scalar(magic);
  scalar(bodies);
  if (magic != format_magic) throw std::invalid_argument("sim::restore_state: the bytes are not a saved sim state");
  if (bodies != state.position_m.size())
    throw std::invalid_argument("sim::restore_state: the saved state has " + std::to_string(bodies) +
                                " bodies but the model has " + std::to_string(state.position_m.size()));
  scalar(state.step_count);
  scalar(state.time_s);
  vec3s(state.position_m);
  for (auto& q : state.orientation) {
    scalar(q.w), scalar(q.x), scalar(q.y), scalar(q.z);
  }
  vec3s(state.linear_velocity_m_per_s);
  vec3s(state.angular_velocity_rad_per_s);
  vec3s(state.external_force_n);
  vec3s(state.external_torque_n_m);
  for (std::size_t i = 0; i < state.kinematic_target.size(); ++i) {
    auto& t = state.kinematic_target[i];
    sink.bytes(&t.position_m[0], 3 * sizeof(double));
    scalar(t.orientation.w), scalar(t.orientation.x), scalar(t.orientation.y), scalar(t.orientation.z);
    scalar(state.kinematic_target_set[i]);
  }
  vec3s(state.contact_force_n);
  vec3s(state.contact_torque_n_m);
  auto count = static_cast<std::uint64_t>(state.manifold_count);
  scalar(count);
  if (count > state.manifolds.size())
    throw std::invalid_argument("sim::restore_state: the saved state has more contacts than the model has room for");
  if constexpr (std::is_same_v<Sink, Reader>) state.manifold_count = static_cast<std::size_t>(count);
  for (std::size_t i = 0; i < count; ++i) {
    auto& m = state.manifolds[i];
    scalar(m.body_a), scalar(m.body_b), scalar(m.parts), scalar(m.point_count);
    sink.bytes(&m.normal[0], 3 * sizeof(double));
    sink.bytes(&m.angular_impulse_n_m_s[0], 3 * sizeof(double));
    if (m.point_count > 4) throw std::invalid_argument("sim::restore_state: a saved manifold has more than 4 points");
    for (std::uint32_t k = 0; k < m.point_count; ++k) {
      auto& p = m.points[k];
      sink.bytes(&p.position_m[0], 3 * sizeof(double));
      scalar(p.separation_m), scalar(p.id), scalar(p.normal_impulse_n_s), scalar(p.position_impulse_n_s);
      sink.bytes(&p.tangent_impulse_n_s[0], 3 * sizeof(double));
    }
  }
}

}  // namespace

void StepScratch::resize_like(const StepScratch& o) {
  auto size = [](auto& mine, const auto& theirs) {
    if (mine.size() != theirs.size()) mine.resize(theirs.size());
  };
  size(bounds_min_m, o.bounds_min_m);
  size(bounds_max_m, o.bounds_max_m);
  sweep_order = o.sweep_order;  // must stay a permutation of the bodies
  size(pairs, o.pairs);
  pair_count = 0;
  size(new_manifolds, o.new_manifolds);
  size(constraints, o.constraints);
  size(inverse_inertia_world, o.inverse_inertia_world);
  size(velocity_changes, o.velocity_changes);
  size(pseudo_linear_m_per_s, o.pseudo_linear_m_per_s);
  size(pseudo_angular_rad_per_s, o.pseudo_angular_rad_per_s);
  size(moved_m, o.moved_m);
  size(turned_rad, o.turned_rad);
  size(vertices_m, o.vertices_m);
  size(face_normals, o.face_normals);
  size(edge_arcs, o.edge_arcs);
  size(face_sides, o.face_sides);
  size(clip_in_m, o.clip_in_m);
  size(clip_out_m, o.clip_out_m);
  size(clip_in_ids, o.clip_in_ids);
  size(clip_out_ids, o.clip_out_ids);
  size(candidates, o.candidates);
}

State make_state(const Model& model) {
  const std::size_t n = model.body_count();
  State s;
  s.position_m.resize(n);
  s.orientation.resize(n);
  s.linear_velocity_m_per_s.resize(n);
  s.angular_velocity_rad_per_s.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Body& b = model.bodies[i];
    s.position_m[i] = b.initial_pose.position_m;
    s.orientation[i] = b.initial_pose.orientation;
    s.linear_velocity_m_per_s[i] = b.initial_linear_velocity_m_per_s;
    s.angular_velocity_rad_per_s[i] = b.initial_angular_velocity_rad_per_s;
  }
  s.external_force_n.assign(n, glm::dvec3(0.0));
  s.external_torque_n_m.assign(n, glm::dvec3(0.0));
  s.kinematic_target.assign(n, Pose{});
  s.kinematic_target_set.assign(n, 0);
  s.contact_force_n.assign(n, glm::dvec3(0.0));
  s.contact_torque_n_m.assign(n, glm::dvec3(0.0));
  s.manifolds.resize(model.max_contact_pairs);

  // scratch: sized once here so that the step never allocates
  StepScratch& w = s.scratch;
  w.bounds_min_m.resize(n);
  w.bounds_max_m.resize(n);
  w.sweep_order.resize(n);
  for (std::size_t i = 0; i < n; ++i) w.sweep_order[i] = static_cast<BodyId>(i);
  w.pairs.resize(2 * model.max_contact_pairs);  // bounds may overlap without touching
  w.new_manifolds.resize(model.max_contact_pairs);
  w.constraints.resize(model.max_contact_pairs);
  w.inverse_inertia_world.resize(n);
  w.velocity_changes.resize(n);
  w.pseudo_linear_m_per_s.resize(n);
  w.pseudo_angular_rad_per_s.resize(n);
  w.moved_m.resize(n);
  w.turned_rad.resize(n);
  w.vertices_m.resize(std::max<std::size_t>(model.max_polytope_vertices, 8));
  w.face_normals.resize(std::max<std::size_t>(model.max_polytope_faces, 6));
  w.edge_arcs.resize(std::max<std::size_t>(model.max_polytope_edges, 12));
  w.face_sides.resize(w.face_normals.size());
  const std::size_t clip = 2 * model.max_face_vertices + 8;
  w.clip_in_m.resize(clip);
  w.clip_out_m.resize(clip);
  w.clip_in_ids.resize(clip);
  w.clip_out_ids.resize(clip);
  w.candidates.resize(std::max(clip, w.vertices_m.size()));
  return s;
}

std::uint64_t hash_state(const State& state) {
  Fnv1a h;
  visit_fields(h, const_cast<State&>(state));  // the hasher only reads
  return h.value;
}

void save_state(const State& state, std::vector<std::uint8_t>& bytes_out) {
  bytes_out.clear();
  Writer w{bytes_out};
  visit_fields(w, const_cast<State&>(state));  // the writer only reads
}

void restore_state(const Model& model, std::span<const std::uint8_t> bytes, State& state_out) {
  if (state_out.position_m.size() != model.body_count() || state_out.manifolds.size() != model.max_contact_pairs)
    state_out = make_state(model);
  Reader r{bytes};
  visit_fields(r, state_out);
  if (r.at != bytes.size()) throw std::invalid_argument("sim::restore_state: extra bytes after the saved state");
}

}  // namespace graspsim::sim
