// posix_spawnp with an argument vector and a pipe for standard input; no shell anywhere.
#include "scenes/render/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <cstdio>
#include <stdexcept>

#include "haptics/file_io.hpp"

extern char** environ;

namespace graspsim::cli {
namespace {

// Closes on every path out.
struct Fd {
  int fd = -1;
  ~Fd() { reset(); }
  void reset() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

// SIGPIPE ignored while we feed a child that may exit early: the write reports EPIPE instead.
struct IgnoreSigpipe {
  struct sigaction old {};
  IgnoreSigpipe() {
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGPIPE, &ignore, &old);
  }
  ~IgnoreSigpipe() { sigaction(SIGPIPE, &old, nullptr); }
};

struct FileActions {
  posix_spawn_file_actions_t actions;
  FileActions() { posix_spawn_file_actions_init(&actions); }
  ~FileActions() { posix_spawn_file_actions_destroy(&actions); }
};

}  // namespace

bool program_on_path(std::string_view program) {
  const char* path = std::getenv("PATH");
  std::string_view dirs = path != nullptr ? path : "/usr/bin:/bin";
  while (true) {
    const std::size_t colon = dirs.find(':');
    std::string candidate(dirs.substr(0, colon));
    if (candidate.empty()) candidate.push_back('.');
    candidate.push_back('/');
    candidate.append(program);
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
      return true;
    if (colon == std::string_view::npos) return false;
    dirs.remove_prefix(colon + 1);
  }
}

void run_program(const std::vector<std::string>& argv, std::string_view stdin_bytes, std::string_view install_hint) {
  if (argv.empty() || argv[0].empty()) throw std::invalid_argument("run_program: no program given");
  const std::string& name = argv[0];
  const auto fail = [&](const std::string& why) { return std::runtime_error(name + ": " + why); };
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  int fds[2] = {-1, -1};
  if (::pipe2(fds, O_CLOEXEC) != 0) throw fail(std::string("cannot make a pipe: ") + std::strerror(errno));
  Fd read_end{fds[0]}, write_end{fds[1]};
  FileActions fa;
  if (stdin_bytes.empty()) posix_spawn_file_actions_addopen(&fa.actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  else posix_spawn_file_actions_adddup2(&fa.actions, read_end.fd, STDIN_FILENO);
  // the child gets its standard input, output and error and nothing else: a descriptor opened
  // without close-on-exec anywhere in the process (the live view's accepted sockets: the
  // library's accept() sets no flag) would otherwise stay open in gnuplot or ffmpeg
  posix_spawn_file_actions_addclosefrom_np(&fa.actions, STDERR_FILENO + 1);

  pid_t pid = -1;
  const int rc = name.find('/') == std::string::npos
                     ? posix_spawnp(&pid, name.c_str(), &fa.actions, nullptr, args.data(), environ)
                     : posix_spawn(&pid, name.c_str(), &fa.actions, nullptr, args.data(), environ);
  if (rc == ENOENT) {
    std::string why = name.find('/') == std::string::npos ? "not found on PATH" : "not found";
    if (!install_hint.empty()) why.append("; ").append(install_hint);
    throw fail(why);
  }
  if (rc != 0) throw fail(std::string("cannot start: ") + std::strerror(rc));
  read_end.reset();

  std::string write_error;
  {
    const IgnoreSigpipe quiet;
    std::size_t done = 0;
    while (done < stdin_bytes.size()) {
      const ssize_t n = ::write(write_end.fd, stdin_bytes.data() + done, stdin_bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        write_error = std::strerror(n < 0 ? errno : EIO);
        break;
      }
      done += static_cast<std::size_t>(n);
    }
    write_end.reset();
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw fail(std::string("cannot wait for it: ") + std::strerror(errno));
  }
  if (WIFSIGNALED(status)) throw fail("killed by signal " + std::to_string(WTERMSIG(status)));
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
    throw fail("exited with status " + std::to_string(WEXITSTATUS(status)));
  if (!write_error.empty()) throw fail("stopped reading its input (" + write_error + ")");
}

bool write_and_plot(const std::string& table_path, std::string_view table, const std::string& script_path,
                    std::string_view script, const std::string& png_path, std::string_view option) {
  haptics::write_whole_file(table_path, table, option);
  haptics::write_whole_file(script_path, script, option);
  if (!program_on_path("gnuplot")) {
    std::fprintf(stderr, "graspsim: gnuplot not found: wrote %s only (install gnuplot-nox for the plot)\n", table_path.c_str());
    return false;
  }
  try {
    run_program({"gnuplot", "-c", script_path, png_path, table_path}, {}, "install gnuplot-nox");
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(e.what()) + " (on " + script_path + ")");
  }
  return true;
}

}  // namespace graspsim::cli
