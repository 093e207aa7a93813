// The session recorder: ring producer in the tick, write(2) from its own thread.
#include "haptics/recorder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "haptics/file_io.hpp"

namespace graspsim::haptics {
namespace {

// write(2) all of it; false on a real error (errno set).
bool write_all(int fd, const std::byte* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

SessionRecorder::SessionRecorder(const std::string& path, const SessionHeader& header,
                                 RecorderConfig config)
    : path_(path),
      devices_(header.device_names.size()),
      config_(config),
      ring_(config.ring_records, session_record_bytes(header.device_names.size()) - 4),
      staging_(config.ring_records * session_record_bytes(header.device_names.size())) {
  if (!(config.flush_interval_s > 0.0))
    throw std::invalid_argument(path + ": the recorder's flush interval must be positive");
  const std::vector<std::byte> bytes = encode_session_header(header);
  try {
    fd_ = open_output(path, "session log");  // a FIFO nobody reads is refused, not waited for
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());  // the path and errno's words: a missing folder, a FIFO
  }
  if (!write_all(fd_, bytes.data(), bytes.size())) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    throw std::invalid_argument(path + ": cannot write the session log header (" + why + ")");
  }
  writer_ = std::thread([this] { writer_main(); });
}

SessionRecorder::~SessionRecorder() { close(); }

bool SessionRecorder::record(std::uint64_t tick, double time_s, std::uint32_t loop_flags,
                             std::span<const DeviceSample> samples,
                             std::span<const DeviceCommand> commands,
                             std::span<const std::uint16_t> safety_flags) {
  const std::span<std::byte> slot = ring_.producer_slot();
  if (slot.empty()) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  encode_session_record(slot, tick, time_s, loop_flags, samples, commands, safety_flags);
  ring_.publish();
  return true;
}

std::size_t SessionRecorder::drain() {
  const std::size_t payload = ring_.record_bytes();
  std::size_t count = 0;
  std::byte* out = staging_.data();
  for (std::span<const std::byte> slot = ring_.consumer_slot(); !slot.empty();
       slot = ring_.consumer_slot()) {
    std::memcpy(out, slot.data(), payload);
    const std::uint32_t crc = crc32(slot);
    std::memcpy(out + payload, &crc, 4);
    out += payload + 4;
    ring_.release();
    if (++count == config_.ring_records) break;  // staging is full; the rest on the next pass
  }
  if (count == 0 || fd_ < 0) return count;
  if (!write_all(fd_, staging_.data(), static_cast<std::size_t>(out - staging_.data()))) {
    if (!failed_.load(std::memory_order_relaxed)) {
      error_ = std::strerror(errno);
      failed_.store(true, std::memory_order_release);
    }
    return 0;
  }
  written_.fetch_add(count, std::memory_order_relaxed);
  return count;
}

void SessionRecorder::writer_main() {
  const auto interval = std::chrono::duration<double>(config_.flush_interval_s);
  while (!stop_.load(std::memory_order_acquire)) {
    std::this_thread::sleep_for(interval);
    drain();
  }
  while (drain() > 0) {
  }
}

void SessionRecorder::close() {
  if (writer_.joinable()) {
    stop_.store(true, std::memory_order_release);
    writer_.join();
  }
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

std::string SessionRecorder::write_error() const {
  return failed_.load(std::memory_order_acquire) ? error_ : std::string();
}

}  // namespace graspsim::haptics
