// The video (ffmpeg) and the plots (gnuplot), both started without a shell.
#include "scenes/render/media.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "scenes/render/process.hpp"
#include "scenes/format/quantities.hpp"
#include "scenes/render/renderer.hpp"

namespace graspsim::render {
namespace {

// a path ffmpeg must not take for an option, nor its '%' for part of the frame pattern
std::string for_ffmpeg(const std::string& path, bool pattern_dir) {
  std::string p = !path.empty() && path[0] == '-' ? "./" + path : path;
  if (!pattern_dir) return p;
  std::string out;
  for (const char c : p) {
    out += c;
    if (c == '%') out += '%';
  }
  return out;
}

int column(const scenes::Recording& r, const std::string& name) {
  const int c = r.column(name);
  if (c < 0) throw RenderError("plots: the recording has no column " + name);
  return c;
}

}  // namespace

bool make_video(const std::string& frames_dir, double frame_rate_hz, const std::string& mp4) {
  if (!cli::program_on_path("ffmpeg")) return false;
  std::ostringstream rate;
  rate.precision(17);
  rate << frame_rate_hz;
  const std::string pattern = for_ffmpeg((std::filesystem::path(frames_dir) / "").string(), true) + "frame_%06d.png";
  try {
    cli::run_program({"ffmpeg", "-hide_banner", "-loglevel", "error", "-nostdin", "-y", "-framerate", rate.str(), "-i", pattern,
                      "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset", "veryfast", "-crf", "20", "-pix_fmt",
                      "yuv420p", "-movflags", "+faststart", for_ffmpeg(mp4, false)},
                     {}, "install ffmpeg");
  } catch (const std::runtime_error& e) {
    throw RenderError(std::string(e.what()) + " (making " + mp4 + ")");
  }
  return true;
}

std::string finger_plot_script(const scenes::SessionModel& model, const scenes::Recording& recording, std::size_t finger) {
  const std::string f(scenes::kFingerNames[static_cast<std::size_t>(model.scene.fingers[finger].finger)]);
  const int fn = column(recording, f + ".normal_force_n"), ft = column(recording, f + ".tangential_force_n"),
            limit = column(recording, f + ".friction_limit_n"), slip = column(recording, f + ".slipping"),
            contact = column(recording, f + ".in_contact");
  std::vector<std::pair<std::string, int>> heights;
  for (const scenes::SceneObject& o : model.scene.objects)
    if (o.motion != scenes::Motion::static_body) heights.emplace_back(o.name, column(recording, o.name + ".z_m"));
  // at most about 20000 rows: every tick of a 20 s run
  const std::size_t rows = recording.rows(), every = std::max<std::size_t>(1, (rows + 19999) / 20000);
  std::ostringstream s;
  s.precision(9);
  s << "# graspsim: " << f << "'s forces, slip and the objects' heights; gnuplot -c SCRIPT OUTPUT.png\n"
    << "set datafile missing '?'\n$data << EOD\n";
  for (std::size_t i = 0; i < rows; i += every) {
    const auto at = [&](int c) { return recording.at(i, static_cast<std::size_t>(c)); };
    s << at(0) << ' ' << at(fn) << ' ' << at(ft) << ' ' << at(limit) << ' ';
    if (at(contact) != 0.0) s << at(slip);
    else s << '?';
    for (const auto& h : heights) s << ' ' << at(h.second) * 100.0;
    s << '\n';
  }
  s << "EOD\n"
    << "set terminal pngcairo size 900,1000 font ',10'\nset output ARG1\n"
    << "set multiplot layout 4,1 title '" << f << ": contact forces, slip and the objects'' heights'\n"
    << "set grid\nset key top right\nset lmargin 10\nset xlabel 'time (s)'\n"
    // one time axis for all four (a panel whose last rows are blank would end early)
    << "set xrange [0:" << (rows > 0 ? recording.at(rows - 1, 0) : 1.0) << "]\n"
    << "set ylabel 'F_n (N)'\nplot $data using 1:2 with lines lw 1.5 lc rgb '#1f77b4' title 'normal force F_n'\n"
    << "set ylabel 'force (N)'\nplot $data using 1:3 with lines lw 1.5 lc rgb '#2ca02c' title '|F_t|', "
       "'' using 1:4 with lines dt 2 lc rgb '#d62728' title 'bound mu_s F_n'\n"
    << "set ylabel 'slipping'\nset yrange [-0.2:1.2]\nset ytics ('stuck' 0, 'slipping' 1)\n"
       "plot $data using 1:($5) with steps lw 2 lc rgb '#9467bd' title 'stuck or slipping (blank: free)'\n"
    << "set yrange [*:*]\nset ytics auto\nset ylabel 'height (cm)'\n";
  if (heights.empty()) {
    s << "plot 0 with lines lc rgb '#888888' title 'no moving object'\n";
  } else {
    s << "plot ";
    for (std::size_t k = 0; k < heights.size(); ++k)
      s << (k == 0 ? "$data" : ", ''") << " using 1:" << 6 + k << " with lines lw 1.5 title '" << heights[k].first << " z'";
    s << '\n';
  }
  s << "unset multiplot\n";
  return s.str();
}

std::vector<std::string> make_plots(const scenes::SessionModel& model, const scenes::Recording& recording, const std::string& dir) {
  if (!cli::program_on_path("gnuplot")) return {};
  if (recording.rows() < 2) throw RenderError("the run recorded " + std::to_string(recording.rows()) + " ticks: too few to plot");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw RenderError(dir + ": cannot create the folder for the plots (" + ec.message() + ")");
  std::vector<std::string> written;
  for (std::size_t i = 0; i < model.scene.fingers.size(); ++i) {
    const std::string png = (std::filesystem::path(dir) / (std::string(scenes::kFingerNames[static_cast<std::size_t>(model.scene.fingers[i].finger)]) + ".png")).string();
    try {
      cli::run_program({"gnuplot", "-c", "/dev/stdin", png}, finger_plot_script(model, recording, i), "install gnuplot-nox");
    } catch (const std::runtime_error& e) {
      throw RenderError(std::string(e.what()) + " (plotting " + png + ")");
    }
    written.push_back(png);
  }
  return written;
}

}  // namespace graspsim::render
