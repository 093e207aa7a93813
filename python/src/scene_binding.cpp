// graspsim.Scene: a scene file or dict, changed field by field before it is compiled. A change
// is made on a copy of the JSON document, which the scene loader then reads as it reads a file:
// the same validation and the same one-line errors (naming the field by its JSON pointer), and
// a Scene that only ever holds what the loader accepted.
#include <pybind11/stl.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "python/src/bindings.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/format/scene_loader.hpp"

namespace graspsim::python {
namespace {

// The loader's reading of `doc`: a SceneError (graspsim.SceneError) naming the field when it
// refuses it.
scenes::SceneDescription parse(const nlohmann::ordered_json& doc, const std::string& file, const std::string& folder) {
  return scenes::parse_scene(doc.dump(), file, folder);
}

Scene load(const std::string& path) {
  Scene s;
  s.description = scenes::load_scene(path);  // size limit, errors and folder rule as `graspsim run`
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  s.doc = nlohmann::ordered_json::parse(text.str());
  s.file = path;
  s.folder = std::filesystem::path(path).parent_path().string();
  return s;
}

Scene from_dict(const py::dict& d, const std::string& folder) {
  Scene s;
  s.doc = to_json(d, "");
  s.file = "<scene dict>";
  s.folder = folder;
  s.description = parse(s.doc, s.file, s.folder);
  return s;
}

nlohmann::ordered_json::json_pointer pointer_of(const Scene& s, const std::string& pointer) {
  try {
    return nlohmann::ordered_json::json_pointer(pointer);
  } catch (const nlohmann::ordered_json::exception&) {
    throw scenes::SceneError(s.file + ": \"" + pointer + "\" is not a JSON pointer: write it as /objects/0/mass_kg");
  }
}

// Sets the field on a copy, which replaces the scene only once the loader accepts it.
void set(Scene& s, const std::string& pointer, const py::handle& value) {
  nlohmann::ordered_json doc = s.doc;
  const auto ptr = pointer_of(s, pointer);
  if (ptr.empty()) throw scenes::SceneError(s.file + ": set() changes a field; \"\" is the whole scene (make a new one instead)");
  // the parent must exist: a misspelt "/objets/0/mass_kg" must not make a new branch
  if (!doc.contains(ptr.parent_pointer())) {
    throw scenes::SceneError(s.file + ": " + pointer + ": the scene has no " + ptr.parent_pointer().to_string() +
                             ": change a field of something the scene has");
  }
  nlohmann::ordered_json& parent = doc[ptr.parent_pointer()];
  if (parent.is_array()) {
    const std::string& last = ptr.back();
    const bool append = last == "-";
    std::size_t index = 0;
    if (!append) {
      try {
        std::size_t used = 0;
        index = std::stoul(last, &used);
        if (used != last.size()) throw std::invalid_argument(last);
      } catch (const std::exception&) {
        throw scenes::SceneError(s.file + ": " + pointer + ": " + ptr.parent_pointer().to_string() + " is a list: index it by a number");
      }
      if (index >= parent.size()) {
        throw scenes::SceneError(s.file + ": " + pointer + ": " + ptr.parent_pointer().to_string() + " has " + std::to_string(parent.size()) +
                                 " items (0 to " + std::to_string(parent.size()) + " - 1; \"-\" appends one)");
      }
    }
    if (append) {
      parent.push_back(to_json(value, pointer));
    } else {
      parent[index] = to_json(value, pointer);
    }
  } else if (parent.is_object()) {
    parent[ptr.back()] = to_json(value, pointer);
  } else {
    throw scenes::SceneError(s.file + ": " + pointer + ": " + ptr.parent_pointer().to_string() + " is a " + parent.type_name() +
                             ", which has no fields");
  }
  scenes::SceneDescription description = parse(doc, s.file, s.folder);
  s.doc = std::move(doc);
  s.description = std::move(description);
}

py::object get(const Scene& s, const std::string& pointer) {
  const auto ptr = pointer_of(s, pointer);
  if (!s.doc.contains(ptr)) throw py::key_error(s.file + ": the scene has no " + pointer);
  return to_python(s.doc[ptr]);
}

}  // namespace

void bind_scene(py::module_& m) {
  // SceneError is a ValueError: the scene's content is wrong, and callers may catch either
  py::register_exception<scenes::SceneError>(m, "SceneError", PyExc_ValueError);

  py::class_<Scene>(m, "Scene", "A scene, validated by the scene loader; change it with set() before run() or Session()")
      .def("to_dict", [](const Scene& s) { return to_python(s.doc); }, "The scene as a dict (the scene file's JSON)")
      .def("set", &set, py::arg("pointer"), py::arg("value"),
           "Sets the field at a JSON pointer (\"/objects/1/mass_kg\"); the scene loader validates the result and "
           "raises SceneError naming the field, leaving the scene as it was")
      .def("get", &get, py::arg("pointer"), "The field at a JSON pointer")
      .def("copy", [](const Scene& s) { return Scene(s); })
      .def("__copy__", [](const Scene& s) { return Scene(s); })
      .def("__deepcopy__", [](const Scene& s, const py::dict&) { return Scene(s); })
      // Dask and multiprocessing send scenes to other processes: the document, read again there
      .def(py::pickle([](const Scene& s) { return py::make_tuple(s.doc.dump(), s.file, s.folder); },
                      [](const py::tuple& t) {
                        if (t.size() != 3) throw std::runtime_error("graspsim.Scene: not a pickled Scene");
                        Scene s;
                        s.doc = nlohmann::ordered_json::parse(t[0].cast<std::string>());
                        s.file = t[1].cast<std::string>();
                        s.folder = t[2].cast<std::string>();
                        s.description = parse(s.doc, s.file, s.folder);
                        return s;
                      }))
      .def_property_readonly("name", [](const Scene& s) { return s.description.name; })
      .def_property_readonly("file", [](const Scene& s) { return s.file; })
      .def_property_readonly("folder", [](const Scene& s) { return s.folder; })
      .def_property_readonly("duration_s", [](const Scene& s) { return s.description.duration_s; })
      .def_property_readonly("finger_count", [](const Scene& s) { return s.description.fingers.size(); })
      .def_property_readonly("object_count", [](const Scene& s) { return s.description.objects.size(); })
      .def("__repr__", [](const Scene& s) { return "<graspsim.Scene \"" + s.description.name + "\" from " + s.file + ">"; });

  m.def("load_scene", &load, py::arg("path"), "Reads and validates a scene file (as `graspsim run` does)");
  m.def("scene_from_dict", &from_dict, py::arg("d"), py::arg("folder") = ".",
        "A scene from a dict; the files it names are found in `folder` and must stay in it");
}

}  // namespace graspsim::python
