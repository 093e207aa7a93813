// The hostile glTF corpus (tests/scenes/gltf_hostile/cases.txt): accessors whose numbers wrap,
// deep nesting, instancing bombs, buffers named many times, images, URIs leaving the mesh's folder
// in every spelling, NUL bytes, what glTF 2.0 forbids. Each is refused with one line naming the
// file and the place, never a crash, and the reader opens no file outside the mesh's folder (every
// open is traced through GltfReadOptions::on_open; gltf_trace_opens.sh checks the system calls).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "scenes/format/gltf_files.hpp"
#include "scenes/format/gltf_mesh.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/format/scene_loader.hpp"
#include "tests/scenes/format/corpus_list.hpp"

namespace fs = std::filesystem;
using namespace graspsim::scenes;

namespace {

fs::path corpus() { return fs::path(GRASPSIM_SOURCE_DIR) / "tests/scenes/gltf_hostile"; }
fs::path mesh_dir() { return corpus() / "mesh"; }

struct Case {
  std::string mesh, expected;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.mesh; }

std::vector<Case> cases() {
  std::vector<Case> out;
  for (auto& [mesh, expected] : graspsim::test::read_corpus_list((corpus() / "cases.txt").string())) out.push_back({mesh, expected});
  return out;
}

struct Traced {
  std::vector<fs::path> opened;
  std::string error;
  std::optional<LoadedMesh> mesh;
};

Traced load_traced(const fs::path& path) {
  Traced t;
  GltfReadOptions options;
  options.on_open = [&t](const fs::path& p) { t.opened.push_back(p); };
  try {
    t.mesh = load_gltf_mesh(path.string(), options);
    require_solid_mesh(*t.mesh, path.string());
  } catch (const SceneError& e) {
    t.error = e.what();
  }
  return t;
}

bool is_inside(const fs::path& p, const fs::path& dir) {
  const fs::path a = fs::weakly_canonical(p), d = fs::weakly_canonical(dir);
  const auto [end, _] = std::mismatch(d.begin(), d.end(), a.begin(), a.end());
  return end == d.end();
}

class HostileGltf : public testing::TestWithParam<Case> {};

TEST_P(HostileGltf, RefusedInOneLineOpeningNothingOutsideItsFolder) {
  const Case& c = GetParam();
  const fs::path path = mesh_dir() / c.mesh;
  const Traced t = load_traced(path);
  ASSERT_FALSE(t.opened.empty());
  EXPECT_EQ(t.opened.front(), path);
  for (const fs::path& p : t.opened) EXPECT_TRUE(is_inside(p, mesh_dir())) << "opened " << p;
  if (c.expected.empty()) {
    EXPECT_EQ(t.error, "");
    ASSERT_TRUE(t.mesh.has_value());
    EXPECT_EQ(t.mesh->triangles.size(), 12u);
    return;
  }
  EXPECT_EQ(t.error.find('\n'), std::string::npos) << t.error;
  EXPECT_EQ(t.error.rfind(path.string() + ": ", 0), 0u) << t.error;
  EXPECT_LT(t.error.size(), path.string().size() + 400) << "a long error line: " << t.error.substr(0, 500);
  EXPECT_NE(t.error.find(c.expected), std::string::npos) << "expected \"" << c.expected << "\" in: " << t.error;
}

std::string case_name(const testing::TestParamInfo<Case>& info) {
  std::string name;
  for (const char ch : info.param.mesh) name += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Corpus, HostileGltf, testing::ValuesIn(cases()), case_name);

TEST(HostileGltfCorpus, HoldsEveryClass) { EXPECT_GE(cases().size(), 55u); }

// 24 buffers name one file (two spellings of it): it is opened once.
TEST(GltfFiles, AFileNamedByManyBuffersIsReadOnce) {
  const Traced t = load_traced(mesh_dir() / "buffers_one_file.gltf");
  EXPECT_EQ(t.error, "");
  EXPECT_EQ(t.opened, (std::vector<fs::path>{mesh_dir() / "buffers_one_file.gltf", mesh_dir() / "inside.bin"}));
}

// 200 image URIs (/etc/passwd, traversals, a real file): none is opened.
TEST(GltfFiles, ImagesAreNeverOpened) {
  const Traced t = load_traced(mesh_dir() / "images_everywhere.gltf");
  EXPECT_EQ(t.error, "");
  EXPECT_EQ(t.opened, (std::vector<fs::path>{mesh_dir() / "images_everywhere.gltf", mesh_dir() / "inside.bin"}));
}

// A name found only in the current folder is not found: files are looked for in the mesh's folder alone.
TEST(GltfFiles, ANameInTheCurrentFolderOnlyIsNotFound) {
  const fs::path cwd = fs::path(testing::TempDir()) / ("gltf_cwd_" + std::to_string(::getpid()));
  fs::create_directories(cwd);
  fs::copy_file(mesh_dir() / "inside.bin", cwd / "cwd_only.bin", fs::copy_options::overwrite_existing);
  const fs::path before = fs::current_path();
  fs::current_path(cwd);
  const Traced t = load_traced(mesh_dir() / "uri_cwd_only.gltf");
  fs::current_path(before);
  fs::remove_all(cwd);
  EXPECT_NE(t.error.find("cwd_only.bin': cannot open: No such file or directory"), std::string::npos) << t.error;
  EXPECT_EQ(t.opened, (std::vector<fs::path>{mesh_dir() / "uri_cwd_only.gltf", mesh_dir() / "cwd_only.bin"}));
}

// A 16 MiB data URI with garbage at its end: the error names the place, never echoes the data.
TEST(GltfFiles, AHugeDataUriIsNotEchoed) {
  const fs::path dir = fs::path(testing::TempDir()) / ("gltf_big_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ifstream in(mesh_dir() / "box_ok.gltf");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string marker = "base64,";
  text.insert(text.find(marker) + marker.size(), std::string(std::size_t{16} << 20, 'A'));
  text.insert(text.find("\"}]"), "!!!!");  // the end of the buffer's URI
  std::ofstream(dir / "big.gltf") << text;
  const Traced t = load_traced(dir / "big.gltf");
  fs::remove_all(dir);
  EXPECT_NE(t.error.find("/buffers/0/uri: the URI \"data:application/octet-stream;base64,AAA...\" has a character that is not base64"),
            std::string::npos) << t.error.substr(0, 300);
  EXPECT_LT(t.error.size(), 400u);
}

// The buffers of one mesh may pull in 256 MiB in all: a second large file is refused before it is read.
TEST(GltfFiles, TheBuffersOfAMeshAreCappedInTotal) {
  const fs::path dir = fs::path(testing::TempDir()) / ("gltf_cap_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::uintmax_t a = std::uintmax_t{129} << 20, b = std::uintmax_t{128} << 20;
  std::ofstream(dir / "a.bin").close();
  std::ofstream(dir / "b.bin").close();
  fs::resize_file(dir / "a.bin", a);  // sparse: no disk used
  fs::resize_file(dir / "b.bin", b);
  std::ofstream(dir / "two.gltf") << R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":)" << a << R"(,"uri":"a.bin"},{"byteLength":)" << b
                                  << R"(,"uri":"b.bin"}]})";
  const Traced t = load_traced(dir / "two.gltf");
  fs::remove_all(dir);
  EXPECT_NE(t.error.find("/buffers/1/uri: the URI \"b.bin\" cannot be read ("), std::string::npos) << t.error;
  EXPECT_NE(t.error.find("over the 127 MiB limit"), std::string::npos) << t.error;
  EXPECT_NE(t.error.find("the buffers of one mesh may hold 256 MiB in all"), std::string::npos) << t.error;
  EXPECT_EQ(t.opened.size(), 3u);  // the mesh, a.bin, and b.bin: opened, refused on its size before a byte is read
  EXPECT_EQ(gltf::kMaxBufferBytes, std::uint64_t{256} << 20);
}

// A mesh's scale brings it into the sizes a primitive may have (1e-5 to 10 m).
TEST(GltfScale, AScaledMeshStaysWithinAShapesSizes) {
  const fs::path dir = fs::path(testing::TempDir()) / ("gltf_scale_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::copy_file(mesh_dir() / "box_ok.glb", dir / "box.glb", fs::copy_options::overwrite_existing);
  const auto scene_with_scale = [&](const std::string& scale) {
    std::ofstream(dir / "scene.json") << R"({"graspsim_scene": 1, "objects": [{"name": "box", "shape": {"type": "mesh", "file": "box.glb", "scale": )"
                                      << scale << "}}]}";
    try {
      load_scene((dir / "scene.json").string());
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string large = scene_with_scale("10000"), small = scene_with_scale("0.0001"), fine = scene_with_scale("100");
  fs::remove_all(dir);
  // the box is 2 cm: 200 m at scale 1e4, 2e-6 m at 1e-4, 2 m at 100
  EXPECT_NE(large.find("box.glb: the mesh is 200 m across once scaled, outside the 1e-5 to 10 m"), std::string::npos) << large;
  EXPECT_NE(small.find("box.glb: the mesh is 2e-06 m across once scaled"), std::string::npos) << small;
  EXPECT_EQ(fine, "");
}

}  // namespace
