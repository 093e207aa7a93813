// graspsim hand evaluate --tracked FILE and hand make-tracking (issue 25): the fingertip error
// of the synergy hand against a recorded tracked hand, and the example recording's generator.
#include "scenes/program/cli_hand_tracked.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <sstream>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

#include "avatar/evaluation.hpp"
#include "haptics/file_io.hpp"
#include "haptics/tracked_hand.hpp"
#include "scenes/program/cli.hpp"
#include "scenes/render/process.hpp"

namespace graspsim::cli {
namespace {

using avatar::Finger;
using nlohmann::json;

constexpr const char* kFingerColumns[] = {"thumb", "index", "middle", "ring", "little"};

avatar::TrackedJoints to_avatar(const haptics::TrackedHandFrame& f) {
  avatar::TrackedJoints j;
  for (std::size_t k = 0; k < f.joints.size(); ++k) {
    j.pose[k] = {f.joints[k].position_m, f.joints[k].orientation};
    j.radius_m[k] = f.joints[k].radius_m;
  }
  return j;
}

haptics::TrackedHandFrame to_haptics(double t, const avatar::TrackedJoints& j) {
  haptics::TrackedHandFrame f;
  f.time_s = t;
  for (std::size_t k = 0; k < f.joints.size(); ++k) f.joints[k] = {j.pose[k].position_m, j.pose[k].orientation, j.radius_m[k]};
  return f;
}

// The plot script takes its paths as arguments, as hand evaluate's does.
constexpr const char* kPlotScript =
    "# graspsim hand evaluate --tracked: gnuplot -c hand_evaluate_tracked.gp OUTPUT.png hand_evaluate_tracked.dat\n"
    "set terminal pngcairo size 900,600\nset output ARG1\n"
    "set title 'Fingertip error against the tracked hand vs number of synergies (median over frames)'\n"
    "set xlabel 'synergies n_z'\nset ylabel 'fingertip error (mm)'\nset logscale y\nset grid\nset xtics 1\n"
    "set key outside right\nset yrange [0.01:*]\n"
    "plot for [f=0:4] ARG2 using 1:(column(2+f)) with linespoints lt f+1 title word('thumb index middle ring little', f+1).' projection', "
    "for [f=0:4] '' using 1:(column(12+f)) with linespoints lt f+1 dashtype 2 title word('thumb index middle ring little', f+1).' controller'\n";

std::string dat_table(const avatar::TrackedEvaluation& e) {
  std::ostringstream t;
  t << "# synergies projection_median_mm[thumb index middle ring little] projection_max_mm[5] "
       "controller_median_mm[5] controller_max_mm[5]\n";
  for (const auto& r : e.rows) {
    t << r.synergy_count;
    for (const auto* a : {&r.projection.median_m, &r.projection.max_m, &r.controller.median_m, &r.controller.max_m})
      for (double v : *a) t << ' ' << v * 1e3;
    t << '\n';
  }
  return t.str();
}

void print_errors(const char* label, const avatar::FingerErrors& e) {
  std::printf("%-12s", label);
  for (std::size_t f = 0; f < 5; ++f) std::printf(" %7.3f %7.3f", e.median_m[f] * 1e3, e.max_m[f] * 1e3);
  std::printf("\n");
}

void print_table(const char* title, const avatar::TrackedEvaluation& e, bool controller) {
  std::printf("%s\n%-12s", title, "n_z");
  for (const char* f : kFingerColumns) std::printf(" %15s", (std::string(f) + " med/max").c_str());
  std::printf("\n");
  for (const auto& r : e.rows) print_errors(std::to_string(r.synergy_count).c_str(), controller ? r.controller : r.projection);
}

json errors_json(const avatar::FingerErrors& e) {
  json out = json::object();
  for (std::size_t f = 0; f < 5; ++f) out[kFingerColumns[f]] = {{"median_m", e.median_m[f]}, {"max_m", e.max_m[f]}};
  return out;
}

}  // namespace

void run_evaluate_tracked(const TrackedEvaluateOptions& o, const avatar::SynergyData& data) {
  if (o.ticks_per_frame < 1 || o.ticks_per_frame > 10000) throw CliError("--ticks must be 1 to 10000 per tracked frame");
  haptics::TrackedHandRecording rec;
  try {
    rec = haptics::read_tracked_hand_file(o.file);
  } catch (const std::invalid_argument& e) {
    throw CliError(std::string("--tracked: ") + e.what());
  }
  if (rec.side && *rec.side != o.side)
    throw CliError("--tracked: " + o.file + " records a " + *rec.side + " hand but --side is " + o.side + ": give --side " + *rec.side);
  std::string dat;
  if (!o.out_dir.empty()) {
    try {
      haptics::prepare_output_dir(o.out_dir, "--out");
    } catch (const std::runtime_error& e) {
      throw CliError(e.what());
    }
    dat = (std::filesystem::path(o.out_dir) / "hand_evaluate_tracked.dat").string();
  }
  std::vector<avatar::TrackedJoints> frames;
  for (const auto& f : rec.frames) frames.push_back(to_avatar(f));
  const avatar::TrackedEvaluation e =
      avatar::evaluate_tracked_hand(o.side == "left" ? avatar::Side::left : avatar::Side::right, data, frames, o.ticks_per_frame);
  if (o.json) {
    json rows = json::array();
    for (const auto& r : e.rows)
      rows.push_back({{"synergies", r.synergy_count}, {"projection", errors_json(r.projection)}, {"controller", errors_json(r.controller)}});
    const json out = {{"file", o.file}, {"side", o.side}, {"frames", frames.size()}, {"ticks_per_frame", o.ticks_per_frame},
                      {"measured", errors_json(e.measured)}, {"rows", rows}};
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("graspsim hand evaluate --tracked %s: %s hand, %zu frames over %.3f s; fingertip error against the tracked "
                "tips, median and max over the frames (mm)\n",
                o.file.c_str(), o.side.c_str(), frames.size(), rec.frames.back().time_s - rec.frames.front().time_s);
    print_errors("measured q", e.measured);
    print_table("projection: q_m + S z, z = S^+ (q - q_m) (joint-space least squares, ranges not applied)", e, false);
    const std::string title = "controller: update() pulled by the five tracked tips, " + std::to_string(o.ticks_per_frame) +
                              " ticks per frame from the previous frame (fingertip-space least squares, ranges applied)";
    print_table(title.c_str(), e, true);
  }
  std::fflush(stdout);
  if (o.out_dir.empty()) return;
  const std::string gp = (std::filesystem::path(o.out_dir) / "hand_evaluate_tracked.gp").string();
  const std::string png = (std::filesystem::path(o.out_dir) / "hand_evaluate_tracked.png").string();
  try {
    if (write_and_plot(dat, dat_table(e), gp, kPlotScript, png, "--out")) std::fprintf(stderr, "graspsim: wrote %s\n", png.c_str());
  } catch (const std::runtime_error& err) {
    throw CliError(err.what());
  }
}

namespace {

struct MakeTrackingOptions {
  std::string out;
  std::string side = "right";
  double noise_mm = 0.3;
  std::uint64_t seed = 25;
  int digits = 7;
};

// The minimum-jerk fraction (Flash & Hogan 1985) of [t0, t1] at t.
double smooth(double t, double t0, double t1) {
  const double u = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
  return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
}

// Uniform in [-1, 1) from the generator's raw bits: std::mt19937_64 is specified bit for bit,
// the standard distributions are not, so the file is the same with every standard library.
double unit_noise(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-52 - 1.0; }

void run_make_tracking(const MakeTrackingOptions& o, const avatar::SynergyData& data) {
  if (o.out.empty()) throw CliError("--out FILE.csv is needed");
  if (!(o.noise_mm >= 0.0 && o.noise_mm <= 10.0)) throw CliError("--noise-mm must be 0 to 10");
  if (o.digits < 6 || o.digits > 17) throw CliError("--digits must be 6 to 17");
  const avatar::Side side = o.side == "left" ? avatar::Side::left : avatar::Side::right;
  const avatar::HandModel model = avatar::build_hand_model(side, 1, data);
  // a grasp closing: every joint from the mean posture 60 % of the way to its upper bound (the
  // closing direction of flexion), abduction too, between 0.2 s and 1.4 s
  avatar::JointVector closed = model.mean_rad + 0.6 * (model.limits.upper_rad - model.mean_rad);
  // the wrist: palm down in an OpenXR space (Y up, -Z forward), moving 6 cm right, 3 cm up and
  // 2 cm forward and turning 35 deg about the forearm over the 2 s
  const glm::dquat palm_down = glm::quat_cast(glm::dmat3(glm::dvec3(1, 0, 0), glm::dvec3(0, 0, -1), glm::dvec3(0, 1, 0)));
  const glm::dvec3 p0(0.15, 1.0, -0.3), travel(0.06, 0.03, -0.02);
  std::mt19937_64 rng(o.seed);
  haptics::TrackedHandRecording rec;
  rec.side = o.side;
  for (int i = 0; i <= 60; ++i) {
    const double t = i / 30.0;
    const double grip = smooth(t, 0.2, 1.4), move = smooth(t, 0.0, 2.0);
    const avatar::JointVector q = model.mean_rad + grip * (closed - model.mean_rad);
    const avatar::Pose palm{p0 + move * travel, glm::angleAxis(0.6108652381980153 * move, palm_down * glm::dvec3(0, 1, 0)) * palm_down};
    avatar::TrackedJoints j = avatar::tracked_joints_of_posture(model, palm, q);
    for (auto& pose : j.pose)
      for (int a = 0; a < 3; ++a) pose.position_m[a] += o.noise_mm * 1e-3 * unit_noise(rng);
    rec.frames.push_back(to_haptics(t, j));
  }
  try {
    haptics::write_whole_file(o.out, haptics::tracked_hand_csv(rec, o.digits), "--out");
  } catch (const std::runtime_error& e) {
    throw CliError(e.what());
  }
  std::fprintf(stderr, "graspsim: wrote %s (%zu frames)\n", o.out.c_str(), rec.frames.size());
}

}  // namespace

void add_make_tracking_command(CLI::App& hand, std::function<avatar::SynergyData()> data) {
  auto o = std::make_shared<MakeTrackingOptions>();
  CLI::App* m = hand.add_subcommand("make-tracking",
                                    "write a tracked-hand recording (OpenXR joints, CSV) of the avatar's own hand: a grasp "
                                    "closing and a wrist motion, 2 s at 30 Hz, with seeded noise");
  m->add_option("--out", o->out, "the .csv file to write")->required();
  m->add_option("--side", o->side, "right or left")->check(CLI::IsMember({"right", "left"}));
  m->add_option("--noise-mm", o->noise_mm, "uniform noise on every joint position, +- mm per axis (default 0.3)");
  m->add_option("--seed", o->seed, "noise seed (default 25)");
  m->add_option("--digits", o->digits, "significant digits of the numbers written (default 7)");
  m->callback([o, data] { run_make_tracking(*o, data()); });
}

}  // namespace graspsim::cli
