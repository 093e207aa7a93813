// Scripted trajectories and the scripted device against closed-form values.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "haptics/scripted.hpp"
#include "haptics/trajectory.hpp"

using namespace graspsim::haptics;

TEST(Trajectory, LinearInterpolatesPositionAndConstantVelocity) {
  const Trajectory t({{0.0, {0, 0, 0}}, {2.0, {0.02, -0.04, 0.01}}}, Interpolation::linear, false);
  const TrajectoryPoint p = t.evaluate(0.5);
  EXPECT_DOUBLE_EQ(p.position_m[0], 0.005);
  EXPECT_DOUBLE_EQ(p.position_m[1], -0.01);
  EXPECT_DOUBLE_EQ(p.position_m[2], 0.0025);
  EXPECT_DOUBLE_EQ(p.velocity_m_per_s[0], 0.01);
  EXPECT_DOUBLE_EQ(p.velocity_m_per_s[1], -0.02);
  // holds the ends
  EXPECT_EQ(t.evaluate(-1.0).position_m, (glm::dvec3{0, 0, 0}));
  EXPECT_EQ(t.evaluate(5.0).position_m, (glm::dvec3{0.02, -0.04, 0.01}));
  EXPECT_EQ(t.evaluate(5.0).velocity_m_per_s, (glm::dvec3{0, 0, 0}));
}

TEST(Trajectory, MinimumJerkMatchesClosedForm) {
  const double T = 1.5, d = 0.03;
  const Trajectory t({{0.0, {0, 0, 0}}, {T, {0, 0, d}}}, Interpolation::minimum_jerk, false);
  for (double time = 0.0; time <= T; time += 0.01) {
    const double s = time / T;
    const double x = d * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5));
    const double v = d * (30 * s * s - 60 * std::pow(s, 3) + 30 * std::pow(s, 4)) / T;
    const TrajectoryPoint p = t.evaluate(time);
    EXPECT_NEAR(p.position_m[2], x, 1e-15);
    EXPECT_NEAR(p.velocity_m_per_s[2], v, 1e-14);
  }
  // the midpoint is half way at the peak speed 15 d / (8 T)
  EXPECT_NEAR(t.evaluate(T / 2).position_m[2], d / 2, 1e-16);
  EXPECT_NEAR(t.evaluate(T / 2).velocity_m_per_s[2], 15 * d / (8 * T), 1e-15);
}

TEST(Trajectory, VelocityIsTheDerivativeOfPosition) {
  const Trajectory t = Trajectory::builtin("press");
  const double h = 1e-6;
  for (double time = 0.05; time < 3.0; time += 0.1) {
    const double fd = (t.evaluate(time + h).position_m[2] - t.evaluate(time - h).position_m[2]) / (2 * h);
    EXPECT_NEAR(t.evaluate(time).velocity_m_per_s[2], fd, 1e-7) << "t = " << time;
  }
}

TEST(Trajectory, LoopingWrapsAround) {
  const Trajectory sq = Trajectory::builtin("square");
  ASSERT_TRUE(sq.loops());
  for (double time : {0.3, 1.7, 2.2, 3.9}) {
    const TrajectoryPoint a = sq.evaluate(time), b = sq.evaluate(time + 4.0);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.position_m[k], b.position_m[k], 1e-15);
  }
  EXPECT_NEAR(sq.evaluate(1.5).position_m[1], 0.0, 1e-15);  // half way up the right side
  EXPECT_NEAR(sq.evaluate(1.5).position_m[0], 0.02, 1e-15);
}

TEST(Trajectory, ButtonsHoldFromTheirKeyframe) {
  const Trajectory t = Trajectory::builtin("press");
  EXPECT_EQ(t.evaluate(0.5).buttons, 0u);
  EXPECT_EQ(t.evaluate(1.5).buttons, 1u);
  EXPECT_EQ(t.evaluate(2.5).buttons, 1u);
  EXPECT_EQ(t.evaluate(3.5).buttons, 0u);
}

TEST(Trajectory, ParsesJsonAndCsv) {
  const Trajectory j = Trajectory::from_json_text(
      R"({"interpolation": "minimum_jerk", "loop": false,
          "keyframes": [{"t": 0, "p": [0, 0, 0]}, {"t": 1, "p": [0.01, 0, 0], "buttons": 2}]})",
      "inline.json");
  EXPECT_EQ(j.interpolation(), Interpolation::minimum_jerk);
  EXPECT_NEAR(j.evaluate(0.5).position_m[0], 0.005, 1e-16);
  EXPECT_EQ(j.evaluate(2.0).buttons, 2u);
  const Trajectory c = Trajectory::from_csv_text("t,x,y,z,buttons\n0,0,0,0,0\n1,0,0.02,0,1\n", "inline.csv");
  EXPECT_DOUBLE_EQ(c.evaluate(0.25).position_m[1], 0.005);
  EXPECT_EQ(c.evaluate(1.0).buttons, 1u);
}

TEST(Trajectory, FromFileByExtension) {
  const std::string path = ::testing::TempDir() + "traj_test.csv";
  std::ofstream(path) << "t,x,y,z\n0,0,0,0\n2,0.04,0,0\n";
  EXPECT_DOUBLE_EQ(Trajectory::from_file(path).evaluate(1.0).position_m[0], 0.02);
}

TEST(Trajectory, BadInputNamesThePlaceAndTheFix) {
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([] { Trajectory({}, Interpolation::linear, false, "a.json"); }).find("a.json: no keyframes"),
            std::string::npos);
  EXPECT_NE(message([] {
              Trajectory({{1.0, {0, 0, 0}}, {1.0, {0, 0, 0}}}, Interpolation::linear, false, "b.csv");
            }).find("keyframe 1 does not come after"),
            std::string::npos);
  EXPECT_NE(message([] { Trajectory({{0.0, {NAN, 0, 0}}}, Interpolation::linear, false, "c"); })
                .find("not a finite number"),
            std::string::npos);
  EXPECT_NE(message([] { Trajectory::from_csv_text("t,x,y,z\n0,0,zero,0\n", "d.csv"); }).find("d.csv:2:"),
            std::string::npos);
  EXPECT_NE(message([] { Trajectory::from_csv_text("time,x\n", "e.csv"); }).find("header t,x,y,z"),
            std::string::npos);
  EXPECT_NE(message([] { Trajectory::from_json_text("{", "f.json"); }).find("f.json: not valid JSON"),
            std::string::npos);
  EXPECT_NE(message([] { Trajectory::from_json_text(R"({"interpolation": "cubic", "keyframes": []})", "g.json"); })
                .find("use \"linear\" or \"minimum_jerk\""),
            std::string::npos);
  EXPECT_NE(message([] { Trajectory::from_file("/nonexistent/x.json"); }).find("cannot open"), std::string::npos);
  EXPECT_NE(message([] { Trajectory::builtin("spiral"); }).find("built in: still, press, square"),
            std::string::npos);
  // found by fuzzing: a number beyond the doubles threw nlohmann's out_of_range past the reader
  EXPECT_NE(message([] { Trajectory::from_json_text("99999993e099999999999999999999999993e0", "h.json"); })
                .find("h.json: not valid JSON ([json.exception.out_of_range.406] number overflow"),
            std::string::npos);
  EXPECT_NE(message([] { Trajectory::from_json_text(R"({"keyframes": [{"t": 1e999, "p": [0, 0, 0]}]})", "i.json"); })
                .find("i.json: not valid JSON"),
            std::string::npos);
  // CSV: values that are no numbers, or out of the doubles, name the line and the column
  EXPECT_EQ(message([] { Trajectory::from_csv_text("t,x,y,z\n0,1e999,0,0\n", "j.csv"); }),
            "j.csv:2: x='1e999' is not a finite number (seconds and metres, e.g. 0.5)");
  EXPECT_EQ(message([] { Trajectory::from_csv_text("t,x,y,z,buttons\n0,0,0,0,-1\n", "k.csv"); }),
            "k.csv:2: buttons='-1' is not a whole number from 0 to 65535 (bit i = button i)");
  EXPECT_EQ(message([] { Trajectory::from_csv_text("t,x,y,z\n0,0,0\n", "l.csv"); }),
            "l.csv:2: expected 4 comma-separated values, got 3");
}

// A .json trajectory file took a misspelt key, a negative time or a button mask of -1 (every
// button held) without a word; it is now as strict as a scene's inline keyframes.
TEST(Trajectory, AJsonFileIsAsStrictAsInlineKeyframes) {
  const auto message = [](std::string_view text) {
    try {
      Trajectory::from_json_text(text, "t.json");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(R"({"keyframes": [{"t": 0, "p": [0, 0, 0], "buton": 1}]})"),
            "t.json: /keyframes/0: unknown key \"buton\" (did you mean \"buttons\"?); the keys are \"t\", \"p\", \"buttons\"");
  EXPECT_EQ(message(R"({"keyframes": [{"t": 0, "p": [0, 0, 0]}], "interpolaton": "linear"})"),
            "t.json: unknown key \"interpolaton\" (did you mean \"interpolation\"?); the keys are \"interpolation\", "
            "\"loop\", \"keyframes\"");
  EXPECT_EQ(message(R"({"keyframes": [{"t": -0.5, "p": [0, 0, 0]}, {"t": 1, "p": [0, 0, 0]}]})"),
            "t.json: keyframe 0 is at -0.500000 s; times are 0 or later");
  EXPECT_EQ(message(R"({"keyframes": [{"t": 0, "p": [0, 0, 0], "buttons": -1}]})"),
            "t.json: /keyframes/0/buttons: -1 is not a button mask from 0 to 65535 (bit i = button i)");
  EXPECT_EQ(message(R"({"keyframes": [{"t": 0, "p": [0, 0, 0], "buttons": 65536}]})"),
            "t.json: /keyframes/0/buttons: 65536 is not a button mask from 0 to 65535 (bit i = button i)");
  EXPECT_EQ(message(R"({"keyframes": [{"t": 0, "p": [0, 0, 0], "buttons": 1.5}]})"),
            "t.json: /keyframes/0/buttons: 1.5 is not a button mask from 0 to 65535 (bit i = button i)");
  EXPECT_EQ(message(R"({"keyframes": [{"t": "0", "p": [0, 0, 0]}]})"), "t.json: /keyframes/0/t: not a number (seconds, 0 or later)");
  EXPECT_EQ(message(R"({"keyframes": [{"t": 0, "p": [0, 0, 0]}], "loop": 1})"), "t.json: /loop: not true or false");
  EXPECT_EQ(message(R"({"keyframes": [{"t": 0, "p": [0, 0, 0]}], "interpolation": 3})"),
            "t.json: /interpolation: not a string; use \"linear\" or \"minimum_jerk\"");
  EXPECT_EQ(message(R"([1, 2])"), "t.json: needs an object {\"keyframes\": [...]}");
  // the CSV reader and the constructor hold the same limits
  EXPECT_EQ(message(R"({"keyframes": [{"t": 0, "p": [0, 0, 0], "buttons": 65535}]})"), "no error");
  EXPECT_THROW(Trajectory::from_csv_text("t,x,y,z\n-1,0,0,0\n", "n.csv"), std::invalid_argument);
  EXPECT_THROW(Trajectory({{0.0, {0, 0, 0}, 65536}}, Interpolation::linear, false, "c"), std::invalid_argument);
}

TEST(ScriptedDevice, SamplesAreTheTrajectoryAtTickTimes) {
  ScriptedDevice dev("scripted:0", Trajectory::builtin("press"));
  DeviceSample s;
  EXPECT_EQ(dev.read(s), DeviceStatus::not_open);
  dev.open();
  const Trajectory ref = Trajectory::builtin("press");
  for (int k = 0; k < 3500; ++k) {
    ASSERT_EQ(dev.read(s), DeviceStatus::ok);
    const TrajectoryPoint p = ref.evaluate(k * 0.001);
    ASSERT_EQ(s.sequence, static_cast<std::uint64_t>(k));
    ASSERT_DOUBLE_EQ(s.timestamp_s, k * 0.001);
    ASSERT_EQ(s.position_m, p.position_m);
    ASSERT_EQ(s.velocity_m_per_s, p.velocity_m_per_s);
    ASSERT_EQ(s.buttons, p.buttons);
    ASSERT_EQ(dev.write(DeviceCommand{{1, 2, 3}}), DeviceStatus::ok);
  }
  EXPECT_EQ(dev.last_command().force_n, (glm::dvec3{1, 2, 3}));
  EXPECT_DOUBLE_EQ(dev.limits().peak_force_n, 8.0);
}
