// The scene-error corpus (tests/scenes/bad/errors.txt): every malformed scene and mesh gives one
// line of error naming the file, the place and what was expected, and exit status 2; never a
// crash (under the sanitizers, never a leak or undefined behaviour either).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include "tests/support/run_graspsim.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/scenes/format/corpus_list.hpp"

namespace {

struct BadInput {
  std::string argument, expected;
};
// What gtest (and so ctest's test list) shows of a case: the file given, not its bytes.
void PrintTo(const BadInput& c, std::ostream* os) { *os << c.argument; }

std::string corpus_dir() { return GRASPSIM_SOURCE_DIR "/tests/scenes/bad"; }

std::vector<BadInput> corpus() {
  std::vector<BadInput> out;
  for (auto& [argument, expected] : graspsim::test::read_corpus_list(corpus_dir() + "/errors.txt")) out.push_back({argument, expected});
  return out;
}

class SceneErrors : public testing::TestWithParam<BadInput> {};

TEST_P(SceneErrors, OneLineNamingThePlaceAndExitTwo) {
  const BadInput& bad = GetParam();
  const graspsim::test::ScratchDir scratch("graspsim_bad_out");
  const std::string out = scratch.sub("out");
  const auto r = graspsim::test::run_program({GRASPSIM_EXE, "run", bad.argument, "--out", out}, corpus_dir());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
  EXPECT_EQ(r.err.rfind("graspsim: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(bad.expected), std::string::npos) << "expected \"" << bad.expected << "\" in: " << r.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/forces.csv")) << "a refused scene wrote outputs";
}

std::string case_name(const testing::TestParamInfo<BadInput>& info) {
  std::string name;
  for (const char c : info.param.argument) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name + "_" + std::to_string(info.index);
}

INSTANTIATE_TEST_SUITE_P(Corpus, SceneErrors, testing::ValuesIn(corpus()), case_name);

TEST(SceneErrorsCorpus, HoldsAtLeast25Cases) { EXPECT_GE(corpus().size(), 25u); }

// A scene file over the 16 MiB limit is refused before it is read.
TEST(SceneErrorsCorpus, AnOversizedSceneIsRefusedUnread) {
  const graspsim::test::ScratchDir scratch("graspsim_big_scene");
  const std::string big = scratch.sub("big.json");
  {
    std::ofstream f(big);
    f << "{\"objects\": [], \"description\": \"" << std::string((16u << 20) + 1, 'x') << "\"}";
  }
  const auto r = graspsim::test::run_program({GRASPSIM_EXE, "run", big, "--out", scratch.sub("out")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("over the 16 MiB limit"), std::string::npos) << r.err;
}

}  // namespace
