// graspsim: the command line.
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <string_view>

#include "scenes/program/bench_cli.hpp"
#include "scenes/program/cli.hpp"
#include "scenes/format/json_reader.hpp"

namespace {

// The deepest subcommand the user named, and the first word after it that is no option.
struct Where {
  const CLI::App* app;
  std::string path;  // "graspsim hand"
  std::string stray; // "fly", or empty
};

Where where_parsing_stopped(const CLI::App& top) {
  Where w{&top, "graspsim", ""};
  for (bool descended = true; descended;) {
    descended = false;
    for (const CLI::App* sub : w.app->get_subcommands()) {
      w.path += " " + sub->get_name();
      w.app = sub;
      descended = true;
      break;
    }
  }
  for (const std::string& word : w.app->remaining(false))
    if (!word.empty() && word[0] != '-') {
      w.stray = word;
      break;
    }
  return w;
}

std::string command_list(const CLI::App& app) {
  std::string out;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    out += (out.empty() ? "" : ", ") + sub->get_name();
  return out;
}

// What went wrong, naming the word that was not understood and the commands there are.
std::string explain(const CLI::App& app, const CLI::ParseError& e) {
  const Where w = where_parsing_stopped(app);
  const std::string commands = command_list(*w.app);
  if (!commands.empty() && !w.stray.empty())
    return "'" + w.stray + "' is not a command of " + w.path + "; its commands: " + commands + " (see " + w.path +
           " --help)";
  if (!commands.empty() && w.app->get_subcommands().empty() && w.app->get_require_subcommand_min() > 0)
    return w.path + " needs a command: " + commands + " (see " + w.path + " --help)";
  return std::string(e.what()) + " (see " + w.path + " --help)";
}

// Output that did not reach its destination (a full disk, a closed pipe) is a failure.
bool standard_output_ok() {
  const bool ok = std::fflush(stdout) == 0 && std::ferror(stdout) == 0;
  const int err = errno;
  if (std::fclose(stdout) != 0 || !ok) {
    std::fprintf(stderr, "graspsim: error: cannot write to standard output: %s\n", std::strerror(ok ? errno : err));
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  // `graspsim sweep ...` is the Python module's command, every word after `sweep` its own
  if (argc >= 2 && std::string_view(argv[1]) == "sweep") return graspsim::cli::exec_sweep(argc - 2, argv + 2);
  CLI::App app{"graspsim: a grasp simulator for haptics"};
  app.require_subcommand(1);
  app.failure_message(CLI::FailureMessage::simple);
  graspsim::cli::add_hand_commands(app);
  graspsim::cli::add_devices_commands(app);
  graspsim::cli::add_run_commands(app);
  graspsim::cli::add_check_command(app);
  graspsim::cli::add_bench_commands(app);
  graspsim::cli::add_sweep_command(app);
  // CLI11 takes `--view ""` for `--view` (its value is optional): an empty port is refused here
  for (int i = 1; i < argc; ++i) {
    const std::string_view word = argv[i];
    if (word == "--view=" || (word == "--view" && i + 1 < argc && argv[i + 1][0] == '\0')) {
      std::fprintf(stderr, "graspsim: error: --view: an empty value: give a port, or no value for 8080\n");
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; every other parse error is one line and exit 2.
    if (e.get_exit_code() == 0) {
      const int code = app.exit(e);
      return standard_output_ok() ? code : 1;
    }
    std::fprintf(stderr, "graspsim: error: %s\n", graspsim::cli::printable(explain(app, e)).c_str());
    return 2;
  } catch (const graspsim::cli::CliError& e) {
    std::fprintf(stderr, "graspsim: error: %s\n", graspsim::cli::printable(e.what()).c_str());
    return 2;
  } catch (const graspsim::scenes::SceneError& e) {
    std::fprintf(stderr, "graspsim: error: %s\n", graspsim::cli::printable(e.what()).c_str());
    return 2;
  } catch (const graspsim::cli::CommandFailed& e) {
    std::fprintf(stderr, "graspsim: %s\n", graspsim::cli::printable(e.what()).c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "graspsim: error: %s\n", graspsim::cli::printable(e.what()).c_str());
    return 1;
  }
  return standard_output_ok() ? 0 : 1;
}
