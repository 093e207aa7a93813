// graspsim._core: the extension under the package graspsim (graspsim/__init__.py).
#include <cstdlib>

#include "python/src/bindings.hpp"

namespace graspsim::python {

std::string data_dir() {
  // an empty value is not a folder: it means the one built in, as an unset one does
  if (const char* dir = std::getenv("GRASPSIM_DATA_DIR"); dir != nullptr && *dir != '\0') return dir;
  return GRASPSIM_DATA_DIR;
}

}  // namespace graspsim::python

PYBIND11_MODULE(_core, m) {
  m.doc() = "graspsim's C++ core: scenes, offline runs, the step-by-step session";
  graspsim::python::bind_scene(m);
  graspsim::python::bind_result(m);
  graspsim::python::bind_session(m);
}
