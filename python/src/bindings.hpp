#pragma once
// The extension graspsim._core (module.cpp): one file per concept, each adding its classes and
// functions to the module. The Python API over them is graspsim/__init__.py.
#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "scenes/format/scene.hpp"

namespace graspsim::python {

namespace py = pybind11;

/// A scene as Python holds it: its JSON document (the keys in the order given) and what the
/// scene loader made of it. Every change goes through the loader again (scene_binding.cpp), so a
/// Scene is always one the loader accepts.
struct Scene {
  nlohmann::ordered_json doc;
  std::string file;    ///< names the scene in errors: its path, or "<scene dict>"
  std::string folder;  ///< where the files it names are found
  scenes::SceneDescription description;
};

/// JSON and Python values (json_python.cpp): dict, list, str, bool, int, float, None. A value
/// of another type is a TypeError naming `where` (a JSON pointer).
py::object to_python(const nlohmann::ordered_json& value);
nlohmann::ordered_json to_json(const py::handle& value, const std::string& where);

/// The project's data folder (the hand's synergies): $GRASPSIM_DATA_DIR where set, else the
/// source tree's data/ as built in, as for the program.
std::string data_dir();

void bind_scene(py::module_& m);    // scene_binding.cpp: Scene, load_scene, scene_from_dict, SceneError
void bind_result(py::module_& m);   // result_binding.cpp: run, Result
void bind_session(py::module_& m);  // session_binding.cpp: Session

}  // namespace graspsim::python
