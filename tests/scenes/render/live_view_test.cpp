// The live view: its server's routes in process (a frame published is the frame served, the
// stream's parts are JPEGs), and end to end, `graspsim run --view` opened in headless Chromium
// (Debian's chromium, driven over the DevTools protocol on a pipe), whose page sees the picture
// change and the forces of both fingers. Skipped when chromium is not installed.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenes/render/process.hpp"
#include "tests/support/run_graspsim.hpp"
#include "tests/support/scratch_dir.hpp"
#include "scenes/render/image.hpp"
#include "scenes/render/live_view.hpp"
// last: it brings <resolv.h>, whose _res macro breaks Eigen's headers after it
#include <httplib.h>

namespace graspsim::render {
namespace {

using Clock = std::chrono::steady_clock;

Image flat(std::uint8_t value) {
  Image i;
  i.width = 32;
  i.height = 24;
  i.rgb.assign(32 * 24 * 3, value);
  return i;
}

TEST(LiveView, ServesTheNewestFrameItsStateAndAStreamOfJpegs) {
  LiveView view(0);
  ASSERT_GT(view.port(), 0);
  httplib::Client client("127.0.0.1", view.port());
  EXPECT_EQ(client.Get("/frame.jpg")->status, 503);  // nothing published yet
  const std::string a = encode_jpeg(flat(40), 80), b = encode_jpeg(flat(200), 80);
  view.publish(a, R"({"t_s":0.5})");
  view.publish(b, R"({"t_s":0.6})");
  const auto frame = client.Get("/frame.jpg");
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->body, b);
  EXPECT_EQ(frame->get_header_value("Content-Type"), "image/jpeg");
  EXPECT_EQ(client.Get("/state.json")->body, R"({"t_s":0.6})");
  const auto page = client.Get("/");
  EXPECT_NE(page->body.find("/stream.mjpg"), std::string::npos);
  // the stream: the newest frame at once, then each new one as it is published
  std::string stream;
  std::thread more([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    view.publish(a, "{}");
  });
  client.Get("/stream.mjpg", [&](const char* data, std::size_t n) {
    stream.append(data, n);
    return stream.find(a) == std::string::npos;  // stop once the second frame came
  });
  more.join();
  EXPECT_EQ(stream.find("--graspsimframe\r\nContent-Type: image/jpeg\r\nContent-Length: " + std::to_string(b.size()) + "\r\n\r\n"), 0u);
  EXPECT_NE(stream.find(b), std::string::npos);
  EXPECT_EQ(view.frames(), 3u);
}

// A port already taken is refused before the run, naming the port and the way out.
TEST(LiveView, APortInUseIsAClearErrorBeforeTheRun) {
  LiveView taken(0);
  const std::string port = std::to_string(taken.port());
  const test::ScratchDir scratch("graspsim_view_in_use");
  const std::string out = scratch.sub("out");
  const test::ProgramRun r = test::run_program({GRASPSIM_EXE, "run", "--duration", "0.1", "--no-plots", "--view", port, "--out", out});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--view " + port + ": cannot listen on 127.0.0.1:" + port + " (in use? give another port, or 0 for any free one)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/forces.csv"));
}

// The sockets open in this process, as /proc/self/fd shows them ("socket:[inode]").
std::vector<std::string> open_sockets() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) {
    std::error_code ec;
    const std::string target = std::filesystem::read_symlink(e.path(), ec).string();
    if (!ec && target.rfind("socket:", 0) == 0) out.push_back(target);
  }
  return out;
}

// gnuplot and ffmpeg used to inherit the live view's sockets (listening and accepted) and any
// other descriptor without close-on-exec: a child of run_program now holds none of them.
TEST(LiveView, AProgramStartedDuringTheViewInheritsNoSocket) {
  const std::vector<std::string> before = open_sockets();
  LiveView view(0);
  // a watcher connected and accepted: its socket, made here without close-on-exec, and the
  // server's end of it, which the library's accept() gives no flag either
  const int client = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(client, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(view.port()));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(client, reinterpret_cast<const sockaddr*>(&to), sizeof to), 0);
  // the listening socket, ours and the accepted one: wait (bounded) for the server to accept
  std::vector<std::string> ours;
  for (int i = 0; i < 5000 && ours.size() < before.size() + 3; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ours = open_sockets();
  }
  ASSERT_GE(ours.size(), before.size() + 3) << "the server did not accept the connection";
  const std::string listing = testing::TempDir() + "/graspsim_child_fds_" + std::to_string(::getpid());
  cli::run_program({"/bin/sh", "-c", "for f in /proc/$$/fd/*; do readlink \"$f\" || true; done > \"$0\"", listing});
  std::ifstream in(listing);
  const std::string child((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(listing);
  ::close(client);
  EXPECT_NE(child.find("graspsim_child_fds_"), std::string::npos) << "the child did not list its own output: " << child;
  for (const std::string& s : ours) EXPECT_EQ(child.find(s), std::string::npos) << "the child holds " << s << ":\n" << child;
}

// A child process with some of its descriptors piped to us.
struct Child {
  pid_t pid = -1;
  ~Child() {
    if (pid > 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
    }
  }
  int stop(int signal) {
    int status = 0;
    ::kill(pid, signal);
    ::waitpid(pid, &status, 0);
    pid = -1;
    return status;
  }
};

// Reads until `marker` arrives on fd or the deadline passes; returns what was read.
std::string read_until(int fd, const std::string& marker, Clock::time_point deadline) {
  std::string got;
  char buf[4096];
  while (got.find(marker) == std::string::npos && Clock::now() < deadline) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    got.append(buf, static_cast<std::size_t>(n));
  }
  return got;
}

// The DevTools protocol over --remote-debugging-pipe: JSON messages ended by NUL, ours on the
// browser's fd 3, its answers on its fd 4.
class DevTools {
 public:
  DevTools(int to_browser, int from_browser) : out_(to_browser), in_(from_browser) {}
  nlohmann::json call(const std::string& method, const nlohmann::json& params, const std::string& session, Clock::time_point deadline) {
    nlohmann::json m = {{"id", ++id_}, {"method", method}, {"params", params}};
    if (!session.empty()) m["sessionId"] = session;
    const std::string text = m.dump() + '\0';
    if (::write(out_, text.data(), text.size()) != static_cast<ssize_t>(text.size())) return {};
    for (;;) {
      const std::size_t end = buffer_.find('\0');
      if (end != std::string::npos) {
        const nlohmann::json answer = nlohmann::json::parse(buffer_.substr(0, end), nullptr, false);
        buffer_.erase(0, end + 1);
        if (answer.is_object() && answer.value("id", -1) == id_) return answer;
        continue;  // an event, or an answer to something else
      }
      const std::string more = read_until(in_, std::string(1, '\0'), deadline);
      if (more.empty()) return {};
      buffer_ += more;
    }
  }

 private:
  int out_, in_;
  int id_ = 0;
  std::string buffer_;
};

TEST(LiveView, HeadlessChromiumSeesThePictureChange) {
  if (!cli::program_on_path("chromium")) GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it)";
  const auto deadline = Clock::now() + std::chrono::seconds(90);
  const std::string dir = testing::TempDir() + "/graspsim_view_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);

  // graspsim: the demo at real-time pace, the live view on any free port, announced on stderr
  int err_pipe[2];
  ASSERT_EQ(::pipe(err_pipe), 0);
  Child run;
  run.pid = ::fork();
  if (run.pid == 0) {
    ::dup2(err_pipe[1], 2);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::execl(GRASPSIM_EXE, GRASPSIM_EXE, "run", "--view", "0", "--no-frames", "--no-plots", "--size", "160x120", "--duration", "120",
            "--out", (dir + "/out").c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(err_pipe[1]);
  const std::string said = read_until(err_pipe[0], "/ (", deadline);
  const std::size_t at = said.find("http://127.0.0.1:");
  ASSERT_NE(at, std::string::npos) << said;
  const std::string url = said.substr(at, said.find("/ (", at) + 1 - at);

  // chromium, headless, its DevTools on fds 3 and 4
  int to_browser[2], from_browser[2];
  ASSERT_EQ(::pipe(to_browser), 0);
  ASSERT_EQ(::pipe(from_browser), 0);
  Child browser;
  browser.pid = ::fork();
  if (browser.pid == 0) {
    // out of the way of 3 and 4 first, then onto them
    const int r = ::fcntl(to_browser[0], F_DUPFD, 10), w = ::fcntl(from_browser[1], F_DUPFD, 10);
    ::dup2(r, 3);
    ::dup2(w, 4);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    const std::string profile = "--user-data-dir=" + dir + "/profile";
    ::execlp("chromium", "chromium", "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync", "--remote-debugging-pipe",
             profile.c_str(), url.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(to_browser[0]);
  ::close(from_browser[1]);
  DevTools devtools(to_browser[1], from_browser[0]);
  const nlohmann::json targets = devtools.call("Target.getTargets", nlohmann::json::object(), "", deadline);
  std::string page;
  for (const auto& t : targets["result"]["targetInfos"])
    if (t["type"] == "page") page = t["targetId"];
  ASSERT_FALSE(page.empty()) << targets.dump();
  const std::string session =
      devtools.call("Target.attachToTarget", {{"targetId", page}, {"flatten", true}}, "", deadline)["result"]["sessionId"];
  const auto evaluate = [&](const std::string& expression) {
    return devtools.call("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}}, session, deadline)["result"]["result"]["value"];
  };
  int changes = 0;
  std::string fingers;
  while (Clock::now() < deadline && (changes < 3 || fingers.find("index") == std::string::npos)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    const nlohmann::json c = evaluate("Number(document.getElementById('changes').textContent)");
    if (c.is_number()) changes = c.get<int>();
    const nlohmann::json f = evaluate("document.getElementById('fingers').textContent");
    if (f.is_string()) fingers = f.get<std::string>();
  }
  std::printf("the page saw the picture change %d times; forces: %s\n", changes, fingers.c_str());
  EXPECT_GE(changes, 3);
  EXPECT_NE(fingers.find("thumb"), std::string::npos);
  EXPECT_NE(fingers.find("index"), std::string::npos);
  devtools.call("Browser.close", nlohmann::json::object(), "", Clock::now() + std::chrono::seconds(10));
  browser.stop(SIGTERM);
  // Ctrl-C ends a paced run cleanly: zero force, outputs written, exit status 1 (stopped early)
  const int status = run.stop(SIGINT);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << status;
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/summary.json"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace graspsim::render
