// The one file reader and writer: what is not a regular file, or is over its limit, is refused
// before a byte is read; a write that the disk refuses is an error naming the file.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "haptics/file_io.hpp"
#include "haptics/recorder.hpp"

namespace graspsim::haptics {
namespace {

std::filesystem::path temp_dir() {
  const auto dir = std::filesystem::temp_directory_path() / ("graspsim_file_io_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

std::string message_of(const std::string& path, std::size_t limit) {
  try {
    read_regular_file(path, limit, "test file");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(FileIo, ReadsARegularFileWhole) {
  const auto path = temp_dir() / "ok.txt";
  write_whole_file(path.string(), std::string("abc\0def", 7), "test file");
  const std::string back = read_regular_file(path.string(), 7, "test file");
  EXPECT_EQ(back, std::string("abc\0def", 7));
}

TEST(FileIo, RefusesWhatIsNotARegularFileOrTooLarge) {
  const auto dir = temp_dir();
  EXPECT_NE(message_of(dir.string(), 1024).find("is a directory"), std::string::npos);
  EXPECT_NE(message_of("/dev/zero", 1024).find("is not a regular file"), std::string::npos);
  const auto link = dir / "zero_link";
  std::filesystem::remove(link);
  std::filesystem::create_symlink("/dev/zero", link);
  EXPECT_NE(message_of(link.string(), 1024).find("is not a regular file"), std::string::npos);
  const auto fifo = dir / "fifo";
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(message_of(fifo.string(), 1024).find("is not a regular file"), std::string::npos);  // and no hang
  const auto big = dir / "big.txt";
  write_whole_file(big.string(), std::string(1025, 'x'), "test file");
  const std::string over = message_of(big.string(), 1024);
  EXPECT_NE(over.find("1025 bytes, over the 1 KiB limit"), std::string::npos) << over;
  EXPECT_EQ(read_regular_file(big.string(), 1025, "test file").size(), 1025u);
  EXPECT_NE(message_of((dir / "missing").string(), 1024).find("cannot open: No such file"), std::string::npos);
  EXPECT_NE(message_of(big.string(), 1024).find("test file '" + big.string() + "'"), std::string::npos);
}

TEST(FileIo, AFullDiskIsAnErrorNamingTheFile) {
  try {
    write_whole_file("/dev/full", "forces", "forces.csv");
    FAIL() << "writing to /dev/full succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("forces.csv '/dev/full': write failed: No space left on device"),
              std::string::npos)
        << e.what();
  }
}

// A FIFO nobody reads blocked the open for ever (graspsim run --gltf FIFO hung).
TEST(FileIo, AFifoThatNobodyReadsIsRefusedAtOnce) {
  const std::string fifo = (temp_dir() / "nobody_reads.glb").string();
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    write_whole_file(fifo, "bytes", "--gltf");
    FAIL() << "writing to a FIFO nobody reads succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create: No such device or address (a FIFO that nobody reads; give a file)"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(fifo);
}

// The session recorder opened its log with a plain open(): `--record FIFO` (run, devices probe)
// hung there for ever. It opens it as the other outputs are now. Should the open block again,
// the guard opens the FIFO's reading end after 10 s, which releases it, and the test fails.
TEST(FileIo, ASessionLogToAFifoThatNobodyReadsIsRefusedAtOnce) {
  const std::string fifo = (temp_dir() / "nobody_reads.gslog").string();
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  SessionHeader header;
  header.device_names = {"scripted:0"};
  header.device_limits = {DeviceLimits{}};
  std::atomic<bool> done{false};
  std::string message;
  std::thread opener([&] {
    try {
      SessionRecorder recorder(fifo, header);
    } catch (const std::invalid_argument& e) {
      message = e.what();
    }
    done.store(true);
  });
  for (int i = 0; i < 1000 && !done.load(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const bool blocked = !done.load();
  int reader = -1;
  if (blocked) reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);  // releases the open
  opener.join();
  if (reader >= 0) ::close(reader);
  EXPECT_FALSE(blocked) << "the recorder's open() waited for a reader";
  EXPECT_NE(message.find("session log '" + fifo + "': cannot create: No such device or address (a FIFO that nobody reads"),
            std::string::npos)
      << message;
  std::filesystem::remove(fifo);
}

// Checked before the work: an existing file is left as it is, a new one leaves no trace, a
// folder or a path in a missing folder is an error naming the flag.
TEST(FileIo, WhereResultsGoIsCheckedWithoutTouchingIt) {
  const auto dir = temp_dir();
  const std::string kept = (dir / "kept.glb").string();
  write_whole_file(kept, "old bytes", "test");
  check_can_create(kept, "--gltf");
  EXPECT_EQ(read_regular_file(kept, 100, "test"), "old bytes");
  const std::string fresh = (dir / "fresh.glb").string();
  check_can_create(fresh, "--gltf");
  EXPECT_FALSE(std::filesystem::exists(fresh));
  EXPECT_THROW(check_can_create(dir.string(), "--gltf"), std::runtime_error);
  EXPECT_THROW(check_can_create((dir / "missing" / "x.glb").string(), "--gltf"), std::runtime_error);
  const std::string made = (dir / "a" / "b").string();
  prepare_output_dir(made, "--out");
  EXPECT_TRUE(std::filesystem::is_directory(made));
  EXPECT_TRUE(std::filesystem::is_empty(made));
  try {
    prepare_output_dir("/dev/null/x", "--out");
    FAIL() << "made a folder under /dev/null";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--out '/dev/null/x': cannot create the folder"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir / "a");
  std::filesystem::remove(kept);
}

TEST(FileIo, DescribesLimitsInBinaryUnits) {
  EXPECT_EQ(describe_bytes(64u << 20), "64 MiB");
  EXPECT_EQ(describe_bytes(1024), "1 KiB");
  EXPECT_EQ(describe_bytes(1000), "1000 bytes");
  EXPECT_EQ(describe_bytes(std::size_t{2} << 30), "2 GiB");
}

}  // namespace
}  // namespace graspsim::haptics
