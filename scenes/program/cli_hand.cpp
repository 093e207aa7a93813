// graspsim hand pose | track | evaluate: the avatar's command line (issue 2). The JSON field
// names are a contract other tools read.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "avatar/evaluation.hpp"
#include "haptics/file_io.hpp"
#include "haptics/numbers.hpp"
#include "scenes/program/cli.hpp"
#include "scenes/program/cli_hand_tracked.hpp"
#include "scenes/render/process.hpp"

namespace graspsim::cli {
namespace {

using avatar::Finger;
using avatar::Side;
using Vec3 = glm::dvec3;
using nlohmann::json;

std::string synergy_csv() { return data_dir() + "/hand/santello_synergies.csv"; }

avatar::SynergyData synergy_data() {
  const std::string path = synergy_csv();
  return avatar::parse_synergy_csv(haptics::read_regular_file(path, avatar::kMaxSynergyCsvBytes, "synergy file"), path);
}

// Comma-separated finite numbers; `count` < 0 accepts any number of them.
std::vector<double> parse_numbers(const std::string& text, const std::string& option, int count, const char* example) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    const haptics::ParsedNumber n = haptics::parse_number(cell);
    if (n.status == haptics::NumberStatus::out_of_range)
      throw CliError(option + ": '" + cell + "' is out of range: use 0 or a magnitude from 2.2e-308 to 1.8e308 (e.g. " +
                     option + " " + example + ")");
    if (n.status != haptics::NumberStatus::ok)
      throw CliError(option + ": '" + cell + "' is not a finite number (e.g. " + option + " " + example + ")");
    values.push_back(n.value);
  }
  if (!text.empty() && text.back() == ',') throw CliError(option + ": trailing comma (e.g. " + option + " " + example + ")");
  if (count >= 0 && static_cast<int>(values.size()) != count)
    throw CliError(option + ": expected " + std::to_string(count) + " values, got " + std::to_string(values.size()) +
                   " (e.g. " + option + " " + example + ")");
  return values;
}

Vec3 parse_point(const std::string& text, const std::string& option) {
  const auto v = parse_numbers(text, option, 3, "0.01,0.09,-0.05 in metres");
  return {v[0], v[1], v[2]};
}

Side parse_side(const std::string& s) { return s == "left" ? Side::left : Side::right; }

avatar::HandModel load_model(const std::string& side, int synergies) {
  if (synergies < 1 || synergies > avatar::kMaxSynergies)
    throw CliError("--synergies " + std::to_string(synergies) + " is out of range: use 1 to 15");
  try {
    return avatar::build_hand_model(parse_side(side), synergies, synergy_data());
  } catch (const std::invalid_argument& e) {
    throw CliError(e.what());
  }
}

json vec(const Vec3& v) { return json::array({v.x, v.y, v.z}); }

json joint_vector(const avatar::JointVector& q) {
  json a = json::array();
  for (int j = 0; j < avatar::kJointCount; ++j) a.push_back(q[j]);
  return a;
}

json synergy_vector(const avatar::SynergyVector& z) {
  json a = json::array();
  for (int i = 0; i < z.size(); ++i) a.push_back(z[i]);
  return a;
}

json pose_json(const avatar::HandModel& m, const avatar::SynergyVector& z, const avatar::JointVector& q,
               const std::vector<std::string>& clamped) {
  json bones, tips, joints;
  for (Finger f : avatar::kAllFingers) {
    const std::string name(avatar::finger_name(f));
    const auto& b = m.skeleton.bones[static_cast<std::size_t>(avatar::finger_index(f))];
    json jb = {{"mc", b.mc_m}, {"pp", b.pp_m}};
    if (f != Finger::thumb) jb["mp"] = b.mp_m;
    jb["dp"] = b.dp_m;
    bones[name] = jb;
    tips[name] = vec(avatar::fingertip(m, f, q));
    const auto jp = avatar::joint_positions(m.skeleton, f, avatar::finger_joints(q, f));
    if (f == Finger::thumb) joints[name] = {{"tm", vec(jp[0])}, {"mcp", vec(jp[1])}, {"ip", vec(jp[2])}};
    else joints[name] = {{"mcp", vec(jp[0])}, {"pip", vec(jp[1])}, {"dip", vec(jp[2])}};
  }
  return {{"side", avatar::side_name(m.side)}, {"synergies", m.synergy_count}, {"z", synergy_vector(z)},
          {"q_rad", joint_vector(q)},        {"bones_m", bones},            {"fingertips_m", tips},
          {"joints_m", joints},              {"clamped_joints", clamped}};
}

struct PoseOptions {
  std::string side = "right";
  int synergies = 2;
  std::string z;
  bool json = false;
};

void run_pose(const PoseOptions& o) {
  const avatar::HandModel m = load_model(o.side, o.synergies);
  avatar::SynergyVector z = avatar::SynergyVector::Zero(o.synergies);
  if (!o.z.empty()) {
    const auto v = parse_numbers(o.z, "--z", o.synergies, "0.5,-0.2 (one value per synergy)");
    for (int i = 0; i < o.synergies; ++i) z[i] = v[static_cast<std::size_t>(i)];
  }
  avatar::JointVector q = avatar::synergy_posture(m, z);
  std::vector<std::string> clamped;
  for (int j = 0; j < avatar::kJointCount; ++j)
    if (q[j] < m.limits.lower_rad[j] || q[j] > m.limits.upper_rad[j]) clamped.emplace_back(avatar::joint_name(j));
  avatar::clamp_to_limits(m, q);
  const json out = pose_json(m, z, q, clamped);
  if (o.json) {
    std::printf("%s\n", out.dump(2).c_str());
    return;
  }
  std::printf("%s hand, %d synergies\n%-16s %9s %9s %9s\n", o.side.c_str(), o.synergies, "joint", "q_deg", "min_deg", "max_deg");
  for (int j = 0; j < avatar::kJointCount; ++j)
    std::printf("%-16s %9.2f %9.2f %9.2f\n", std::string(avatar::joint_name(j)).c_str(), q[j] * 180 / M_PI,
                m.limits.lower_rad[j] * 180 / M_PI, m.limits.upper_rad[j] * 180 / M_PI);
  for (Finger f : avatar::kAllFingers) {
    const Vec3 t = avatar::fingertip(m, f, q);
    std::printf("%-6s tip %8.4f %8.4f %8.4f m\n", std::string(avatar::finger_name(f)).c_str(), t.x, t.y, t.z);
  }
  std::printf("clamped joints: %zu\n", clamped.size());
}

struct TrackOptions {
  std::string side = "right";
  int synergies = 2;
  std::string thumb, index;
  int ticks = 500;
  double wrist_gain = 0.0;
  bool json = false;
};

void run_track(const TrackOptions& o) {
  const avatar::HandModel base = load_model(o.side, o.synergies);
  const Vec3 thumb = parse_point(o.thumb, "--thumb");
  const Vec3 index = parse_point(o.index, "--index");
  if (o.ticks < 1 || o.ticks > 10'000'000) throw CliError("--ticks " + std::to_string(o.ticks) + " is out of range: use 1 to 10000000");
  // 1e-3 m per N per tick moves the wrist 1 mm a tick under a 1 N pull: beyond it the palm flies
  constexpr double max_wrist_gain = 1e-3;
  if (!(o.wrist_gain >= 0.0 && o.wrist_gain <= max_wrist_gain))
    throw CliError("--wrist-gain " + haptics::format_number(o.wrist_gain) + " is out of range: give 0 to " +
                   haptics::format_number(max_wrist_gain) + " m per N per tick (0 keeps the palm still)");
  avatar::HandModel m = base;
  m.gains.wrist_gain_m_per_n = o.wrist_gain;
  avatar::HandState s = avatar::mean_state(m);  // the palm frame at the world origin
  const double t0 = glm::length(avatar::world_fingertip(m, s, Finger::thumb) - thumb);
  const double i0 = glm::length(avatar::world_fingertip(m, s, Finger::index) - index);
  std::vector<std::array<double, 3>> table = {{0.0, t0, i0}};
  auto on_tick = [&](int k, const avatar::HandState& st) {
    const bool print = k == o.ticks || k == 1 || k == 2 || k == 5 || (k % 10 == 0 && (k <= 50 || k % 50 == 0) &&
                                                                       (k <= 200 || k % 100 == 0));
    if (print)
      table.push_back({static_cast<double>(k), glm::length(avatar::world_fingertip(m, st, Finger::thumb) - thumb),
                       glm::length(avatar::world_fingertip(m, st, Finger::index) - index)});
  };
  const avatar::TrackRun run = avatar::track_pinch(m, thumb, index, o.ticks, s, on_tick);
  if (o.json) {
    const json out = {{"side", o.side},
                      {"synergies", o.synergies},
                      {"ticks", o.ticks},
                      {"thumb_error_m", run.thumb_error_m},
                      {"index_error_m", run.index_error_m},
                      {"converged_tick", run.converged_tick < 0 ? json(nullptr) : json(run.converged_tick)},
                      {"max_limit_violation_rad", run.max_limit_violation_rad},
                      {"z", synergy_vector(s.z)},
                      {"q_rad", joint_vector(s.q)},
                      {"wrist_m", vec(avatar::wrist_pose(m, s).position_m)},
                      {"fingertips_m", {{"thumb", vec(avatar::world_fingertip(m, s, Finger::thumb))},
                                        {"index", vec(avatar::world_fingertip(m, s, Finger::index))}}}};
    std::printf("%s\n", out.dump(2).c_str());
    return;
  }
  std::printf("graspsim hand track: %s hand, %d synergies, %d ticks of 1 ms from the mean posture\n", o.side.c_str(),
              o.synergies, o.ticks);
  std::printf("%8s %16s %16s\n", "tick", "thumb_error_mm", "index_error_mm");
  for (const auto& r : table) std::printf("%8.0f %16.3f %16.3f\n", r[0], r[1] * 1e3, r[2] * 1e3);
  if (run.converged_tick > 0) std::printf("converged (both under 0.5 mm from then on) at tick %d\n", run.converged_tick);
  else std::printf("not converged to 0.5 mm (the targets may be out of reach for %d synergies)\n", o.synergies);
  std::printf("max joint range violation: %.3g rad\n", run.max_limit_violation_rad);
}

// targets x ticks: 30 controller runs each (15 synergy counts, with and without the ranges);
// 20 x 1000 take 14 s on one core here, so the limit is some 10 minutes
constexpr long long kMaxEvaluateTargetTicks = 1'000'000;

struct EvaluateOptions {
  std::string side = "right";
  int targets = 200;
  int ticks = 1000;
  std::string out_dir;
  bool json = false;
  std::string tracked;  // a tracked-hand recording: its fingertip errors instead of the pinch targets
  int ticks_per_frame = 300;
};

// The output folder is made (and shown writable) before the work, not after 15 s of it.
std::string prepare_out_dir(const std::string& dir) {
  try {
    haptics::prepare_output_dir(dir, "--out");
  } catch (const std::runtime_error& e) {
    throw CliError(e.what());
  }
  return (std::filesystem::path(dir) / "hand_evaluate.dat").string();
}

// The plot script takes its paths as arguments (gnuplot -c SCRIPT PNG DAT): no path is ever
// written into gnuplot's or a shell's syntax.
constexpr const char* kPlotScript =
    "# graspsim hand evaluate: gnuplot -c hand_evaluate.gp OUTPUT.png hand_evaluate.dat\n"
    "set terminal pngcairo size 900,600\nset output ARG1\n"
    "set title 'Residual pinch error after tracking vs number of synergies'\n"
    "set xlabel 'synergies n_z'\nset ylabel 'fingertip error (mm)'\nset logscale y\nset grid\nset xtics 1\n"
    "set key top right\n"
    "plot ARG2 using 1:2 with linespoints title 'mean', '' using 1:3 with linespoints title 'median', "
    "'' using 1:4 with linespoints title '95th percentile', "
    "'' using 1:6 with linespoints dashtype 2 title 'mean, no joint ranges', "
    "'' using 1:7 with linespoints dashtype 2 title 'median, no joint ranges'\n";

void write_plot(const std::string& dir, const std::string& dat, const std::vector<avatar::EvaluationRow>& rows) {
  namespace fs = std::filesystem;
  std::ostringstream table;
  table << "# synergies mean_mm median_mm p95_mm max_mm free_mean_mm free_median_mm\n";
  for (const auto& r : rows)
    table << r.synergy_count << ' ' << r.mean_error_m * 1e3 << ' ' << r.median_error_m * 1e3 << ' ' << r.p95_error_m * 1e3
          << ' ' << r.max_error_m * 1e3 << ' ' << r.free_mean_error_m * 1e3 << ' ' << r.free_median_error_m * 1e3 << '\n';
  const std::string gp = (fs::path(dir) / "hand_evaluate.gp").string();
  const std::string png = (fs::path(dir) / "hand_evaluate.png").string();
  try {
    if (!write_and_plot(dat, table.str(), gp, kPlotScript, png, "--out")) return;
  } catch (const std::runtime_error& e) {
    throw CliError(e.what());
  }
  std::fprintf(stderr, "graspsim: wrote %s\n", png.c_str());
}

void print_evaluation(const EvaluateOptions& o, const std::vector<avatar::EvaluationRow>& rows, std::uint64_t seed);

void run_evaluate(const EvaluateOptions& o) {
  if (!o.tracked.empty()) {
    load_model(o.side, 1);  // checks the data file
    run_evaluate_tracked({o.tracked, o.side, o.ticks_per_frame, o.out_dir, o.json}, synergy_data());
    return;
  }
  if (o.targets < 1 || o.targets > 100000) throw CliError("--targets must be 1 to 100000");
  if (o.ticks < 1 || o.ticks > 100000) throw CliError("--ticks must be 1 to 100000");
  // each target is tracked for --ticks ticks at every synergy count, with and without the joint
  // ranges: the work is the product, and both maxima together asked for days
  const long long work = static_cast<long long>(o.targets) * o.ticks;
  if (work > kMaxEvaluateTargetTicks) {
    throw CliError("--targets x --ticks is " + std::to_string(work) + ", more than the limit of " +
                   std::to_string(kMaxEvaluateTargetTicks) + " (the default 200 x 1000 takes about 2 minutes): fewer targets or ticks");
  }
  load_model(o.side, 1);  // checks the data file
  const std::string dat = o.out_dir.empty() ? std::string() : prepare_out_dir(o.out_dir);
  constexpr std::uint64_t kSeed = 20100627;  // fixed: the same targets on every run
  const bool terminal = ::isatty(STDERR_FILENO) == 1;
  const auto started = std::chrono::steady_clock::now();
  const auto elapsed_s = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); };
  // one line on a terminal, rewritten after each synergy count; none when piped
  const auto progress = [&](int done, int total) {
    std::fprintf(stderr, "\rgraspsim: hand evaluate: %d targets x %d ticks: n_z %d of %d done, %.1f s", o.targets,
                 o.ticks, done, total, elapsed_s());
    if (done == total) std::fputc('\n', stderr);
  };
  if (terminal) progress(0, avatar::kMaxSynergies);
  const auto rows = avatar::evaluate_synergy_counts(parse_side(o.side), synergy_data(), o.targets, o.ticks, kSeed,
                                                    terminal ? std::function<void(int, int)>(progress)
                                                             : std::function<void(int, int)>());
  if (o.json) {
    json table = json::array();
    for (const auto& r : rows)
      table.push_back({{"synergies", r.synergy_count},
                       {"mean_error_m", r.mean_error_m},
                       {"median_error_m", r.median_error_m},
                       {"p95_error_m", r.p95_error_m},
                       {"max_error_m", r.max_error_m},
                       {"mean_thumb_error_m", r.mean_thumb_error_m},
                       {"mean_index_error_m", r.mean_index_error_m},
                       {"converged_fraction", r.converged_fraction},
                       {"free_mean_error_m", r.free_mean_error_m},
                       {"free_median_error_m", r.free_median_error_m}});
    const json out = {{"side", o.side}, {"targets", o.targets}, {"ticks", o.ticks}, {"seed", kSeed}, {"rows", table}};
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    print_evaluation(o, rows, kSeed);
  }
  std::fflush(stdout);
  if (!o.out_dir.empty()) write_plot(o.out_dir, dat, rows);
}

void print_evaluation(const EvaluateOptions& o, const std::vector<avatar::EvaluationRow>& rows, std::uint64_t seed) {
  std::printf("graspsim hand evaluate: %s hand, %d pinch targets (tips of random full-hand postures within the ranges,"
              " seed %llu), %d ticks from the mean\n",
              o.side.c_str(), o.targets, static_cast<unsigned long long>(seed), o.ticks);
  std::printf("error = max(thumb, index) final fingertip error; free_ = the same run without joint ranges\n");
  std::printf("%4s %9s %9s %9s %9s %9s %9s %7s %11s %11s\n", "n_z", "mean_mm", "median_mm", "p95_mm", "max_mm", "thumb_mm",
              "index_mm", "<0.5mm", "free_mean", "free_median");
  for (const auto& r : rows)
    std::printf("%4d %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f %6.1f%% %11.3f %11.3f\n", r.synergy_count, r.mean_error_m * 1e3,
                r.median_error_m * 1e3, r.p95_error_m * 1e3, r.max_error_m * 1e3, r.mean_thumb_error_m * 1e3,
                r.mean_index_error_m * 1e3, r.converged_fraction * 100, r.free_mean_error_m * 1e3,
                r.free_median_error_m * 1e3);
}

}  // namespace

void add_hand_commands(CLI::App& app) {
  CLI::App* hand = app.add_subcommand("hand", "the synergy-driven hand avatar")->require_subcommand(1);
  const auto sides = CLI::IsMember({"right", "left"});

  auto pose = std::make_shared<PoseOptions>();
  CLI::App* p = hand->add_subcommand("pose", "the posture q_m + S z, its bones, joints and fingertips");
  p->add_option("--side", pose->side, "right or left")->check(sides);
  p->add_option("--synergies", pose->synergies, "number of synergies n_z (1..15)");
  p->add_option("--z", pose->z, "synergy values z1,z2,... (n_z of them; default zeros)");
  p->add_flag("--json", pose->json, "print JSON");
  p->callback([pose] { run_pose(*pose); });

  auto track = std::make_shared<TrackOptions>();
  CLI::App* t = hand->add_subcommand("track", "track fixed thumb and index targets (world = palm frame at the origin)");
  t->add_option("--side", track->side, "right or left")->check(sides);
  t->add_option("--synergies", track->synergies, "number of synergies n_z (1..15)");
  t->add_option("--thumb", track->thumb, "thumb target x,y,z (m)")->required();
  t->add_option("--index", track->index, "index target x,y,z (m)")->required();
  t->add_option("--ticks", track->ticks, "controller ticks of 1 ms (default 500)");
  t->add_option("--wrist-gain", track->wrist_gain, "k_w of eq. 5, m per N per tick (default 0: palm fixed)");
  t->add_flag("--json", track->json, "print JSON");
  t->callback([track] { run_track(*track); });

  auto eval = std::make_shared<EvaluateOptions>();
  CLI::App* e = hand->add_subcommand("evaluate", "residual pinch error against the number of synergies, n_z = 1..15");
  e->add_option("--side", eval->side, "right or left")->check(sides);
  CLI::Option* targets = e->add_option("--targets", eval->targets, "number of seeded pinch targets (default 200)");
  CLI::Option* ticks = e->add_option("--ticks", eval->ticks, "ticks per target (default 1000)");
  e->add_option("--out", eval->out_dir, "directory for hand_evaluate.dat and the gnuplot image hand_evaluate.png");
  e->add_flag("--json", eval->json, "print JSON");
  CLI::Option* tracked = e->add_option("--tracked", eval->tracked,
                "a tracked-hand recording (.csv/.json, OpenXR joints): fingertip errors per finger against it instead "
                "(table and hand_evaluate_tracked.png in --out)")->excludes(targets)->excludes(ticks);
  e->add_option("--ticks-per-frame", eval->ticks_per_frame, "with --tracked: controller ticks per recorded frame (default 300)")
      ->needs(tracked);
  e->callback([eval] { run_evaluate(*eval); });

  add_make_tracking_command(*hand, synergy_data);
}

}  // namespace graspsim::cli
