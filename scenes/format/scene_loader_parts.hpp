#pragma once
// The pieces of the scene loader (internal header): one reader per section of the file, each
// reading its JSON into the description and failing with the value's JSON pointer.
#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "scenes/format/gltf_mesh.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/format/scene.hpp"
#include "scenes/format/scene_loader.hpp"

namespace graspsim::scenes::loader {

/// What every section reader needs: the description so far and where files are found.
struct Context {
  SceneDescription& scene;
  std::string base_dir;
  LoadOptions options;
  /// Each mesh file read once, by its resolved path: objects sharing a mesh share the read
  /// (a scene of many copies of one mesh read it per object).
  mutable std::map<std::string, LoadedMesh> meshes;
  mutable std::size_t mesh_reads = 0;  ///< files read into `meshes` (what the tests count)
  /// The file `v` names (its string `name`), in the scene's folder (folder_paths.hpp); a
  /// SceneError at `v` naming the path and the fix when the rule refuses it.
  std::string resolve(const JsonValue& v, const std::string& name) const;
};

// common pieces (scene_loader.cpp)
ScenePose read_pose(const JsonValue& v);
glm::dquat read_orientation(const JsonValue& v);
std::uint32_t read_material_name(const Context& c, const JsonValue& v);
std::uint32_t read_object_name(const Context& c, const JsonValue& v, bool dynamic_only);

/// How a keyframed path is written: "interpolation" (linear or minimum_jerk), "loop", and
/// "keyframes", each with the keys `keyframe_keys` (t_s among them) and a time of 0 or later,
/// later than the one before; `each` reads the rest of every keyframe.
struct KeyframeList {
  bool minimum_jerk = false;
  bool loop = false;
};
KeyframeList read_keyframes(const JsonValue& v, const std::vector<std::string_view>& keyframe_keys, std::size_t max_keyframes,
                            const std::function<void(const JsonValue& keyframe, double time_s)>& each);

/// A file a scene names, read whole under its limit; a SceneError naming it otherwise.
std::string read_named_file(const std::string& path, std::size_t max_bytes, std::string_view what);

// sections
void read_materials(Context& c, const JsonValue& v);              // scene_loader.cpp
void read_objects(Context& c, const JsonValue& v);                // scene_loader_objects.cpp
void read_hand(Context& c, const JsonValue& v);                   // scene_loader_fingers.cpp
DeviceMap read_map(const JsonValue& v);                         // scene_loader_fingers.cpp
/// A device as a finger's "device" is written (backend, index, options, trajectory, operator, map,
/// clutch_button); where it is made (make_devices) its backend's options are checked.
DeviceDescription read_device(const Context& c, const JsonValue& v);  // scene_loader_fingers.cpp
void read_wrist_from(const Context& c, const JsonValue& v, HandDescription& h);  // scene_loader_wrist.cpp
void read_fingers(Context& c, const JsonValue& v);                // scene_loader_fingers.cpp
void read_wrenches(Context& c, const JsonValue& v);               // scene_loader_check.cpp
void read_camera(Context& c, const JsonValue& v);                 // scene_loader_check.cpp
void read_outputs(Context& c, const JsonValue& v);                // scene_loader_check.cpp
void read_expectations(Context& c, const JsonValue& v);           // scene_loader_check.cpp
void read_simulation(Context& c, const JsonValue& v);             // scene_loader_simulation.cpp
void read_recorded_contacts(Context& c, const JsonValue& v);      // scene_loader_simulation.cpp
std::uint64_t read_expect_hash(const JsonValue& v);                // scene_loader_check.cpp

}  // namespace graspsim::scenes::loader
