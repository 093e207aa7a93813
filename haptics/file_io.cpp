#include "haptics/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <utility>

namespace graspsim::haptics {
namespace {

std::string where(std::string_view what, const std::string& path) {
  return std::string(what) + " '" + path + "'";
}

// Closes on every path out of a reader or writer.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string describe_bytes(std::size_t bytes) {
  constexpr std::size_t kib = 1024, mib = kib * 1024, gib = mib * 1024;
  if (bytes >= gib && bytes % gib == 0) return std::to_string(bytes / gib) + " GiB";
  if (bytes >= mib && bytes % mib == 0) return std::to_string(bytes / mib) + " MiB";
  if (bytes >= kib && bytes % kib == 0) return std::to_string(bytes / kib) + " KiB";
  return std::to_string(bytes) + " bytes";
}

std::string read_regular_file(const std::string& path, std::size_t max_bytes, std::string_view what) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; the type check below refuses it.
  Fd f{::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK)};
  if (f.fd < 0) throw std::invalid_argument(where(what, path) + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) throw std::invalid_argument(where(what, path) + ": cannot stat: " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw std::invalid_argument(where(what, path) + ": is a directory, not a file");
  if (!S_ISREG(st.st_mode)) {
    throw std::invalid_argument(where(what, path) + ": is not a regular file (a device, FIFO or socket); give a file");
  }
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    throw std::invalid_argument(where(what, path) + ": is " + std::to_string(st.st_size) + " bytes, over the " +
                                describe_bytes(max_bytes) + " limit for this kind of file");
  }
  std::string out(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t done = 0;
  while (done < out.size()) {
    const ssize_t n = ::read(f.fd, out.data() + done, out.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::invalid_argument(where(what, path) + ": read failed: " + std::strerror(errno));
    if (n == 0) break;  // shrank while being read: keep what is there
    done += static_cast<std::size_t>(n);
  }
  out.resize(done);
  return out;
}

int open_output(const std::string& path, std::string_view what) {
  // O_NONBLOCK: a FIFO nobody reads fails at once (ENXIO) instead of blocking the open forever;
  // the writes after it block as usual
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NONBLOCK, 0644);
  if (fd < 0) {
    const int e = errno;
    throw std::runtime_error(where(what, path) + ": cannot create: " + std::strerror(e) +
                             (e == ENXIO ? " (a FIFO that nobody reads; give a file)" : ""));
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) {
    const int e = errno;
    ::close(fd);
    throw std::runtime_error(where(what, path) + ": cannot set it blocking: " + std::strerror(e));
  }
  return fd;
}

OutputFile OutputFile::create(const std::string& path, std::string_view what) {
  return OutputFile(open_output(path, what), where(what, path), true);
}

OutputFile OutputFile::standard_output() {
  if (std::fflush(stdout) != 0) throw std::runtime_error(std::string("standard output: write failed: ") + std::strerror(errno));
  return OutputFile(STDOUT_FILENO, "standard output", false);
}

OutputFile::OutputFile(OutputFile&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), name_(std::move(other.name_)), owned_(other.owned_) {}

OutputFile::~OutputFile() {
  if (fd_ >= 0 && owned_) ::close(fd_);
}

void OutputFile::write(std::string_view bytes) {
  if (fd_ < 0) throw std::logic_error(name_ + ": written after close");
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(name_ + ": write failed: " + std::strerror(n < 0 ? errno : EIO));
    done += static_cast<std::size_t>(n);
  }
}

void OutputFile::close() {
  const int fd = std::exchange(fd_, -1);
  if (fd < 0 || !owned_) return;
  if (::close(fd) != 0) throw std::runtime_error(name_ + ": close failed: " + std::strerror(errno));
}

void write_whole_file(const std::string& path, std::string_view bytes, std::string_view what) {
  OutputFile out = OutputFile::create(path, what);
  out.write(bytes);
  out.close();
}

void check_can_create(const std::string& path, std::string_view what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {  // kept as it is until the work writes it
    if (S_ISDIR(st.st_mode)) throw std::runtime_error(where(what, path) + ": is a folder; give a file name");
    if (::access(path.c_str(), W_OK) != 0) throw std::runtime_error(where(what, path) + ": cannot write: " + std::strerror(errno));
    return;
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(where(what, path) + ": cannot create: " + std::strerror(errno));
  ::close(fd);
  ::unlink(path.c_str());
}

void prepare_output_dir(const std::string& dir, std::string_view what) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(where(what, dir) + ": cannot create the folder (" + ec.message() + ")");
  const std::string probe = (std::filesystem::path(dir) / ".graspsim_probe").string();
  try {
    check_can_create(probe, what);
  } catch (const std::runtime_error&) {
    throw std::runtime_error(where(what, dir) + ": cannot write in the folder; give a writable one");
  }
}

}  // namespace graspsim::haptics
