#pragma once
// forces.csv, one recorded row at a time: the header (the recording's column names) and each row
// (numbers in their shortest exact form, a finger's touched object by name). The writer thread
// appends rows as the run goes (recording_stream.hpp); write_forces_csv writes a whole recording
// after a run. Both use these two functions, so the file is the same bytes either way.
#include <span>
#include <string>
#include <vector>

#include "scenes/session/recording.hpp"
#include "scenes/session/session.hpp"

namespace graspsim::scenes {

/// The name of the object a recorded index means ("" for -1 or none).
std::string object_name(const SessionModel& model, double index);

/// Appends the header line: the column names, comma-separated.
void append_csv_header(std::string& out, const std::vector<std::string>& column_names);

/// Appends one recorded row as a line of forces.csv.
void append_csv_row(std::string& out, const SessionModel& model, std::span<const double> row);

/// The CSV text of the recording, one row every `every` ticks (a short recording: it is built in
/// memory).
std::string forces_csv(const SessionModel& model, const Recording& recording, int every);

/// Writes the recording as forces.csv to `path` a piece at a time (an hour's recording is never
/// held as text); throws std::runtime_error naming the file.
void write_forces_csv(const std::string& path, const SessionModel& model, const Recording& recording, int every);

}  // namespace graspsim::scenes
