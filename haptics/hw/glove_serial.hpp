#pragma once
// The glove's serial port (haptics/README.md "The glove"): a tty in raw mode at the scene's
// baud, read and written without ever waiting, and the assembly of the byte stream into lines
// in a fixed buffer. open() may allocate and throw; read_some()/write_some() never do.
#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "haptics/hw/opengloves_protocol.hpp"

namespace graspsim::haptics::hw {

/// What one non-blocking transfer did.
enum class SerialIo : unsigned char {
  ok,        ///< bytes moved (possibly none: nothing pending, or the output is full)
  vanished,  ///< the port is gone (unplugged, hung up: EOF, EIO, ENXIO, ENODEV)
  error,     ///< any other errno
};

class GloveSerial {
 public:
  GloveSerial() = default;
  ~GloveSerial();
  GloveSerial(const GloveSerial&) = delete;
  GloveSerial& operator=(const GloveSerial&) = delete;

  /// Opens `path` (O_NONBLOCK, O_NOCTTY), raw 8N1 at `baud`, no flow control, and drops what
  /// was pending. Throws DeviceError naming `who`, the path, the errno and the fix.
  void open(const std::string& path, int baud, std::string_view who);
  void close();
  bool is_open() const { return fd_ >= 0; }
  /// Reads what is pending, up to out.size() bytes; `got` 0 when nothing is.
  SerialIo read_some(std::span<char> out, std::size_t& got);
  /// Writes what the port takes now; `put` may be less than the bytes (the rest is the
  /// caller's to send later), 0 when the output is full.
  SerialIo write_some(std::span<const char> bytes, std::size_t& put);
  /// Writes all of `bytes`, waiting up to timeout_ms for room (close() and tests only).
  bool write_all(std::span<const char> bytes, int timeout_ms);
  int last_errno() const { return errno_; }

 private:
  int fd_ = -1;
  int errno_ = 0;
};

/// Whether the standard termios speeds include `baud` (9600 to 4000000).
bool glove_baud_supported(int baud);

/// The serial ports with stable names, /dev/serial/by-id/usb-<maker>_<product>_<serial>-if00
/// (udev makes them from the USB ids), sorted; empty when there is no such folder.
std::vector<std::string> list_serial_ports_by_id();
/// The first by-id port whose name contains `part` (e.g. "1a86_USB_Serial" or "Espressif"),
/// or empty.
std::string find_serial_port_by_id(std::string_view part);

/// Splits a byte stream into lines in a fixed buffer. A line longer than kGloveMaxLineBytes is
/// dropped whole (counted as too_long, once, when its newline comes); bytes without a newline
/// wait for the next feed.
class GloveLineAssembler {
 public:
  /// Calls on_line(std::string_view line_without_newline) for each complete line, and
  /// on_overlong() for each over-long one.
  template <class OnLine, class OnOverlong>
  void feed(std::span<const char> bytes, OnLine&& on_line, OnOverlong&& on_overlong) {
    for (const char c : bytes) {
      if (c == '\n') {
        if (overlong_) on_overlong();
        else on_line(std::string_view(line_.data(), size_));
        size_ = 0;
        overlong_ = false;
      } else if (size_ < line_.size()) {
        line_[size_++] = c;
      } else {
        overlong_ = true;
      }
    }
  }
  void clear() {
    size_ = 0;
    overlong_ = false;
  }
  std::size_t pending() const { return size_; }

 private:
  // one byte over the limit, so that a line of exactly the limit plus '\r' still fits
  std::array<char, kGloveMaxLineBytes + 1> line_{};
  std::size_t size_ = 0;
  bool overlong_ = false;
};

}  // namespace graspsim::haptics::hw
