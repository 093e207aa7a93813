// graspsim check --jobs N: scenes run side by side give the bits the serial run gives (state
// hashes, measures, forces.csv, summary.json), the console prints them in the order named, N is
// validated, and Ctrl-C stops every job at once without leaving a report behind.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/scenes/session/check_cli.hpp"

namespace {

namespace fs = std::filesystem;
using graspsim::test::ProgramRun;
using namespace graspsim::test::check_cli;

// A regression scene cut to `duration_s`, its expectations replaced by ones within it, written
// into `dir` with its meshes beside it: the hand, meshes, stacks and platforms of the library,
// run briefly.
void write_cut(const std::string& dir, const std::string& name, double duration_s) {
  nlohmann::ordered_json s = nlohmann::ordered_json::parse(slurp(std::string(GRASPSIM_SOURCE_DIR) + "/scenes/regression/" + name + ".json"));
  s["duration_s"] = duration_s;
  s.erase("expect_hash");
  fs::create_directories(dir);
  for (auto& o : s["objects"]) {
    if (o["shape"]["type"] != "mesh") continue;
    for (const char* key : {"file", "convex_parts"}) {
      const fs::path from = fs::path(GRASPSIM_SOURCE_DIR) / "scenes/regression" / o["shape"][key].get<std::string>();
      fs::create_directories(fs::path(dir) / "meshes");
      fs::copy_file(from, fs::path(dir) / "meshes" / from.filename(), fs::copy_options::overwrite_existing);
      o["shape"][key] = "meshes/" + from.filename().string();
    }
  }
  std::string moving;
  for (const auto& o : s["objects"])
    if (!o.contains("motion") && o["shape"]["type"] != "plane") moving = o["name"].get<std::string>();
  s["expect"] = nlohmann::ordered_json::array();
  s["expect"].push_back({{"quantity", moving + ".speed_m_per_s"}, {"over_s", {0, duration_s}}, {"statistic", "max"}, {"at_least", 0}});
  if (!s["fingers"].empty()) s["expect"].push_back({{"friction_cone", "all"}});
  std::ofstream(dir + "/" + name + ".json") << s.dump(1) << "\n";
}

// summary.json but for its wall-clock block
std::string summary_without_timing(const std::string& path) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(slurp(path));
  j.erase("timing");
  return j.dump();
}

TEST(CheckJobs, TwoJobsGiveTheSerialBitsInTheSerialOrder) {
  const std::string dir = scratch("jobs_bits");
  // named so that the first is the longest: two jobs finish the others first
  const std::vector<std::pair<std::string, double>> scenes{
      {"sphere_pinch_left", 2.0}, {"mug_concave_mesh", 0.8}, {"stack_knocked_over", 0.8}, {"moving_platform", 0.5}, {"torsion_held", 0.5}};
  std::vector<std::string> files;
  for (const auto& [name, duration] : scenes) {
    write_cut(dir + "/scenes", name, duration);
    files.push_back(dir + "/scenes/" + name + ".json");
  }
  const auto run = [&](const std::string& jobs, const std::string& out, bool json) {
    std::vector<std::string> args{"check"};
    args.insert(args.end(), files.begin(), files.end());
    args.insert(args.end(), {"--jobs", jobs, "--out", out});
    if (json) args.push_back("--json");
    return graspsim_with(args);
  };
  const ProgramRun serial = run("1", dir + "/one", true), parallel = run("2", dir + "/two", true);
  ASSERT_EQ(serial.exit_code, 0) << serial.err << serial.out;
  ASSERT_EQ(parallel.exit_code, 0) << parallel.err;
  // the measures, the order and the state hashes, to the bit
  EXPECT_EQ(parallel.out, serial.out);
  const nlohmann::json report = nlohmann::json::parse(serial.out);
  ASSERT_EQ(report.size(), scenes.size());
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    EXPECT_EQ(report[i]["scene"], files[i]);
    EXPECT_EQ(report[i]["state_hash"].get<std::string>().size(), 16u);
    const std::string one = dir + "/one/" + scenes[i].first, two = dir + "/two/" + scenes[i].first;
    EXPECT_EQ(slurp(two + "/forces.csv"), slurp(one + "/forces.csv")) << scenes[i].first;
    EXPECT_FALSE(slurp(one + "/forces.csv").empty());
    EXPECT_EQ(summary_without_timing(two + "/summary.json"), summary_without_timing(one + "/summary.json")) << scenes[i].first;
  }
  // the console: each scene's lines in the order named, as the serial run prints them
  const ProgramRun console1 = run("1", dir + "/one", false), console3 = run("0", dir + "/any", false);
  EXPECT_EQ(console1.exit_code, 0) << console1.err;
  EXPECT_EQ(console3.out, console1.out);
  std::size_t at = 0;
  for (const std::string& f : files) {
    const std::size_t found = console3.out.find(f + "\n", at);
    ASSERT_NE(found, std::string::npos) << f << " out of order in:\n" << console3.out;
    at = found;
  }
}

TEST(CheckJobs, TheNumberOfJobsIsValidatedInOneLine) {
  const std::string dir = scratch("jobs_valid");
  std::ofstream(dir + "/s.json") << R"({"duration_s": 0.01, "objects": [{"name": "b", "shape": {"type": "sphere", "radius_m": 0.01}}],
    "expect": [{"quantity": "b.z_m", "at_s": 0, "at_most": 1}]})";
  for (const std::string bad : {"-1", "257", "two", "1.5", ""}) {
    const ProgramRun r = graspsim_with({"check", dir + "/s.json", "--jobs", bad});
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--jobs"), std::string::npos) << bad << ": " << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << bad << ": " << r.err;
  }
  for (const std::string good : {"0", "1", "256"}) {
    const ProgramRun r = graspsim_with({"check", dir + "/s.json", "--jobs", good});
    EXPECT_EQ(r.exit_code, 0) << good << ": " << r.err;
    EXPECT_NE(r.out.find("1 of 1 checks passed"), std::string::npos) << r.out;
  }
}

// Ctrl-C (SIGINT to the process, as a terminal sends it) while two jobs run: the process ends by
// the signal, not after the scenes, and leaves neither the report nor a temporary file.
TEST(CheckJobs, CtrlCStopsEveryJob) {
  const std::string dir = scratch("jobs_interrupt");
  std::ofstream(dir + "/a_quick.json") << R"({"duration_s": 0.01, "objects": [{"name": "b", "shape": {"type": "sphere", "radius_m": 0.01}}],
    "expect": [{"quantity": "b.z_m", "at_s": 0, "at_most": 1}]})";
  // minutes of simulated time each: far longer than the test waits
  for (const char* name : {"b_long", "c_long", "d_long"}) {
    std::ofstream(dir + "/" + name + ".json") << R"({"duration_s": 600, "objects": [
      {"name": "table", "shape": {"type": "plane"}},
      {"name": "b", "shape": {"type": "box", "size_m": [0.05, 0.05, 0.05]}, "pose": {"position_m": [0, 0, 0.5]}}],
      "expect": [{"quantity": "b.z_m", "at_s": 600, "at_most": 1}]})";
  }
  const std::string out_path = dir + "/stdout.txt";
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    const std::string exe = GRASPSIM_EXE, junit = dir + "/report.xml";
    ::execl(exe.c_str(), exe.c_str(), "check", dir.c_str(), "--jobs", "2", "--junit", junit.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // the quick scene's lines show the jobs are running (its file name is printed once it is done)
  while (slurp(out_path).find("a_quick.json\n") == std::string::npos) {
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, WNOHANG), 0) << "check ended before it was interrupted";
    ::usleep(10000);
  }
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) << "status " << status;
  EXPECT_EQ(slurp(out_path).find("b_long.json"), std::string::npos) << slurp(out_path);
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_NE(e.path().extension(), ".xml") << e.path();
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

}  // namespace
