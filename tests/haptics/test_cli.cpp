// graspsim devices [--json] and graspsim devices probe, run as a user runs them.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "haptics/gravity.hpp"
#include "haptics/recorder.hpp"
#include "haptics/scripted.hpp"
#include "scenes/render/process.hpp"
#include "tests/support/run_graspsim.hpp"

namespace {

struct CliRun {
  int exit_code = -1;
  std::string out;
};

// `stdout_to`: a file for the program's standard output; then `out` is its standard error.
CliRun run_graspsim(const std::string& args, bool with_stderr = false, const std::string& stdout_to = "") {
  const graspsim::test::ProgramRun p = graspsim::test::run_graspsim(args, stdout_to);
  return {p.exit_code, !stdout_to.empty() ? p.err : with_stderr ? p.out + p.err : p.out};
}

// The command fails with exit 2 and says `expected` (its standard error, stdout to `stdout_to`).
void expect_user_error(const std::string& args, const std::string& expected, const std::string& stdout_to = "") {
  const CliRun r = run_graspsim(args, true, stdout_to);
  EXPECT_EQ(r.exit_code, 2) << args;
  EXPECT_NE(r.out.find(expected), std::string::npos) << args << ": " << r.out;
}

}  // namespace

TEST(DevicesCli, ListsBackendsAndDevices) {
  const CliRun r = run_graspsim("devices");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("backends:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("scripted:0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("operator:0"), std::string::npos) << r.out;
}

TEST(DevicesCli, JsonNamesEveryBackend) {
  const CliRun r = run_graspsim("devices --json");
  ASSERT_EQ(r.exit_code, 0);
  const auto j = nlohmann::json::parse(r.out);
  std::vector<std::string> names;
  for (const auto& b : j["backends"]) names.push_back(b["name"]);
  ASSERT_GE(names.size(), 3u);
  EXPECT_EQ(names[0], "scripted");
  EXPECT_EQ(names[1], "operator");
  EXPECT_EQ(names[2], "replay");
  EXPECT_EQ(j["devices"][0]["name"], "scripted:0");
  EXPECT_TRUE(j["backends"][0]["available"].get<bool>());
}

// An option the backend does not know was only warned about, and the probe ran without it.
TEST(DevicesCli, UnknownOptionsAreErrorsNamingTheKnownOnes) {
  expect_user_error("devices probe operator:0 --seconds 0.01 --option mass_gk=0.1",
                    "operator:0: unknown option 'mass_gk' for backend operator (did you mean 'mass_kg'?); its options: "
                    "trajectory, mass_kg, stiffness_n_per_m, damping_ns_per_m");
  expect_user_error("devices probe scripted:0 --seconds 0.01 --option colour=blue",
                    "scripted:0: unknown option 'colour' for backend scripted; its options: trajectory");
  const CliRun list = run_graspsim("devices --option fiel=x.gslog", true);
  EXPECT_NE(list.out.find("warning: --option fiel: no backend has this option; known: scripted:trajectory"),
            std::string::npos)
      << list.out;
}

TEST(DevicesCli, ProbeReportsTheRangeOfAKnownTrajectory) {
  // the built-in square spans +-20 mm in x and y; 1.2 s covers its first side and a bit
  const CliRun r = run_graspsim("devices probe scripted:0 --seconds 1.2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["stop"], "requested");
  EXPECT_EQ(j["ticks"], 1200);
  EXPECT_NEAR(j["position_min_m"][0].get<double>(), -0.02, 1e-12);
  EXPECT_NEAR(j["position_max_m"][0].get<double>(), 0.02, 1e-12);
  EXPECT_NEAR(j["position_min_m"][1].get<double>(), -0.02, 1e-12);
  EXPECT_NEAR(j["position_max_m"][1].get<double>(), -0.02 + 0.04 * 0.199, 1e-4);
  EXPECT_GT(j["sample_rate_hz"].get<double>(), 0.0);
  EXPECT_EQ(j["status"], "ok");
}

TEST(DevicesCli, ProbeAReplayedLogAndAFileTrajectory) {
  const std::string log = ::testing::TempDir() + "cli.gslog";
  {
    graspsim::haptics::SessionHeader h;
    h.device_names = {"falcon:0"};
    h.device_limits = {graspsim::haptics::virtual_device_limits()};
    graspsim::haptics::SessionRecorder rec(log, h);
  }
  const CliRun listed = run_graspsim("devices --option file=" + log);
  EXPECT_NE(listed.out.find("replay:0"), std::string::npos) << listed.out;
  const std::string csv = ::testing::TempDir() + "cli_traj.csv";
  std::FILE* f = std::fopen(csv.c_str(), "w");
  std::fputs("t,x,y,z,buttons\n0,0,0,0.01,0\n0.1,0,0,0.03,4\n", f);
  std::fclose(f);
  const CliRun r = run_graspsim("devices probe scripted:1 --seconds 0.3 --option trajectory=" + csv);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("z [+0.0100, +0.0300] m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("buttons seen 0x4"), std::string::npos) << r.out;
}

TEST(DevicesCli, UserErrorsAreOneClearLineAndExit2) {
  CliRun r = run_graspsim("devices probe phantom:0", true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("graspsim: error: no backend 'phantom'"), std::string::npos) << r.out;
  r = run_graspsim("devices probe scripted:0 --seconds -1", true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("--seconds -1 is out of range: give 0.001 (one tick) to 3600 s"), std::string::npos) << r.out;
  r = run_graspsim("devices probe replay:0", true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("option file=PATH"), std::string::npos) << r.out;
  r = run_graspsim("devices --option nonsense", true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("is not KEY=VALUE"), std::string::npos) << r.out;
}

TEST(DevicesCli, ProbeRecordsASessionThatReplaysAndExportsAsCsv) {
  const std::string log = ::testing::TempDir() + "cli_probe.gslog";
  CliRun r = run_graspsim("devices probe scripted:0 --seconds 0.25 --option trajectory=press --record " + log);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  r = run_graspsim("devices probe replay:0 --seconds 0.2 --json --option file=" + log);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["position_max_m"][2].get<double>(), 0.02, 1e-12);  // press starts 20 mm up
  const std::string csv = ::testing::TempDir() + "cli_probe.csv";
  r = run_graspsim("devices csv " + log + " --out " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::FILE* f = std::fopen(csv.c_str(), "r");
  ASSERT_NE(f, nullptr);
  int lines = 0;
  for (int c; (c = std::fgetc(f)) != EOF;) lines += c == '\n';
  std::fclose(f);
  EXPECT_EQ(lines, 1 + 250 + 1);  // header, 250 ticks, the closing record
  r = run_graspsim("devices csv /no/such.gslog", true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("session log '/no/such.gslog': cannot open: No such file"), std::string::npos) << r.out;
}

TEST(DevicesCli, CalibratesAVirtualFingerToItsSpring) {
  // the force that holds the operator's finger at p against its intent (the origin) is
  // k p = 200 N/m * p: the fitted model must be that line
  const std::string model = ::testing::TempDir() + "cli_gravity.txt";
  CliRun r = run_graspsim("devices calibrate operator:0 --offline --option trajectory=still --out " + model);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("27 points"), std::string::npos) << r.out;
  std::FILE* f = std::fopen(model.c_str(), "r");
  ASSERT_NE(f, nullptr);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;) text.push_back(static_cast<char>(c));
  std::fclose(f);
  const auto m = graspsim::haptics::GravityModel::from_text(text, model);
  const auto got = m.force({0.01, -0.015, 0.005});
  EXPECT_NEAR(got[0], 2.0, 0.01);
  EXPECT_NEAR(got[1], -3.0, 0.01);
  EXPECT_NEAR(got[2], 1.0, 0.01);
  // applied in a probe it is accepted; a bad file is a clear error
  r = run_graspsim("devices probe scripted:0 --seconds 0.1 --gravity " + model);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  r = run_graspsim("devices probe scripted:0 --seconds 0.1 --gravity /no/such.txt", true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("gravity calibration '/no/such.txt': cannot open: No such file"), std::string::npos) << r.out;
  r = run_graspsim("devices calibrate falcon:0 --offline --out " + model, true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("--offline is for virtual devices"), std::string::npos) << r.out;
}

// Issue 18: each of these ran without end, wrote nothing with exit 0, or said too little.
TEST(DevicesCli, NothingHangsOnAnEndlessFileOrATooShortRun) {
  expect_user_error("devices csv /dev/zero", "session log '/dev/zero': is not a regular file");
  expect_user_error("devices probe operator:0 --gravity /dev/zero",
                    "gravity calibration '/dev/zero': is not a regular file");
  const std::string link = ::testing::TempDir() + "zero_link.csv";
  std::filesystem::remove(link);
  std::filesystem::create_symlink("/dev/zero", link);
  expect_user_error("devices probe scripted:0 --option trajectory=" + link,
                    "trajectory file '" + link + "': is not a regular file");
  expect_user_error("devices probe scripted:0 --seconds 0.0004",
                    "--seconds 4e-04 is out of range: give 0.001 (one tick) to 3600 s");
  expect_user_error("devices probe operator:0 --option stiffness_n_per_m=1e307",
                    "stiffness_n_per_m='1e307' is out of range; stiffness_n_per_m must be a number from 1 to 1e+05 N/m");
  expect_user_error("devices calibrate operator:0 --offline --option damping_ns_per_m=1e308 --out /dev/null",
                    "damping_ns_per_m must be a number from 0 to 1000 N s/m");
  expect_user_error("devices probe operator:0 --option mass_kg=1e-320",
                    "mass_kg='1e-320' is out of range; mass_kg must be a number from 0.001 to 10 kg");
  expect_user_error("devices csv /tmp", "session log '/tmp': is a directory, not a file");
  expect_user_error("devices probe scripted:0 --option trajectory=zigzag",
                    "no built-in trajectory 'zigzag'; built in: still, press, square");
}

// `devices csv LOG --out LOG` replaced the log with its own CSV (exit 0); by another spelling or
// a hard link too. Each is refused before anything is written: the log keeps every byte.
TEST(DevicesCli, CsvOntoItsOwnLogIsRefusedBeforeAnythingIsWritten) {
  const std::string dir = ::testing::TempDir() + "cli_csv_onto_log_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/sub");
  const std::string log = dir + "/run.gslog";
  ASSERT_EQ(run_graspsim("devices probe scripted:0 --seconds 0.01 --record " + log).exit_code, 0);
  const auto bytes = [](const std::string& path) {
    std::string text;
    if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
      for (int c; (c = std::fgetc(f)) != EOF;) text.push_back(static_cast<char>(c));
      std::fclose(f);
    }
    return text;
  };
  const std::string before = bytes(log);
  ASSERT_GT(before.size(), 16u);
  std::filesystem::create_hard_link(log, dir + "/hard.gslog");
  for (const std::string& out : {log, dir + "/./sub/../run.gslog", dir + "/hard.gslog"}) {
    expect_user_error("devices csv " + log + " --out " + out, "--out " + out + " is the session log (" + log + ")");
    EXPECT_EQ(bytes(log), before) << out;
  }
  std::filesystem::remove_all(dir);
}

TEST(DevicesCli, AFullDiskIsAnErrorNamingTheFile) {
  const std::string log = ::testing::TempDir() + "cli_full.gslog";
  const CliRun r = run_graspsim("devices probe scripted:0 --seconds 0.01 --record " + log);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  expect_user_error("devices csv " + log + " --out /dev/full",
                    "CSV file '/dev/full': write failed: No space left on device");
  expect_user_error("devices csv " + log, "standard output: write failed: No space left on device", "/dev/full");
  expect_user_error("devices calibrate operator:0 --offline --option trajectory=still --out /dev/full",
                    "gravity calibration '/dev/full': write failed: No space left on device");
  expect_user_error("devices calibrate operator:0 --offline --out /no/such/dir/g.txt",
                    "gravity calibration '/no/such/dir/g.txt': cannot create");
  const CliRun pose = run_graspsim("hand pose --json", true, "/dev/full");
  EXPECT_EQ(pose.exit_code, 1);
  EXPECT_NE(pose.out.find("graspsim: error: cannot write to standard output: No space left on device"), std::string::npos)
      << pose.out;
}

TEST(DevicesCli, CsvQuotesDeviceNamesOfAnyLength) {
  const std::string log = ::testing::TempDir() + "cli_names.gslog";
  const std::string long_name(3000, 'n');
  {
    graspsim::haptics::SessionHeader h;
    h.device_names = {"a,\"b\"", long_name};
    h.device_limits = {graspsim::haptics::virtual_device_limits(), graspsim::haptics::virtual_device_limits()};
    graspsim::haptics::SessionRecorder rec(log, h);
    graspsim::haptics::DeviceSample s[2];
    graspsim::haptics::DeviceCommand c[2];
    const std::uint16_t flags[2] = {0, 0};
    rec.record(0, 0.0, 0, s, c, flags);
  }
  const CliRun r = run_graspsim("devices csv " + log);
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("\n0,0,0,\"a,\"\"b\"\"\",0,0,0,"), std::string::npos) << r.out.substr(0, 400);
  EXPECT_NE(r.out.find("\n0,0,0," + long_name + ",0,0,0,"), std::string::npos);
  int lines = 0;
  for (char ch : r.out) lines += ch == '\n';
  EXPECT_EQ(lines, 3);
}

TEST(GraspsimCli, UnknownCommandsAreNamedWithTheCommandsThereAre) {
  expect_user_error("frobnicate", "'frobnicate' is not a command of graspsim; its commands: hand, devices");
  expect_user_error("hand fly", "'fly' is not a command of graspsim hand; its commands: pose, track, evaluate");
  expect_user_error("hand", "graspsim hand needs a command: pose, track, evaluate");
}

TEST(GraspsimCli, NumbersOutOfRangeSayTheRange) {
  expect_user_error("hand pose --z 1e-320,0",
                    "--z: '1e-320' is out of range: use 0 or a magnitude from 2.2e-308 to 1.8e308");
  expect_user_error("hand track --thumb 0,0,0 --index 0,0,0 --wrist-gain 1e10",
                    "--wrist-gain 1e+10 is out of range: give 0 to 0.001 m per N per tick");
}

// gnuplot ran through a shell with the path in quotes: an apostrophe broke it and $(...) ran.
TEST(GraspsimCli, EvaluatePlotsIntoAnyPathWithoutAShell) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / ("cli_shell_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path old_cwd = fs::current_path();
  fs::current_path(dir);  // where a shell would have run `touch PWNED`
  const std::string out = (dir / "x'$(touch PWNED)'").string();
  EXPECT_NO_THROW(graspsim::cli::run_program({GRASPSIM_EXE, "hand", "evaluate", "--targets", "2", "--ticks", "5",
                                              "--out", out}));
  fs::current_path(old_cwd);
  EXPECT_FALSE(fs::exists(dir / "PWNED"));
  EXPECT_FALSE(fs::exists(old_cwd / "PWNED"));
  EXPECT_TRUE(fs::is_regular_file(fs::path(out) / "hand_evaluate.dat"));
  if (graspsim::cli::program_on_path("gnuplot")) {
    EXPECT_GT(fs::file_size(fs::path(out) / "hand_evaluate.png"), 1000u);
  }
  // an --out that cannot be made fails before the work
  const CliRun r = run_graspsim("hand evaluate --out /dev/null/x", true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("--out '/dev/null/x': cannot create the folder"), std::string::npos) << r.out;
}

TEST(Process, RunsWithoutAShellAndSaysWhatWentWrong) {
  const std::string missing = "graspsim-no-such-program";
  try {
    graspsim::cli::run_program({missing}, {}, "install it");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "graspsim-no-such-program: not found on PATH; install it");
  }
  try {
    graspsim::cli::run_program({"false"});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "false: exited with status 1");
  }
  // the bytes reach its standard input: cmp exits 0 only when they equal the file
  const std::string file = ::testing::TempDir() + "process_stdin.txt";
  std::FILE* f = std::fopen(file.c_str(), "w");
  std::fputs("a'b $(x) `y`\n", f);
  std::fclose(f);
  EXPECT_NO_THROW(graspsim::cli::run_program({"cmp", "-s", "-", file}, "a'b $(x) `y`\n"));
  EXPECT_THROW(graspsim::cli::run_program({"cmp", "-s", "-", file}, "something else\n"), std::runtime_error);
  EXPECT_TRUE(graspsim::cli::program_on_path("sh"));
  EXPECT_FALSE(graspsim::cli::program_on_path(missing));
}

namespace {

// A one-finger scene whose scripted or operator device carries `options`.
std::string scene_with_device_options(const std::string& backend, const std::string& name) {
  const std::string path = ::testing::TempDir() + name;
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fprintf(f, R"({"graspsim_scene": 1, "name": "options", "gravity_m_per_s2": [0, 0, -9.81],
 "time_step_s": 0.001, "duration_s": 0.01,
 "materials": {"table": {"static_friction": 0.5, "dynamic_friction": 0.4}},
 "objects": [{"name": "table", "shape": {"type": "plane", "half_size_m": 1.0}, "material": "table"}],
 "fingers": [{"finger": "index", "radius_m": 0.008, "stiffness_n_per_m": 1000.0, "damping_ns_per_m": 8.0,
   "material": "table",
   "device": {"backend": "%s", "options": {"trajectory": "press"}, "trajectory": "still"}}]})",
               backend.c_str());
  std::fclose(f);
  return path;
}

}  // namespace

// A scene's scripted and operator devices read none of their options, so anything passed.
TEST(DevicesCli, AScenesScriptedOrOperatorDeviceWithOptionsIsRefused) {
  const std::string out = ::testing::TempDir() + "cli_options_out";
  expect_user_error("run " + scene_with_device_options("scripted", "cli_scripted_options.json") + " --out " + out,
                    "/fingers/0/device/options/trajectory: the scripted backend takes no options in a scene; give "
                    "its settings in \"trajectory\"");
  expect_user_error("run " + scene_with_device_options("operator", "cli_operator_options.json") + " --out " + out,
                    "/fingers/0/device/options/trajectory: the operator backend takes no options in a scene; give "
                    "its settings in \"trajectory\" and \"operator\"");
}

// `--record` to a FIFO nobody reads hung in open(); it is refused at once, as other outputs are.
TEST(DevicesCli, RecordingToAFifoNobodyReadsIsRefused) {
  const std::string fifo = ::testing::TempDir() + "cli_record_fifo.gslog";
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expect_user_error("devices probe scripted:0 --seconds 0.05 --record " + fifo,
                    "session log '" + fifo + "': cannot create: No such device or address (a FIFO that nobody reads; give a file)");
  std::filesystem::remove(fifo);
}
