// libFuzzer harness: the scene loader (parse_scene) and, for what it accepts, the compiler
// (compile_session: hulls, contact meshes, the hand) and a few ticks of the session. Files a
// scene names are found beside the regression scenes, so the seeds' meshes resolve.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "scenes/format/json_reader.hpp"
#include "scenes/format/scene_loader.hpp"
#include "scenes/session/session.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace graspsim::scenes;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    SceneDescription scene = parse_scene(text, "fuzz.json", GRASPSIM_SOURCE_DIR "/scenes/regression");
    scene.duration_s = std::min(scene.duration_s, 0.005);  // a few ticks: the loader and compiler are under test
    const auto model = compile_session(std::move(scene), {GRASPSIM_DATA_DIR});
    SessionState state(*model);
    Recording recording = make_recording(*model);
    SnapshotBuffer snapshots;
    size_snapshots(*model, snapshots);
    std::vector<graspsim::haptics::DeviceSample> samples(model->scene.fingers.size());
    std::vector<graspsim::haptics::DeviceCommand> commands(samples.size());
    for (std::uint64_t t = 0; t < model->ticks; ++t) tick(*model, state, samples, commands, recording, snapshots);
  } catch (const SceneError&) {
    // a refused scene is the expected answer to most inputs
  }
  return 0;
}
