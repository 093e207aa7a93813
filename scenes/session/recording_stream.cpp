#include "scenes/session/recording_stream.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "scenes/session/forces_csv.hpp"

namespace graspsim::scenes {
namespace {

constexpr std::size_t kFlushBytes = std::size_t{1} << 20;
constexpr std::size_t kBatchRows = 256;  // rows given back to the tick at a time

std::size_t rows_in_ring_bytes(std::size_t columns) {
  return std::max<std::size_t>(16, RecordingStream::kRingBytes / (std::max<std::size_t>(1, columns) * sizeof(double)));
}

// A file of our own in `dir`, unlinked at once: it lives while it is open and never outlives the run.
int unlinked_file(const std::string& dir, std::string& name) {
  std::string folder = dir;
  if (folder.empty()) {
    const char* tmp = std::getenv("TMPDIR");
    folder = tmp != nullptr && *tmp != '\0' ? tmp : "/tmp";
  }
  name = "the recording's row file in '" + folder + "'";
  std::string path = (std::filesystem::path(folder) / ".graspsim-recording-XXXXXX").string();
  const int fd = ::mkostemp(path.data(), O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(name + ": cannot create it: " + std::strerror(errno) + " (give a writable folder)");
  ::unlink(path.c_str());
  return fd;
}

}  // namespace

RecordingStream::RecordingStream(const SessionModel& model, const StreamFiles& files, bool realtime, std::size_t ring_rows)
    : model_(model),
      ring_(ring_rows > 0 ? ring_rows : rows_in_ring_bytes(model.column_names.size()), model.column_names.size()),
      recording_(model.column_names, ring_, !realtime),
      every_(std::max(1, files.every)),
      realtime_(realtime),
      grasp_(model),
      graded_row_(model.grasp.objects.empty() ? 0 : model.column_names.size()) {
  rows_fd_ = unlinked_file(files.rows_dir, rows_name_);
  try {
    if (!files.csv_path.empty()) {
      csv_.emplace(haptics::OutputFile::create(files.csv_path, "forces.csv"));
      append_csv_header(text_, model.column_names);
    }
  } catch (...) {
    ::close(rows_fd_);
    throw;
  }
  raw_.reserve(kFlushBytes + model.column_names.size() * sizeof(double));
  std::size_t longest_name = 0;
  for (const SceneObject& o : model.scene.objects) longest_name = std::max(longest_name, o.name.size());
  text_.reserve(kFlushBytes + (kCsvNumberBytes + longest_name) * model.column_names.size());
  writer_ = std::thread([this] { main(); });
}

RecordingStream::~RecordingStream() {
  stop_.store(true, std::memory_order_release);
  if (writer_.joinable()) writer_.join();
  if (rows_fd_ >= 0) ::close(rows_fd_);
}

void RecordingStream::fail(const std::string& message) {
  if (error_.empty()) error_ = message;
}

void RecordingStream::take(std::span<const double> ring_row) {
  std::span<const double> row = ring_row;
  if (!graded_row_.empty()) {
    std::copy(ring_row.begin(), ring_row.end(), graded_row_.begin());
    // In real time the tick never waits and a full ring drops rows: past half full, the writer
    // stops evaluating hulls (the last value repeats, counted) until it has caught up, so that
    // no row is lost to them. Offline the tick waits instead, and every evaluation is made.
    const bool behind = realtime_ && ring_.ready() > ring_.capacity() / 2;
    if (grasp_.fill(graded_row_, !behind)) ++grasp_deferred_;
    row = graded_row_;
  }
  if (!rows_failed_) raw_.append(reinterpret_cast<const char*>(row.data()), row.size_bytes());
  if (csv_ && taken_ % static_cast<std::uint64_t>(every_) == 0) append_csv_row(text_, model_, row);
  ++taken_;
}

void RecordingStream::flush() {
  std::size_t done = 0;
  while (!rows_failed_ && done < raw_.size()) {
    const ssize_t n = ::write(rows_fd_, raw_.data() + done, raw_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      rows_failed_ = true;
      fail(rows_name_ + ": write failed: " + std::strerror(n < 0 ? errno : EIO) + " (free space there; the recording stops at " +
           std::to_string(in_file_) + " rows)");
      break;
    }
    done += static_cast<std::size_t>(n);
    file_bytes_ += static_cast<std::uint64_t>(n);
  }
  const std::size_t row_bytes = model_.column_names.size() * sizeof(double);
  in_file_ = row_bytes == 0 ? taken_ : file_bytes_ / row_bytes;  // whole rows only
  raw_.clear();
  if (csv_) {
    try {
      csv_->write(text_);
    } catch (const std::runtime_error& e) {
      fail(std::string(e.what()) + " (forces.csv stops there)");
      csv_.reset();
    }
  }
  text_.clear();
}

void RecordingStream::main() {
  for (;;) {
    const bool stopping = stop_.load(std::memory_order_acquire);  // before ready(): every row published is seen
    std::size_t n = ring_.ready();
    if (n == 0) {
      if (stopping) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    n = std::min(n, kBatchRows);
    for (std::size_t k = 0; k < n; ++k) {
      take(ring_.front(k));
      // within the buffers' reserve: the writer allocates nothing after its start either
      if (raw_.size() >= kFlushBytes || text_.size() >= kFlushBytes) flush();
    }
    ring_.release(n);
  }
  flush();
}

Recording RecordingStream::finish() {
  stop_.store(true, std::memory_order_release);
  if (writer_.joinable()) writer_.join();
  if (csv_) {
    try {
      csv_->close();
    } catch (const std::runtime_error& e) {
      fail(e.what());
    }
    csv_.reset();
  }
  const std::uint64_t published = recording_.rows();
  Recording out = std::move(recording_);
  out.read_back(std::make_unique<RowFile>(std::exchange(rows_fd_, -1), static_cast<std::size_t>(in_file_), model_.column_names.size(),
                                          rows_name_));
  out.add_dropped(published - in_file_);  // rows a failed write lost
  return out;
}

}  // namespace graspsim::scenes
