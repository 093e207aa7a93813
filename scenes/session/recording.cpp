#include "scenes/session/recording.hpp"

#include <algorithm>

namespace graspsim::scenes {

Recording::Recording(std::vector<std::string> column_names, std::size_t capacity)
    : names_(std::move(column_names)), capacity_(capacity), values_(names_.size() * capacity, 0.0) {}

Recording::Recording(Recording&& other) noexcept { *this = std::move(other); }

Recording& Recording::operator=(Recording&& other) noexcept {
  names_ = std::move(other.names_);
  capacity_ = other.capacity_;
  values_ = std::move(other.values_);
  rows_.store(other.rows_.load());
  dropped_ = other.dropped_;
  return *this;
}

int Recording::column(std::string_view name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  return it == names_.end() ? -1 : static_cast<int>(it - names_.begin());
}

std::span<double> Recording::next_row() {
  const std::size_t r = rows_.load(std::memory_order_relaxed);
  if (r >= capacity_) {
    ++dropped_;
    return {};
  }
  return {values_.data() + r * names_.size(), names_.size()};
}

void Recording::commit_row() {
  const std::size_t r = rows_.load(std::memory_order_relaxed);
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
