#pragma once
// The paper's demo (left hand) run offline to 2.3 s, when the thumb and index squeeze the
// sphere on the table: the snapshot every render benchmark draws.
#include "haptics/registry.hpp"
#include "scenes/format/default_scene.hpp"
#include "scenes/render/watcher.hpp"
#include "scenes/session/run.hpp"
#include "scenes/format/scene_loader.hpp"

namespace graspsim::bench_render {

struct DemoSession {
  scenes::RunResult run;
  scenes::Snapshot pinch;
};

inline scenes::RunOptions offline_options(const haptics::Registry& registry) {
  scenes::RunOptions o;
  o.compile.data_dir = GRASPSIM_DATA_DIR;
  o.registry = &registry;
  return o;
}

inline const DemoSession& demo() {
  static const DemoSession d = [] {
    static const haptics::Registry registry = haptics::default_registry();
    scenes::SceneDescription scene = scenes::parse_scene(scenes::default_scene_json(true), "<paper demo>", "");
    scene.duration_s = 2.3;
    render::WatcherOptions w;
    w.keep_snapshots = true;
    w.frame_rate_hz = 10.0;
    render::Watcher watcher(w);
    scenes::RunOptions o = offline_options(registry);
    o.watcher = &watcher;
    DemoSession out{scenes::run_scene(std::move(scene), o), {}};
    out.pinch = watcher.snapshots().back();
    return out;
  }();
  return d;
}

}  // namespace graspsim::bench_render
