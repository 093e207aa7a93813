#include "haptics/atomic_file.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <utility>

namespace graspsim::haptics {
namespace {

std::string where(std::string_view what, const std::string& path) { return std::string(what) + " '" + path + "'"; }

// The file a path names, through symbolic links (a dangling one names its target, to be made).
std::filesystem::path target_of(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path p(path);
  if (!std::filesystem::is_symlink(p, ec)) return p;
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(p, ec);
  return ec ? p : resolved;
}

// Existing and not a regular file: the reason it cannot be replaced; else empty.
std::string not_replaceable(const std::filesystem::path& target) {
  struct stat st {};
  if (::stat(target.c_str(), &st) != 0) return {};
  if (S_ISDIR(st.st_mode)) return "is a folder; give a file name";
  if (!S_ISREG(st.st_mode)) return "is not a regular file (a device, FIFO or socket); give a file name";
  return {};
}

// SIGINT, SIGTERM and SIGHUP held back on this thread while it lives; delivered after.
class HeldSignals {
 public:
  HeldSignals() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~HeldSignals() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  HeldSignals(const HeldSignals&) = delete;
  HeldSignals& operator=(const HeldSignals&) = delete;

 private:
  sigset_t old_;
};

}  // namespace

void check_can_replace(const std::string& path, std::string_view what) {
  const std::filesystem::path target = target_of(path);
  if (const std::string why = not_replaceable(target); !why.empty()) throw std::runtime_error(where(what, path) + ": " + why);
  const std::filesystem::path dir = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    throw std::runtime_error(where(what, path) + ": cannot create a file in its folder '" + dir.string() + "': " + std::strerror(errno));
  }
}

void replace_file_atomically(const std::string& path, std::string_view bytes, std::string_view what) {
  const std::filesystem::path target = target_of(path);
  if (const std::string why = not_replaceable(target); !why.empty()) throw std::runtime_error(where(what, path) + ": " + why);
  struct stat existing {};
  const bool exists = ::stat(target.c_str(), &existing) == 0;
  static std::atomic<unsigned> counter{0};
  const HeldSignals held;
  std::filesystem::path temp;
  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    // beside the target (a rename is atomic only within one file system), hidden, never an
    // existing file (O_EXCL)
    std::string name = ".";  // appended piece by piece: GCC 12 misreads a chain of + here (-Wrestrict)
    name += target.filename().string();
    name += ".tmp";
    name += std::to_string(::getpid());
    name += '_';
    name += std::to_string(counter.fetch_add(1));
    temp = target.parent_path() / name;
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && (errno != EEXIST || attempt > 100)) {
      throw std::runtime_error(where(what, path) + ": cannot create a file beside it: " + std::strerror(errno));
    }
  }
  const auto fail = [&](const std::string& step) {
    const int e = errno;
    if (fd >= 0) ::close(fd);
    ::unlink(temp.c_str());
    throw std::runtime_error(where(what, path) + ": " + step + " failed: " + std::strerror(e));
  };
  if (exists && ::fchmod(fd, existing.st_mode & 07777) != 0) fail("keeping its permissions");
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      fail("write");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) fail("fsync");
  const int closing = std::exchange(fd, -1);
  if (::close(closing) != 0) fail("close");
  if (::rename(temp.c_str(), target.c_str()) != 0) fail("rename");
}

}  // namespace graspsim::haptics
