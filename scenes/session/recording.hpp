#pragma once
// What a run leaves behind, filled by the tick without allocating:
// - Recording: one row of the quantities table (quantities.hpp) per tick, preallocated for the
//   whole run; one writer (the tick), any number of readers of the rows already published.
// - SnapshotBuffer: the newest state for whoever watches (the renderer), a triple buffer.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "avatar/hand_types.hpp"

namespace graspsim::scenes {

class Recording {
 public:
  Recording() = default;
  /// Room for `capacity` rows of `column_names.size()` values.
  Recording(std::vector<std::string> column_names, std::size_t capacity);
  /// Moves are for setting up, before a tick writes into it.
  Recording(Recording&& other) noexcept;
  Recording& operator=(Recording&& other) noexcept;

  const std::vector<std::string>& column_names() const { return names_; }
  std::size_t columns() const { return names_.size(); }
  std::size_t capacity() const { return capacity_; }
  /// Index of a column by name, or -1.
  int column(std::string_view name) const;

  /// The tick's row to fill, or an empty span when the recording is full (then counted).
  std::span<double> next_row();
  /// Publishes the row next_row() gave.
  void commit_row();
  /// Rows published so far (safe to read from another thread).
  std::size_t rows() const { return rows_.load(std::memory_order_acquire); }
  std::span<const double> row(std::size_t i) const { return {values_.data() + i * names_.size(), names_.size()}; }
  double at(std::size_t row, std::size_t column) const { return values_[row * names_.size() + column]; }
  std::uint64_t dropped_rows() const { return dropped_; }
  /// Forgets every row (a reset).
  void clear() { rows_.store(0, std::memory_order_release); }

 private:
  std::vector<std::string> names_;
  std::size_t capacity_ = 0;
  std::vector<double> values_;
  std::atomic<std::size_t> rows_{0};
  std::uint64_t dropped_ = 0;
};

/// One haptic finger as the renderer draws it (world frame).
struct FingerSnapshot {
  glm::dvec3 device_m{0.0};
  glm::dvec3 proxy_m{0.0};
  glm::dvec3 contact_point_m{0.0};
  glm::dvec3 normal{0.0};
  glm::dvec3 force_n{0.0};  ///< sent to the device (world frame)
  bool in_contact = false;
  bool slipping = false;
};

/// The state of one tick for a watcher: every object's pose (shape frame), the hand, the fingers.
struct Snapshot {
  std::uint64_t tick = 0;
  double time_s = 0.0;
  std::vector<glm::dvec3> object_position_m;
  std::vector<glm::dquat> object_orientation;
  bool has_hand = false;
  std::array<double, 20> joint_angles_rad{};  ///< the hand's q (avatar order)
  avatar::Pose wrist;                         ///< the palm frame in the world (avatar::wrist_pose)
  std::vector<FingerSnapshot> fingers;
};

/// Triple buffer: the tick publishes without waiting, a reader takes the newest snapshot.
/// Buffers are sized once (resize_like), so publishing copies without allocating.
class SnapshotBuffer {
 public:
  /// Sizes all three buffers like `shape`.
  void resize_like(const Snapshot& shape);
  /// Writer: the buffer to fill, then publish().
  Snapshot& back() { return buffers_[back_]; }
  void publish();
  /// Reader: the newest published snapshot (stable until the next call); false if none since
  /// the last call.
  bool take(Snapshot& out);

 private:
  std::array<Snapshot, 3> buffers_;
  int back_ = 0;
  int front_ = 1;
  // index of the middle buffer, bit 2 set when it holds a snapshot the reader has not taken
  std::atomic<int> middle_{2};
};

}  // namespace graspsim::scenes
