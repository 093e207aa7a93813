// Frames at the scene's rate, offline between ticks or paced on the renderer's own thread.
#include "scenes/render/watcher.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "haptics/file_io.hpp"

namespace graspsim::render {
namespace {

constexpr std::size_t kMaxThumbnails = 64;
constexpr int kThumbnailWidth = 160;
constexpr int kJpegQuality = 85;

}  // namespace

Watcher::Watcher(WatcherOptions options) : options_(std::move(options)) {
  if (!(options_.frame_rate_hz > 0.0) || !std::isfinite(options_.frame_rate_hz))
    throw RenderError("the frame rate must be a positive number of frames per simulated second");
}

Watcher::~Watcher() = default;

void Watcher::begin(const scenes::SessionModel& model, bool threaded) {
  model_ = &model;
  if (!options_.frames_dir.empty()) {
    // a folder of frames from an earlier, longer run would leave its tail in the video
    std::error_code ec;
    std::filesystem::create_directories(options_.frames_dir, ec);
    if (ec) throw RenderError(options_.frames_dir + ": cannot create the folder for the frames (" + ec.message() + ")");
    for (const auto& e : std::filesystem::directory_iterator(options_.frames_dir)) {
      const std::string name = e.path().filename().string();
      if (e.is_regular_file() && name.starts_with("frame_") && name.ends_with(".png")) std::filesystem::remove(e.path());
    }
  }
  // offline, the loop's thread draws: the context is made here, on it
  if (!threaded && renders()) {
    renderer_ = std::make_unique<Renderer>(model, options_.render);
    renderer_name_ = renderer_->description();
  }
}

bool Watcher::wants(std::uint64_t tick) { return tick == next_tick_; }

void Watcher::see(const scenes::Snapshot& snapshot) {
  show(snapshot);
  // frame k at tick round(k / (rate dt)): the video's clock is the simulation's; a frame that
  // would fall on a tick already shown (a rate above 1 / dt) is skipped
  const double ticks_per_frame = 1.0 / (options_.frame_rate_hz * model_->dt_s);
  for (;;) {
    next_tick_ = static_cast<std::uint64_t>(std::llround(static_cast<double>(frames_ + skipped_) * ticks_per_frame));
    if (next_tick_ > snapshot.tick) break;
    ++skipped_;
  }
}

void Watcher::watch(scenes::SnapshotBuffer& snapshots, std::atomic<bool>& ready, const std::atomic<bool>& stop) {
  try {
    // below the tick's thread: llvmpipe's worker threads, started with the context, inherit it
    ::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), 10);
    if (renders()) {
      renderer_ = std::make_unique<Renderer>(*model_, options_.render);
      renderer_name_ = renderer_->description();
    }
    scenes::SnapshotBuffer shape;
    scenes::size_snapshots(*model_, shape);
    scenes::Snapshot s = shape.back();
    ready.store(true);
    double next_time_s = 0.0;
    for (;;) {
      const bool last = stop.load();
      if (snapshots.take(s) && s.time_s >= next_time_s - 1e-9) {
        const double due = std::floor(s.time_s * options_.frame_rate_hz + 1e-9);
        const double shown = static_cast<double>(frames_ + skipped_);
        if (due > shown) fill_behind(static_cast<std::uint64_t>(due - shown));
        show(s);
        next_time_s = (due + 1.0) / options_.frame_rate_hz;
      }
      if (last) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  } catch (const std::exception& e) {
    if (error_.empty()) error_ = e.what();
  }
  ready.store(true);
  renderer_.reset();  // the context belongs to this thread
}

void Watcher::show(const scenes::Snapshot& snapshot) {
  if (!error_.empty()) return;
  try {
    if (options_.keep_snapshots) kept_.push_back(snapshot);
    if (renders()) draw_and_send(snapshot);
  } catch (const std::exception& e) {
    error_ = e.what();
  }
  ++frames_;
}

std::string Watcher::frame_path(std::uint64_t index) const {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06llu.png", static_cast<unsigned long long>(index));
  return (std::filesystem::path(options_.frames_dir) / name).string();
}

// The renderer fell behind the clock by `count` frames: each is the last one drawn again, so the
// video (a frame every 1 / rate) keeps the run's duration and pace.
void Watcher::fill_behind(std::uint64_t count) {
  skipped_ += count;
  if (options_.frames_dir.empty() || last_png_.empty() || !error_.empty()) return;
  try {
    for (std::uint64_t k = 0; k < count; ++k, ++repeated_) haptics::write_whole_file(frame_path(frames_ + repeated_), last_png_, "frame");
  } catch (const std::exception& e) {
    error_ = e.what();
  }
}

void Watcher::draw_and_send(const scenes::Snapshot& snapshot) {
  const Image& image = renderer_->draw(snapshot);
  const std::uint64_t index = frames_ + repeated_;  // the file's place in the video
  if (!options_.frames_dir.empty()) {
    last_png_ = encode_png(image);
    haptics::write_whole_file(frame_path(index), last_png_, "frame");
    if (index % stride_ == 0) {
      thumbnails_.push_back({downscale(image, std::max(1, image.width / kThumbnailWidth)), snapshot.time_s});
      if (thumbnails_.size() >= kMaxThumbnails) {
        std::vector<SheetCell> every_other;
        for (std::size_t i = 0; i < thumbnails_.size(); i += 2) every_other.push_back(std::move(thumbnails_[i]));
        thumbnails_ = std::move(every_other);
        stride_ *= 2;
      }
    }
  }
  if (options_.view != nullptr) options_.view->publish(encode_jpeg(image, kJpegQuality), live_state_json(*model_, snapshot, index));
}

void Watcher::finish() const {
  if (!error_.empty()) throw RenderError("the frames stopped: " + error_);
}

std::vector<SheetCell> Watcher::sheet_cells(std::size_t count) const {
  if (thumbnails_.size() <= count) return thumbnails_;
  std::vector<SheetCell> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(thumbnails_[i * (thumbnails_.size() - 1) / (count - 1)]);
  return out;
}

std::string live_state_json(const scenes::SessionModel& model, const scenes::Snapshot& s, std::uint64_t frame) {
  nlohmann::ordered_json fingers = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < s.fingers.size(); ++i) {
    const scenes::FingerSnapshot& f = s.fingers[i];
    const double normal = f.in_contact ? std::abs(glm::dot(f.force_n, f.normal)) : 0.0;
    const double total = glm::length(f.force_n);
    const double tangential = f.in_contact ? std::sqrt(std::max(0.0, total * total - normal * normal)) : 0.0;
    fingers.push_back({{"finger", scenes::kFingerNames[static_cast<std::size_t>(model.scene.fingers[i].finger)]},
                       {"normal_n", normal},
                       {"tangential_n", tangential},
                       {"magnitude_n", total},
                       {"in_contact", f.in_contact},
                       {"slipping", f.slipping}});
  }
  return nlohmann::ordered_json{{"t_s", s.time_s}, {"frame", frame}, {"fingers", fingers}}.dump();
}

}  // namespace graspsim::render
