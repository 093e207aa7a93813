// Golden state hashes: a scene's "expect_hash" is compared with the run's final state hash (a
// failing check naming the scene, the hash expected and the one found), and
// `check --update-hashes` rewrites that key alone, in place.
#include <gtest/gtest.h>

#include <sys/stat.h>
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

// A ball falling for 50 ms from `z`, written as make_scenes.py writes (indent 1), with `hash`
// as its last key when given.
std::string ball(const std::string& z, const std::string& hash = "") {
  return "{\n \"duration_s\": 0.05,\n \"objects\": [\n  {\n   \"name\": \"ball\",\n   \"shape\": {\"type\": \"sphere\", \"radius_m\": 0.02},\n"
         "   \"pose\": {\"position_m\": [0, 0, " + z + "]}\n  }\n ],\n \"expect\": [{\"quantity\": \"ball.z_m\", \"at_s\": 0, \"at_least\": 0}]" +
         (hash.empty() ? "" : ",\n \"expect_hash\": \"" + hash + "\"") + "\n}\n";
}

// the run's hash, whether the scene's expect_hash is it or not
std::string state_hash_of(const std::string& scene) {
  const ProgramRun r = graspsim_with({"check", scene, "--json"});
  EXPECT_NE(r.exit_code, 2) << r.err;
  return nlohmann::json::parse(r.out)[0]["state_hash"].get<std::string>();
}

ino_t inode(const std::string& p) {
  struct stat st {};
  ::stat(p.c_str(), &st);
  return st.st_ino;
}

TEST(CheckHash, TheRightHashPassesAndAMovedOneFailsNamingBoth) {
  const std::string dir = scratch("hash_compare");
  write(dir + "/s.json", ball("0.5"));
  const std::string found = state_hash_of(dir + "/s.json");
  ASSERT_EQ(found.size(), 16u);
  write(dir + "/s.json", ball("0.5", found));
  ProgramRun r = graspsim_with({"check", dir + "/s.json"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("  pass state hash " + found + "\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 of 2 checks passed"), std::string::npos) << r.out;
  // the same scene dropped from a micrometre higher: the bits move, the expectation still passes
  write(dir + "/s.json", ball("0.500001", found));
  const std::string moved = state_hash_of(dir + "/s.json");
  EXPECT_NE(moved, found);
  r = graspsim_with({"check", dir + "/s.json", "--junit", dir + "/r.xml"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find(dir + "/s.json\n  pass ball.z_m at 0 s: 0.500001"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  FAIL state hash: expected " + found + ", found " + moved + ": the run's bits changed"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("graspsim check " + dir + "/s.json --update-hashes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 of 2 checks passed"), std::string::npos) << r.out;
  const std::string xml = slurp(dir + "/r.xml");
  EXPECT_NE(xml.find("<testcase name=\"state hash " + found + "\" classname=\"s\">\n      <failure message=\"expected " + found +
                     ", found " + moved),
            std::string::npos)
      << xml;
  // on a toolchain of other bits: the expectations alone, and a note
  r = graspsim_with({"check", dir + "/s.json", "--ignore-hashes"});
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("  expect_hash not compared (--ignore-hashes)\n1 of 1 checks passed"), std::string::npos) << r.out;
  r = graspsim_with({"check", dir + "/s.json", "--json"});
  const nlohmann::json j = nlohmann::json::parse(r.out)[0];
  EXPECT_EQ(j["state_hash"], moved);
  EXPECT_EQ(j["expect_hash"], (nlohmann::json{{"expected", found}, {"compared", true}, {"passed", false}}));
}

TEST(CheckHash, UpdateRewritesThatKeyAloneAndOnlyWhenItMoved) {
  const std::string dir = scratch("hash_update");
  write(dir + "/a.json", ball("0.5", "0123456789abcdef"));
  write(dir + "/b.json", ball("0.25"));
  const std::string a_hash = state_hash_of(dir + "/a.json"), b_hash = state_hash_of(dir + "/b.json");
  ProgramRun r = graspsim_with({"check", dir, "--update-hashes", "--jobs", "2"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(dir + "/a.json\n  pass ball.z_m at 0 s: 0.5 (>= 0; ball.z_m at 0 s)\n  expect_hash written: " + a_hash +
                       " (was 0123456789abcdef)\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("  expect_hash written: " + b_hash + " (had none)\n"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(dir + "/a.json"), ball("0.5", a_hash));
  EXPECT_EQ(slurp(dir + "/b.json"), ball("0.25", b_hash));
  // nothing moved: nothing written
  const ino_t a_inode = inode(dir + "/a.json");
  r = graspsim_with({"check", dir, "--update-hashes"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("  expect_hash unchanged\n"), std::string::npos) << r.out;
  EXPECT_EQ(inode(dir + "/a.json"), a_inode);
  EXPECT_EQ(slurp(dir + "/a.json"), ball("0.5", a_hash));
  r = graspsim_with({"check", dir});
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("4 of 4 checks passed"), std::string::npos) << r.out;
  EXPECT_EQ(graspsim_with({"check", dir, "--update-hashes", "--out", dir + "/out"}).exit_code, 2);
}

}  // namespace
