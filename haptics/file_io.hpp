#pragma once
// Whole-file reads and writes for every reader and writer of the project (session logs,
// trajectories, calibrations, scenes, meshes, outputs). A reader refuses what is not a regular
// file (a directory, /dev/zero, a FIFO, a link to one) and anything over its size limit before
// reading a byte; a writer checks every write and the close, so a full disk is an error that
// names the file, never a silent success.
#include <cstddef>
#include <string>
#include <string_view>

namespace graspsim::haptics {

/// The contents of the regular file at `path`, at most `max_bytes` long. Throws
/// std::invalid_argument "<what> '<path>': <why>" when it cannot be opened, is not a regular
/// file, or is larger than the limit (naming the limit).
std::string read_regular_file(const std::string& path, std::size_t max_bytes, std::string_view what);

/// Creates or truncates `path` and writes `bytes` to it, checking every write and the close.
/// Throws std::runtime_error "<what> '<path>': <why>" (e.g. "No space left on device").
void write_whole_file(const std::string& path, std::string_view bytes, std::string_view what);

/// Makes the folder `dir` (and its parents) and shows that a file can be written in it, before
/// any work whose results go there; throws std::runtime_error "<what> '<dir>': ..." otherwise.
void prepare_output_dir(const std::string& dir, std::string_view what);

/// Shows that `path` can be created (a probe, removed again) before the work that will write it;
/// throws std::runtime_error as OutputFile::create does.
void check_can_create(const std::string& path, std::string_view what);

/// Opens `path` for writing (created or truncated) as every output is: without waiting, so that a
/// FIFO nobody reads is refused at once (ENXIO) instead of hanging in open(), then blocking again
/// for the writes. Returns the descriptor, the caller's to close; throws std::runtime_error
/// "<what> '<path>': cannot create: <why>".
int open_output(const std::string& path, std::string_view what);

/// A file written piece by piece (a CSV export of any length), every write and the close
/// checked like write_whole_file's; or the standard output, whose errors name it.
class OutputFile {
 public:
  /// Creates or truncates `path`; throws std::runtime_error "<what> '<path>': cannot create: <why>".
  static OutputFile create(const std::string& path, std::string_view what);
  /// The process's standard output (C stdio's buffer is flushed first); close() leaves fd 1 open.
  static OutputFile standard_output();
  OutputFile(OutputFile&& other) noexcept;
  OutputFile& operator=(OutputFile&&) = delete;
  ~OutputFile();  // closes without a check when close() was not called (an error is on its way)

  /// Every byte is written or std::runtime_error names the file and why.
  void write(std::string_view bytes);
  /// Closes (or, for the standard output, syncs nothing and keeps it open), checking the close.
  void close();

 private:
  OutputFile(int fd, std::string name, bool owned) : fd_(fd), name_(std::move(name)), owned_(owned) {}
  int fd_ = -1;
  std::string name_;  // "<what> '<path>'" or "standard output"
  bool owned_ = true;
};

/// "1 MiB", "64 MiB": a byte count as the limits are documented.
std::string describe_bytes(std::size_t bytes);

}  // namespace graspsim::haptics
