#pragma once
// The one command-line harness of the tests: runs the graspsim program as a user does (no shell:
// fork and exec with an argument list) and keeps its exit status, standard output and error.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace graspsim::test {

struct ProgramRun {
  int exit_code = -1;  ///< -1: killed by a signal (a crash)
  std::string out, err;
};

inline std::string slurp_fd(int fd) {
  std::string s;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    s.append(buf, static_cast<std::size_t>(n));
  }
  return s;
}

/// `stdout_path`: the program's standard output goes to this file (e.g. /dev/full) instead.
inline ProgramRun run_program(const std::vector<std::string>& args, const std::string& cwd = "",
                              const std::string& stdout_path = "") {
  ProgramRun r;
  char out_name[] = "/tmp/graspsim_test_out_XXXXXX";
  char err_name[] = "/tmp/graspsim_test_err_XXXXXX";
  const int out_fd = ::mkstemp(out_name), err_fd = ::mkstemp(err_name);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int to = stdout_path.empty() ? out_fd : ::open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (to < 0) ::_exit(127);
    ::dup2(to, 1);
    ::dup2(err_fd, 2);
    if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) ::_exit(127);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  ::lseek(out_fd, 0, SEEK_SET);
  ::lseek(err_fd, 0, SEEK_SET);
  r.out = slurp_fd(out_fd);
  r.err = slurp_fd(err_fd);
  ::close(out_fd);
  ::close(err_fd);
  ::unlink(out_name);
  ::unlink(err_name);
  return r;
}

#ifdef GRASPSIM_EXE
/// The built graspsim with `args` split at spaces (the tests' arguments hold none of their own).
inline ProgramRun run_graspsim(const std::string& args, const std::string& stdout_path = "") {
  std::vector<std::string> argv{GRASPSIM_EXE};
  std::istringstream words(args);
  for (std::string w; words >> w;) argv.push_back(w);
  return run_program(argv, "", stdout_path);
}
#endif

}  // namespace graspsim::test
