#pragma once
// A recording read back from its row file (rows of raw doubles, fixed width, as the writer thread
// wrote them): mapped read-only a window at a time, so that reading an hour's recording (2 GB for
// the paper's demo) holds a few windows in memory, not the file. The readers (expectations,
// summary, plots) go through the rows in order, with a look back at the first row or the one
// before: a few windows kept by last use serve both without remapping.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace graspsim::scenes {

class RowFile {
 public:
  /// Reads `rows` rows of `columns` doubles from the open descriptor `fd` (taken: closed here).
  /// Throws std::runtime_error naming `name` when the file is shorter than that.
  RowFile(int fd, std::size_t rows, std::size_t columns, std::string name);
  RowFile(const RowFile&) = delete;
  RowFile& operator=(const RowFile&) = delete;
  ~RowFile();

  std::size_t rows() const { return rows_; }
  /// Row i's first value (i < rows()), valid until rows of kWindows other windows have been read.
  /// Not for two threads at once: the windows are this reader's.
  const double* row(std::size_t i) const;

  /// Bytes of file one window maps (a multiple of the page size), and how many are kept.
  static constexpr std::size_t kWindowBytes = std::size_t{4} << 20;
  static constexpr std::size_t kWindows = 4;

 private:
  struct Window {
    std::uint64_t first = 0;  ///< file offset of its start
    std::size_t bytes = 0;    ///< 0: unmapped
    const char* data = nullptr;
    std::uint64_t used = 0;   ///< when last read (a counter)
  };
  const Window& map(std::uint64_t offset) const;

  int fd_ = -1;
  std::size_t rows_ = 0, row_bytes_ = 0;
  std::uint64_t file_bytes_ = 0;
  std::string name_;
  mutable std::array<Window, kWindows> windows_{};
  mutable std::size_t last_ = 0;
  mutable std::uint64_t clock_ = 0;
};

}  // namespace graspsim::scenes
