#pragma once
// What a run shows, taken from the snapshots its tick publishes (scenes::RunWatcher): at the
// scene's frame rate it renders a frame, writes it as DIR/frames/frame_NNNNNN.png, keeps a
// thumbnail for the contact sheet, sends it to the live view, and keeps the snapshot for the
// glTF export.
//   offline: frame k shows tick round(k / (rate dt)), drawn on the loop's thread between ticks,
//            so two runs give the same files;
//   paced (real time, or --view): a thread of its own (nice 10, and so llvmpipe's workers it
//            starts) takes the newest snapshot whenever a frame is due; a frame it could not
//            draw in time is skipped (counted), the tick never waits.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "scenes/render/image.hpp"
#include "scenes/render/live_view.hpp"
#include "scenes/render/renderer.hpp"
#include "scenes/session/run.hpp"

namespace graspsim::render {

struct WatcherOptions {
  RenderSettings render;
  std::string frames_dir;      ///< write PNG frames here (empty: none)
  LiveView* view = nullptr;    ///< publish each frame there (none: nullptr)
  bool keep_snapshots = false; ///< keep each frame's snapshot (for the glTF export)
  double frame_rate_hz = 30.0;
};

class Watcher final : public scenes::RunWatcher {
 public:
  /// Throws RenderError for a frame rate that is not positive and finite.
  explicit Watcher(WatcherOptions options);
  ~Watcher() override;

  void begin(const scenes::SessionModel& model, bool threaded) override;
  bool wants(std::uint64_t tick) override;
  void see(const scenes::Snapshot& snapshot) override;
  void watch(scenes::SnapshotBuffer& snapshots, std::atomic<bool>& ready, const std::atomic<bool>& stop) override;

  /// After the run: throws RenderError with the first error a frame met (drawing, encoding,
  /// writing; after it no more frames were drawn).
  void finish() const;
  /// Frames shown (rendered, or kept for the glTF only).
  std::uint64_t frames() const { return frames_; }
  /// Paced runs: frames that were due while the renderer was still drawing the one before.
  std::uint64_t skipped() const { return skipped_; }
  /// PNG files written: the frames drawn, and the last one repeated for each skipped after it.
  std::uint64_t frame_files() const { return frames_ + repeated_; }
  /// Each frame's snapshot, when kept.
  const std::vector<scenes::Snapshot>& snapshots() const { return kept_; }
  /// Up to `count` thumbnails evenly over the run, for contact_sheet().
  std::vector<SheetCell> sheet_cells(std::size_t count) const;
  /// The GL renderer's name, once a frame was drawn.
  const std::string& renderer() const { return renderer_name_; }

 private:
  bool renders() const { return !options_.frames_dir.empty() || options_.view != nullptr; }
  void show(const scenes::Snapshot& snapshot);
  void draw_and_send(const scenes::Snapshot& snapshot);

  WatcherOptions options_;
  const scenes::SessionModel* model_ = nullptr;
  std::unique_ptr<Renderer> renderer_;
  std::string renderer_name_;
  std::string frame_path(std::uint64_t index) const;
  void fill_behind(std::uint64_t count);
  std::string last_png_;  ///< paced runs: the last frame written, repeated where the renderer fell behind
  std::uint64_t frames_ = 0, skipped_ = 0, repeated_ = 0, next_tick_ = 0;
  std::vector<scenes::Snapshot> kept_;
  // thumbnails of every `stride_`-th frame, the stride doubled whenever they get too many
  std::vector<SheetCell> thumbnails_;
  std::uint64_t stride_ = 1;
  std::string error_;
};

/// The fingers' forces of a snapshot as the live view shows them (a JSON object).
std::string live_state_json(const scenes::SessionModel& model, const scenes::Snapshot& snapshot, std::uint64_t frame);

}  // namespace graspsim::render
