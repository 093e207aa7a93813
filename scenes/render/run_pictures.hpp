#pragma once
// What `graspsim run` shows, set up before the run and finished after it: the watcher (frames,
// glTF snapshots), the live view, then the video, the contact sheet, the plots and the glTF
// file. scenes/README.md ("Outputs") documents the files.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scenes/render/live_view.hpp"
#include "scenes/render/watcher.hpp"
#include "scenes/session/run.hpp"

namespace graspsim::render {

struct PictureOptions {
  bool frames = true;   ///< DIR/frames/*.png, DIR/video.mp4 (with ffmpeg), DIR/contact_sheet.png
  bool plots = true;    ///< DIR/plots/<finger>.png (with gnuplot)
  bool markers = false; ///< device points, proxies and force arrows in the frames
  int width = 640, height = 480;
  std::string gltf;     ///< write the animated glTF here (.glb or .gltf; empty: none)
  std::optional<int> view_port;  ///< serve the live view on 127.0.0.1 at this port (0: any)
};

/// What finish() wrote, a line each for the terminal, and what it could not make.
struct Shown {
  std::vector<std::string> wrote;
  /// Video or plots not made (ffmpeg or gnuplot missing or failing): the frames, the run's
  /// files and the other outputs are still written, so these warn and do not fail the run.
  std::vector<std::string> warnings;
};

class RunPictures {
 public:
  /// Throws RenderError for a glTF name without .glb or .gltf, a frame rate out of range, a
  /// port the live view cannot listen on.
  RunPictures(const PictureOptions& options, const std::string& out_dir, double frame_rate_hz);
  ~RunPictures();

  /// The run's watcher, or nullptr when nothing is to be watched.
  scenes::RunWatcher* watcher();
  /// The live view asks for real-time pace.
  bool paced() const { return view_ != nullptr; }
  /// The live view's address, or empty.
  std::string view_url() const;
  /// After the run: writes the video, the contact sheet, the plots and the glTF file. Throws
  /// RenderError for frames that failed and a file that cannot be written.
  Shown finish(const scenes::RunResult& run);

 private:
  PictureOptions options_;
  std::string out_dir_;
  double frame_rate_hz_;
  std::unique_ptr<LiveView> view_;
  std::unique_ptr<Watcher> watcher_;
};

}  // namespace graspsim::render
