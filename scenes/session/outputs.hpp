#pragma once
// The files a run writes (scenes/README.md documents each column and field):
// - forces.csv: t_s, then <finger>.<quantity> and <object>.<quantity> columns, one row per tick
//   or every Nth, SI units, numbers in their shortest exact form;
// - summary.json: contacts, lift heights, slip events, expectations, tick times.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenes/session/check.hpp"
#include "scenes/session/forces_csv.hpp"
#include "scenes/session/run.hpp"

namespace graspsim::scenes {

/// The summary document (JSON text). Everything in it but its "timing" block is the same on
/// every run of the same scene and inputs.
std::string summary_json(const RunResult& run, const std::vector<ExpectationResult>& expectations);

/// A number for JSON, which has no infinity or NaN: those become the strings "inf", "-inf", "nan".
nlohmann::ordered_json json_number(double v);

/// One expectation's result as summary.json and `graspsim check --json` write it.
nlohmann::ordered_json expectation_json(const ExpectationResult& e);

/// The warning for a recording that lost ticks: how many, how many it holds, what misses them.
std::string dropped_rows_text(const Recording& recording);

/// The summary's few lines for a terminal.
std::string summary_text(const RunResult& run, const std::vector<ExpectationResult>& expectations);

/// Writes forces.csv (unless the run streamed it there) and summary.json into `dir` (created if
/// missing); throws naming the file.
void write_outputs(const std::string& dir, const RunResult& run, const std::vector<ExpectationResult>& expectations, int every);

}  // namespace graspsim::scenes
