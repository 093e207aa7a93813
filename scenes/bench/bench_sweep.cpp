// The sweeps of `graspsim bench --sweep`, their tables and plots (bench_sweep.hpp).
#include "scenes/bench/bench_sweep.hpp"

#include <cstdio>
#include <stdexcept>

#include "scenes/bench/bench_scenes.hpp"

namespace graspsim::scenes {
namespace {

constexpr int kObjectCounts[] = {1, 2, 5, 10, 20, 50, 100};
constexpr double kFingerRadiiM[] = {0.0, 0.005};

// The CSV's columns after x, in order; the plots find theirs by name.
const std::vector<std::string> kColumns = {
    "finger_radius_mm", "sliding", "fingers", "objects", "ticks", "tick_median_us", "tick_p99_us", "tick_p999_us", "tick_max_us",
    "tick_mean_us", "input_us", "contact_us", "avatar_us", "sim_us", "output_us", "publish_us", "contact_mean_us",
    "contact_per_finger_median_us", "contact_per_finger_mean_us", "allocations_per_tick", "ticks_per_second", "error"};

// gnuplot's 1-based column of a name (x is column 1)
int column(const std::string& name) {
  for (std::size_t i = 0; i < kColumns.size(); ++i)
    if (kColumns[i] == name) return static_cast<int>(i) + 2;
  throw std::logic_error("no sweep column " + name);
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

struct Point {
  double x;
  double radius_m;
  SceneDescription scene;
  int rings = 0;  // the ball felt as a mesh of this many rings; 0: as sim's sphere
  bool sliding = false;
};

BenchOptions with_warmup(const BenchOptions& o, std::uint64_t warmup) {
  BenchOptions out = o;
  out.warmup_ticks = warmup;
  return out;
}

SweepTable run_one(const std::string& name, const BenchOptions& options, const std::function<void(const std::string&)>& progress) {
  SweepTable t;
  t.name = name;
  std::vector<std::function<Point()>> points;  // scenes made one at a time: a 1M-triangle one is large
  if (name == "mesh") {
    t.x_name = "triangles";
    t.title = "Tick and contact vs triangles of the ball (the pinch; fingers sliding on it held still)";
    const double duration = static_cast<double>(kPinchWarmupTicks + options.ticks) * 1e-3 + 1.0;
    for (const bool sliding : {false, true})
      for (const double r : kFingerRadiiM)
        for (const int rings : kMeshRings)
          points.push_back([=] {
            return Point{4.0 * rings * (rings - 1), r, sliding ? mesh_slide_scene(r, duration) : mesh_pinch_scene(r), rings, sliding};
          });
  } else if (name == "objects") {
    t.x_name = "objects_on_table";
    t.title = "Tick time vs objects on the table (the pinch, boxes of 4 cm beside it)";
    for (const int n : kObjectCounts) points.push_back([=] { return Point{double(n), 0.008, objects_scene(n)}; });
  } else if (name == "fingers") {
    t.x_name = "haptic_fingers";
    t.title = "Tick time vs haptic fingers (the pinch, fingers evenly around the ball)";
    for (int k = 2; k <= 5; ++k) points.push_back([=] { return Point{double(k), 0.008, fingers_scene(k)}; });
  } else if (name == "synergies") {
    t.x_name = "synergies";
    t.title = "Tick time vs the hand's synergies n_z (the pinch)";
    for (int n = 1; n <= 15; ++n) points.push_back([=] { return Point{double(n), 0.008, synergies_scene(n)}; });
  } else {
    std::string known;
    for (const std::string& k : kSweepNames) known += (known.empty() ? "" : ", ") + k;
    throw std::invalid_argument("no sweep \"" + name + "\"; the sweeps: " + known);
  }
  for (const auto& make : points) {
    Point p = make();
    if (progress) progress(name + ": " + p.scene.name);
    SweepRow row;
    row.x = p.x;
    row.finger_radius_m = p.radius_m;
    row.sliding = p.sliding;
    const std::unique_ptr<SessionModel> model = compile_session(std::move(p.scene), options.compile);
    if (p.rings > 0) feel_sphere_as_mesh(*model, "ball", p.rings);
    row.result = bench_model(*model, with_warmup(options, kPinchWarmupTicks));
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace

std::vector<SweepTable> run_sweeps(const BenchOptions& options, const std::vector<std::string>& names,
                                   const std::function<void(const std::string&)>& progress) {
  std::vector<SweepTable> out;
  for (const std::string& n : names.empty() ? kSweepNames : names) out.push_back(run_one(n, options, progress));
  return out;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c == '\n' ? ' ' : c;
  }
  return out + "\"";
}

std::string sweep_csv(const SweepTable& table) {
  std::string out = table.x_name;
  for (const std::string& c : kColumns) out.append(",").append(c);
  out += "\n";
  for (const SweepRow& row : table.rows) {
    const BenchResult& r = row.result;
    const auto& contact = r.stage_us[static_cast<std::size_t>(Stage::contact)];
    const double per_finger = r.fingers > 0 ? 1.0 / static_cast<double>(r.fingers) : 0.0;
    std::vector<double> v = {row.finger_radius_m * 1e3, row.sliding ? 1.0 : 0.0, double(r.fingers), double(r.objects), double(r.ticks), r.tick_us.median,
                             r.tick_us.p99, r.tick_us.p999, r.tick_us.max, r.tick_us.mean};
    for (const TimeStats& s : r.stage_us) v.push_back(s.median);
    v.insert(v.end(), {contact.mean, contact.median * per_finger, contact.mean * per_finger, r.allocations_per_tick, r.ticks_per_second});
    out += number(row.x);
    for (const double x : v) out.append(",").append(number(x));
    out.append(",").append(csv_field(r.error)).append("\n");
  }
  return out;
}

std::string sweep_plot_script(const SweepTable& table) {
  // a gnuplot single-quoted string: a quote inside is written twice
  const auto quoted = [](const std::string& text) {
    std::string out = "'";
    for (const char c : text) out += c == '\'' ? std::string("''") : std::string(1, c == '\n' ? ' ' : c);
    return out + "'";
  };
  const auto col = [](const std::string& name) { return std::to_string(column(name)); };
  std::string s = "# graspsim bench --sweep: gnuplot -c " + table.name + ".gp OUTPUT.png " + table.name + ".csv\n";
  s += "set terminal pngcairo size 900,600\nset output ARG1\nset datafile separator ','\n";
  s += "set title " + quoted(table.title) + "\nset xlabel " + quoted(table.x_name) + "\nset ylabel 'microseconds per tick (median unless said)'\n";
  s += "set grid\nset key top left\nset logscale y\n";
  std::vector<std::pair<std::string, std::string>> lines;  // (using, title)
  if (table.name == "mesh") {
    s += "set logscale x\n";
    // one line per motion and finger radius: the other rows' values are undefined (1/0)
    const auto only = [&](const char* sliding, const char* radius_mm, const std::string& name) {
      std::string u = "1:($";
      u.append(col("sliding")).append("==").append(sliding).append(" && $").append(col("finger_radius_mm")).append("==");
      u.append(radius_mm).append(" ? $").append(col(name)).append(" : 1/0)");
      return u;
    };
    for (const auto& [sliding, motion] : {std::pair{"0", "pinch"}, std::pair{"1", "sliding"}})
      for (const auto& [radius, label] : {std::pair{"0", "point proxy"}, std::pair{"5", "5 mm finger"}}) {
        const std::string what = std::string(motion) + ", " + label;
        lines.push_back({only(sliding, radius, "tick_median_us"), "tick, " + what});
        lines.push_back({only(sliding, radius, "contact_per_finger_mean_us"), "contact per finger (mean), " + what});
      }
  } else {
    if (table.name == "objects") s += "set logscale x\n";
    lines = {{"1:" + col("tick_median_us"), "tick"},
             {"1:" + col("tick_p99_us"), "tick p99"},
             {"1:" + col("tick_p999_us"), "tick p99.9"},
             {"1:" + col("contact_us"), "contact"},
             {"1:" + col("avatar_us"), "avatar"},
             {"1:" + col("sim_us"), "sim"}};
  }
  s += "plot ";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    s += std::string(i == 0 ? "ARG2" : "''") + " skip 1 using " + lines[i].first + " with linespoints title " + quoted(lines[i].second);
    s += i + 1 < lines.size() ? ", \\\n     " : "\n";
  }
  return s;
}

}  // namespace graspsim::scenes
