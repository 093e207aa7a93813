#pragma once
// What a run leaves besides its frames, made after it: the MP4 of the frames (ffmpeg), the
// contact sheet, the per-finger plots (gnuplot), the glTF file. External programs start without
// a shell (scenes/process.hpp): ffmpeg with an argument list, gnuplot with its script on its
// standard input and every path passed as an argument.
#include <string>
#include <vector>

#include "scenes/session/recording.hpp"
#include "scenes/session/session.hpp"

namespace graspsim::render {

/// DIR/frames/frame_%06d.png at `frame_rate_hz` into `mp4` (H.264, yuv420p, for any player).
/// Returns false, doing nothing, when ffmpeg is not on PATH; throws RenderError when it fails.
bool make_video(const std::string& frames_dir, double frame_rate_hz, const std::string& mp4);

/// The plots of a run into `dir` (created): per haptic finger, `<finger>.png`, four panels over
/// time: the normal force F_n; |F_t| with its bound mu_s F_n; stuck (0), slipping (1) or free
/// (blank); every dynamic or kinematic object's height. Returns the files written, or nothing
/// when gnuplot is not on PATH; throws RenderError when it fails or the run has under two rows.
std::vector<std::string> make_plots(const scenes::SessionModel& model, const scenes::Recording& recording, const std::string& dir);

/// The gnuplot script of one finger's plot (its data inline), reading the output path from
/// ARG1: what make_plots feeds gnuplot.
std::string finger_plot_script(const scenes::SessionModel& model, const scenes::Recording& recording, std::size_t finger);

}  // namespace graspsim::render
