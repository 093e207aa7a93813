// graspsim run: the session's command line (check is cli_check.cpp).
//   graspsim run [SCENE] [--out DIR] [--duration S] [--realtime] [--record FILE] [--replay FILE]
//                [--log-every N] [--side left|right] [--json] [--allow-outside-paths]
//                [--no-frames] [--no-plots] [--size WxH] [--markers] [--gltf FILE] [--view [PORT]]
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "haptics/file_io.hpp"
#include "haptics/numbers.hpp"
#include "haptics/registry.hpp"
#include "scenes/session/check.hpp"
#include "scenes/program/cli.hpp"
#include "scenes/format/default_scene.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/session/outputs.hpp"
#include "scenes/program/program_registry.hpp"
#include "scenes/render/renderer.hpp"
#include "scenes/render/run_pictures.hpp"
#include "scenes/session/run.hpp"
#include "scenes/format/scene_loader.hpp"

namespace graspsim::cli {
namespace {

using namespace graspsim::scenes;

struct RunArgs {
  std::string scene;
  std::string out = "out";
  std::optional<double> duration_s;
  bool realtime = false;
  std::string record, replay;
  std::optional<int> log_every;
  std::string side;
  bool json = false;
  LoadOptions load;  // --allow-outside-paths
  render::PictureOptions pictures;   // run
  std::string size = "640x480";
};

// "640x480" -> width and height, each 16 to kMaxImageSide pixels
void parse_size(const std::string& text, render::PictureOptions& out) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x' || w < 16 || h < 16 ||
      w > render::kMaxImageSide || h > render::kMaxImageSide)
    throw CliError("--size " + text + ": give WIDTHxHEIGHT in pixels, each 16 to " + std::to_string(render::kMaxImageSide) +
                   " (e.g. 640x480)");
  out.width = w;
  out.height = h;
}

// --view takes the word after it when there is one, so `run --view scene.json` read the scene as
// the port: a value that is not a number is refused, naming what it looks like and the fix
CLI::Validator port_number() {
  const auto check = [](std::string& value) -> std::string {
    if (!value.empty() && value.size() <= 5 && value.find_first_not_of("0123456789") == std::string::npos) return "";
    if (!value.empty() && value.find_first_not_of("0123456789") == std::string::npos) return "a port is 0 (any free one) to 65535";
    const std::string shown = "\"" + printable(value, 80) + "\" is not a port";
    if (value.find_first_of("./") != std::string::npos) {
      return shown + " but looks like a file: give the scene before --view (graspsim run SCENE --view [PORT]) or the port "
                     "after it (--view 8080 SCENE)";
    }
    return shown + ": give a number from 0 (any free port) to 65535, or --view alone for 8080";
  };
  return CLI::Validator(check, "PORT", "PORT");
}

SceneDescription scene_of(const RunArgs& a) {
  if (a.scene.empty()) {
    const bool left = a.side != "right";
    return parse_scene(default_scene_json(left), left ? "<built-in paper demo, left hand>" : "<built-in paper demo, right hand>", "");
  }
  if (!a.side.empty()) throw CliError("--side picks the hand of the built-in demo; a scene file names its own (\"hand\": {\"side\"})");
  return load_scene(a.scene, a.load);
}

RunOptions run_options(const RunArgs& a, const haptics::Registry& registry) {
  RunOptions o;
  o.compile.data_dir = data_dir();
  o.registry = &registry;
  o.realtime = a.realtime;
  o.record_path = a.record;
  o.replay_path = a.replay;
  o.progress = ::isatty(STDERR_FILENO) == 1 && !a.json;
  return o;
}

void run_command(const RunArgs& a) {
  if (a.realtime && !a.replay.empty()) throw CliError("--replay feeds recorded samples offline; drop --realtime");
  SceneDescription scene = scene_of(a);
  if (a.duration_s) {
    // CLI11's range lets NaN through (every comparison with it is false)
    // no cap: the recording streams to disk, and run_scene checks the disk it will take
    if (!std::isfinite(*a.duration_s) || *a.duration_s < 0.0) {
      throw CliError("--duration: a number of seconds, 0 or more, found " + haptics::format_number(*a.duration_s));
    }
    scene.duration_s = *a.duration_s;
  }
  const int every = a.log_every.value_or(scene.outputs.log_every);
  const haptics::Registry registry = program_registry();
  render::PictureOptions pictures = a.pictures;
  parse_size(a.size, pictures);
  std::vector<NamedPath> inputs{{"the scene", a.scene}, {"the --replay log", a.replay}};
  for (const NamedFile& f : files_of(scene)) inputs.push_back({f.what, f.path});
  const std::filesystem::path out_dir(a.out);
  refuse_outputs_onto_inputs({{"--record", a.record},
                              {"--gltf", pictures.gltf},
                              {"--out's forces.csv", (out_dir / "forces.csv").string()},
                              {"--out's summary.json", (out_dir / "summary.json").string()}},
                             inputs);
  // where the results go is checked before the run: a session of minutes must not end unwritten
  try {
    haptics::prepare_output_dir(a.out, "--out");
    if (!pictures.gltf.empty()) haptics::check_can_create(pictures.gltf, "--gltf");
  } catch (const std::runtime_error& e) {
    throw CliError(e.what());
  }
  std::unique_ptr<render::RunPictures> shown;
  try {
    shown = std::make_unique<render::RunPictures>(pictures, a.out, scene.outputs.frame_rate_hz);
  } catch (const render::RenderError& e) {
    throw CliError(e.what());
  }
  if (!shown->view_url().empty())
    std::fprintf(stderr, "graspsim: live view at %s (%s)\n", shown->view_url().c_str(), a.realtime ? "real time" : "offline at real-time pace");
  RunOptions options = run_options(a, registry);
  options.watcher = shown->watcher();
  options.paced = shown->paced() && !a.realtime;
  // the recording streams into --out as the run goes: forces.csv, and the row file it is read
  // back from (unlinked: it never stays); Ctrl-C keeps every row recorded before it
  options.forces_csv_path = (out_dir / "forces.csv").string();
  options.log_every = every;
  options.recording_dir = a.out;
  options.stop_on_signal = true;
  const RunResult run = run_scene(std::move(scene), options);
  const std::vector<ExpectationResult> expectations = evaluate_expectations(*run.model, run.recording);
  write_outputs(a.out, run, expectations, every);
  const render::Shown shown_files = shown->finish(run);
  for (const std::string& w : shown_files.warnings) std::fprintf(stderr, "graspsim: warning: %s\n", w.c_str());
  if (run.recording.dropped_rows() > 0) std::fprintf(stderr, "graspsim: warning: %s\n", dropped_rows_text(run.recording).c_str());
  if (a.json) {
    std::fputs(summary_json(run, expectations).c_str(), stdout);
  } else {
    std::fputs(summary_text(run, expectations).c_str(), stdout);
    std::printf("  wrote %s/forces.csv and %s/summary.json\n", a.out.c_str(), a.out.c_str());
    for (const std::string& line : shown_files.wrote) std::printf("  wrote %s\n", line.c_str());
  }
  if (!run.recording_error.empty()) throw CommandFailed("the recording could not be written: " + run.recording_error);
  if (run.loop.reason != haptics::StopReason::requested || !run.session_error.empty()) {
    throw CommandFailed("the run stopped early: " + run.loop.message + (run.session_error.empty() ? "" : "; " + run.session_error));
  }
}

}  // namespace

void add_run_commands(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand("run", "run a scene (default: the paper's demo) and write forces.csv and summary.json");
  run->add_option("scene", args->scene, "a scene file (.json); none: the built-in paper demo")->check(non_empty());
  run->add_option("--out", args->out, "the folder to write forces.csv and summary.json into (default out)")->check(non_empty());
  run->add_option("--duration", args->duration_s,
                  "simulated seconds (default: the scene's duration_s); no cap: the run is refused only when its recording "
                  "would not fit in the free space of --out");
  run->add_flag("--realtime", args->realtime, "real devices on the 1 kHz clock with the watchdog (default: offline)");
  run->add_option("--record", args->record, "record the devices' samples and commands to a session log")->check(non_empty());
  run->add_option("--replay", args->replay, "feed the fingers from a recorded session log instead of their devices")
      ->check(non_empty());
  run->add_option("--log-every", args->log_every, "write every Nth tick to forces.csv (default 1)")->check(CLI::Range(1, 1000000));
  run->add_option("--side", args->side, "the built-in demo's hand (default left, as the paper's operator)")
      ->check(CLI::IsMember({"left", "right"}));
  run->add_flag("--json", args->json, "print the summary as JSON");
  add_allow_outside_paths(*run, args->load.allow_outside_paths);
  run->add_flag("--frames,!--no-frames", args->pictures.frames,
                "PNG frames at the scene's frame rate in DIR/frames/, DIR/video.mp4 (with ffmpeg) and DIR/contact_sheet.png "
                "(default on; --no-frames for none)");
  run->add_flag("--plots,!--no-plots", args->pictures.plots, "per-finger plots in DIR/plots/ with gnuplot (default on)");
  run->add_option("--size", args->size, "frame size WIDTHxHEIGHT in pixels (default 640x480)")->check(non_empty());
  run->add_flag("--markers", args->pictures.markers, "draw device points, proxies and force arrows in the frames");
  run->add_option("--gltf", args->pictures.gltf, "write the run as an animated glTF 2.0 file (.glb or .gltf)")->check(non_empty());
  run->add_option("--view", args->pictures.view_port,
                  "serve the live view on http://127.0.0.1:PORT/ (default 8080; 0: any free port); offline runs then go at "
                  "real-time pace")
      ->check(non_empty())
      ->check(port_number())
      ->expected(0, 1)
      ->default_str("8080");
  run->callback([args] { run_command(*args); });
}

}  // namespace graspsim::cli
