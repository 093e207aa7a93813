// The run and check command lines against hostile values: empty strings are errors, not "not
// given"; a label or name with control characters cannot forge a line of check's output; check's
// outputs keep two scenes of one file name apart and are checked before the runs; a folder's
// JSON that is not a scene is skipped and named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include "scenes/session/json_names.hpp"
#include "tests/support/run_graspsim.hpp"

namespace {

namespace fs = std::filesystem;

std::string scratch(const std::string& name) {
  const fs::path p = fs::path(testing::TempDir()) / ("graspsim_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

void write(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

// A ball at rest on nothing for 10 ms: a scene that runs in no time, with one expectation.
std::string tiny_scene(const std::string& label) {
  return R"({"duration_s": 0.01, "gravity_m_per_s2": [0, 0, 0],
    "objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}}],
    "expect": [{"label": ")" + label + R"(", "quantity": "ball.lift_m", "statistic": "max", "over_s": [0, 0.01], "at_most": 0.01}]})";
}

graspsim::test::ProgramRun graspsim_run(std::vector<std::string> args) {
  args.insert(args.begin(), GRASPSIM_EXE);
  return graspsim::test::run_program(args);
}

void expect_one_line_error(const graspsim::test::ProgramRun& r, const std::string& has, const std::string& what) {
  EXPECT_EQ(r.exit_code, 2) << what << ": " << r.err;
  EXPECT_EQ(r.err.rfind("graspsim: error: ", 0), 0u) << what << ": " << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << what << ": not one line: " << r.err;
  EXPECT_NE(r.err.find(has), std::string::npos) << what << ": " << r.err;
}

TEST(CliInputs, AnEmptyValueIsAnErrorNotTheDefault) {
  const std::string out = scratch("empty");
  const std::vector<std::string> quick{"--duration", "0.01", "--no-frames", "--no-plots", "--out", out};
  const std::vector<std::vector<std::string>> cases{
      {"run", ""}, {"run", "--record", ""}, {"run", "--gltf", ""}, {"run", "--view", ""}, {"run", "--out", ""}};
  for (std::vector<std::string> args : cases) {
    const std::string what = args.back().empty() ? args[args.size() - 2] + " \"\"" : args.back();
    args.insert(args.end(), quick.begin(), quick.end());
    expect_one_line_error(graspsim_run(args), "an empty value", what);
  }
  expect_one_line_error(graspsim_run({"bench", "--ticks", ""}), "an empty value", "bench --ticks \"\"");
  expect_one_line_error(graspsim_run({"check", ""}), "an empty value", "check \"\"");
  EXPECT_FALSE(fs::exists(out + "/forces.csv"));
}

// --record onto the scene used to erase it after the run; --gltf onto the mesh, the mesh.
TEST(CliInputs, AnOutputThatNamesAnInputIsRefusedBeforeAnythingIsWritten) {
  const std::string dir = scratch("onto_input");
  const std::string scene = dir + "/scene.json", mug = dir + "/mug.glb";
  fs::copy_file(std::string(GRASPSIM_SOURCE_DIR) + "/scenes/regression/meshes/mug.glb", mug);
  const std::string text = R"({"duration_s": 0.01, "objects": [{"name": "cup", "shape": {"type": "mesh", "file": "mug.glb"}}]})";
  write(scene, text);
  const auto size_of_mug = fs::file_size(mug);
  const std::vector<std::string> quick{"--no-frames", "--no-plots", "--out", dir + "/out"};
  std::vector<std::string> args{"run", scene, "--record", dir + "/./scene.json"};
  args.insert(args.end(), quick.begin(), quick.end());
  expect_one_line_error(graspsim_run(args), "--record " + dir + "/./scene.json is the scene", "--record onto the scene");
  args = {"run", scene, "--gltf", mug};
  args.insert(args.end(), quick.begin(), quick.end());
  expect_one_line_error(graspsim_run(args), "is the mesh of \"cup\"", "--gltf onto the mesh");
  args = {"run", dir + "/out/summary.json", "--out", dir + "/out", "--no-frames", "--no-plots"};
  fs::create_directories(dir + "/out");
  write(dir + "/out/summary.json", tiny_scene("ok"));
  expect_one_line_error(graspsim_run(args), "--out's summary.json", "--out holding the scene");
  std::ifstream back(scene);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(back)), std::istreambuf_iterator<char>()), text);
  EXPECT_EQ(fs::file_size(mug), size_of_mug);
  EXPECT_FALSE(fs::exists(dir + "/out/forces.csv"));
}

// Every file a scene reads is an input, not only the scene and its meshes: a scripted finger's
// trajectory kept as forces.csv in the folder the outputs go to was overwritten by run (and by
// check --out), which streamed the recording over the file it was reading keyframes from.
TEST(CliInputs, AnOutputOntoATrajectoryFileIsRefusedForRunAndCheck) {
  const std::string dir = scratch("onto_trajectory");
  const std::string trajectory = "t,x,y,z\n0,0,0,0.1\n0.01,0,0,0.1\n";
  const std::string scene_text = R"({"duration_s": 0.01, "gravity_m_per_s2": [0, 0, 0],
    "objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}}],
    "fingers": [{"finger": "index", "device": {"backend": "scripted", "trajectory": "forces.csv"}}],
    "expect": [{"label": "ok", "quantity": "ball.lift_m", "statistic": "max", "over_s": [0, 0.01], "at_most": 0.01}]})";
  // run: the scene and its trajectory in the --out folder
  write(dir + "/out/scene.json", scene_text);
  write(dir + "/out/forces.csv", trajectory);
  expect_one_line_error(graspsim_run({"run", dir + "/out/scene.json", "--out", dir + "/out", "--no-frames", "--no-plots"}),
                        "--out's forces.csv " + dir + "/out/forces.csv is the trajectory of finger 0", "run --out onto the trajectory");
  // check: the scene's own output folder is DIR/<scene name>/, where this scene keeps its trajectory
  write(dir + "/checked/scene/scene.json", scene_text);
  write(dir + "/checked/scene/forces.csv", trajectory);
  const auto r = graspsim_run({"check", dir + "/checked/scene/scene.json", "--out", dir + "/checked"});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("is the trajectory of finger 0"), std::string::npos) << r.out << r.err;
  for (const std::string& f : {dir + "/out/forces.csv", dir + "/checked/scene/forces.csv"}) {
    std::ifstream back(f);
    EXPECT_EQ(std::string((std::istreambuf_iterator<char>(back)), std::istreambuf_iterator<char>()), trajectory) << f;
  }
}

// The name a summary.json escape gives back: "\\" a backslash, "\xHH" that byte (the rule of
// scenes/README.md), read here independently of the writer.
std::string unescape_name(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size() && s[i + 1] == '\\') {
      out += '\\';
      ++i;
    } else if (s[i] == '\\' && i + 3 < s.size() && s[i + 1] == 'x') {
      out += static_cast<char>(std::stoi(s.substr(i + 2, 2), nullptr, 16));
      i += 3;
    } else {
      out += s[i];
    }
  }
  return out;
}

// A scene file named with a byte that is not UTF-8 ended the run with nlohmann's type error 316
// and no summary.json, then was written with U+FFFD in place of the byte, which loses the name.
// It is written escaped, the byte as the text \xFF, a valid multibyte character as it is, a
// backslash doubled: the name read back is the file's name.
TEST(CliOutputs, ANonUtf8FileNameIsWrittenEscapedInSummaryJson) {
  const std::string dir = scratch("non_utf8");
  const std::string scene = dir + "/b\xff\xc3\xa9\\x.json";  // b, the byte 0xFF, e-acute, a backslash, x
  write(scene, tiny_scene("ok"));
  const auto r = graspsim_run({"run", scene, "--no-frames", "--no-plots", "--out", dir + "/out"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(dir + "/out/summary.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // in the JSON text each backslash of the escaped name is itself escaped: \xFF reads \\xFF
  EXPECT_NE(text.find("/b\\\\xFF\xc3\xa9\\\\\\\\x.json\""), std::string::npos) << text;
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["file"].get<std::string>(), dir + "/b\\xFF\xc3\xa9\\\\x.json");
  EXPECT_EQ(unescape_name(j["file"].get<std::string>()), scene);
  // check --json writes the scene's name by the same rule
  const auto c = graspsim_run({"check", scene, "--json"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(unescape_name(nlohmann::json::parse(c.out)[0]["scene"].get<std::string>()), scene) << c.out;
}

// The rule byte by byte (RFC 3629's well-formed sequences): what is not UTF-8 is escaped, an
// overlong form, a surrogate, a code point past U+10FFFF or a cut sequence included; what is,
// up to four bytes long, is kept.
TEST(CliOutputs, TheNameEscapeKeepsUtf8AndEscapesEveryOtherByte) {
  using graspsim::scenes::escape_name;
  EXPECT_EQ(escape_name("plain name.json"), "plain name.json");
  EXPECT_EQ(escape_name("\xe2\x82\xac \xf0\x9d\x84\x9e"), "\xe2\x82\xac \xf0\x9d\x84\x9e");  // the euro sign, a G clef
  EXPECT_EQ(escape_name("a\\b"), "a\\\\b");
  EXPECT_EQ(escape_name("\xff"), "\\xFF");
  EXPECT_EQ(escape_name("\xc0\xaf"), "\\xC0\\xAF");                  // '/' written overlong
  EXPECT_EQ(escape_name("\xed\xa0\x80"), "\\xED\\xA0\\x80");          // a surrogate, U+D800
  EXPECT_EQ(escape_name("\xf4\x90\x80\x80"), "\\xF4\\x90\\x80\\x80");  // U+110000
  EXPECT_EQ(escape_name("\xe2\x82"), "\\xE2\\x82");                  // cut short
  EXPECT_EQ(escape_name("\xe2\x82x"), "\\xE2\\x82x");
}

// An error quoting a huge value is cut, saying how much was left out: one readable line.
TEST(CliInputs, AnErrorQuotingAHugeValueIsCut) {
  const auto r = graspsim_run({std::string(100000, 'x')});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_LT(r.err.size(), 4300u);
  EXPECT_NE(r.err.find("more bytes not shown)"), std::string::npos) << r.err.substr(0, 200);
}

TEST(CliInputs, ADurationOfNanIsNamedAsSuch) {
  expect_one_line_error(graspsim_run({"run", "--duration", "nan", "--no-frames", "--no-plots", "--out", scratch("nan")}),
                        "--duration: a number of seconds, 0 or more, found nan", "--duration nan");
  expect_one_line_error(graspsim_run({"run", "--duration", "-1", "--no-frames", "--no-plots", "--out", scratch("nan")}),
                        "--duration: a number of seconds, 0 or more, found -1", "--duration -1");
}

// The 600 s cap is gone (the recording streams to disk): 700 s of a ball at rest run, every tick
// in forces.csv.
TEST(CliInputs, ADurationPastTheOldCapRuns) {
  const std::string dir = scratch("long");
  write(dir + "/ball.json", tiny_scene("at rest"));
  const auto r = graspsim_run({"run", dir + "/ball.json", "--duration", "700", "--log-every", "1000", "--no-frames", "--no-plots",
                               "--out", dir + "/out"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::ifstream csv(dir + "/out/forces.csv");
  std::size_t lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 1u + 700u);  // the header, then ticks 0, 1000, ..., 699000
}

// A command name with an escape character is printed escaped, not sent to the terminal raw.
TEST(CliInputs, AControlCharacterInACommandNameIsPrintedEscaped) {
  const auto r = graspsim_run({"ru\x1b[2Jn"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ru\\x1b[2Jn"), std::string::npos) << r.err;
}

// A label holding "\n  pass ..." used to print a pass line of its own under a failing check.
TEST(CheckOutput, ALabelWithANewlineCannotForgeALine) {
  const std::string dir = scratch("forge");
  write(dir + "/forge.json", tiny_scene(R"(ok\n  pass everything is fine: 0 (at most 1; forged))"));
  const auto r = graspsim_run({"check", dir + "/forge.json"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find("\n  pass everything is fine"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  pass ok\\n  pass everything is fine"), std::string::npos) << r.out;
}

TEST(CheckOutput, TwoScenesOfOneFileNameKeepBothOutputs) {
  const std::string dir = scratch("same_name");
  write(dir + "/a/x.json", tiny_scene("a"));
  write(dir + "/b/x.json", tiny_scene("b"));
  const auto r = graspsim_run({"check", dir + "/a/x.json", dir + "/b/x.json", "--out", dir + "/out"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir + "/out/x/summary.json"));
  EXPECT_TRUE(fs::exists(dir + "/out/x_2/summary.json"));
  std::ifstream second(dir + "/out/x_2/summary.json");
  const std::string text((std::istreambuf_iterator<char>(second)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("b/x.json"), std::string::npos) << text;
}

TEST(CheckOutput, AFoldersJsonThatIsNotASceneIsSkippedAndNamed) {
  const std::string dir = scratch("not_a_scene");
  write(dir + "/scene.json", tiny_scene("ok"));
  write(dir + "/parts.json", "[[[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]]");
  const auto r = graspsim_run({"check", dir});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("skipped " + dir + "/parts.json: not a scene"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("1 of 1 checks passed"), std::string::npos) << r.out;
}

TEST(CheckOutput, AnUnwritableOutIsRefusedBeforeTheRuns) {
  const std::string dir = scratch("bad_out");
  write(dir + "/scene.json", tiny_scene("ok"));
  write(dir + "/file", "a file, not a folder");
  const auto r = graspsim_run({"check", dir + "/scene.json", "--out", dir + "/file/sub"});
  expect_one_line_error(r, "--out", "check --out onto a file");
  // the folder given is named, not the scene's folder inside it that the first run would write
  EXPECT_EQ(r.err.find("sub/scene"), std::string::npos) << "the scene ran before --out was checked: " << r.err;
}

}  // namespace
