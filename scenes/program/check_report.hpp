#pragma once
// What `graspsim check` found for each scene, and how it is reported: the console's lines (in the
// order the scenes were named, whatever order the jobs finished in), the JSON array of --json, and
// the JUnit XML of --junit that CI systems read.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenes/session/check.hpp"

namespace graspsim::cli {

/// One scene's check, kept after its run (the recording is gone by then).
struct SceneCheck {
  std::string file;
  /// Why the scene could not be checked (it could not be read or built, its devices not made,
  /// its outputs not written): its only result. A scene or command-line mistake is `user_error`
  /// (exit status 2), anything else exit status 1.
  std::string error;
  bool user_error = false;
  bool stopped = false;  ///< the run stopped early (a fault, a refused input)
  std::string stop_message;
  std::vector<scenes::ExpectationResult> results;
  std::uint64_t found_hash = 0;                ///< the session's hash at the end of the run
  std::optional<std::uint64_t> expected_hash;  ///< the scene's expect_hash
  bool hash_compared = false;                  ///< expected_hash is a check (not skipped, not updated)
  std::vector<std::string> notes;              ///< lines of its own: a hash written, a hash not compared
  std::vector<std::string> inputs;             ///< the files it read: the scene, its meshes
  double wall_s = 0.0;                         ///< load, runs and outputs, for JUnit's time only

  bool hash_passed() const { return !hash_compared || expected_hash == found_hash; }
  std::size_t checks() const { return error.empty() ? results.size() + (stopped ? 1 : 0) + (hash_compared ? 1 : 0) : 1; }
  std::size_t failures() const;  ///< failed checks (an error is none: it is counted apart)
};

/// The console's lines for one scene, every name and message through printable().
std::string check_text(const SceneCheck& c);

/// One scene in check --json's array.
nlohmann::ordered_json check_json(const SceneCheck& c);

/// JUnit XML: a <testsuite> per scene (named by its file), a <testcase> per check (its label;
/// the run stopping early and the state hash are checks too) with a <failure> whose message holds
/// the measured value, the bound and where it was measured; a scene that could not be checked is
/// one <testcase> with an <error>. Every name and message is escaped as xml_text does.
std::string junit_xml(const std::vector<SceneCheck>& checks);

/// `text` for XML 1.0 character data and attribute values: as the console prints it (control
/// characters as \n, \t, \xNN; cut past 4096 bytes), bytes that are not UTF-8 (and U+FFFE,
/// U+FFFF, which XML does not allow) as \xNN, and & < > " ' as entities, so that any label, even
/// one holding "]]>", "</failure>" or a NUL, reads back as the console's text.
std::string xml_text(std::string_view text);

}  // namespace graspsim::cli
