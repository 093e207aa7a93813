// graspsim check: scenes run offline, in parallel with --jobs, their expectations and golden
// state hashes checked, reported on the console (in the order named), as JSON or as JUnit XML.
//   graspsim check SCENE...|DIR [--out DIR] [--json] [--jobs N] [--junit FILE] [--update-hashes | --ignore-hashes]
//                  [--allow-outside-paths]
#include <CLI/CLI.hpp>
#include <pthread.h>
#include <sched.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "haptics/atomic_file.hpp"
#include "haptics/file_io.hpp"
#include "scenes/format/expect_hash.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/format/scene_loader.hpp"
#include "scenes/program/check_report.hpp"
#include "scenes/program/cli.hpp"
#include "scenes/program/program_registry.hpp"
#include "scenes/session/check_variants.hpp"
#include "scenes/session/json_names.hpp"
#include "scenes/session/outputs.hpp"
#include "scenes/session/run.hpp"

namespace graspsim::cli {
namespace {

using namespace graspsim::scenes;

/// More jobs than this is a typo (each runs a scene with its own writer thread and row file).
constexpr int kMaxJobs = 256;

struct CheckArgs {
  std::vector<std::string> scenes;
  std::string out;  ///< empty: no outputs
  bool json = false;
  int jobs = 1;
  std::string junit;
  bool update_hashes = false;
  bool ignore_hashes = false;
  LoadOptions load;  ///< --allow-outside-paths
};

// The scenes to check: files as named, and the .json files of each folder in name order (a folder's
// scenes without expectations, such as real-time templates, are left out).
std::vector<std::string> scene_files(const std::vector<std::string>& args, const LoadOptions& load) {
  std::vector<std::string> out;
  for (const std::string& a : args) {
    if (std::filesystem::is_directory(a)) {
      std::vector<std::string> found;
      for (const auto& e : std::filesystem::directory_iterator(a)) {
        if (e.path().extension() != ".json" || !e.is_regular_file()) continue;
        // a folder may hold other JSON (convex parts, trajectories): skipped and named, not fatal
        try {
          if (load_scene(e.path().string(), load).expectations.empty()) continue;
        } catch (const SceneError& err) {
          std::fprintf(stderr, "graspsim: check: skipped %s: not a scene (%s)\n", printable(e.path().string()).c_str(),
                       printable(err.what(), 300).c_str());
          continue;
        }
        found.push_back(e.path().string());
      }
      std::sort(found.begin(), found.end());
      if (found.empty()) throw CliError("check: the folder " + a + " holds no .json scene with expectations");
      out.insert(out.end(), found.begin(), found.end());
    } else {
      out.push_back(a);
    }
  }
  return out;
}

// Each scene's folder under --out: two scenes of one file name (a/x.json, b/x.json) get x and
// x_2, not one folder written twice; named in input order, so any number of jobs agrees.
std::vector<std::string> out_dirs(const std::vector<std::string>& files, const std::string& out) {
  std::vector<std::string> dirs;
  if (out.empty()) return std::vector<std::string>(files.size());
  std::set<std::string> taken;
  for (const std::string& file : files) {
    const std::string stem = std::filesystem::path(file).stem().string();
    std::string name = stem;
    for (int k = 2; !taken.insert(name).second; ++k) name = stem + "_" + std::to_string(k);
    dirs.push_back((std::filesystem::path(out) / name).string());
  }
  return dirs;
}

// Loads, runs and checks one scene, its outputs written to `out_dir` (empty: none). Never
// throws: what went wrong is the check's error. Runs on a job's thread: it shares nothing
// writable with the others (the registry is read only).
SceneCheck check_scene(const std::string& file, const std::string& out_dir, const haptics::Registry& registry,
                       const LoadOptions& load) {
  SceneCheck c;
  c.file = file;
  c.inputs.push_back(file);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    SceneDescription scene = load_scene(file, load);
    std::vector<NamedPath> inputs;
    for (const NamedFile& f : files_of(scene)) {
      if (f.path != file) c.inputs.push_back(f.path);
      inputs.push_back({f.what, f.path});
    }
    if (scene.expectations.empty()) throw CliError(file + ": /expect: the scene has no expectations to check");
    // a scene's outputs never land on a file it reads (a scene kept in the --out folder, say)
    if (!out_dir.empty()) {
      const std::filesystem::path dir(out_dir);
      refuse_outputs_onto_inputs({{"--out's forces.csv", (dir / "forces.csv").string()},
                                  {"--out's summary.json", (dir / "summary.json").string()}},
                                 inputs);
    }
    c.expected_hash = scene.expect_hash;
    RunOptions options;
    options.compile.data_dir = data_dir();
    options.registry = &registry;
    // the row file goes beside the outputs when there are any (it is unlinked at once): $TMPDIR
    // may be a tmpfs, where an hour's rows would sit in memory
    if (!out_dir.empty()) options.recording_dir = std::filesystem::path(out_dir).parent_path().string();
    const SceneDescription as_written = scene;  // the variants are turned from it
    const RunResult run = run_scene(std::move(scene), options);
    c.results = evaluate_expectations(*run.model, run.recording);
    check_variants(as_written, options, c.results);
    if (!out_dir.empty()) write_outputs(out_dir, run, c.results, run.model->scene.outputs.log_every);
    c.stopped = run.loop.reason != haptics::StopReason::requested || !run.session_error.empty();
    c.stop_message = run.loop.message + (run.session_error.empty() ? "" : "; " + run.session_error);
    c.found_hash = run.final_hash;
  } catch (const SceneError& e) {
    c.error = e.what();
    c.user_error = true;
  } catch (const CliError& e) {
    c.error = e.what();
    c.user_error = true;
  } catch (const std::exception& e) {
    c.error = e.what();
  }
  c.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return c;
}

// The cores this process may run on (taskset, cgroup cpusets), for --jobs 0.
int available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// Runs task(i) for every i below n on `jobs` threads (on the calling thread alone for one) and
// hands each result to `done` on the calling thread in index order, as soon as it and every one
// before it are finished: the console reads the same for any number of jobs. The jobs' threads
// block SIGINT, SIGTERM and SIGHUP, so that Ctrl-C reaches the calling thread and its default
// action ends the whole process (every job with it) at once, or after a file it is replacing.
void for_each_in_order(std::size_t n, int jobs, const std::function<SceneCheck(std::size_t)>& task,
                       const std::function<void(SceneCheck&)>& done) {
  if (jobs <= 1 || n <= 1) {
    for (std::size_t i = 0; i < n; ++i) {
      SceneCheck c = task(i);
      done(c);
    }
    return;
  }
  std::vector<std::optional<SceneCheck>> finished(n);
  std::mutex mutex;
  std::condition_variable ready;
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> workers;
  sigset_t stops, old;
  sigemptyset(&stops);
  for (const int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&stops, s);
  pthread_sigmask(SIG_BLOCK, &stops, &old);  // inherited by the jobs' threads
  for (int w = 0; w < std::min<int>(jobs, static_cast<int>(n)); ++w) {
    try {
      workers.emplace_back([&] {
        for (std::size_t i; (i = next.fetch_add(1)) < n;) {
          SceneCheck c = task(i);
          const std::lock_guard lock(mutex);
          finished[i] = std::move(c);
          ready.notify_all();
        }
      });
    } catch (const std::system_error&) {
      break;  // the system gives no more threads (a process limit): the jobs started take every scene
    }
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  if (workers.empty()) {  // not one: this thread checks them, as --jobs 1 does
    for (std::size_t i = 0; i < n; ++i) {
      SceneCheck c = task(i);
      done(c);
    }
    return;
  }
  const auto join = [&] {
    for (std::thread& t : workers) t.join();
  };
  try {
    for (std::size_t i = 0; i < n; ++i) {
      std::unique_lock lock(mutex);
      ready.wait(lock, [&] { return finished[i].has_value(); });
      SceneCheck c = std::move(*finished[i]);
      finished[i].reset();
      lock.unlock();
      done(c);
    }
  } catch (...) {
    next.store(n);  // no job takes another scene
    join();
    throw;
  }
  join();
}

// --update-hashes: the scene file's expect_hash set to the run's hash, the rest of the file
// byte for byte, replaced at once; a note says what changed.
void update_hash(SceneCheck& c) {
  if (!c.error.empty() || c.expected_hash == c.found_hash) {
    if (c.error.empty()) c.notes.push_back("expect_hash unchanged");
    return;
  }
  const std::string text = haptics::read_regular_file(c.file, kMaxSceneFileBytes, "scene file");
  haptics::replace_file_atomically(c.file, set_expect_hash(text, c.found_hash, c.file), "scene file");
  c.notes.push_back("expect_hash written: " + state_hash_text(c.found_hash) +
                    (c.expected_hash ? " (was " + state_hash_text(*c.expected_hash) + ")" : " (had none)"));
}

std::string canonical_or_same(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec);
  return ec ? path : p.string();
}

// --junit onto a scene or a mesh, or onto one of --out's files, would destroy what it names.
void refuse_junit_onto(const CheckArgs& a, const std::vector<std::string>& inputs, const std::vector<std::string>& dirs) {
  if (a.junit.empty()) return;
  std::vector<NamedPath> named;
  for (const std::string& in : inputs) named.push_back({"an input", in});
  refuse_outputs_onto_inputs({{"--junit", a.junit}}, named);
  const std::string junit = canonical_or_same(a.junit);
  for (const std::string& dir : dirs) {
    for (const char* name : {"forces.csv", "summary.json"}) {
      const std::string out = (std::filesystem::path(dir) / name).string();
      if (!dir.empty() && canonical_or_same(out) == junit) {
        throw CliError("--junit " + printable(a.junit) + " is --out's " + out + ": write the report elsewhere");
      }
    }
  }
}

void check_command(const CheckArgs& a) {
  if (a.update_hashes && !a.out.empty()) throw CliError("--update-hashes rewrites the scenes; run it without --out");
  if (a.update_hashes && a.ignore_hashes) throw CliError("--update-hashes and --ignore-hashes: give one");
  const haptics::Registry registry = program_registry();
  const std::vector<std::string> files = scene_files(a.scenes, a.load);
  const std::vector<std::string> dirs = out_dirs(files, a.out);
  refuse_junit_onto(a, files, dirs);
  // where the results go is checked before the runs, as run's --out is
  try {
    if (!a.out.empty()) haptics::prepare_output_dir(a.out, "--out");
    if (!a.junit.empty()) haptics::check_can_replace(a.junit, "--junit");
  } catch (const std::runtime_error& e) {
    throw CliError(e.what());
  }
  const int jobs = a.jobs == 0 ? available_cores() : a.jobs;
  std::vector<SceneCheck> checks;
  std::size_t failed = 0, total = 0, update_errors = 0;
  for_each_in_order(
      files.size(), jobs, [&](std::size_t i) { return check_scene(files[i], dirs[i], registry, a.load); },
      [&](SceneCheck& c) {
        c.hash_compared = c.expected_hash.has_value() && !a.update_hashes && !a.ignore_hashes;
        if (c.expected_hash && a.ignore_hashes) c.notes.push_back("expect_hash not compared (--ignore-hashes)");
        if (a.update_hashes) {
          try {
            update_hash(c);
          } catch (const std::exception& e) {
            ++update_errors;
            c.notes.push_back(std::string("FAIL expect_hash not written: ") + e.what());
          }
        }
        total += c.checks();
        failed += c.failures();
        if (!a.json) {
          std::fputs(check_text(c).c_str(), stdout);
          std::fflush(stdout);  // a CI log shows each scene as it is done
        }
        checks.push_back(std::move(c));
      });
  if (!a.junit.empty()) {
    std::vector<std::string> inputs;
    for (const SceneCheck& c : checks) inputs.insert(inputs.end(), c.inputs.begin() + 1, c.inputs.end());
    refuse_junit_onto(a, inputs, {});  // the meshes are known once the scenes are read
    haptics::replace_file_atomically(a.junit, junit_xml(checks), "--junit");
  }
  std::size_t errors = 0;
  const SceneCheck* first_error = nullptr;
  for (const SceneCheck& c : checks) {
    if (c.error.empty()) continue;
    ++errors;
    if (first_error == nullptr || (c.user_error && !first_error->user_error)) first_error = &c;
  }
  if (a.json) {
    nlohmann::ordered_json report = nlohmann::ordered_json::array();
    for (const SceneCheck& c : checks) report.push_back(check_json(c));
    std::fputs(dump_with_names_escaped(report).c_str(), stdout);
  } else {
    std::printf("%zu of %zu checks passed%s\n", total - failed - errors, total,
                errors == 0 ? "" : (", " + std::to_string(errors) + " scenes could not be checked").c_str());
  }
  if (first_error != nullptr) {
    const std::string more = errors > 1 ? " (and " + std::to_string(errors - 1) + " more scenes that could not be checked)" : "";
    if (first_error->user_error) throw CliError(first_error->error + more);
    throw std::runtime_error(first_error->error + more);
  }
  if (update_errors > 0) throw std::runtime_error(std::to_string(update_errors) + " expect_hash rewrites failed (see above)");
  if (failed > 0) throw CommandFailed(std::to_string(failed) + " of " + std::to_string(total) + " checks failed");
}

}  // namespace

void add_check_command(CLI::App& app) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* check = app.add_subcommand("check", "run scenes offline and check their expectations (exit 1 if any fails)");
  check->add_option("scenes", args->scenes, "scene files, or folders of them")->required()->check(non_empty());
  check->add_option("--out", args->out, "also write each scene's outputs into DIR/<scene>/")->check(non_empty());
  check->add_flag("--json", args->json, "print the results as JSON");
  check->add_option("--jobs,-j", args->jobs,
                    "run N scenes at once, each on a thread of its own (default 1; 0: one per core); the results and the "
                    "order they are printed in do not change")
      ->check(CLI::Range(0, kMaxJobs));
  check->add_option("--junit", args->junit, "also write the results as JUnit XML to FILE (replaced at once when all are done)")
      ->check(non_empty());
  add_allow_outside_paths(*check, args->load.allow_outside_paths);
  check->add_flag("--update-hashes", args->update_hashes,
                  "write each scene's final state hash into its expect_hash (the rest of the file unchanged) instead of "
                  "comparing them");
  check->add_flag("--ignore-hashes", args->ignore_hashes,
                  "check the expectations only, not expect_hash (a toolchain other than the one the hashes were written with)");
  check->callback([args] { check_command(*args); });
}

}  // namespace graspsim::cli
