// What check prints and writes for each scene: the console's lines, --json, --junit.
#include "scenes/program/check_report.hpp"

#include <cstdio>
#include <filesystem>

#include "haptics/numbers.hpp"
#include "scenes/format/expect_hash.hpp"
#include "scenes/program/cli.hpp"
#include "scenes/session/json_names.hpp"
#include "scenes/session/outputs.hpp"

namespace graspsim::cli {
namespace {

using scenes::ExpectationResult;
using scenes::state_hash_text;

std::string hash_failure(const SceneCheck& c) {
  return "expected " + state_hash_text(c.expected_hash.value_or(0)) + ", found " + state_hash_text(c.found_hash) +
         ": the run's bits changed (a compiler, flag or code change); if on purpose, graspsim check " + c.file +
         " --update-hashes";
}

// "measured 0.0123 (>= 0.05; ball.lift_m min over 3.5-5.5 s)", every digit of the measure
std::string expectation_message(const ExpectationResult& r) {
  std::string measured = haptics::format_number(r.measured);
  if (r.measured_rad) measured += " m, turned " + haptics::format_number(*r.measured_rad) + " rad";
  return "measured " + measured + " (" + r.bound + "; " + r.detail + ")";
}

// The length of the well-formed UTF-8 sequence at text[i] that XML allows, or 0: UTF-8 as
// summary.json reads it (utf8_length), less U+FFFE and U+FFFF, which XML 1.0 excludes.
std::size_t xml_utf8_length(std::string_view text, std::size_t i) {
  const auto at = [&](std::size_t k) { return i + k < text.size() ? static_cast<unsigned char>(text[i + k]) : 0u; };
  if (at(0) == 0xef && at(1) == 0xbf && (at(2) == 0xbe || at(2) == 0xbf)) return 0;  // U+FFFE, U+FFFF
  return scenes::utf8_length(text, i);
}

std::string attr(const char* name, const std::string& value) { return std::string(" ") + name + "=\"" + xml_text(value) + "\""; }

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", s);
  return text;
}

// One <testcase>: passed, or with a <failure> or <error> of `kind` whose message is `message`.
void testcase(std::string& out, const std::string& classname, const std::string& name, const char* outcome, const char* kind,
              const std::string& message) {
  out += "    <testcase" + attr("name", name) + attr("classname", classname);
  if (outcome == nullptr) {
    out += "/>\n";
    return;
  }
  out += ">\n      <" + std::string(outcome) + attr("message", message) + attr("type", kind) + ">" + xml_text(message) + "</" +
         outcome + ">\n    </testcase>\n";
}

}  // namespace

std::size_t SceneCheck::failures() const {
  if (!error.empty()) return 0;
  std::size_t n = (stopped ? 1 : 0) + (hash_passed() ? 0 : 1);
  for (const ExpectationResult& r : results) n += r.passed ? 0 : 1;
  return n;
}

std::string xml_text(std::string_view raw) {
  const std::string text = printable(raw);
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = xml_utf8_length(text, i);
    if (n == 0) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned char>(text[i]));
      out += hex;
      ++i;
      continue;
    }
    switch (text[i]) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out.append(text, i, n);
    }
    i += n;
  }
  return out;
}

std::string check_text(const SceneCheck& c) {
  std::string out = printable(c.file) + "\n";
  const auto line = [&](const std::string& text) { out += "  " + text + "\n"; };
  if (!c.error.empty()) {
    line("ERROR " + printable(c.error));
    return out;
  }
  if (c.stopped) line("FAIL the run stopped early: " + printable(c.stop_message));
  for (const ExpectationResult& r : c.results) {
    char measured[32];
    std::snprintf(measured, sizeof measured, "%.6g", r.measured);
    line((r.passed ? "pass " : "FAIL ") + printable(r.label) + ": " + measured + " (" + printable(r.bound) + "; " + printable(r.detail) + ")");
  }
  if (c.hash_compared) {
    if (c.hash_passed()) {
      line("pass state hash " + state_hash_text(c.found_hash));
    } else {
      line("FAIL state hash: " + printable(hash_failure(c)));
    }
  }
  for (const std::string& note : c.notes) line(printable(note));
  return out;
}

nlohmann::ordered_json check_json(const SceneCheck& c) {
  nlohmann::ordered_json js = {{"scene", c.file}};
  if (!c.error.empty()) {
    js["error"] = c.error;
    return js;
  }
  js["stopped_early"] = c.stopped;
  js["expectations"] = nlohmann::ordered_json::array();
  for (const ExpectationResult& r : c.results) js["expectations"].push_back(scenes::expectation_json(r));
  js["state_hash"] = state_hash_text(c.found_hash);
  if (c.expected_hash) {
    js["expect_hash"] = {{"expected", state_hash_text(*c.expected_hash)}, {"compared", c.hash_compared}, {"passed", c.hash_passed()}};
  }
  if (!c.notes.empty()) js["notes"] = c.notes;  // a hash written, a hash not compared
  return js;
}

std::string junit_xml(const std::vector<SceneCheck>& checks) {
  std::size_t tests = 0, failures = 0, errors = 0;
  double wall = 0.0;
  std::string suites;
  for (const SceneCheck& c : checks) {
    const std::size_t e = c.error.empty() ? 0 : 1;
    tests += c.checks();
    failures += c.failures();
    errors += e;
    wall += c.wall_s;
    // grouped by the scene's file name: CI systems split a classname at its dots
    std::string classname = std::filesystem::path(c.file).stem().string();
    for (char& ch : classname) ch = ch == '.' ? '_' : ch;
    suites += "  <testsuite" + attr("name", c.file) + attr("tests", std::to_string(c.checks())) +
              attr("failures", std::to_string(c.failures())) + attr("errors", std::to_string(e)) + attr("time", seconds(c.wall_s)) + ">\n";
    if (!c.error.empty()) testcase(suites, classname, "the scene could not be checked", "error", "scene error", c.error);
    if (c.error.empty() && c.stopped) testcase(suites, classname, "the run ends as the scene asks", "failure", "stopped early", c.stop_message);
    for (const ExpectationResult& r : c.results) {
      testcase(suites, classname, r.label, r.passed ? nullptr : "failure", "expectation", expectation_message(r));
    }
    if (c.error.empty() && c.hash_compared) {
      testcase(suites, classname, "state hash " + state_hash_text(*c.expected_hash), c.hash_passed() ? nullptr : "failure", "state hash",
               hash_failure(c));
    }
    suites += "  </testsuite>\n";
  }
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites" + attr("name", "graspsim check") + attr("tests", std::to_string(tests)) +
         attr("failures", std::to_string(failures)) + attr("errors", std::to_string(errors)) + attr("time", seconds(wall)) + ">\n" +
         suites + "</testsuites>\n";
}

}  // namespace graspsim::cli
