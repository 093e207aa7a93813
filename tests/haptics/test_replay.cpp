// A replayed log that stops early, at a corrupt or torn record or at its end: the run that
// outlives it faults, saying where the log stops and how many ticks it drove (one flipped bit
// gave exit 0 after 4 of 200 ticks, the rest made up from the last sample), and a bad status
// byte is said to be a corrupt log, not a USB cable.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include "haptics/loop.hpp"
#include "haptics/recorder.hpp"
#include "haptics/replay.hpp"
#include "haptics/session_log.hpp"
#include "loop_config.hpp"

using namespace graspsim::haptics;

namespace {

constexpr std::uint64_t kTicks = 200;

// A log of one device and kTicks ticks (no closing record); returns the header's size.
std::size_t write_log(const std::string& path, DeviceStatus status_at_7 = DeviceStatus::ok) {
  SessionHeader h;
  h.device_names = {"operator:0"};
  h.device_limits = {DeviceLimits{8.0, 3000.0, 20.0, 0.04, {0, 0, 0.135}, true}};
  {
    SessionRecorder rec(path, h);
    for (std::uint64_t t = 0; t < kTicks; ++t) {
      DeviceSample s;
      s.position_m = {0.001 * static_cast<double>(t), 0, 0};
      s.sequence = t;
      s.status = t == 7 ? status_at_7 : DeviceStatus::ok;
      const DeviceCommand c{{0, 0, 0}};
      const std::uint16_t flags = 0;
      EXPECT_TRUE(rec.record(t, 0.001 * static_cast<double>(t), 0, {&s, 1}, {&c, 1}, {&flags, 1}));
    }
  }
  return std::filesystem::file_size(path) - kTicks * session_record_bytes(1);
}

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void put_bytes_of(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

LoopReport replay_for(const std::string& path, std::uint64_t ticks) {
  const auto log = std::make_shared<const SessionLog>(read_session_log(path));
  ReplayDevice replay("replay:0", log, 0);
  replay.open();
  HapticLoop loop({&replay}, graspsim::haptics::test::quiet_loop_config());
  return loop.run_offline(ticks, [](const TickInput&, std::span<DeviceCommand>) {});
}

// The loop's message says `text`, and blames no cable.
void expect_says(const LoopReport& r, const std::string& text) {
  EXPECT_NE(r.message.find(text), std::string::npos) << r.message;
  EXPECT_EQ(r.message.find("cable"), std::string::npos) << r.message;
}

TEST(Replay, ACorruptRecordEndsTheRunSayingWhereAndHowManyTicksItDrove) {
  const std::string path = ::testing::TempDir() + "flipped.gslog";
  const std::size_t header = write_log(path);
  std::string bytes = bytes_of(path);
  const std::size_t record4 = header + 4 * session_record_bytes(1);
  bytes[record4 + 40] = static_cast<char>(bytes[record4 + 40] ^ 0x08);  // one flipped bit
  put_bytes_of(path, bytes);
  const SessionLog log = read_session_log(path);
  EXPECT_EQ(log.ticks(), 4u);
  EXPECT_EQ(log.damage, "record 4 (byte offset " + std::to_string(record4) + ") fails its CRC-32 check");
  const LoopReport r = replay_for(path, kTicks);
  EXPECT_EQ(r.reason, StopReason::device_fault) << r.message;
  EXPECT_EQ(r.device_status, DeviceStatus::protocol_error);
  EXPECT_EQ(r.ticks, 4u);
  expect_says(r, "device 'replay:0' reported protocol_error after 4 ticks; zero force was sent to every device; the "
                 "session log '" + path + "' is corrupt: it stops at record 4 (byte offset " + std::to_string(record4) +
                 ") fails its CRC-32 check; the replay drove 4 ticks and the run wanted more");
}

TEST(Replay, ATornTailIsWhereTheLogStops) {
  const std::string path = ::testing::TempDir() + "torn_replay.gslog";
  const std::size_t header = write_log(path);
  std::filesystem::resize_file(path, header + 10 * session_record_bytes(1) + 60);
  const LoopReport r = replay_for(path, kTicks);
  EXPECT_EQ(r.ticks, 10u);
  expect_says(r, "it stops at a torn record of 60 bytes at byte offset " +
                 std::to_string(header + 10 * session_record_bytes(1)) + "; the replay drove 10 ticks");
}

// A status byte that is no status, under a good CRC (a log made or mended by hand).
TEST(Replay, AStatusByteThatIsNoStatusIsACorruptLogNotACable) {
  const std::string path = ::testing::TempDir() + "bad_status.gslog";
  const std::size_t header = write_log(path);
  std::string bytes = bytes_of(path);
  const std::size_t rb = session_record_bytes(1);
  const std::size_t record9 = header + 9 * rb;
  const std::size_t status = record9 + 20 + 9 * 8 + 8 + 8 + 4;  // tick fields, then the device's
  ASSERT_EQ(bytes[status], 0);                                  // ok, as recorded
  bytes[status] = static_cast<char>(200);
  const std::uint32_t crc = crc32(std::as_bytes(std::span(bytes.data() + record9, rb - 4)));
  std::memcpy(bytes.data() + record9 + rb - 4, &crc, 4);
  put_bytes_of(path, bytes);
  const LoopReport r = replay_for(path, kTicks);
  EXPECT_EQ(r.ticks, 9u);
  expect_says(r, "is corrupt: it stops at record 9 (byte offset " + std::to_string(record9) +
                 ") holds status byte 200 for device 0, which is no device status");
}

TEST(Replay, ARunLongerThanAWholeLogFaultsAtItsEnd) {
  const std::string path = ::testing::TempDir() + "whole.gslog";
  write_log(path);
  EXPECT_EQ(replay_for(path, kTicks).reason, StopReason::requested);  // as long as the log: fine
  const LoopReport r = replay_for(path, kTicks + 50);
  EXPECT_EQ(r.reason, StopReason::device_fault);
  EXPECT_EQ(r.device_status, DeviceStatus::disconnected);
  EXPECT_EQ(r.ticks, kTicks);
  expect_says(r, "the session log '" + path + "' ends after its 200 ticks; the replay drove 200 ticks and "
                 "the run wanted more: run no longer than the recorded session");
}

// A recorded fault status is replayed as recorded, and said to be the log's.
TEST(Replay, ARecordedFaultIsSaidToBeTheRecordings) {
  const std::string path = ::testing::TempDir() + "recorded_fault.gslog";
  write_log(path, DeviceStatus::io_error);
  const LoopReport r = replay_for(path, kTicks);
  EXPECT_EQ(r.ticks, 7u);
  EXPECT_EQ(r.device_status, DeviceStatus::io_error);
  expect_says(r, "records this status for device 0 at its tick 7: the replay repeats the recorded session");
}

}  // namespace
