// graspsim check --junit FILE: JUnit XML that an XML parser reads back (a suite per scene, a case
// per check, the measured value and the bound in each failure, a scene that cannot be checked as
// an <error>), hostile labels escaped, the file replaced at once, every write checked, and never
// written onto an input.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/scenes/session/check_cli.hpp"

namespace {

namespace fs = std::filesystem;
using graspsim::test::ProgramRun;
using namespace graspsim::test::check_cli;

// A ball at rest for 10 ms, z = 0.02: `label` passes with at_most 1, fails with at_most 0.01.
std::string ball_scene(const std::string& label, double at_most) {
  return R"({"duration_s": 0.01, "gravity_m_per_s2": [0, 0, 0],
    "objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}, "pose": {"position_m": [0, 0, 0.02]}}],
    "expect": [{"label": ")" + label + R"(", "quantity": "ball.z_m", "at_s": 0.01, "at_most": )" + std::to_string(at_most) + "}]}";
}

// The XML read back by Python's parser (the one CI scripts use), one line per element and
// attribute in document order: what a CI system sees.
std::string parsed_by_python(const std::string& xml_path) {
  const std::string script =
      "import sys, xml.etree.ElementTree as ET\n"
      "def show(e, depth):\n"
      "    line = '  ' * depth + e.tag + ''.join(f' {k}=\"{v}\"' for k, v in sorted(e.attrib.items()) if k != 'time')\n"
      "    if e.text and e.text.strip(): line += ' text=\"' + e.text + '\"'\n"
      "    sys.stdout.buffer.write((line + '\\n').encode('utf-8'))\n"
      "    for c in e: show(c, depth + 1)\n"
      "show(ET.parse(sys.argv[1]).getroot(), 0)\n";
  const ProgramRun r = graspsim::test::run_program({GRASPSIM_PYTHON, "-c", script, xml_path});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.out;
}

TEST(CheckJunit, ASceneBuiltToFailReadsBackWithItsMeasureAndBound) {
  if (std::string(GRASPSIM_PYTHON).empty()) GTEST_SKIP() << "no python3 to read the XML back";
  const std::string dir = scratch("junit_fail");
  write(dir + "/a_pass.json", ball_scene("rests", 1));
  write(dir + "/b_fail.json", ball_scene("rests low", 0.01));
  write(dir + "/c_broken.json", R"({"objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": -1}}], "expect": []})");
  const std::string xml = dir + "/report.xml";
  const ProgramRun r = graspsim_with({"check", dir + "/a_pass.json", dir + "/b_fail.json", dir + "/c_broken.json", "--junit", xml});
  EXPECT_EQ(r.exit_code, 2) << "a scene that cannot be checked is an error: " << r.err;
  EXPECT_NE(r.out.find("1 of 3 checks passed, 1 scenes could not be checked"), std::string::npos) << r.out;
  const std::string expected =
      "testsuites errors=\"1\" failures=\"1\" name=\"graspsim check\" tests=\"3\"\n"
      "  testsuite errors=\"0\" failures=\"0\" name=\"" + dir + "/a_pass.json\" tests=\"1\"\n"
      "    testcase classname=\"a_pass\" name=\"rests\"\n"
      "  testsuite errors=\"0\" failures=\"1\" name=\"" + dir + "/b_fail.json\" tests=\"1\"\n"
      "    testcase classname=\"b_fail\" name=\"rests low\"\n"
      "      failure message=\"measured 0.02 (<= 0.01; ball.z_m at 0.01 s)\" type=\"expectation\" text=\"measured 0.02 (<= 0.01; "
      "ball.z_m at 0.01 s)\"\n"
      "  testsuite errors=\"1\" failures=\"0\" name=\"" + dir + "/c_broken.json\" tests=\"1\"\n"
      "    testcase classname=\"c_broken\" name=\"the scene could not be checked\"\n"
      "      failure_or_error\n";
  const std::string got = parsed_by_python(xml);
  // the error's message is the loader's one line, whatever its words
  const std::size_t error_at = got.find("      error message=\"" + dir + "/c_broken.json: /objects/0/shape/radius_m: expected");
  ASSERT_NE(error_at, std::string::npos) << got;
  EXPECT_EQ(got.substr(0, error_at) + "      failure_or_error\n", expected) << got;
}

// Labels may hold anything: control characters, "]]>", markup, quotes, characters XML refuses;
// file names bytes that are not UTF-8. Each reads back as the console prints it.
TEST(CheckJunit, AHostileLabelReadsBackAsTheConsolePrintsIt) {
  if (std::string(GRASPSIM_PYTHON).empty()) GTEST_SKIP() << "no python3 to read the XML back";
  const std::string dir = scratch("junit_hostile");
  // JSON escapes for a NUL, an escape, a newline, a tab and U+FFFE (no XML character), and markup
  write(dir + "/\xff.json", ball_scene(R"(a\u0000b\u001b[2J\n\t]]></failure><x a=\"'&amp; \u00e9 \ufffe end)", 0.01));
  const std::string xml = dir + "/report.xml";
  const ProgramRun r = graspsim_with({"check", dir + "/\xff.json", "--junit", xml});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const std::string console = "a\\x00b\\x1b[2J\\n\\t]]></failure><x a=\"'&amp; \xc3\xa9 \xef\xbf\xbe end";
  EXPECT_NE(r.out.find("  FAIL " + console + ": "), std::string::npos) << r.out;
  const std::string text = slurp(xml);
  EXPECT_NE(text.find(" name=\"a\\x00b\\x1b[2J\\n\\t]]&gt;&lt;/failure&gt;&lt;x a=&quot;&apos;&amp;amp; \xc3\xa9 \\xef\\xbf\\xbe end\""),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(" name=\"" + dir + "/\\xff.json\""), std::string::npos) << text;
  // read back: the console's text, but for the bytes XML cannot hold, written as the console's \xNN
  const std::string got = parsed_by_python(xml);
  EXPECT_NE(got.find(" name=\"a\\x00b\\x1b[2J\\n\\t]]></failure><x a=\"'&amp; \xc3\xa9 \\xef\\xbf\\xbe end\""), std::string::npos) << got;
  EXPECT_NE(got.find("testsuite errors=\"0\" failures=\"1\" name=\"" + dir + "/\\xff.json\""), std::string::npos) << got;
}

TEST(CheckJunit, TheReportIsReplacedAtOnceAndNeverWrittenOntoAnInput) {
  const std::string dir = scratch("junit_replace");
  write(dir + "/s.json", ball_scene("rests", 1));
  const std::string scene = slurp(dir + "/s.json");
  for (const std::string& onto : {dir + "/s.json", dir + "/./s.json"}) {
    const ProgramRun r = graspsim_with({"check", dir + "/s.json", "--junit", onto});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("--junit " + onto + " is an input (" + dir + "/s.json): writing it would destroy it"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "") << "refused before the runs";
  }
  EXPECT_EQ(slurp(dir + "/s.json"), scene);
  fs::create_directories(dir + "/folder");
  for (const std::string& bad : std::vector<std::string>{dir + "/folder", "/dev/null", dir + "/no/such/folder/r.xml"}) {
    const ProgramRun r = graspsim_with({"check", dir + "/s.json", "--junit", bad});
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_EQ(r.err.rfind("graspsim: error: --junit '" + bad + "': ", 0), 0u) << r.err;
    EXPECT_EQ(r.out, "") << "refused before the runs";
  }
  // an existing report is replaced (a new file renamed over it), its permissions kept, nothing left beside it
  write(dir + "/r.xml", "old");
  fs::permissions(dir + "/r.xml", fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  const auto inode = [](const std::string& p) {
    struct stat st {};
    ::stat(p.c_str(), &st);
    return st.st_ino;
  };
  const auto before = inode(dir + "/r.xml");
  EXPECT_EQ(graspsim_with({"check", dir + "/s.json", "--junit", dir + "/r.xml"}).exit_code, 0);
  EXPECT_EQ(slurp(dir + "/r.xml").rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites", 0), 0u);
  EXPECT_NE(inode(dir + "/r.xml"), before);
  EXPECT_EQ(fs::status(dir + "/r.xml").permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"folder", "r.xml", "s.json"}));
}

// A write that fails (here the file-size limit, as a full disk would) is an error naming the
// report; the old report stays whole and no temporary file is left.
TEST(CheckJunit, AFailedWriteIsAnErrorAndKeepsTheOldReport) {
  const std::string dir = scratch("junit_short");
  write(dir + "/s.json", ball_scene(std::string(600, 'x'), 1));
  write(dir + "/r.xml", "old");
  char err_name[] = "/tmp/graspsim_junit_err_XXXXXX";
  const int err_fd = ::mkstemp(err_name);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const rlimit limit{512, 512};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    ::signal(SIGXFSZ, SIG_IGN);  // the write fails with EFBIG instead of killing the process
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);  // a device: not limited
    ::dup2(err_fd, 2);
    const std::string exe = GRASPSIM_EXE, scene = dir + "/s.json", xml = dir + "/r.xml";
    ::execl(exe.c_str(), exe.c_str(), "check", scene.c_str(), "--junit", xml.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  const std::string err = slurp(err_name);
  ::close(err_fd);
  ::unlink(err_name);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << status << ": " << err;
  EXPECT_NE(err.find("--junit '" + dir + "/r.xml': write failed: File too large"), std::string::npos) << err;
  EXPECT_EQ(slurp(dir + "/r.xml"), "old");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2u) << "a temporary file was left";
}

}  // namespace
