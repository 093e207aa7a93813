#include "scenes/session/forces_csv.hpp"

#include <charconv>

#include "haptics/file_io.hpp"
#include "scenes/format/quantities.hpp"

namespace graspsim::scenes {
namespace {

constexpr std::size_t kFingerBlock = kFingerQuantities.size();

void append_number(std::string& out, double v) {
  char text[32];
  // shortest form that reads back to the same double: the CSV is exact and the same every run
  const auto [end, ec] = std::to_chars(text, text + sizeof text, v);
  out.append(text, ec == std::errc() ? end : text);
}

}  // namespace

std::string object_name(const SessionModel& model, double index) {
  if (index < 0.0) return "";
  const auto i = static_cast<std::size_t>(index);
  return i < model.scene.objects.size() ? model.scene.objects[i].name : "";
}

void append_csv_header(std::string& out, const std::vector<std::string>& column_names) {
  for (std::size_t c = 0; c < column_names.size(); ++c) out += (c ? "," : "") + column_names[c];
  out += '\n';
}

void append_csv_row(std::string& out, const SessionModel& model, std::span<const double> row) {
  const std::size_t fingers = model.scene.fingers.size();
  for (std::size_t c = 0; c < row.size(); ++c) {
    if (c > 0) out += ',';
    const bool touching = c >= 1 && c < 1 + fingers * kFingerBlock && (c - 1) % kFingerBlock == finger_q::touching;
    if (touching) {
      out += object_name(model, row[c]);
    } else {
      append_number(out, row[c]);
    }
  }
  out += '\n';
}

std::string forces_csv(const SessionModel& model, const Recording& rec, int every) {
  std::string out;
  append_csv_header(out, rec.column_names());
  for (std::size_t r = 0; r < rec.rows(); r += static_cast<std::size_t>(every)) append_csv_row(out, model, rec.row(r));
  return out;
}

void write_forces_csv(const std::string& path, const SessionModel& model, const Recording& rec, int every) {
  haptics::OutputFile file = haptics::OutputFile::create(path, "forces.csv");
  std::string text;
  append_csv_header(text, rec.column_names());
  for (std::size_t r = 0; r < rec.rows(); r += static_cast<std::size_t>(every)) {
    append_csv_row(text, model, rec.row(r));
    if (text.size() >= (std::size_t{1} << 20)) {
      file.write(text);
      text.clear();
    }
  }
  file.write(text);
  file.close();
}

}  // namespace graspsim::scenes
