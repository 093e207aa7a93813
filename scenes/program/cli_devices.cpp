// graspsim devices ...: the haptic devices' command line (issue 5).
//   graspsim devices [--json] [--option KEY=VALUE]...      backends and what is connected
//   graspsim devices probe NAME [--seconds S] [--home] [--record LOG] [--json] [--option K=V]...
//                                                          read a device: its rate and range
//   graspsim devices csv LOG [--out FILE]                  a session log as CSV
//   graspsim devices calibrate NAME --out FILE [--offline] [--home] [--option K=V]...
//                                                          gravity compensation (Formaglio 2008)
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "haptics/file_io.hpp"
#include "haptics/gravity.hpp"
#include "haptics/loop.hpp"
#include "haptics/numbers.hpp"
#include "haptics/recorder.hpp"
#include "haptics/registry.hpp"
#include "haptics/session_log.hpp"
#include "scenes/program/cli.hpp"
#include "scenes/program/program_registry.hpp"

namespace graspsim::cli {
namespace {

using haptics::DeviceOptions;

struct DevicesArgs {
  bool json = false;
  std::vector<std::string> options;
  std::string name;
  double seconds = 2.0;
  bool home = false;
  std::string record;  // session log path, or empty
  std::string log;     // csv: the log to export
  std::string out;     // csv: the output file, or empty for stdout; calibrate: the model
  std::string gravity; // probe: a calibration to apply
  bool offline = false;
};

DeviceOptions parse_options(const std::vector<std::string>& raw);

std::unique_ptr<haptics::Device> open_device(const DevicesArgs& args) {
  const haptics::Registry registry = scenes::program_registry();
  try {
    const DeviceOptions options = parse_options(args.options);
    // create() refuses a key the device's backend does not know
    std::unique_ptr<haptics::Device> device = registry.create(args.name, options);
    device->open();
    if (args.home) device->home();
    return device;
  } catch (const haptics::DeviceError& e) {
    throw CliError(e.what());
  } catch (const std::invalid_argument& e) {  // a malformed device name
    throw CliError(e.what());
  }
}

DeviceOptions parse_options(const std::vector<std::string>& raw) {
  DeviceOptions out;
  for (const std::string& kv : raw) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw CliError("--option '" + kv + "' is not KEY=VALUE (e.g. --option file=session.gslog)");
    out[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  return out;
}

void list_devices(const DevicesArgs& args) {
  const haptics::Registry registry = scenes::program_registry();
  const DeviceOptions options = parse_options(args.options);
  // the options go to every backend's enumeration: warn about a key that none declares
  for (const auto& [key, value] : options) {
    bool known = false;
    std::string keys;
    for (const haptics::Backend& b : registry.backends())
      for (const haptics::OptionInfo& o : b.options) {
        known = known || o.key == key;
        keys += (keys.empty() ? "" : ", ") + b.name + ":" + o.key;
      }
    if (!known)
      std::fprintf(stderr, "graspsim: warning: --option %s: no backend has this option; known: %s\n", key.c_str(),
                   keys.c_str());
  }
  nlohmann::json backends = nlohmann::json::array();
  nlohmann::json devices = nlohmann::json::array();
  for (const haptics::Backend& b : registry.backends()) {
    nlohmann::json entry{{"name", b.name}, {"description", b.description}, {"available", true}};
    try {
      for (const haptics::DeviceInfo& d : b.enumerate(options))
        devices.push_back({{"name", d.name}, {"backend", d.backend}, {"description", d.description}});
    } catch (const std::exception& e) {
      entry["available"] = false;
      entry["error"] = e.what();
    }
    backends.push_back(entry);
  }
  if (args.json) {
    std::cout << nlohmann::json{{"backends", backends}, {"devices", devices}}.dump(2) << "\n";
    return;
  }
  std::cout << "backends:\n";
  for (const auto& b : backends) {
    std::printf("  %-11s %-12s %s\n", b["name"].get<std::string>().c_str(),
                b["available"].get<bool>() ? "available" : "unavailable",
                b["available"].get<bool>() ? b["description"].get<std::string>().c_str()
                                           : b["error"].get<std::string>().c_str());
  }
  std::cout << "devices:\n";
  if (devices.empty()) std::cout << "  (none)\n";
  for (const auto& d : devices)
    std::printf("  %-14s %s\n", d["name"].get<std::string>().c_str(),
                d["description"].get<std::string>().c_str());
}

haptics::GravityModel read_gravity(const std::string& path) {
  try {
    return haptics::GravityModel::from_file(path);
  } catch (const std::invalid_argument& e) {
    throw CliError(std::string(e.what()) + " (make one with `graspsim devices calibrate`)");
  }
}

// What a probe saw, gathered in the tick (no allocation there).
struct ProbeTally {
  std::uint64_t fresh_samples = 0;  // ticks whose sample had a new sequence number
  std::uint64_t last_sequence = std::numeric_limits<std::uint64_t>::max();
  glm::dvec3 min_m{INFINITY, INFINITY, INFINITY}, max_m{-INFINITY, -INFINITY, -INFINITY};
  glm::dvec3 min_rad{INFINITY, INFINITY, INFINITY}, max_rad{-INFINITY, -INFINITY, -INFINITY};
  std::uint32_t buttons_seen = 0;
  haptics::DeviceStatus status = haptics::DeviceStatus::not_open;
};

nlohmann::json json_vec(const glm::dvec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

void probe_device(const DevicesArgs& args) {
  // under half a period the tick count rounds to 0, which the loop would take as "until stopped"
  if (!(std::isfinite(args.seconds) && args.seconds >= 0.001 && args.seconds <= 3600.0))
    throw CliError("--seconds " + haptics::format_number(args.seconds) +
                   " is out of range: give 0.001 (one tick) to 3600 s");
  std::unique_ptr<haptics::Device> device = open_device(args);
  haptics::LoopConfig config;
  config.print_warnings = false;  // reported below, once
  // the probe only ever commands zero force: a scheduling hiccup of a shared machine need not
  // end it (a real session keeps the 5 ms default)
  config.safety.watchdog_timeout_s = 0.5;
  haptics::HapticLoop loop({device.get()}, config);
  if (!args.gravity.empty()) loop.set_gravity_compensation(0, read_gravity(args.gravity));
  std::unique_ptr<haptics::SessionRecorder> recorder;
  if (!args.record.empty()) {
    try {
      haptics::Device* const devices[] = {device.get()};
      recorder = std::make_unique<haptics::SessionRecorder>(args.record,
                                                            haptics::make_session_header(devices, config.period_s));
    } catch (const std::invalid_argument& e) {
      throw CliError(e.what());
    }
    loop.set_recorder(recorder.get());
  }
  ProbeTally tally;
  const haptics::LoopReport report =
      loop.run_for(args.seconds, [&tally](const haptics::TickInput& in, std::span<haptics::DeviceCommand>) {
        const haptics::DeviceSample& s = in.samples[0];
        tally.status = s.status;
        if (s.sequence == tally.last_sequence) return;
        tally.last_sequence = s.sequence;
        ++tally.fresh_samples;
        for (int a = 0; a < 3; ++a) {
          tally.min_m[a] = std::min(tally.min_m[a], s.position_m[a]);
          tally.max_m[a] = std::max(tally.max_m[a], s.position_m[a]);
          tally.min_rad[a] = std::min(tally.min_rad[a], s.rotation_rad[a]);
          tally.max_rad[a] = std::max(tally.max_rad[a], s.rotation_rad[a]);
        }
        tally.buttons_seen |= s.buttons;
      });
  device->close();
  if (recorder) recorder->close();
  const haptics::LoopStats& st = report.stats;
  // fresh samples per second over the same span as the loop's rate (first to last tick)
  const double sample_rate_hz =
      st.elapsed_s > 0.0 && tally.fresh_samples > 1 ? static_cast<double>(tally.fresh_samples - 1) / st.elapsed_s : 0.0;
  if (args.json) {
    nlohmann::json j{{"device", args.name},
                     {"seconds", args.seconds},
                     {"stop", std::string(haptics::to_string(report.reason))},
                     {"message", report.message},
                     {"ticks", report.ticks},
                     {"loop_rate_hz", st.rate_hz()},
                     {"sample_rate_hz", sample_rate_hz},
                     {"jitter_p99_s", st.latency_quantile_s(0.99)},
                     {"jitter_worst_s", st.worst_latency_s},
                     {"missed_deadlines", st.missed_deadlines},
                     {"status", std::string(haptics::to_string(tally.status))},
                     {"buttons_seen", tally.buttons_seen},
                     {"realtime_warning", report.realtime.warning}};
    if (tally.fresh_samples > 0) {
      j["position_min_m"] = json_vec(tally.min_m);
      j["position_max_m"] = json_vec(tally.max_m);
      j["rotation_min_rad"] = json_vec(tally.min_rad);
      j["rotation_max_rad"] = json_vec(tally.max_rad);
    }
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%s: %.1f samples/s over %.2f s (loop %.1f Hz, %llu ticks, jitter p99 %.0f us, worst %.0f us, "
                "%llu missed deadlines)\n",
                args.name.c_str(), sample_rate_hz, st.elapsed_s, st.rate_hz(),
                static_cast<unsigned long long>(report.ticks), st.latency_quantile_s(0.99) * 1e6,
                st.worst_latency_s * 1e6, static_cast<unsigned long long>(st.missed_deadlines));
    if (tally.fresh_samples > 0) {
      const char* axes = "xyz";
      for (int a = 0; a < 3; ++a)
        std::printf("  %c [%+.4f, %+.4f] m\n", axes[a], tally.min_m[a], tally.max_m[a]);
      if (tally.min_rad != glm::dvec3{0, 0, 0} || tally.max_rad != glm::dvec3{0, 0, 0})
        for (int a = 0; a < 3; ++a)
          std::printf("  r%c [%+.4f, %+.4f] rad\n", axes[a], tally.min_rad[a], tally.max_rad[a]);
    }
    std::printf("  buttons seen 0x%x, status %s\n", tally.buttons_seen,
                std::string(haptics::to_string(tally.status)).c_str());
    if (!report.realtime.warning.empty())
      std::fprintf(stderr, "graspsim: warning: %s\n", report.realtime.warning.c_str());
  }
  if (report.reason != haptics::StopReason::requested) throw CliError(args.name + ": " + report.message);
}

void export_csv(const DevicesArgs& args) {
  // `--out` onto the log itself (by any spelling or hard link) replaced the log with its CSV
  refuse_outputs_onto_inputs({{"--out", args.out}}, {{"the session log", args.log}});
  haptics::SessionLog log;
  try {
    log = haptics::read_session_log(args.log);
  } catch (const std::invalid_argument& e) {
    throw CliError(e.what());
  }
  if (log.trailing_bytes > 0)
    std::fprintf(stderr, "graspsim: warning: %s: %zu bytes after tick %zu are a torn record (the run was "
                 "killed?); exported up to there\n",
                 args.log.c_str(), log.trailing_bytes, log.ticks());
  try {
    haptics::OutputFile out =
        args.out.empty() ? haptics::OutputFile::standard_output() : haptics::OutputFile::create(args.out, "CSV file");
    haptics::write_session_csv(log, [&out](std::string_view piece) { out.write(piece); });
    out.close();
  } catch (const std::runtime_error& e) {
    throw CliError(std::string(e.what()) + "; check the folder exists, is writable and has space");
  }
}

// Holds the handle at a grid of workspace points, fits the gravity model, saves it. Offline
// runs (virtual devices only: their time is their own) go as fast as the machine allows.
void calibrate_device(const DevicesArgs& args) {
  if (args.offline) {
    const std::string backend = haptics::parse_device_name(args.name).backend;
    if (backend != "scripted" && backend != "operator" && backend != "replay")
      throw CliError(args.name + ": --offline is for virtual devices (scripted, operator, replay); a real "
                     "device runs on the 1 kHz clock, drop --offline");
  }
  // the output is created first: a folder that is not there fails now, not after the run
  std::optional<haptics::OutputFile> out;
  try {
    out.emplace(haptics::OutputFile::create(args.out, "gravity calibration"));
  } catch (const std::runtime_error& e) {
    throw CliError(std::string(e.what()) + "; check the folder exists and is writable");
  }
  std::unique_ptr<haptics::Device> device = open_device(args);
  haptics::LoopConfig config;
  haptics::HapticLoop loop({device.get()}, config);
  const haptics::GravityCalibrationConfig cal_config;
  std::unique_ptr<haptics::GravityCalibration> cal;
  try {
    cal = std::make_unique<haptics::GravityCalibration>(cal_config, device->limits(), config.period_s);
  } catch (const std::invalid_argument& e) {
    throw CliError(args.name + ": " + e.what());
  }
  const double per_point_s = cal_config.move_s + cal_config.settle_s + cal_config.average_s;
  const auto ticks = static_cast<std::uint64_t>(
      std::ceil((static_cast<double>(cal->points().size()) * per_point_s + config.safety.ramp_in_s) / config.period_s));
  haptics::GravityCalibration& c = *cal;
  const auto tick = [&c, &loop](const haptics::TickInput& in, std::span<haptics::DeviceCommand> out) {
    out[0] = c.tick(in.samples[0]);
    if (c.done()) loop.request_stop();
  };
  if (!args.offline)
    std::fprintf(stderr, "graspsim: calibrating %s: %zu points, about %.0f s; let go of the handle\n",
                 args.name.c_str(), cal->points().size(), static_cast<double>(ticks) * config.period_s);
  const haptics::LoopReport report = args.offline ? loop.run_offline(ticks, tick) : loop.run_for(static_cast<double>(ticks) * config.period_s, tick);
  device->close();
  if (!cal->done())
    throw CliError(args.name + ": calibration stopped after " + std::to_string(cal->points_done()) + " of " +
                   std::to_string(cal->points().size()) + " points: " + report.message);
  haptics::GravityModel model;
  try {
    model = cal->model();
  } catch (const std::invalid_argument& e) {
    throw CliError(args.name + ": " + e.what());
  }
  try {
    out->write(model.to_text());
    out->close();
  } catch (const std::runtime_error& e) {
    throw CliError(std::string(e.what()) + "; check the folder exists, is writable and has space");
  }
  const glm::dvec3 centre = model.force(device->limits().workspace_center_m);
  std::printf("%s: %zu points, fit residual %.3g N rms; holding force at the workspace centre (%+.4f, %+.4f, "
              "%+.4f) N; saved to %s\n",
              args.name.c_str(), cal->points_done(), model.residual_rms_n(), centre[0], centre[1], centre[2],
              args.out.c_str());
}

}  // namespace

void add_devices_commands(CLI::App& app) {
  auto args = std::make_shared<DevicesArgs>();
  CLI::App* devices = app.add_subcommand(
      "devices", "haptic devices: list the backends and what is connected, or probe one");
  devices->add_flag("--json", args->json, "print JSON");
  devices->add_option("--option", args->options,
                      "backend option KEY=VALUE, e.g. file=session.gslog (replay), "
                      "firmware=PATH (falcon), trajectory=press (scripted); repeatable");
  CLI::App* probe = devices->add_subcommand("probe", "read a device for a while: its sample rate and range");
  probe->add_option("name", args->name, "device name, e.g. falcon:0, scripted:0 (see `graspsim devices`)")
      ->required();
  probe->add_option("--seconds", args->seconds, "how long to read (default 2)");
  probe->add_flag("--home", args->home, "home the device first (the Falcon needs the handle moved out and in)");
  probe->add_flag("--json", args->json, "print JSON");
  probe->add_option("--option", args->options, "backend option KEY=VALUE; repeatable");
  probe->add_option("--record", args->record, "record the probe as a session log (replay it with replay:0)");
  probe->add_option("--gravity", args->gravity, "apply this gravity calibration (from `devices calibrate`)");
  probe->callback([args] { probe_device(*args); });
  CLI::App* csv = devices->add_subcommand("csv", "export a session log as CSV, one row per tick and device");
  csv->add_option("log", args->log, "the session log (.gslog)")->required();
  csv->add_option("--out", args->out, "write to this file instead of standard output");
  csv->callback([args] { export_csv(*args); });
  CLI::App* calibrate = devices->add_subcommand(
      "calibrate", "gravity compensation: hold the handle at workspace points, fit, save (Formaglio et al. 2008)");
  calibrate->add_option("name", args->name, "device name, e.g. falcon:0")->required();
  calibrate->add_option("--out", args->out, "where to save the calibration")->required();
  calibrate->add_flag("--offline", args->offline, "as fast as possible (virtual devices only)");
  calibrate->add_flag("--home", args->home, "home the device first");
  calibrate->add_option("--option", args->options, "backend option KEY=VALUE; repeatable");
  calibrate->callback([args] { calibrate_device(*args); });
  devices->callback([args, probe, csv, calibrate] {
    if (!probe->parsed() && !csv->parsed() && !calibrate->parsed()) list_devices(*args);
  });
}

}  // namespace graspsim::cli
