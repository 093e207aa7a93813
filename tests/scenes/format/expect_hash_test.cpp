// A scene's golden state hash: one spelling (16 lower-case hex digits), read by the loader with a
// one-line error otherwise, and rewritten in place with every other byte of the file kept.
#include <gtest/gtest.h>

#include <string>

#include "scenes/format/expect_hash.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/format/scene_loader.hpp"

namespace {

using graspsim::scenes::parse_scene;
using graspsim::scenes::parse_state_hash;
using graspsim::scenes::SceneError;
using graspsim::scenes::set_expect_hash;
using graspsim::scenes::state_hash_text;

TEST(ExpectHash, HasOneSpelling) {
  EXPECT_EQ(parse_state_hash("0123456789abcdef"), 0x0123456789abcdefULL);
  EXPECT_EQ(parse_state_hash("ffffffffffffffff"), ~0ULL);
  EXPECT_EQ(state_hash_text(42), "000000000000002a");
  EXPECT_EQ(parse_state_hash(state_hash_text(0xfedcba9876543210ULL)), 0xfedcba9876543210ULL);
  for (const char* bad : {"0123456789ABCDEF", "123456789abcdef", "00123456789abcdef", "0x23456789abcdef", " 123456789abcdef",
                          "0123456789abcdeg", ""}) {
    EXPECT_FALSE(parse_state_hash(bad).has_value()) << bad;
  }
}

TEST(ExpectHash, TheLoaderReadsItAndRefusesAnyOtherSpellingInOneLine) {
  const std::string head = R"({"objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}}], "expect_hash": )";
  EXPECT_EQ(parse_scene(head + "\"00000000000000ff\"}", "s.json", "").expect_hash, 0xffULL);
  EXPECT_FALSE(parse_scene(R"({"objects": []})", "s.json", "").expect_hash.has_value());
  for (const std::string bad : {"\"00000000000000FF\"", "255", "\"ff\"", "null"}) {
    try {
      parse_scene(head + bad + "}", "s.json", "");
      ADD_FAILURE() << bad << " was taken";
    } catch (const SceneError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("s.json: /expect_hash: expected 16 lower-case hex digits", 0), 0u) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

// The file as json.dump(indent=1) writes it (make_scenes.py), with and without the key.
const std::string kWritten = "{\n \"name\": \"a\",\n \"objects\": [\n  {\n   \"name\": \"ball\"\n  }\n ]\n}\n";

TEST(ExpectHash, AddedAsTheLastKeyIndentedAsTheOthers) {
  EXPECT_EQ(set_expect_hash(kWritten, 0xab, "s.json"),
            "{\n \"name\": \"a\",\n \"objects\": [\n  {\n   \"name\": \"ball\"\n  }\n ],\n \"expect_hash\": \"00000000000000ab\"\n}\n");
  EXPECT_EQ(set_expect_hash("{\"objects\": [], \"n\": 1}", 1, "s.json"), "{\"objects\": [], \"n\": 1, \"expect_hash\": \"0000000000000001\"}");
  EXPECT_EQ(set_expect_hash("{\n\t\"n\": true\n}", 2, "s.json"), "{\n\t\"n\": true,\n\t\"expect_hash\": \"0000000000000002\"\n}");
}

TEST(ExpectHash, ReplacedInPlaceAndNothingElse) {
  const std::string with = set_expect_hash(kWritten, 0xab, "s.json");
  const std::string updated = set_expect_hash(with, 0x0123456789abcdefULL, "s.json");
  std::string expected = with;
  expected.replace(expected.find("00000000000000ab"), 16, "0123456789abcdef");
  EXPECT_EQ(updated, expected);
  // spaces around the colon, the key spelt with an escape: the same key, kept as written
  EXPECT_EQ(set_expect_hash("{\"expect\\u005fhash\"  :  \"0000000000000000\", \"n\": 1}", 3, "s.json"),
            "{\"expect\\u005fhash\"  :  \"0000000000000003\", \"n\": 1}");
}

// The key's name written inside a string or as the key of a nested object is not the scene's.
TEST(ExpectHash, OnlyTheTopLevelKeyIsTouched) {
  const std::string text = R"({"description": "say \"expect_hash\": \"0000000000000000\"", "camera": {"expect_hash": "x"}})";
  EXPECT_EQ(set_expect_hash(text, 5, "s.json"), text.substr(0, text.size() - 1) + R"(, "expect_hash": "0000000000000005"})");
}

TEST(ExpectHash, AFileThatIsNoObjectIsRefusedNamingIt) {
  for (const std::string bad : {"[1]", "{", "{}", "{\"a\": 1} x", "{\"expect_hash\": 5}", ""}) {
    try {
      set_expect_hash(bad, 1, "s.json");
      ADD_FAILURE() << bad << " was rewritten";
    } catch (const SceneError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("s.json: ", 0), 0u) << e.what();
    }
  }
}

}  // namespace
