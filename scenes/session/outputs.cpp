// forces.csv and summary.json.
#include "scenes/session/outputs.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "haptics/file_io.hpp"
#include "scenes/format/quantities.hpp"
#include "scenes/session/grasp_columns.hpp"
#include "scenes/session/json_names.hpp"
#include "scenes/session/forces_csv.hpp"

namespace graspsim::scenes {
namespace {

constexpr std::size_t kFingerBlock = kFingerQuantities.size();

struct FingerStats {
  std::size_t contact_ticks = 0;
  double first_contact_s = -1.0;
  std::set<std::string> touched;
  std::size_t slip_events = 0;
  double max_normal_force_n = 0.0;
  double max_friction_ratio = 0.0;
};

FingerStats finger_stats(const SessionModel& model, const Recording& rec, std::size_t f) {
  FingerStats s;
  const std::size_t c = 1 + f * kFingerBlock;
  bool was_slipping = false;
  for (std::size_t r = 0; r < rec.rows(); ++r) {
    const bool touching = rec.at(r, c + finger_q::in_contact) != 0.0;
    const bool slipping = touching && rec.at(r, c + finger_q::slipping) != 0.0;
    if (touching) {
      if (s.contact_ticks++ == 0) s.first_contact_s = rec.at(r, 0);
      s.touched.insert(object_name(model, rec.at(r, c + finger_q::touching)));
      s.max_normal_force_n = std::max(s.max_normal_force_n, rec.at(r, c + finger_q::normal_force));
      const double limit = rec.at(r, c + finger_q::friction_limit);
      s.max_friction_ratio = std::max(s.max_friction_ratio, friction_ratio(rec.at(r, c + finger_q::tangential_force), limit, kConeToleranceN));
    }
    if (slipping && !was_slipping) ++s.slip_events;
    was_slipping = slipping;
  }
  return s;
}

double max_lift_m(const SessionModel& model, const Recording& rec, std::size_t o) {
  const std::size_t z = model.object_columns + o * kObjectQuantities.size() + object_q::z;
  double lift = 0.0;
  for (std::size_t r = 0; r < rec.rows(); ++r) lift = std::max(lift, rec.at(r, z) - rec.at(0, z));
  return lift;
}

// Per graded object, over the rows where a grasp exists (two or more contacts, fingers' or
// segments', hold it): the least and the median of each grasp column over the rows where it was
// evaluated (the L-infinity form is NaN past its limit); "nan" when no row has one.
nlohmann::ordered_json grasp_summary(const SessionModel& model, const Recording& rec) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  std::vector<contact::GraspContact> contacts(max_contacts_in_row(model));
  for (std::size_t k = 0; k < model.grasp.objects.size(); ++k) {
    const std::uint32_t o = model.grasp.objects[k].object;
    std::array<std::vector<double>, grasp_q::count> values;
    for (std::size_t r = 0; r < rec.rows(); ++r) {
      if (object_contacts_of_row(model, rec.row(r), o, contacts) < 2) continue;
      for (std::size_t q = 0; q < grasp_q::count; ++q) {
        const double v = rec.at(r, model.grasp.first_column + k * grasp_q::count + q);
        if (!std::isnan(v)) values[q].push_back(v);
      }
    }
    nlohmann::ordered_json jo;
    jo["rows_with_grasp"] = values[0].size();
    for (std::size_t q = 0; q < grasp_q::count; ++q) {
      std::vector<double>& v = values[q];
      std::sort(v.begin(), v.end());
      const double nan = std::numeric_limits<double>::quiet_NaN();
      const std::string name(kGraspQuantities[q].name);
      jo[name + "_min"] = json_number(v.empty() ? nan : v.front());
      jo[name + "_median"] = json_number(v.empty() ? nan : 0.5 * (v[(v.size() - 1) / 2] + v[v.size() / 2]));
    }
    out[model.scene.objects[o].name] = jo;
  }
  return out;
}

}  // namespace

std::string dropped_rows_text(const Recording& rec) {
  return "recording: " + std::to_string(rec.dropped_rows()) + " ticks were not recorded (" + std::to_string(rec.rows()) +
         " were): the summary and the expectations measured only those";
}

nlohmann::ordered_json json_number(double v) {
  // JSON has no infinity or NaN (nlohmann would write null): say them as strings
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0.0 ? "inf" : "-inf";
  return v;
}

nlohmann::ordered_json expectation_json(const ExpectationResult& e) {
  nlohmann::ordered_json j = {{"label", e.label}, {"passed", e.passed}, {"measured", json_number(e.measured)}};
  if (e.measured_rad) j["measured_rad"] = json_number(*e.measured_rad);
  j["bound"] = e.bound;
  j["detail"] = e.detail;
  return j;
}

namespace {

std::string fixed(double v, int digits) {
  char text[40];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

}  // namespace

std::string summary_json(const RunResult& run, const std::vector<ExpectationResult>& expectations) {
  const SessionModel& model = *run.model;
  const Recording& rec = run.recording;
  nlohmann::ordered_json j;
  j["scene"] = model.scene.name;
  j["file"] = model.scene.file;
  j["time_step_s"] = model.dt_s;
  j["duration_s"] = static_cast<double>(model.ticks) * model.dt_s;
  j["ticks"] = rec.rows();
  j["dropped_rows"] = rec.dropped_rows();  // ticks not recorded (a real-time writer behind, a failed write)
  if (!run.recording_error.empty()) j["recording_error"] = run.recording_error;
  j["stopped"] = {{"reason", std::string(haptics::to_string(run.loop.reason))}, {"message", run.loop.message}};
  if (!run.session_error.empty()) j["stopped"]["session"] = run.session_error;
  char hash[20];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(run.final_hash));
  j["state_hash"] = hash;
  nlohmann::ordered_json fingers = nlohmann::ordered_json::object();
  for (std::size_t f = 0; f < model.scene.fingers.size(); ++f) {
    const FingerStats s = finger_stats(model, rec, f);
    nlohmann::ordered_json jf;
    jf["contact_s"] = static_cast<double>(s.contact_ticks) * model.dt_s;
    jf["first_contact_s"] = s.first_contact_s >= 0.0 ? nlohmann::ordered_json(s.first_contact_s) : nlohmann::ordered_json();
    jf["touched"] = std::vector<std::string>(s.touched.begin(), s.touched.end());
    jf["slip_events"] = s.slip_events;
    jf["max_normal_force_n"] = s.max_normal_force_n;
    jf["max_friction_ratio"] = json_number(s.max_friction_ratio);
    fingers[std::string(kFingerNames[static_cast<std::size_t>(model.scene.fingers[f].finger)])] = jf;
  }
  j["fingers"] = fingers;
  nlohmann::ordered_json objects = nlohmann::ordered_json::object();
  for (std::size_t o = 0; o < model.scene.objects.size(); ++o) {
    if (model.scene.objects[o].motion != Motion::dynamic) continue;
    objects[model.scene.objects[o].name] = {{"max_lift_m", max_lift_m(model, rec, o)}};
  }
  j["objects"] = objects;
  if (!model.grasp.objects.empty()) {
    j["grasp_quality"] = grasp_summary(model, rec);
    j["grasp_deferred_rows"] = run.grasp_deferred_rows;  // real time: evaluations a writer behind put off
  }
  nlohmann::ordered_json ex = nlohmann::ordered_json::array();
  for (const ExpectationResult& e : expectations) {
    ex.push_back(expectation_json(e));
  }
  j["expectations"] = ex;
  if (run.replay_compared > 0) {
    j["replay"] = {{"compared_commands", run.replay_compared}, {"mismatched_commands", run.replay_mismatched}};
  }
  // wall-clock measures: the only part that differs between runs
  j["timing"] = {{"tick_us", {{"median", run.times.median_us}, {"p99", run.times.p99_us}, {"p999", run.times.p999_us}, {"max", run.times.max_us}}},
                 {"wall_s", run.wall_s},
                 {"simulated_s_per_wall_s", run.wall_s > 0.0 ? static_cast<double>(rec.rows()) * model.dt_s / run.wall_s : 0.0}};
  // a file or device name that is not UTF-8 is written escaped (json_names.hpp), not thrown on
  return dump_with_names_escaped(j);
}

std::string summary_text(const RunResult& run, const std::vector<ExpectationResult>& expectations) {
  const SessionModel& model = *run.model;
  const Recording& rec = run.recording;
  const double simulated = static_cast<double>(run.loop.ticks) * model.dt_s;  // recorded or not
  std::string out = "graspsim: " + (model.scene.name.empty() ? model.scene.file : model.scene.name) + ": " + fixed(simulated, 2) +
                    " s simulated in " + fixed(run.wall_s, 2) + " s";
  if (run.wall_s > 0.0) out += " (" + fixed(simulated / run.wall_s, 1) + "x real time)";
  out += "\n";
  for (std::size_t f = 0; f < model.scene.fingers.size(); ++f) {
    const FingerStats s = finger_stats(model, rec, f);
    std::string touched;
    for (const std::string& t : s.touched) touched += (touched.empty() ? "" : ", ") + t;
    out += "  " + std::string(kFingerNames[static_cast<std::size_t>(model.scene.fingers[f].finger)]) + ": in contact " +
           fixed(static_cast<double>(s.contact_ticks) * model.dt_s, 2) + " s" + (touched.empty() ? "" : " with " + touched) + ", " +
           std::to_string(s.slip_events) + " slip events, F_n up to " + fixed(s.max_normal_force_n, 3) + " N\n";
  }
  std::string lifts;
  for (std::size_t o = 0; o < model.scene.objects.size(); ++o) {
    if (model.scene.objects[o].motion != Motion::dynamic) continue;
    lifts += (lifts.empty() ? "  lifted: " : ", ") + model.scene.objects[o].name + " " + fixed(max_lift_m(model, rec, o) * 100.0, 1) + " cm";
  }
  if (!lifts.empty()) out += lifts + "\n";
  out += "  tick: median " + fixed(run.times.median_us, 1) + " us, p99 " + fixed(run.times.p99_us, 1) + " us, max " +
         fixed(run.times.max_us, 1) + " us\n";
  if (!expectations.empty()) {
    const auto passed = std::count_if(expectations.begin(), expectations.end(), [](const ExpectationResult& e) { return e.passed; });
    out += "  expectations: " + std::to_string(passed) + " of " + std::to_string(expectations.size()) + " passed\n";
  }
  if (rec.dropped_rows() > 0) out += "  " + dropped_rows_text(rec) + "\n";
  if (!run.recording_error.empty()) out += "  recording: " + run.recording_error + "\n";
  if (run.grasp_deferred_rows > 0) {
    out += "  grasp quality: " + std::to_string(run.grasp_deferred_rows) +
           " rows repeat the value before them (the writer was behind the tick; lower \"grasp_quality_edges\" or raise \"grasp_quality_every\")\n";
  }
  if (run.loop.reason != haptics::StopReason::requested || !run.session_error.empty()) {
    out += "  stopped early: " + run.loop.message + (run.session_error.empty() ? "" : "; " + run.session_error) + "\n";
  }
  return out;
}

void write_outputs(const std::string& dir, const RunResult& run, const std::vector<ExpectationResult>& expectations, int every) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("output folder '" + dir + "': cannot create it: " + ec.message());
  const std::filesystem::path csv = std::filesystem::path(dir) / "forces.csv";
  // a run that streamed forces.csv here wrote it already, row by row
  if (run.forces_csv_path.empty() || std::filesystem::path(run.forces_csv_path).lexically_normal() != csv.lexically_normal())
    write_forces_csv(csv.string(), *run.model, run.recording, every);
  haptics::write_whole_file((std::filesystem::path(dir) / "summary.json").string(), summary_json(run, expectations), "summary.json");
}

}  // namespace graspsim::scenes
