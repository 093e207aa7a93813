// ContactState's byte form: what a copy of the state carries (contact_state.hpp), as bytes that
// restore in another process. Every part is a plain value (static_asserts below), written as its
// bits, so a restored state is the same bits as the saved one and continues as it would have. The
// per-proxy caches are carried too: the answers do not depend on them, but their hit counts and
// when they rebuild do, and a restore should leave nothing to tell it from the uninterrupted run.
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "contact/contact_state.hpp"
#include "contact/proximity_detail.hpp"

namespace graspsim::contact {
namespace {

static_assert(std::is_trivially_copyable_v<ProxyState>);
static_assert(std::is_trivially_copyable_v<BodyPose>);
static_assert(std::is_trivially_copyable_v<BodyPrediction>);
static_assert(std::is_trivially_copyable_v<BodyCache>);
static_assert(std::is_trivially_copyable_v<glm::dmat3>);

constexpr std::uint32_t kMagic = 0x31545343;  // "CST1"

template <class T>
void append(std::vector<std::uint8_t>& out, const T* v, std::size_t n) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(v);
  out.insert(out.end(), p, p + n * sizeof(T));
}

template <class T>
const std::uint8_t* take(const std::uint8_t* p, T* v, std::size_t n) {
  std::memcpy(static_cast<void*>(v), p, n * sizeof(T));
  return p + n * sizeof(T);
}

// The header: the magic, then the fingers, bodies and caches the state was sized for.
struct Header {
  std::uint32_t magic = kMagic;
  std::uint32_t have_last_poses = 0;
  std::uint64_t fingers = 0, bodies = 0, scene_bytes = 0;
};

}  // namespace

std::size_t ProximityScene::byte_size() const {
  return poses_.size() * (sizeof(BodyPose) + sizeof(glm::dmat3)) + impl_->body_caches.size() * sizeof(BodyCache);
}

void ProximityScene::append_bytes(std::vector<std::uint8_t>& out) const {
  append(out, poses_.data(), poses_.size());
  append(out, impl_->world_to_body.data(), impl_->world_to_body.size());
  append(out, impl_->body_caches.data(), impl_->body_caches.size());
}

void ProximityScene::read_bytes(const std::uint8_t* bytes) {
  bytes = take(bytes, poses_.data(), poses_.size());
  bytes = take(bytes, impl_->world_to_body.data(), impl_->world_to_body.size());
  take(bytes, impl_->body_caches.data(), impl_->body_caches.size());
  impl_->kept.valid = false;  // as after a copy: a kept cast lives until the next set_poses
  candidate_count_ = 0;
}

void ContactState::append_bytes(std::vector<std::uint8_t>& out) const {
  Header h;
  h.have_last_poses = have_last_poses ? 1u : 0u;
  h.fingers = proxies.size();
  h.bodies = predictions.size();
  h.scene_bytes = scene.byte_size();
  append(out, &h, 1);
  append(out, proxies.data(), proxies.size());
  scene.append_bytes(out);
  append(out, last_poses.data(), last_poses.size());
  append(out, predictions.data(), predictions.size());
}

void ContactState::restore_bytes(std::span<const std::uint8_t> bytes) {
  Header h;
  if (bytes.size() < sizeof h) throw std::invalid_argument("contact state: the bytes are truncated (shorter than a header)");
  const std::uint8_t* p = take(bytes.data(), &h, 1);
  if (h.magic != kMagic) throw std::invalid_argument("contact state: these bytes are not a saved contact state");
  if (h.fingers != proxies.size() || h.bodies != predictions.size() || h.scene_bytes != scene.byte_size()) {
    throw std::invalid_argument("contact state: saved for " + std::to_string(h.fingers) + " fingers and " +
                                std::to_string(h.bodies) + " bodies; this model has " + std::to_string(proxies.size()) +
                                " and " + std::to_string(predictions.size()) + " (restore into a state of the same scene)");
  }
  const std::size_t need = sizeof h + proxies.size() * sizeof(ProxyState) + scene.byte_size() +
                           last_poses.size() * sizeof(BodyPose) + predictions.size() * sizeof(BodyPrediction);
  if (bytes.size() != need) {
    throw std::invalid_argument("contact state: " + std::to_string(bytes.size()) + " bytes where this model's state takes " +
                                std::to_string(need) + " (truncated, or of another version)");
  }
  p = take(p, proxies.data(), proxies.size());
  scene.read_bytes(p);
  p += scene.byte_size();
  p = take(p, last_poses.data(), last_poses.size());
  take(p, predictions.data(), predictions.size());
  have_last_poses = h.have_last_poses != 0;
}

}  // namespace graspsim::contact
