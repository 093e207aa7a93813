// The recording streamed to disk: the ring between the tick and the writer (wrap-around, an
// offline tick that waits for room, real-time rows dropped and counted), the row file read back a
// window at a time, forces.csv and the expectations the same bits as from the recording held in
// memory, no allocation in the tick, a write error named, and memory that does not grow with
// the run's length.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <signal.h>

#include "haptics/file_io.hpp"
#include "haptics/loop.hpp"
#include "scenes/format/default_scene.hpp"
#include "scenes/format/scene_loader.hpp"
#include "scenes/session/check.hpp"
#include "scenes/session/forces_csv.hpp"
#include "scenes/session/recording_stream.hpp"
#include "scenes/session/run.hpp"
#include "tests/scenes/session/offline_options.hpp"
#include "tests/support/alloc_counter.hpp"

namespace graspsim::scenes {
namespace {

using test::offline;

// Runs a program and returns its peak resident memory (VmHWM, KiB) as /proc shows it while it
// runs, read every 5 ms (the peak only grows; wait4's ru_maxrss would carry this test's own
// peak over the fork), or -1 when it did not exit with 0.
// Starts a program, its standard output to /dev/null and its error to `err` (or /dev/null), files
// it writes limited to `file_bytes` (0: no limit; past it a write fails with EFBIG); its pid.
pid_t spawn_quiet(const std::vector<std::string>& args, const std::string& err = "/dev/null", rlim_t file_bytes = 0) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    const int to = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(null, 1);
    ::dup2(to, 2);
    if (file_bytes > 0) {
      const struct rlimit limit {file_bytes, file_bytes};
      ::signal(SIGXFSZ, SIG_IGN);
      ::setrlimit(RLIMIT_FSIZE, &limit);
    }
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

long peak_kib_of(const std::vector<std::string>& args) {
  const pid_t pid = spawn_quiet(args);
  const std::string name = std::filesystem::path(args[0]).filename().string().substr(0, 15);  // the kernel's comm
  long peak = 0;
  const std::string status = "/proc/" + std::to_string(pid) + "/status";
  int wstatus = 0;
  while (::waitpid(pid, &wstatus, WNOHANG) == 0) {
    // only once it is the program: before the exec, the forked copy shows this test's pages
    std::ifstream in(status);
    bool program = false;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("Name:", 0) == 0) program = line.find(name) != std::string::npos;
      if (program && line.rfind("VmHWM:", 0) == 0) peak = std::max(peak, std::stol(line.substr(6)));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0 ? peak : -1;
}

void fill(std::span<double> row, double v) {
  for (std::size_t c = 0; c < row.size(); ++c) row[c] = v + 0.25 * static_cast<double>(c);
}

// 3 slots, 10 rows through them: each comes out once, in order, with its values, as the indices
// wrap around the slots three times.
TEST(RowRing, RowsComeOutInOrderAcrossTheWrapAround) {
  RowRing ring(3, 2);
  double next_out = 0.0;
  for (int r = 0; r < 10; ++r) {
    const std::span<double> slot = ring.claim();
    ASSERT_EQ(slot.size(), 2u);
    fill(slot, r);
    ring.publish();
    if (r % 2 == 1 || ring.ready() == ring.capacity()) {
      for (std::size_t k = 0; k < ring.ready(); ++k) {
        EXPECT_EQ(ring.front(k)[0], next_out + static_cast<double>(k));
        EXPECT_EQ(ring.front(k)[1], next_out + static_cast<double>(k) + 0.25);
      }
      next_out += static_cast<double>(ring.ready());
      ring.release(ring.ready());
    }
  }
  EXPECT_EQ(next_out, 10.0);
  EXPECT_EQ(ring.ready(), 0u);
}

// Real time: with nobody draining, a ring of 4 takes 4 rows and drops the next 6, counted; room
// made again takes rows again.
TEST(RowRing, ARealTimeRecordingDropsRowsWhenTheRingIsFullAndCountsThem) {
  RowRing ring(4, 1);
  Recording rec({"t_s"}, ring, false);
  for (int r = 0; r < 10; ++r) {
    const std::span<double> row = rec.next_row();
    if (row.empty()) continue;
    row[0] = r;
    rec.commit_row();
  }
  EXPECT_EQ(rec.rows(), 4u);
  EXPECT_EQ(rec.dropped_rows(), 6u);
  ASSERT_EQ(ring.ready(), 4u);
  EXPECT_EQ(ring.front(3)[0], 3.0);  // the first four were kept, the rest dropped
  ring.release(2);
  ASSERT_FALSE(rec.next_row().empty());
  rec.commit_row();
  EXPECT_EQ(rec.rows(), 5u);
  EXPECT_EQ(rec.dropped_rows(), 6u);
}

// Offline: a ring of 2 and 1000 rows, drained slowly by another thread: the tick waits for room
// and no row is lost, each in order.
TEST(RowRing, AnOfflineRecordingWaitsForRoomAndLosesNothing) {
  RowRing ring(2, 1);
  Recording rec({"t_s"}, ring, true);
  std::vector<double> seen;
  std::thread consumer([&] {
    while (seen.size() < 1000) {
      if (ring.ready() == 0) {
        std::this_thread::sleep_for(std::chrono::microseconds(50));
        continue;
      }
      seen.push_back(ring.front(0)[0]);
      ring.release(1);
    }
  });
  for (int r = 0; r < 1000; ++r) {
    const std::span<double> row = rec.next_row();
    ASSERT_FALSE(row.empty());
    row[0] = r;
    rec.commit_row();
  }
  consumer.join();
  EXPECT_EQ(rec.dropped_rows(), 0u);
  ASSERT_EQ(seen.size(), 1000u);
  for (std::size_t i = 0; i < seen.size(); ++i) ASSERT_EQ(seen[i], static_cast<double>(i));
}

// A row file of about 3.5 windows, rows of 68 doubles (544 bytes: rows straddle window
// boundaries), read in order, backwards and jumping between the first row and the last: every
// value is the one written.
TEST(RowFile, RowsReadBackAcrossWindowsAreTheOnesWritten) {
  const std::size_t columns = 68, rows = (RowFile::kWindowBytes * 7 / 2) / (columns * 8);
  const std::string path = testing::TempDir() + "/row_file_" + std::to_string(::getpid());
  {
    std::vector<double> all(rows * columns);
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<double>(i) * 0.5;
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(all.data()), static_cast<std::streamsize>(all.size() * 8));
  }
  RowFile file(::open(path.c_str(), O_RDONLY | O_CLOEXEC), rows, columns, "test rows");
  std::filesystem::remove(path);
  const auto expect_row = [&](std::size_t r) {
    const double* row = file.row(r);
    for (std::size_t c = 0; c < columns; ++c) ASSERT_EQ(row[c], static_cast<double>(r * columns + c) * 0.5) << r << ", " << c;
  };
  for (std::size_t r = 0; r < rows; ++r) expect_row(r);
  for (std::size_t r = rows; r-- > 0;) expect_row(r);
  for (std::size_t r = 0; r < rows; r += 97) {
    expect_row(0);
    expect_row(r);
    expect_row(rows - 1);
  }
}

// The paper's demo for 6 s (the ball's grasp), run twice: driven tick by tick into a recording
// held in memory (as every run was), and by run_scene, streamed to forces.csv and read back from
// the row file. forces.csv is the same bytes (every row, and every 7th), and every expectation
// measures the same bits from the file as from memory.
TEST(RecordingStream, ForcesCsvAndExpectationsAreTheSameBitsAsFromMemory) {
  SceneDescription demo = parse_scene(default_scene_json(true), "<paper demo>", "");
  demo.duration_s = 6.0;
  const std::unique_ptr<SessionModel> model = compile_session(demo, offline().compile);
  SessionState state(*model);
  Recording memory = make_recording(*model);
  SnapshotBuffer snapshots;
  size_snapshots(*model, snapshots);
  test::drive_offline(*model, state, memory, snapshots, [](std::uint64_t, bool) {});

  for (const int every : {1, 7}) {
    RunOptions o = offline();
    const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / ("stream_" + std::to_string(every));
    std::filesystem::create_directories(dir);
    o.forces_csv_path = (dir / "forces.csv").string();
    o.log_every = every;
    o.recording_dir = dir.string();
    const RunResult run = run_scene(demo, o);
    EXPECT_EQ(run.recording_error, "");
    ASSERT_EQ(run.recording.rows(), memory.rows());
    EXPECT_EQ(run.recording.dropped_rows(), 0u);
    const std::string streamed = haptics::read_regular_file(o.forces_csv_path, 1u << 30, "forces.csv");
    EXPECT_TRUE(streamed == forces_csv(*model, memory, every)) << "every " << every;
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1) << "the row file is never left behind";

    const std::vector<ExpectationResult> a = evaluate_expectations(*model, memory), b = evaluate_expectations(*run.model, run.recording);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_EQ(a.size(), model->scene.expectations.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(std::memcmp(&a[i].measured, &b[i].measured, sizeof(double)), 0)
          << a[i].label << ": " << a[i].measured << " vs " << b[i].measured;
      EXPECT_EQ(a[i].passed, b[i].passed) << a[i].label;
      EXPECT_EQ(a[i].detail, b[i].detail) << a[i].label;
    }
  }
}

// The tick writing into the stream's ring allocates nothing (nor does the writer, after its
// start), over 2 s of the paper demo's grasp, with a ring of 8 rows that fills again and again
// (the tick waits for the writer).
TEST(RecordingStream, TheTickAllocatesNothingWhileStreaming) {
  SceneDescription demo = parse_scene(default_scene_json(true), "<paper demo>", "");
  demo.duration_s = 2.0;
  const std::unique_ptr<SessionModel> model = compile_session(demo, offline().compile);
  SessionState state(*model);
  RecordingStream stream(*model, {testing::TempDir() + "/alloc_forces.csv", 1, testing::TempDir()}, false, 8);
  SnapshotBuffer snapshots;
  size_snapshots(*model, snapshots);
  std::size_t at_warm = 0, at_end = 0;
  const std::uint64_t warm = 20, ticks = model->ticks;
  test::drive_offline(*model, state, stream.recording(), snapshots, [&](std::uint64_t t, bool before) {
    if (before && t == warm) at_warm = graspsim::test::allocation_count();
    if (!before && t == ticks - 1) at_end = graspsim::test::allocation_count();
  });
  EXPECT_EQ(at_end - at_warm, 0u) << "allocations during " << ticks - warm << " streamed ticks";
  const Recording rec = stream.finish();
  EXPECT_EQ(rec.rows(), ticks);
  EXPECT_EQ(stream.error(), "");
}

// Real time through the writer: 20,000 rows pushed as fast as the loop goes into a ring of 2
// (pausing every 1000), the tick never waiting. However many the writer missed, the rows read back and the rows dropped
// add up to the rows pushed, and those read back are the ones pushed, in order.
TEST(RecordingStream, RealTimeRowsKeptAndDroppedAddUp) {
  const SceneDescription s =
      parse_scene(R"({"objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}}]})", "rt.json", "");
  const std::unique_ptr<SessionModel> model = compile_session(s, offline().compile);
  RecordingStream stream(*model, {"", 1, testing::TempDir()}, true, 2);
  std::vector<int> committed;  // the rows the ring took, as the producer saw them
  committed.reserve(20000);
  for (int r = 0; r < 20000; ++r) {
    if (r % 1000 == 999) std::this_thread::sleep_for(std::chrono::milliseconds(3));  // the writer catches up now and then
    const std::span<double> row = stream.recording().next_row();
    if (row.empty()) continue;
    fill(row, r);
    stream.recording().commit_row();
    committed.push_back(r);
  }
  const Recording rec = stream.finish();
  std::printf("[ measured ] real time into a ring of 2: %zu rows kept, %llu dropped\n", rec.rows(),
              static_cast<unsigned long long>(rec.dropped_rows()));
  // exactly the committed rows, in order, none lost between the ring and the file, each whole;
  // the drop count is every push the ring refused
  ASSERT_EQ(rec.rows(), committed.size());
  EXPECT_EQ(rec.dropped_rows(), 20000u - committed.size());
  for (std::size_t i = 0; i < rec.rows(); ++i) {
    ASSERT_EQ(rec.at(i, 0), static_cast<double>(committed[i])) << "row " << i;
    ASSERT_EQ(rec.at(i, 7), rec.at(i, 0) + 1.75);
  }
}

// A full disk while streaming: the run goes on, and its result names the file and why.
TEST(RecordingStream, AWriteErrorNamesTheFile) {
  SceneDescription s = parse_scene(R"({"duration_s": 0.05, "objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}}]})",
                                   "full.json", "");
  RunOptions o = offline();
  o.forces_csv_path = "/dev/full";
  const RunResult r = run_scene(s, o);
  EXPECT_EQ(r.recording.rows(), 50u);  // the row file is elsewhere: the recording is whole
  EXPECT_NE(r.recording_error.find("forces.csv '/dev/full': write failed: No space left on device"), std::string::npos)
      << r.recording_error;
}

// The row file past what the disk takes (files limited to 1 MiB; a ball for 10 s at 1e-4 s is
// 6.1 MiB of rows): graspsim run ends with exit status 1 naming the row file and the rows it
// holds, and summary.json says it too.
TEST(RecordingStream, ARowFileWriteErrorIsReportedNamingIt) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / ("efbig_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string scene = (dir / "rest.json").string(), out = (dir / "out").string(), err = (dir / "err.txt").string();
  std::ofstream(scene) << R"({"time_step_s": 0.0001, "duration_s": 10, "gravity_m_per_s2": [0, 0, 0],
    "objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}}]})";
  const pid_t pid =
      spawn_quiet({GRASPSIM_EXE, "run", scene, "--log-every", "100000", "--no-frames", "--no-plots", "--out", out}, err, 1u << 20);
  int wstatus = 0;
  ASSERT_EQ(::waitpid(pid, &wstatus, 0), pid);
  ASSERT_TRUE(WIFEXITED(wstatus));
  EXPECT_EQ(WEXITSTATUS(wstatus), 1);
  const std::string message = haptics::read_regular_file(err, 1u << 20, "stderr");
  EXPECT_NE(message.find("the recording could not be written: the recording's row file in '" + out + "': write failed: File too large"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("the recording stops at "), std::string::npos) << message;
  const auto summary = nlohmann::json::parse(haptics::read_regular_file(out + "/summary.json", 1u << 20, "summary.json"));
  EXPECT_NE(summary["recording_error"].get<std::string>().find("File too large"), std::string::npos);
  EXPECT_GT(summary["dropped_rows"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(summary["ticks"].get<std::uint64_t>() + summary["dropped_rows"].get<std::uint64_t>(), 100000u);
  std::filesystem::remove_all(dir);
}

// Memory does not grow with the run: a ball at rest, 1e-4 s ticks, run for 20 s and for 200 s
// (200,000 and 2,000,000 rows of 8 columns: 122 MiB more recording, which the run used to hold
// in memory). The two peaks (VmHWM of the child graspsim) are within 8 MiB.
TEST(RecordingStream, MemoryStaysFlatForATenTimesLongerRun) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / ("flat_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string scene = (dir / "rest.json").string();
  std::ofstream(scene) << R"({"time_step_s": 0.0001, "duration_s": 1, "gravity_m_per_s2": [0, 0, 0],
    "objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}}]})";
  long peak_kb[2] = {0, 0};
  const char* durations[2] = {"20", "200"};
  for (int k = 0; k < 2; ++k) {
    peak_kb[k] = peak_kib_of(
        {GRASPSIM_EXE, "run", scene, "--duration", durations[k], "--no-frames", "--no-plots", "--out", (dir / durations[k]).string()});
    ASSERT_GT(peak_kb[k], 0) << "graspsim run --duration " << durations[k] << " failed";
    std::printf("[ measured ] peak RSS (VmHWM) of a %s s run (1e-4 s ticks): %ld KiB\n", durations[k], peak_kb[k]);
  }
  EXPECT_LT(peak_kb[1] - peak_kb[0], 8 * 1024) << "the 200 s run's peak grew past the 20 s run's by more than 8 MiB";
  std::filesystem::remove_all(dir);
}

// Ctrl-C during an offline `graspsim run` (a long one, 6,000,000 ticks): the run stops after the
// tick under way, and every tick recorded before it is in forces.csv, as summary.json counts them
// (the process used to die of the signal with neither file complete).
TEST(RecordingStream, CtrlCOfAnOfflineRunKeepsEveryRecordedRow) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / ("sigint_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string scene = (dir / "rest.json").string();
  std::ofstream(scene) << R"({"time_step_s": 0.0001, "duration_s": 600, "gravity_m_per_s2": [0, 0, 0],
    "objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}}]})";
  const std::string out = (dir / "out").string(), csv = out + "/forces.csv";
  const pid_t pid = spawn_quiet({GRASPSIM_EXE, "run", scene, "--no-frames", "--no-plots", "--out", out});
  // once the run has streamed a few rows (not during its set-up, which keeps the default handler)
  int wstatus = 0;
  std::error_code ec;
  while (::waitpid(pid, &wstatus, WNOHANG) == 0 && !(std::filesystem::file_size(csv, ec) > (1u << 20) && !ec))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(::kill(pid, SIGINT), 0) << "the run ended before it was interrupted";
  ASSERT_EQ(::waitpid(pid, &wstatus, 0), pid);
  ASSERT_TRUE(WIFEXITED(wstatus)) << "killed by signal " << WTERMSIG(wstatus);
  EXPECT_EQ(WEXITSTATUS(wstatus), 1);  // stopped early, outputs written
  const auto summary = nlohmann::json::parse(haptics::read_regular_file(out + "/summary.json", 1u << 20, "summary.json"));
  EXPECT_EQ(summary["stopped"]["reason"], "sigint");
  const std::uint64_t ticks = summary["ticks"];
  EXPECT_GT(ticks, 0u);
  EXPECT_LT(ticks, 6'000'000u);
  std::ifstream in(csv);
  std::uint64_t lines = 0;
  std::string line, last;
  for (; std::getline(in, line); ++lines) last = line;
  EXPECT_EQ(lines, ticks + 1);  // the header, then every tick recorded
  EXPECT_EQ(std::stod(last.substr(0, last.find(','))), static_cast<double>(ticks - 1) * 1e-4);  // the last row is whole
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace graspsim::scenes
