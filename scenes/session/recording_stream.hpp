#pragma once
// A run's recording streamed to disk off the tick's thread, so that an hour's session holds a
// few megabytes of it in memory, not gigabytes: the tick writes each row into a bounded ring
// (row_ring.hpp, preallocated, no allocation, lock or file in the tick), a writer thread drains
// the ring, appending every row to the row file (raw doubles, fixed width, unlinked at creation
// so that nothing is left behind) and every `every`th to forces.csv. finish() hands back the
// recording, read from the row file through the same row()/at() (row_file.hpp).
//
// Offline, a full ring makes the tick wait for the writer: every row is kept, the same bits. In
// real time the tick never waits: a full ring drops the row, counted in dropped_rows. A write
// error (a full disk) is kept, naming the file, for the run to report; the writer keeps
// draining, so the tick never waits on a dead disk.
//
// The writer also fills each row's grasp-quality columns (grasp_columns.hpp) before writing it:
// the tick hands it the contacts in the row, through the ring, and never evaluates a hull. In
// real time a writer more than half a ring behind defers the evaluations (the last value repeats)
// until it has caught up, so that the hulls never cost a row; grasp_deferred() counts them.
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <thread>

#include "haptics/file_io.hpp"
#include "scenes/session/grasp_columns.hpp"
#include "scenes/session/recording.hpp"
#include "scenes/session/row_ring.hpp"
#include "scenes/session/session.hpp"

namespace graspsim::scenes {

struct StreamFiles {
  std::string csv_path;   ///< forces.csv, written as the run goes (empty: none)
  int every = 1;          ///< forces.csv holds every Nth row
  std::string rows_dir;   ///< the row file's folder (empty: the temporary folder, $TMPDIR or /tmp)
};

/// Refuses (SceneError naming the estimate and the free space) a scene whose streamed recording
/// (recording_bytes, and forces_csv_bytes when forces.csv is written) would not fit in the free
/// space of the folders `files` names; the disk is the recording's only limit.
/// session_budget.cpp.
void check_recording_space(const SceneDescription& scene, const StreamFiles& files);

class RecordingStream {
 public:
  /// The ring's size: enough rows for seconds of a slow disk, never more than this many bytes.
  static constexpr std::size_t kRingBytes = std::size_t{8} << 20;

  /// Creates the files (throws std::runtime_error naming one that cannot be created) and starts
  /// the writer. `realtime`: a full ring drops rows instead of making the tick wait. `ring_rows`:
  /// the ring's rows (0: as many as kRingBytes holds, at least 16).
  RecordingStream(const SessionModel& model, const StreamFiles& files, bool realtime, std::size_t ring_rows = 0);
  RecordingStream(const RecordingStream&) = delete;
  RecordingStream& operator=(const RecordingStream&) = delete;
  ~RecordingStream();  // stops the writer (a run that threw)

  /// The tick's recording (rows into the ring).
  Recording& recording() { return recording_; }
  /// After the last tick: the writer drains the ring and closes the files; the recording of
  /// every row written, read back from the row file. Once.
  Recording finish();
  /// The first write error, naming the file ("" when none): the rows after it are not in that file.
  const std::string& error() const { return error_; }
  /// Rows whose grasp evaluation was deferred because the writer was behind (real time only).
  std::uint64_t grasp_deferred() const { return grasp_deferred_.load(std::memory_order_acquire); }
  /// The row file's name in messages.
  const std::string& rows_name() const { return rows_name_; }

 private:
  void main();
  void take(std::span<const double> row);
  void flush();
  void fail(const std::string& message);

  const SessionModel& model_;
  RowRing ring_;
  Recording recording_;
  int every_ = 1;
  bool realtime_ = false;
  std::atomic<std::uint64_t> grasp_deferred_{0};
  int rows_fd_ = -1;
  std::string rows_name_;
  std::optional<haptics::OutputFile> csv_;
  std::string raw_, text_;          // the writer's buffers, flushed at kFlushBytes
  GraspColumnFiller grasp_;         // the writer's: fills a row's grasp-quality columns
  std::vector<double> graded_row_;  // the row being filled (a copy: the ring's is read-only)
  std::uint64_t taken_ = 0;         // rows taken from the ring
  std::uint64_t file_bytes_ = 0;    // bytes the row file holds
  std::uint64_t in_file_ = 0;       // whole rows the row file holds
  bool rows_failed_ = false;
  std::string error_;
  std::atomic<bool> stop_{false};
  std::thread writer_;
};

}  // namespace graspsim::scenes
