#include "scenes/session/row_file.hpp"

#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace graspsim::scenes {

RowFile::RowFile(int fd, std::size_t rows, std::size_t columns, std::string name)
    : fd_(fd), rows_(rows), row_bytes_(columns * sizeof(double)), name_(std::move(name)) {
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    const int err = errno;
    ::close(fd_);
    throw std::runtime_error(name_ + ": cannot read it back: " + std::strerror(err));
  }
  file_bytes_ = static_cast<std::uint64_t>(st.st_size);
  if (file_bytes_ < static_cast<std::uint64_t>(rows_) * row_bytes_) {
    ::close(fd_);
    throw std::runtime_error(name_ + ": holds " + std::to_string(file_bytes_) + " bytes, fewer than the " + std::to_string(rows_) +
                             " rows written");
  }
}

RowFile::~RowFile() {
  for (const Window& w : windows_)
    if (w.bytes > 0) ::munmap(const_cast<char*>(w.data), w.bytes);
  ::close(fd_);
}

const RowFile::Window& RowFile::map(std::uint64_t offset) const {
  const std::uint64_t first = offset - offset % kWindowBytes;
  ++clock_;
  if (windows_[last_].bytes > 0 && windows_[last_].first == first) {
    windows_[last_].used = clock_;
    return windows_[last_];
  }
  std::size_t pick = 0;
  for (std::size_t k = 0; k < kWindows; ++k) {
    if (windows_[k].bytes > 0 && windows_[k].first == first) {
      pick = k;
      break;
    }
    if (windows_[k].used < windows_[pick].used) pick = k;  // the least recently read (or a free one)
  }
  Window& w = windows_[pick];
  if (w.bytes == 0 || w.first != first) {
    if (w.bytes > 0) ::munmap(const_cast<char*>(w.data), w.bytes);
    w.bytes = 0;
    // one row past the window's end too, so that every row starting in it lies whole in it
    const std::uint64_t bytes = std::min<std::uint64_t>(file_bytes_ - first, kWindowBytes + row_bytes_);
    void* p = ::mmap(nullptr, static_cast<std::size_t>(bytes), PROT_READ, MAP_SHARED, fd_, static_cast<off_t>(first));
    if (p == MAP_FAILED) throw std::runtime_error(name_ + ": cannot map it to read back: " + std::strerror(errno));
    w = {first, static_cast<std::size_t>(bytes), static_cast<const char*>(p), clock_};
  }
  w.used = clock_;
  last_ = pick;
  return w;
}

const double* RowFile::row(std::size_t i) const {
  const std::uint64_t offset = static_cast<std::uint64_t>(i) * row_bytes_;
  const Window& w = map(offset);
  return reinterpret_cast<const double*>(w.data + (offset - w.first));
}

}  // namespace graspsim::scenes
