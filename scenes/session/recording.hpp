#pragma once
// What a run leaves behind, filled by the tick without allocating:
// - Recording: one row of the quantities table (quantities.hpp) per tick. Held in memory
//   (preallocated, for short runs and tests), or streamed: the tick's rows go through a bounded
//   ring (row_ring.hpp) to a writer thread that appends them to disk (recording_stream.hpp), and
//   after the run they are read back from that file (row_file.hpp) through the same row()/at().
// - SnapshotBuffer: the newest state for whoever watches (the renderer), a triple buffer.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "avatar/hand_types.hpp"
#include "scenes/session/row_file.hpp"
#include "scenes/session/row_ring.hpp"

namespace graspsim::scenes {

class Recording {
 public:
  Recording() = default;
  /// In memory: room for `capacity` rows of `column_names.size()` values.
  Recording(std::vector<std::string> column_names, std::size_t capacity);
  /// Streamed: the tick's rows go into `ring` (its writer drains it). A full ring drops the row
  /// (counted in dropped_rows) unless `wait_when_full` (offline: the tick waits for room, no row
  /// is lost). The rows are read once the stream has ended, from read_back's file.
  Recording(std::vector<std::string> column_names, RowRing& ring, bool wait_when_full);
  /// Moves are for setting up, before a tick writes into it, or after the run.
  Recording(Recording&& other) noexcept;
  Recording& operator=(Recording&& other) noexcept;
  ~Recording();

  /// After a stream ended: the rows are those of `file` (the ring is no longer used).
  void read_back(std::unique_ptr<RowFile> file);
  /// Counts rows the stream lost (ticks the ring had no room for are counted by next_row).
  void add_dropped(std::uint64_t n) { dropped_ += n; }

  const std::vector<std::string>& column_names() const { return names_; }
  std::size_t columns() const { return names_.size(); }
  /// Rows it holds in memory (a streamed recording: the ring's).
  std::size_t capacity() const { return capacity_; }
  /// Index of a column by name, or -1.
  int column(std::string_view name) const;

  /// The tick's row to fill, or an empty span when the recording (or the ring) is full (then
  /// counted). No allocation, lock or file; offline streamed, it may wait for the writer.
  std::span<double> next_row();
  /// Publishes the row next_row() gave.
  void commit_row();
  /// Rows published so far (safe to read from another thread).
  std::size_t rows() const { return rows_.load(std::memory_order_acquire); }
  /// In memory: any row published. Read back from a file: valid until rows of RowFile::kWindows
  /// other windows are read, and for one thread at a time.
  std::span<const double> row(std::size_t i) const {
    return {file_ ? file_->row(i) : values_.data() + i * names_.size(), names_.size()};
  }
  double at(std::size_t row, std::size_t column) const {
    return file_ ? file_->row(row)[column] : values_[row * names_.size() + column];
  }
  /// Ticks that were not recorded: a full recording, a full ring (real time), a failed write.
  std::uint64_t dropped_rows() const { return dropped_; }
  /// Forgets every row (a reset).
  void clear() { rows_.store(0, std::memory_order_release); }

 private:
  std::vector<std::string> names_;
  std::size_t capacity_ = 0;
  std::vector<double> values_;
  std::atomic<std::size_t> rows_{0};
  std::uint64_t dropped_ = 0;
  RowRing* ring_ = nullptr;  ///< streamed: where the rows go
  bool wait_when_full_ = false;
  std::unique_ptr<RowFile> file_;  ///< read back: where the rows are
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
