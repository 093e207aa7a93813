// Setting up what a run shows and writing it out afterwards.
#include "scenes/render/run_pictures.hpp"

#include <cstdio>
#include <filesystem>

#include "haptics/file_io.hpp"
#include "scenes/render/gltf_export.hpp"
#include "scenes/render/image.hpp"
#include "scenes/render/media.hpp"

namespace graspsim::render {
namespace {

constexpr std::size_t kSheetCells = 16;
constexpr int kSheetColumns = 4;

std::string path_in(const std::string& dir, const std::string& name) { return (std::filesystem::path(dir) / name).string(); }

}  // namespace

RunPictures::RunPictures(const PictureOptions& options, const std::string& out_dir, double frame_rate_hz)
    : options_(options), out_dir_(out_dir), frame_rate_hz_(frame_rate_hz) {
  if (!options.gltf.empty() && !options.gltf.ends_with(".glb") && !options.gltf.ends_with(".gltf"))
    throw RenderError("--gltf " + options.gltf + ": name the file .glb (binary) or .gltf (JSON with the data inside)");
  if (options.view_port && (*options.view_port < 0 || *options.view_port > 65535))
    throw RenderError("--view " + std::to_string(*options.view_port) + ": a port is 0 (any free one) to 65535");
  if (options.view_port) view_ = std::make_unique<LiveView>(*options.view_port);
  if (!options.frames && !view_ && options.gltf.empty()) return;
  WatcherOptions w;
  w.render.width = options.width;
  w.render.height = options.height;
  w.render.markers = options.markers;
  if (options.frames) w.frames_dir = path_in(out_dir, "frames");
  w.view = view_.get();
  w.keep_snapshots = !options.gltf.empty();
  w.frame_rate_hz = frame_rate_hz;
  watcher_ = std::make_unique<Watcher>(w);
}

RunPictures::~RunPictures() {
  watcher_.reset();
  view_.reset();
}

scenes::RunWatcher* RunPictures::watcher() { return watcher_.get(); }

std::string RunPictures::view_url() const { return view_ ? view_->url() : std::string(); }

Shown RunPictures::finish(const scenes::RunResult& run) {
  Shown shown;
  std::vector<std::string>& lines = shown.wrote;
  if (watcher_) {
    watcher_->finish();
    if (options_.frames && watcher_->frames() > 0) {
      const std::string frames = path_in(out_dir_, "frames");
      std::string line = std::to_string(watcher_->frame_files()) + " frames in " + frames + "/";
      const std::uint64_t repeated = watcher_->frame_files() - watcher_->frames();
      if (repeated > 0) line += " (" + std::to_string(repeated) + " of them repeated: the renderer fell behind)";
      else if (watcher_->skipped() > 0) line += " (" + std::to_string(watcher_->skipped()) + " skipped: more than one a tick)";
      lines.push_back(line);
      const std::string mp4 = path_in(out_dir_, "video.mp4");
      try {
        if (make_video(frames, frame_rate_hz_, mp4)) lines.push_back(mp4);
        else shown.warnings.push_back("no video: ffmpeg is not on PATH (install ffmpeg); the frames are in " + frames + "/");
      } catch (const RenderError& e) {
        shown.warnings.push_back(std::string("no video: ") + e.what() + "; the frames are in " + frames + "/");
      }
      const std::string sheet = path_in(out_dir_, "contact_sheet.png");
      haptics::write_whole_file(sheet, encode_png(contact_sheet(watcher_->sheet_cells(kSheetCells), kSheetColumns)), "contact sheet");
      lines.push_back(sheet);
    }
    if (!options_.gltf.empty()) {
      haptics::write_whole_file(options_.gltf, gltf_document(*run.model, watcher_->snapshots(), options_.gltf.ends_with(".glb")), "--gltf");
      lines.push_back(options_.gltf + " (" + std::to_string(watcher_->snapshots().size()) + " keyframes)");
    }
  }
  if (options_.plots) {
    try {
      const std::vector<std::string> plots = make_plots(*run.model, run.recording, path_in(out_dir_, "plots"));
      if (plots.empty()) shown.warnings.push_back("no plots: gnuplot is not on PATH (install gnuplot-nox)");
      for (const std::string& p : plots) lines.push_back(p);
    } catch (const RenderError& e) {
      shown.warnings.push_back(std::string("no plots: ") + e.what());
    }
  }
  return shown;
}

}  // namespace graspsim::render
