#pragma once
// An emulated OpenGloves glove: the master side of a pseudo-terminal, whose slave the glove
// backend opens as it would /dev/ttyUSB0. The test writes the glove's lines and reads back the
// command lines the host wrote.
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace graspsim::haptics::test {

// The emulated glove: the master side of a pty.
class EmulatedGlove {
 public:
  EmulatedGlove() {
    master_ = posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) throw std::runtime_error("no pty");
    path_ = ptsname(master_);
  }
  ~EmulatedGlove() { hang_up(); }
  const std::string& path() const { return path_; }
  void send(std::string_view bytes) const {
    if (::write(master_, bytes.data(), bytes.size()) != static_cast<ssize_t>(bytes.size())) throw std::runtime_error("pty write");
  }
  // Whether the host has the port open in raw mode (the master reads the slave's settings):
  // until then the line discipline echoes what the glove sends back to it.
  bool host_is_raw() const {
    termios t{};
    return ::tcgetattr(master_, &t) == 0 && (t.c_lflag & ECHO) == 0;
  }
  // What the host has written: every byte that comes within wait_ms of the one before (0:
  // what is there now, without waiting).
  std::string received(int wait_ms = 20) const {
    std::string out;
    char buf[512];
    pollfd p{master_, POLLIN, 0};
    while (::poll(&p, 1, wait_ms) > 0 && (p.revents & POLLIN)) {
      const ssize_t n = ::read(master_, buf, sizeof buf);
      if (n <= 0) break;
      out.append(buf, static_cast<std::size_t>(n));
    }
    return out;
  }
  // Reads and drops what the host wrote, without allocating (for the allocation count).
  void drain() const {
    char buf[512];
    pollfd p{master_, POLLIN, 0};
    while (::poll(&p, 1, 0) > 0 && (p.revents & POLLIN) && ::read(master_, buf, sizeof buf) > 0) {
    }
  }
  void hang_up() {
    if (master_ >= 0) ::close(master_);
    master_ = -1;
  }

 private:
  int master_ = -1;
  std::string path_;
};

}  // namespace graspsim::haptics::test
