#pragma once
// graspsim hand evaluate --tracked and hand make-tracking: recorded hand tracking (issue 25).
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

#include "avatar/synergies.hpp"

namespace graspsim::cli {

struct TrackedEvaluateOptions {
  std::string file;      ///< the recording (.csv or .json)
  std::string side;      ///< right or left; must agree with the file's side when it gives one
  int ticks_per_frame = 0;
  std::string out_dir;   ///< table and plot, when given
  bool json = false;
};

/// The fingertip error against a recording's tracked fingertips for n_z = 1..15: printed, and
/// tabled and plotted into out_dir.
void run_evaluate_tracked(const TrackedEvaluateOptions& o, const avatar::SynergyData& data);

/// `graspsim hand make-tracking`: a recording made from the avatar's own hand.
void add_make_tracking_command(CLI::App& hand, std::function<avatar::SynergyData()> data);

}  // namespace graspsim::cli
