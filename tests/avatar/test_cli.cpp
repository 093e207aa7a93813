// The hand command line, run as the built graspsim: JSON field contract and bad-input errors.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <iterator>
#include <string>

#include "tests/support/run_graspsim.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

struct CliRun {
  int exit_code = -1;
  std::string out;  // stdout, or stderr when err is requested
};

CliRun run(const std::string& args, bool stderr_only = false) {
  const graspsim::test::ProgramRun p = graspsim::test::run_graspsim(args);
  return {p.exit_code, stderr_only ? p.err : p.out};
}

TEST(AvatarCli, PoseJsonHasTheContractFields) {
  const CliRun r = run("hand pose --side left --synergies 3 --z 0.2,-0.1,0.05 --json");
  ASSERT_EQ(r.exit_code, 0);
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["q_rad"].size(), 20u);
  for (const char* f : {"thumb", "index", "middle", "ring", "pinky"}) {
    ASSERT_EQ(j["fingertips_m"][f].size(), 3u) << f;
    EXPECT_TRUE(j["bones_m"][f].contains("mc") && j["bones_m"][f].contains("pp") && j["bones_m"][f].contains("dp"));
    EXPECT_EQ(j["bones_m"][f].contains("mp"), std::string(f) != "thumb") << f;
    EXPECT_EQ(j["joints_m"][f].size(), 3u) << f;
  }
  EXPECT_NEAR(j["bones_m"]["index"]["dp"].get<double>(), 0.019, 1e-12);
  EXPECT_GT(j["fingertips_m"]["thumb"][0].get<double>(), 0.0);  // left thumb on +x
  EXPECT_TRUE(j["clamped_joints"].is_array());
  const auto mean = nlohmann::json::parse(run("hand pose --json").out);
  EXPECT_TRUE(mean["clamped_joints"].empty());  // the mean lies inside every range
  EXPECT_EQ(mean["z"].size(), 2u);
  const auto cut = nlohmann::json::parse(run("hand pose --synergies 2 --z 3,3 --json").out);
  EXPECT_FALSE(cut["clamped_joints"].empty());
}

TEST(AvatarCli, TrackJsonConvergesOnReachableTargets) {
  // targets: the tips of z = (0.2, 0.1) with 2 synergies (inside every range), from hand pose
  const auto pose = nlohmann::json::parse(run("hand pose --synergies 2 --z 0.2,0.1 --json").out);
  ASSERT_TRUE(pose["clamped_joints"].empty());
  auto point = [&](const char* f) {
    const auto& p = pose["fingertips_m"][f];
    return std::to_string(p[0].get<double>()) + "," + std::to_string(p[1].get<double>()) + "," +
           std::to_string(p[2].get<double>());
  };
  const CliRun r = run("hand track --side right --synergies 2 --thumb " + point("thumb") + " --index " + point("index") +
                    " --ticks 300 --json");
  ASSERT_EQ(r.exit_code, 0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["thumb_error_m"].get<double>(), 0.5e-3);
  EXPECT_LT(j["index_error_m"].get<double>(), 0.5e-3);
  ASSERT_TRUE(j["converged_tick"].is_number_integer());
  EXPECT_LE(j["converged_tick"].get<int>(), 200);
  EXPECT_EQ(j["max_limit_violation_rad"].get<double>(), 0.0);
  EXPECT_EQ(j["z"].size(), 2u);
  EXPECT_NEAR(j["z"][0].get<double>(), 0.2, 0.02);
  EXPECT_NEAR(j["z"][1].get<double>(), 0.1, 0.02);
  EXPECT_EQ(j["q_rad"].size(), 20u);
  // far targets: converged_tick is null
  const auto far = nlohmann::json::parse(run("hand track --thumb 0.5,0.5,0.5 --index 0.5,0.5,0.5 --ticks 50 --json").out);
  EXPECT_TRUE(far["converged_tick"].is_null());
}

TEST(AvatarCli, EvaluateJsonHasOneRowPerSynergyCount) {
  const CliRun r = run("hand evaluate --targets 4 --ticks 50 --json");
  ASSERT_EQ(r.exit_code, 0);
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 15u);
  for (int n = 0; n < 15; ++n) EXPECT_EQ(j["rows"][static_cast<std::size_t>(n)]["synergies"].get<int>(), n + 1);
}

TEST(AvatarCli, BadInputGetsOneLineAndExitCode2) {
  for (const char* args : {"hand pose --synergies 0", "hand pose --synergies 16", "hand pose --synergies 2 --z 1,2,3",
                           "hand pose --z 1,abc", "hand track --thumb 0,nan,0 --index 0,0.1,0",
                           "hand track --thumb 0,0.1 --index 0,0.1,0", "hand track --thumb 0,0.1,0 --index x,y,z",
                           "hand track --thumb 0,0.1,0", "hand pose --side middle", "hand pose --frobnicate",
                           "hand track --thumb 0,0.1,0 --index 0,0.1,0 --ticks 0", "hand evaluate --targets 0"}) {
    const CliRun r = run(args, true);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(r.out.rfind("graspsim: error: ", 0), 0u) << args << ": " << r.out;
    EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << args << ": not one line: " << r.out;
  }
}

// Both maxima together (1e5 targets x 1e5 ticks) used to start a run of days; the product is
// refused up front naming its limit, and the smallest refused product is one past it.
TEST(AvatarCli, EvaluateRefusesWorkPastItsLimitBeforeStarting) {
  for (const char* args : {"hand evaluate --targets 100000 --ticks 100000", "hand evaluate --targets 1000 --ticks 1001"}) {
    const CliRun r = run(args, true);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.out.find("more than the limit of 1000000"), std::string::npos) << args << ": " << r.out;
    EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << args << ": not one line: " << r.out;
  }
}

}  // namespace

namespace {

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

const std::string kExampleRecording = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/examples/tracked/grasp_and_turn.csv";

// The committed example recording is what its generator writes, byte for byte.
TEST(AvatarCli, MakeTrackingWritesTheCommittedExample) {
  graspsim::test::ScratchDir dir("make_tracking");
  const std::string out = dir.sub("rec.csv");
  ASSERT_EQ(run("hand make-tracking --out " + out).exit_code, 0);
  const std::string made = file_text(out);
  EXPECT_GT(made.size(), 100000u);
  EXPECT_EQ(made, file_text(kExampleRecording));
}

TEST(AvatarCli, EvaluateTrackedHasPerFingerErrorsForEverySynergyCount) {
  const CliRun r = run("hand evaluate --tracked " + kExampleRecording + " --ticks-per-frame 50 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 15u);
  EXPECT_EQ(j["frames"].get<int>(), 61);
  for (const char* f : {"thumb", "index", "middle", "ring", "little"}) {
    // the recording's noise (0.3 mm per axis) is what the measured posture leaves: under 3 mm
    EXPECT_LT(j["measured"][f]["max_m"].get<double>(), 3e-3) << f;
    EXPECT_GE(j["rows"][0]["projection"][f]["max_m"].get<double>(), j["rows"][0]["projection"][f]["median_m"].get<double>());
  }
  // one synergy cannot close the thumb onto the grasp: centimetres off
  EXPECT_GT(j["rows"][0]["projection"]["thumb"]["median_m"].get<double>(), 0.02);
  const CliRun left = run("hand evaluate --side left --tracked " + kExampleRecording, true);
  EXPECT_EQ(left.exit_code, 2);
  EXPECT_NE(left.out.find("records a right hand but --side is left: give --side right"), std::string::npos) << left.out;
}

}  // namespace
