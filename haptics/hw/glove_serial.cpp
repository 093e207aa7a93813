#include "haptics/hw/glove_serial.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "haptics/device.hpp"

namespace graspsim::haptics::hw {
namespace {

struct Speed {
  int baud;
  speed_t code;
};
constexpr Speed kSpeeds[] = {{9600, B9600},     {19200, B19200},     {38400, B38400},     {57600, B57600},
                             {115200, B115200}, {230400, B230400},   {460800, B460800},   {500000, B500000},
                             {921600, B921600}, {1000000, B1000000}, {2000000, B2000000}, {4000000, B4000000}};

speed_t speed_code(int baud) {
  for (const Speed& s : kSpeeds)
    if (s.baud == baud) return s.code;
  return B0;
}

bool vanished_errno(int e) { return e == EIO || e == ENXIO || e == ENODEV || e == EBADF; }

}  // namespace

bool glove_baud_supported(int baud) { return speed_code(baud) != B0; }

GloveSerial::~GloveSerial() { close(); }

void GloveSerial::open(const std::string& path, int baud, std::string_view who) {
  close();
  const std::string w(who);
  if (!glove_baud_supported(baud))
    throw DeviceError(w + ": baud " + std::to_string(baud) +
                      " is not a standard serial speed: use the glove firmware's, e.g. 115200");
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    std::string fix = e == ENOENT  ? "plug the glove in, or name its port (ls /dev/serial/by-id)"
                      : e == EACCES ? "add yourself to the group of the port (dialout on Debian) and log in again"
                      : e == EBUSY  ? "close the program that holds it (a serial monitor, SteamVR's driver)"
                                    : "check the path";
    throw DeviceError(w + ": cannot open the glove's port " + path + " (" + std::strerror(e) + "): " + fix);
  }
  termios t{};
  if (::isatty(fd) == 0 || ::tcgetattr(fd, &t) != 0) {
    ::close(fd);
    throw DeviceError(w + ": " + path + " is not a serial port: name the glove's tty, e.g. /dev/ttyUSB0");
  }
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB | PARENB);
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  // VMIN 1, not 0: with VMIN = VTIME = 0 an empty read returns 0, which could not be told from
  // a hang-up; with 1 the non-blocking fd returns EAGAIN and 0 means the port is gone
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, speed_code(baud));
  ::cfsetospeed(&t, speed_code(baud));
  if (::tcsetattr(fd, TCSANOW, &t) != 0) {
    const int e = errno;
    ::close(fd);
    throw DeviceError(w + ": cannot set " + path + " to raw " + std::to_string(baud) + " baud (" + std::strerror(e) + ")");
  }
  ::tcflush(fd, TCIOFLUSH);  // what came before open is stale
  fd_ = fd;
  errno_ = 0;
}

void GloveSerial::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

SerialIo GloveSerial::read_some(std::span<char> out, std::size_t& got) {
  got = 0;
  if (fd_ < 0) return SerialIo::vanished;
  const ssize_t n = ::read(fd_, out.data(), out.size());
  if (n > 0) {
    got = static_cast<std::size_t>(n);
    return SerialIo::ok;
  }
  if (n == 0) return SerialIo::vanished;  // end of file: the tty was hung up (VMIN 1, see open)
  errno_ = errno;
  if (errno_ == EAGAIN || errno_ == EWOULDBLOCK || errno_ == EINTR) return SerialIo::ok;
  return vanished_errno(errno_) ? SerialIo::vanished : SerialIo::error;
}

SerialIo GloveSerial::write_some(std::span<const char> bytes, std::size_t& put) {
  put = 0;
  if (fd_ < 0) return SerialIo::vanished;
  if (bytes.empty()) return SerialIo::ok;
  const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
  if (n >= 0) {
    put = static_cast<std::size_t>(n);
    return SerialIo::ok;
  }
  errno_ = errno;
  if (errno_ == EAGAIN || errno_ == EWOULDBLOCK || errno_ == EINTR) return SerialIo::ok;
  return vanished_errno(errno_) ? SerialIo::vanished : SerialIo::error;
}

bool GloveSerial::write_all(std::span<const char> bytes, int timeout_ms) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    std::size_t put = 0;
    if (write_some(bytes.subspan(done), put) != SerialIo::ok) return false;
    done += put;
    if (done < bytes.size()) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, timeout_ms) <= 0) return false;
    }
  }
  return true;
}

std::vector<std::string> list_serial_ports_by_id() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/serial/by-id", ec)) out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string find_serial_port_by_id(std::string_view part) {
  for (const std::string& p : list_serial_ports_by_id())
    if (std::string_view(p).substr(p.rfind('/') + 1).find(part) != std::string_view::npos) return p;
  return {};
}

}  // namespace graspsim::haptics::hw
