// Every file a scene names stays in the scene's folder: a mesh, its convex parts, a trajectory and
// a replayed log, each named by a traversal in every spelling (../x, a/../../x, ./../x), by an
// absolute path, through a symbolic link inside the folder to a file or folder outside it, with
// a NUL byte or empty, is refused in one line naming the scene, the key, the path as written and
// the fix; LoadOptions::allow_outside_paths (--allow-outside-paths) lets the outside ones through,
// never the NUL. Before the rule every one of these but the empty trajectory was opened.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include "scenes/format/json_reader.hpp"
#include "scenes/format/scene_loader.hpp"
#include "tests/support/run_graspsim.hpp"

namespace graspsim::scenes {
namespace {

namespace fs = std::filesystem;

// root/scene/ holds the scene, root/outside/ the files it must not reach; every file the scene
// could name exists in both, valid, so that only the rule can refuse it.
fs::path root() { return fs::path(testing::TempDir()) / ("graspsim_scene_paths_" + std::to_string(::getpid())); }
fs::path scene_dir() { return root() / "scene"; }
fs::path outside_dir() { return root() / "outside"; }

void make_folders() {
  fs::remove_all(root());
  for (const fs::path& d : {scene_dir(), outside_dir(), scene_dir() / "sub"}) {
    fs::create_directories(d);
    fs::copy_file(fs::path(GRASPSIM_SOURCE_DIR) / "tests/scenes/gltf_hostile/mesh/box_ok.glb", d / "box.glb");
    std::ofstream(d / "parts.json") << "[[[0,0,0],[0.01,0,0],[0,0.01,0],[0,0,0.01]]]";
    std::ofstream(d / "tap.csv") << "t,x,y,z,buttons\n0,0,0,0.01,0\n0.5,0,0,-0.002,1\n";
    std::ofstream(d / "log.gslog") << "a log";
    std::ofstream(d / "rec.csv") << "a recording";
  }
  for (const char* f : {"box.glb", "parts.json", "tap.csv", "log.gslog", "rec.csv"}) {
    fs::create_symlink(fs::path("..") / "outside" / f, scene_dir() / (std::string("link_") + f));
  }
  fs::create_directory_symlink("../outside", scene_dir() / "linkdir");
}

// The scene naming `path` (JSON string text, so "a\u0000.csv" holds a NUL) as a file of `kind`.
struct Kind {
  std::string name, file, pointer;
  std::string scene(const std::string& path) const {
    const std::string box = R"({"name": "box", "shape": {"type": "mesh", "file": )";
    if (name == "mesh") return R"({"objects": [)" + box + "\"" + path + "\"}}]}";
    if (name == "parts") return R"({"objects": [)" + box + R"("box.glb", "convex_parts": ")" + path + "\"}}]}";
    const std::string device = name == "trajectory"     ? R"({"backend": "scripted", "trajectory": ")" + path + "\"}"
                               : name == "tracked_hand" ? R"({"backend": "tracked_hand", "options": {"joint": "index_tip", "file": ")" + path + "\"}}"
                                                        : R"({"backend": "replay", "options": {"file": ")" + path + "\"}}";
    return R"({"objects": [], "fingers": [{"finger": "index", "device": )" + device + "}]}";
  }
};

const std::vector<Kind> kKinds{{"mesh", "box.glb", "/objects/0/shape/file"},
                               {"parts", "parts.json", "/objects/0/shape/convex_parts"},
                               {"trajectory", "tap.csv", "/fingers/0/device/trajectory"},
                               {"replay", "log.gslog", "/fingers/0/device/options/file"},
                               {"tracked_hand", "rec.csv", "/fingers/0/device/options/file"}};

struct Spelling {
  std::string name;
  std::string path;  // with F for the kind's file
  std::string refusal;
  bool outside = true;  // allowed with allow_outside_paths
};

const std::vector<Spelling> kSpellings{
    {"dotdot", "../outside/F", "leaves the scene's folder: files a scene names must be in its folder or below it", true},
    {"sub_dotdot", "sub/../../outside/F", "leaves the scene's folder: ", true},
    {"dot_dotdot", "./../outside/F", "leaves the scene's folder: ", true},
    {"absolute", "ROOT/outside/F", "is an absolute path: name the file relative to the scene's folder", true},
    {"symlinked_file", "link_F", "leaves the scene's folder (through a symbolic link)", true},
    {"symlinked_folder", "linkdir/F", "leaves the scene's folder (through a symbolic link)", true},
    {"nul", "a\\u0000F", "holds a NUL byte", false},
    {"empty", "", "is empty: name a file beside the scene", false},
};

struct Case {
  Kind kind;
  Spelling spelling;
  std::string path() const {
    std::string p = spelling.path;
    if (const auto f = p.find('F'); f != std::string::npos) p.replace(f, 1, kind.file);
    if (p.rfind("ROOT", 0) == 0) p.replace(0, 4, root().string());
    return p;
  }
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.kind.name << " " << c.spelling.name; }

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const Kind& k : kKinds)
    for (const Spelling& s : kSpellings) out.push_back({k, s});
  return out;
}

std::string error_of(const Case& c, bool allow_outside) {
  const fs::path scene = scene_dir() / (c.kind.name + "_" + c.spelling.name + ".json");
  std::ofstream(scene) << c.kind.scene(c.path());
  try {
    load_scene(scene.string(), LoadOptions{allow_outside});
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

class ScenePaths : public testing::TestWithParam<Case> {
 public:
  static void SetUpTestSuite() { make_folders(); }
  static void TearDownTestSuite() { fs::remove_all(root()); }
};

TEST_P(ScenePaths, RefusedInOneLineNamingTheSceneTheKeyThePathAndTheFix) {
  const Case& c = GetParam();
  if (c.kind.name == "trajectory" && c.spelling.name == "empty") {
    // a name that is neither built in nor a .json or .csv file was refused before the rule
    EXPECT_NE(error_of(c, false).find(c.kind.pointer + ": expected a built-in trajectory"), std::string::npos) << error_of(c, false);
    return;
  }
  const std::string scene = (scene_dir() / (c.kind.name + "_" + c.spelling.name + ".json")).string();
  const std::string e = error_of(c, false);
  // the path as written, a NUL masked: the error is one printable line
  std::string written = c.path();
  if (const auto nul = written.find("\\u0000"); nul != std::string::npos) written.replace(nul, 6, "?");
  EXPECT_EQ(e.rfind(scene + ": " + c.kind.pointer + ": the path \"" + written + "\" " + c.spelling.refusal, 0), 0u) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_EQ(e.find('\0'), std::string::npos) << e;
  EXPECT_EQ(e.find("a log"), std::string::npos) << e;  // nothing read from the file
  if (c.spelling.outside) {
    EXPECT_NE(e.find("(or, for a scene you trust, give --allow-outside-paths)"), std::string::npos) << e;
  }
  // allowed outside: the outside file is used as named; a NUL or an empty name is still refused
  const std::string allowed = error_of(c, true);
  if (c.spelling.outside) {
    EXPECT_EQ(allowed, "");
  } else {
    EXPECT_NE(allowed.find(c.spelling.refusal), std::string::npos) << allowed;
  }
}

std::string case_name(const testing::TestParamInfo<Case>& info) { return info.param.kind.name + "_" + info.param.spelling.name; }

INSTANTIATE_TEST_SUITE_P(EverySpelling, ScenePaths, testing::ValuesIn(cases()), case_name);

// What stays allowed: a file below the folder, a link inside to a file inside, a name a URI
// would decode ("%2e%2e" is a plain name here), all resolved against the scene's folder and
// written as the scene spelt them.
TEST(ScenePathsInside, FilesBelowTheFolderAndLinksInsideItAreRead) {
  make_folders();
  fs::create_symlink("sub/tap.csv", scene_dir() / "link_in.csv");
  fs::create_directories(scene_dir() / "%2e%2e");
  fs::copy_file(scene_dir() / "tap.csv", scene_dir() / "%2e%2e" / "tap.csv");
  for (const std::string path : {"sub/tap.csv", "./sub/../tap.csv", "link_in.csv", "%2e%2e/tap.csv"}) {
    const Case c{kKinds[2], {"inside", path, "", false}};
    const fs::path scene = scene_dir() / "inside.json";
    std::ofstream(scene) << c.kind.scene(path);
    const SceneDescription s = load_scene(scene.string());
    EXPECT_EQ(s.fingers.at(0).device.trajectory.file, (scene_dir() / path).lexically_normal().string()) << path;
    EXPECT_EQ(s.fingers.at(0).device.trajectory.keyframes.size(), 2u) << path;
  }
  fs::remove_all(root());
}

// The flag on the command line: run, check and bench refuse a scene reaching outside its folder
// (exit 2, before anything runs) and, given --allow-outside-paths, run it.
TEST(ScenePathsFlag, RunCheckAndBenchTakeAllowOutsidePaths) {
  make_folders();
  const std::string scene = (scene_dir() / "flag.json").string();
  std::ofstream(scene) << R"({"duration_s": 0.01, "objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}}],
    "fingers": [{"finger": "index", "device": {"backend": "scripted", "trajectory": "../outside/tap.csv"}}],
    "expect": [{"quantity": "ball.lift_m", "statistic": "max", "over_s": [0, 0.01], "at_most": 1}]})";
  const std::string out = (root() / "out").string();
  const std::vector<std::vector<std::string>> commands{{"run", scene, "--no-frames", "--no-plots", "--out", out},
                                                       {"check", scene},
                                                       {"bench", scene, "--ticks", "5", "--warmup", "1"}};
  for (std::vector<std::string> args : commands) {
    args.insert(args.begin(), GRASPSIM_EXE);
    const test::ProgramRun refused = test::run_program(args);
    EXPECT_EQ(refused.exit_code, 2) << args[1] << ": " << refused.err;
    EXPECT_NE(refused.err.find(scene + ": /fingers/0/device/trajectory: the path \"../outside/tap.csv\" leaves the scene's folder"),
              std::string::npos)
        << args[1] << ": " << refused.err;
    args.push_back("--allow-outside-paths");
    const test::ProgramRun allowed = test::run_program(args);
    EXPECT_EQ(allowed.exit_code, 0) << args[1] << ": " << allowed.err;
  }
  fs::remove_all(root());
}

}  // namespace
}  // namespace graspsim::scenes
