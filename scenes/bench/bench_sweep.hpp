#pragma once
// `graspsim bench --sweep`: how the tick grows with the scene. Four sweeps of bench_scene over
// the scenes of bench_scenes.hpp, each a table (CSV) and a gnuplot script that plots it:
//   mesh       triangles the ball is felt as, 1k to 1M: the pinch, and fingers sliding on the
//              ball held static; point proxies and 5 mm fingers
//   objects    objects on the table, 1 to 100
//   fingers    haptic fingers, 2 to 5
//   synergies  the hand's n_z, 1 to 15
#include <functional>
#include <string>
#include <vector>

#include "scenes/bench/bench.hpp"

namespace graspsim::scenes {

struct SweepRow {
  double x = 0.0;                ///< triangles, objects, fingers or synergies
  double finger_radius_m = 0.0;  ///< the fingers' proxy radius
  bool sliding = false;          ///< mesh: fingers sliding on the static ball, not the pinch
  BenchResult result;
};

struct SweepTable {
  std::string name;    ///< mesh, objects, fingers, synergies: names its files
  std::string x_name;  ///< the CSV column of x
  std::string title;   ///< the plot's
  std::vector<SweepRow> rows;
};

/// Names of the sweeps in the order run_sweeps runs them.
inline const std::vector<std::string> kSweepNames = {"mesh", "objects", "fingers", "synergies"};

/// Runs the named sweeps (kSweepNames when empty), `options.ticks` measured ticks per point
/// after the pinch's warm-up; `progress` (may be empty) hears of each point before it runs.
/// Throws std::invalid_argument for an unknown sweep name.
std::vector<SweepTable> run_sweeps(const BenchOptions& options, const std::vector<std::string>& names,
                                   const std::function<void(const std::string&)>& progress);

/// The table as CSV: a header, then one row per point; times in microseconds.
std::string sweep_csv(const SweepTable& table);

/// One CSV field (RFC 4180): as it is, or quoted (quotes doubled, newlines made spaces) when it
/// holds a comma, a quote or a newline.
std::string csv_field(const std::string& text);

/// A gnuplot script for the table: `gnuplot -c SCRIPT OUTPUT.png TABLE.csv` (the paths are
/// arguments, never gnuplot syntax).
std::string sweep_plot_script(const SweepTable& table);

}  // namespace graspsim::scenes
