#include "scenes/session/recording.hpp"

#include <algorithm>

namespace graspsim::scenes {

Recording::Recording(std::vector<std::string> column_names, std::size_t capacity)
    : names_(std::move(column_names)), capacity_(capacity), values_(names_.size() * capacity, 0.0) {}

Recording::Recording(std::vector<std::string> column_names, RowRing& ring, bool wait_when_full)
    : names_(std::move(column_names)), capacity_(ring.capacity()), ring_(&ring), wait_when_full_(wait_when_full) {}

Recording::Recording(Recording&& other) noexcept { *this = std::move(other); }

Recording::~Recording() = default;

Recording& Recording::operator=(Recording&& other) noexcept {
  names_ = std::move(other.names_);
  capacity_ = other.capacity_;
  values_ = std::move(other.values_);
  rows_.store(other.rows_.load());
  dropped_ = other.dropped_;
  ring_ = other.ring_;
  wait_when_full_ = other.wait_when_full_;
  file_ = std::move(other.file_);
  other.ring_ = nullptr;
  return *this;
}

void Recording::read_back(std::unique_ptr<RowFile> file) {
  ring_ = nullptr;
  values_ = {};
  capacity_ = file->rows();  // full: a row written now is dropped and counted, as in a full recording
  rows_.store(file->rows(), std::memory_order_release);
  file_ = std::move(file);
}

int Recording::column(std::string_view name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  return it == names_.end() ? -1 : static_cast<int>(it - names_.begin());
}

std::span<double> Recording::next_row() {
  if (ring_ != nullptr) {
    std::span<double> slot = ring_->claim();
    if (slot.empty() && wait_when_full_) {
      ring_->wait_for_room();
      slot = ring_->claim();
    }
    if (slot.empty()) ++dropped_;
    return slot;
  }
  const std::size_t r = rows_.load(std::memory_order_relaxed);
  if (r >= capacity_) {
    ++dropped_;
    return {};
  }
  return {values_.data() + r * names_.size(), names_.size()};
}

void Recording::commit_row() {
  const std::size_t r = rows_.load(std::memory_order_relaxed);
  if (ring_ != nullptr) {
    ring_->publish();
    rows_.store(r + 1, std::memory_order_release);
    return;
  }
  if (r < capacity_) rows_.store(r + 1, std::memory_order_release);
}

void SnapshotBuffer::resize_like(const Snapshot& shape) {
  for (Snapshot& b : buffers_) b = shape;
}

void SnapshotBuffer::publish() {
  // hand the filled buffer over as the middle one, marked fresh, and take the old middle back
  const int old = middle_.exchange(back_ | 4, std::memory_order_acq_rel);
  back_ = old & 3;
}

bool SnapshotBuffer::take(Snapshot& out) {
  if ((middle_.load(std::memory_order_acquire) & 4) == 0) return false;
  const int old = middle_.exchange(front_, std::memory_order_acq_rel);
  front_ = old & 3;
  out = buffers_[static_cast<std::size_t>(front_)];
  return true;
}

}  // namespace graspsim::scenes
