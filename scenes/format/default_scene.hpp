#pragma once
// The built-in default scene: the seed paper's demo (scenes/examples/paper_demo_{left,right}.json,
// compiled into the program so that `graspsim run` needs no file).
#include <string_view>

namespace graspsim::scenes {

/// The JSON text of the paper's demo for one hand ("left" or "right").
std::string_view default_scene_json(bool left_hand);

}  // namespace graspsim::scenes
