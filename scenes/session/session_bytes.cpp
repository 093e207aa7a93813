// The session state's byte form (session_bytes.hpp). Sections in a fixed order, each its length
// and its bytes, behind a header: a magic, the version, the scene's hash and the state's hash, so
// that bytes of another scene or version are refused before anything is read, and a restore that
// did not give back the saved state (bytes damaged on the way) is caught by its hash.
#include "scenes/session/session_bytes.hpp"

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace graspsim::scenes {
namespace {

constexpr char kMagic[8] = {'g', 's', 's', 'e', 's', 's', 'i', 'o'};

struct Header {
  char magic[8];
  std::uint32_t version = kSessionBytesVersion;
  std::uint32_t has_whole_hand = 0;
  std::uint64_t scene_hash = 0;
  std::uint64_t state_hash = 0;
  std::uint64_t tick = 0;
};
static_assert(std::is_trivially_copyable_v<Header> && sizeof(Header) == 40);

// The session's own fields and the whole hand's, plain values written as their bits.
static_assert(std::is_trivially_copyable_v<Clutch> && std::is_trivially_copyable_v<sim::Pose>);
static_assert(std::is_trivially_copyable_v<sim::StepReport> && std::is_trivially_copyable_v<SessionState::Refusal>);
static_assert(std::is_trivially_copyable_v<DivergedBody> && std::is_trivially_copyable_v<avatar::SegmentContact>);
static_assert(std::is_trivially_copyable_v<FrictionAnchors> && std::is_trivially_copyable_v<glm::dvec3>);

class Out {
 public:
  explicit Out(std::vector<std::uint8_t>& out) : out_(out) {}
  template <class T>
  void values(const T* v, std::size_t n) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(v);
    out_.insert(out_.end(), p, p + n * sizeof(T));
  }
  template <class T>
  void value(const T& v) { values(&v, 1); }
  // A section: its length, then what `write` appends.
  template <class Write>
  void section(Write&& write) {
    const std::size_t at = out_.size();
    value(std::uint64_t{0});
    write();
    const std::uint64_t length = out_.size() - at - sizeof(std::uint64_t);
    std::memcpy(out_.data() + at, &length, sizeof length);
  }

 private:
  std::vector<std::uint8_t>& out_;
};

class In {
 public:
  explicit In(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  template <class T>
  void values(T* v, std::size_t n) {
    if (bytes_.size() - at_ < n * sizeof(T)) truncated();
    std::memcpy(static_cast<void*>(v), bytes_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
  }
  template <class T>
  void value(T& v) { values(&v, 1); }
  std::span<const std::uint8_t> section() {
    std::uint64_t length = 0;
    value(length);
    if (bytes_.size() - at_ < length) truncated();
    const std::span<const std::uint8_t> s = bytes_.subspan(at_, length);
    at_ += length;
    return s;
  }
  bool done() const { return at_ == bytes_.size(); }
  [[noreturn]] static void truncated() {
    throw std::invalid_argument("restore: the saved session is truncated (give all the bytes save() returned)");
  }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t at_ = 0;
};

template <class Io, class W>
void whole_hand_fields(Io& io, W& w) {
  io.values(w.q.data(), static_cast<std::size_t>(w.q.size()));
  io.value(w.contact_count);
  io.value(w.contacts);
  io.value(w.bodies);
  io.value(w.parts);
  io.value(w.anchors);
  io.value(w.friction_n);
  io.values(w.result.q.data(), static_cast<std::size_t>(w.result.q.size()));
  io.value(w.result.force_n);
  io.value(w.result.gap_m);
  io.value(w.result.contacts);
  io.value(w.contacts_left_out);
}

template <class Io, class S>
void own_fields(Io& io, S& s) {
  io.values(s.device_points_m.data(), s.device_points_m.size());
  io.values(s.body_poses.data(), s.body_poses.size());
  io.values(s.clutches.data(), s.clutches.size());
  io.value(s.last_step);
  io.value(s.status);
  io.value(s.refusal);
  io.value(s.diverged);
}

}  // namespace

std::vector<std::uint8_t> save_session(const SessionModel& model, const SessionState& state, std::uint64_t scene_hash) {
  (void)model;
  std::vector<std::uint8_t> bytes;
  Out out(bytes);
  Header h;
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.has_whole_hand = state.whole_hand ? 1u : 0u;
  h.scene_hash = scene_hash;
  h.state_hash = hash_session(state);
  h.tick = state.tick;
  out.value(h);
  std::vector<std::uint8_t> part;
  sim::save_state(state.sim, part);
  out.section([&] { out.values(part.data(), part.size()); });
  out.section([&] { state.contact.append_bytes(bytes); });
  avatar::save_state(state.hand, part);
  out.section([&] { out.values(part.data(), part.size()); });
  out.section([&] {
    if (state.whole_hand) whole_hand_fields(out, *state.whole_hand);
  });
  out.section([&] { own_fields(out, state); });
  return bytes;
}

void restore_session(const SessionModel& model, std::span<const std::uint8_t> bytes, std::uint64_t scene_hash,
                     SessionState& state) {
  In in(bytes);
  Header h;
  if (bytes.size() < sizeof h || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw std::invalid_argument("restore: these bytes are not a saved graspsim session (give what save() returned)");
  }
  in.value(h);
  if (h.version != kSessionBytesVersion) {
    throw std::invalid_argument("restore: the session was saved in format version " + std::to_string(h.version) +
                                "; this graspsim reads version " + std::to_string(kSessionBytesVersion) +
                                " (save it again with this version)");
  }
  if (h.scene_hash != scene_hash) {
    char names[96];
    std::snprintf(names, sizeof names, "%016llx, this session's is %016llx", static_cast<unsigned long long>(h.scene_hash),
                  static_cast<unsigned long long>(scene_hash));
    throw std::invalid_argument(std::string("restore: the session was saved from another scene (its scene hash ") + names +
                                "): restore it into a Session of the same scene");
  }
  if ((h.has_whole_hand != 0) != state.whole_hand.has_value()) {
    throw std::invalid_argument("restore: the saved session's whole-hand contact does not match this scene's");
  }
  // everything into a copy first: a refusal half-way leaves `state` as it was
  SessionState next(state);
  next.tick = h.tick;
  try {
    sim::restore_state(model.sim, in.section(), next.sim);
    next.contact.restore_bytes(in.section());
    const std::span<const std::uint8_t> hand = in.section();
    if (model.hand) avatar::restore_state(*model.hand, hand, next.hand);  // without a hand it stays the start's
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("restore: ") + e.what());
  }
  In whole(in.section());
  if (next.whole_hand) whole_hand_fields(whole, *next.whole_hand);
  In own(in.section());
  own_fields(own, next);
  if (!whole.done() || !own.done() || !in.done()) {
    throw std::invalid_argument("restore: the saved session's sizes do not match this scene's (saved from another scene or version)");
  }
  if (hash_session(next) != h.state_hash) {
    throw std::invalid_argument("restore: the restored state's hash differs from the saved one's (the bytes were damaged)");
  }
  state = next;
}

}  // namespace graspsim::scenes
