// Frames: a renderer draws the same snapshot to the same bytes, puts each object where the
// camera's projection says, and two offline runs of `graspsim run` write identical PNG files.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "bench/render/demo_session.hpp"
#include "haptics/file_io.hpp"
#include "scenes/render/camera.hpp"
#include "scenes/render/image.hpp"
#include "scenes/render/renderer.hpp"
#include "tests/support/run_graspsim.hpp"
#include "tests/support/scratch_dir.hpp"

namespace graspsim::render {
namespace {

// the pixel (column, row from the top) where a world point lands
glm::ivec2 pixel_of(const scenes::SessionModel& model, const RenderSettings& r, const glm::dvec3& p) {
  const ViewMatrices v = view_matrices(camera_for(model), static_cast<double>(r.width) / r.height, interest_bounds(model));
  const glm::dvec4 c = v.projection * v.view * glm::dvec4(p, 1.0);
  const glm::dvec2 ndc = glm::dvec2(c) / c.w;
  return {static_cast<int>((0.5 * ndc.x + 0.5) * r.width), static_cast<int>((0.5 - 0.5 * ndc.y) * r.height)};
}

TEST(Frames, TheSameSnapshotGivesTheSameBytesAndEachObjectItsColour) {
  const bench_render::DemoSession& demo = bench_render::demo();
  RenderSettings settings;
  settings.width = 160;
  settings.height = 120;
  const Image first = Renderer(*demo.run.model, settings).draw(demo.pinch);
  Renderer again(*demo.run.model, settings);
  again.draw(demo.pinch);
  EXPECT_EQ(again.draw(demo.pinch).rgb, first.rgb);
  // the 4 cm cube ("#3a7bd5") at its centre is blue, the table beside it brown ("#8a6f4e")
  const scenes::SessionModel& m = *demo.run.model;
  const auto at = [&](const glm::dvec3& p) {
    const glm::ivec2 px = pixel_of(m, settings, p);
    EXPECT_TRUE(px.x >= 0 && px.x < settings.width && px.y >= 0 && px.y < settings.height);
    const std::size_t i = 3 * (static_cast<std::size_t>(px.y) * 160 + static_cast<std::size_t>(px.x));
    return glm::ivec3(first.rgb[i], first.rgb[i + 1], first.rgb[i + 2]);
  };
  const glm::ivec3 cube = at(demo.pinch.object_position_m[2]);
  EXPECT_GT(cube.b, cube.r + 60) << cube.r << " " << cube.g << " " << cube.b;
  const glm::ivec3 table = at(demo.pinch.object_position_m[2] + glm::dvec3(0.0, 0.08, 0.0));
  EXPECT_GT(table.r, table.b + 30) << table.r << " " << table.g << " " << table.b;
  // the PNG of it is a PNG of that size
  const std::string png = encode_png(first);
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_EQ(static_cast<unsigned char>(png[19]), 160u);  // IHDR width, big-endian
  EXPECT_EQ(static_cast<unsigned char>(png[23]), 120u);
}

std::string read(const std::filesystem::path& p) { return haptics::read_regular_file(p.string(), 1 << 24, "frame"); }

TEST(Frames, TwoOfflineRunsWriteIdenticalFrames) {
  const std::string base = testing::TempDir() + "/graspsim_frames_" + std::to_string(::getpid());
  const auto run = [&](const std::string& out) {
    return test::run_program({GRASPSIM_EXE, "run", "--duration", "0.2", "--size", "96x72", "--no-plots", "--out", out});
  };
  const test::ProgramRun a = run(base + "_a"), b = run(base + "_b");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  // 0.2 s at 30 frames per simulated second: ticks 0, 33, 67, 100, 133, 167
  std::size_t frames = 0;
  for (const auto& e : std::filesystem::directory_iterator(base + "_a/frames")) {
    ++frames;
    EXPECT_EQ(read(e.path()), read(base + "_b/frames/" + e.path().filename().string())) << e.path();
  }
  EXPECT_EQ(frames, 6u);
  EXPECT_NE(read(base + "_a/frames/frame_000000.png"), read(base + "_a/frames/frame_000005.png"));  // the hand moved
  EXPECT_EQ(read(base + "_a/contact_sheet.png"), read(base + "_b/contact_sheet.png"));
  EXPECT_NE(a.out.find("6 frames in"), std::string::npos) << a.out;
  std::filesystem::remove_all(base + "_a");
  std::filesystem::remove_all(base + "_b");
}

// PATH for one scope (the child graspsim inherits it)
struct PathAs {
  std::string saved = std::getenv("PATH") ? std::getenv("PATH") : "";
  explicit PathAs(const std::string& path) { ::setenv("PATH", path.c_str(), 1); }
  ~PathAs() { ::setenv("PATH", saved.c_str(), 1); }
};

// ffmpeg and gnuplot missing, or failing, cost the video and the plots, not the run: it exits 0
// with its frames, contact sheet and forces written and says on stderr what it could not make.
TEST(Frames, WithoutAWorkingFfmpegOrGnuplotTheRunWarnsAndKeepsItsFrames) {
  const std::string base = testing::TempDir() + "/graspsim_nomedia_" + std::to_string(::getpid());
  const std::string failing = base + "_bin";
  std::filesystem::create_directories(failing);
  for (const char* program : {"ffmpeg", "gnuplot"}) {
    const std::string p = failing + "/" + program;
    haptics::write_whole_file(p, "#!/bin/sh\necho broken >&2\nexit 3\n", "fake program");
    ASSERT_EQ(::chmod(p.c_str(), 0755), 0);
  }
  const std::string empty = base + "_empty";
  std::filesystem::create_directories(empty);
  for (const std::string& dir : {empty, failing}) {
    test::ProgramRun r;
    {
      PathAs path(dir);
      r = test::run_program({GRASPSIM_EXE, "run", "--duration", "0.1", "--size", "96x72", "--out", base + "_out"});
    }
    SCOPED_TRACE(dir);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(std::filesystem::is_regular_file(base + "_out/frames/frame_000002.png"));
    EXPECT_TRUE(std::filesystem::is_regular_file(base + "_out/contact_sheet.png"));
    EXPECT_TRUE(std::filesystem::is_regular_file(base + "_out/forces.csv"));
    EXPECT_FALSE(std::filesystem::exists(base + "_out/video.mp4"));
    if (dir == empty) {
      EXPECT_NE(r.err.find("graspsim: warning: no video: ffmpeg is not on PATH (install ffmpeg)"), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("graspsim: warning: no plots: gnuplot is not on PATH"), std::string::npos) << r.err;
    } else {
      EXPECT_NE(r.err.find("graspsim: warning: no video: ffmpeg"), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("graspsim: warning: no plots: gnuplot"), std::string::npos) << r.err;
    }
    std::filesystem::remove_all(base + "_out");
  }
  std::filesystem::remove_all(failing);
  std::filesystem::remove_all(empty);
}

// Each picture option given wrong is a one-line error naming it and the fix, before the run.
TEST(Frames, APictureOptionGivenWrongIsRefusedByName) {
  const test::ScratchDir scratch("graspsim_bad_options");
  const std::string out = scratch.sub("out");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--size", "10x10"}, "--size 10x10: give WIDTHxHEIGHT in pixels, each 16 to 4096 (e.g. 640x480)"},
      {{"--size", "640x480x2"}, "--size 640x480x2: give WIDTHxHEIGHT"},
      {{"--size", "640"}, "--size 640: give WIDTHxHEIGHT"},
      {{"--gltf", "run.obj"}, "--gltf run.obj: name the file .glb (binary) or .gltf (JSON with the data inside)"},
      {{"--view", "70000"}, "--view 70000: a port is 0 (any free one) to 65535"},
      {{"--view", "123456789012"}, "--view: a port is 0 (any free one) to 65535"},
      // the word after --view is its value: a scene there was read as the port ("Could not convert")
      {{"--view", "scene.json"}, "--view: \"scene.json\" is not a port but looks like a file: give the scene before --view"},
      {{"--view", "80a"}, "--view: \"80a\" is not a port: give a number from 0 (any free port) to 65535"},
      {{"--gltf", "/nonexistent-graspsim/run.glb"}, "--gltf '/nonexistent-graspsim/run.glb': cannot create: No such file or directory"},
  };
  for (const auto& [options, message] : cases) {
    std::vector<std::string> args = {GRASPSIM_EXE, "run", "--duration", "0.1", "--out", out};
    args.insert(args.end(), options.begin(), options.end());
    const test::ProgramRun r = test::run_program(args);
    EXPECT_EQ(r.exit_code, 2) << options[1] << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out + "/forces.csv"));
  // the output folder too: made and shown writable before a tick is run
  const test::ProgramRun r = test::run_program({GRASPSIM_EXE, "run", "--duration", "0.1", "--out", "/dev/null/x"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--out '/dev/null/x': cannot create the folder"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("simulated"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace graspsim::render
