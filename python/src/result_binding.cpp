// graspsim.run and graspsim.Result: a scene run offline (run_scene, as `graspsim run` runs it)
// with the GIL released, its expectations measured and its summary made as the program makes
// them; the recording read back once into one block the Result owns, each column a NumPy view
// on it.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "haptics/file_io.hpp"
#include "haptics/numbers.hpp"
#include "python/src/bindings.hpp"
#include "scenes/format/json_reader.hpp"
#include "haptics/registry.hpp"
#include "scenes/session/check.hpp"
#include "scenes/session/outputs.hpp"
#include "scenes/session/run.hpp"

namespace graspsim::python {
namespace {

struct Result {
  scenes::RunResult run;
  std::vector<scenes::ExpectationResult> expectations;
  std::string summary;  ///< summary.json's text
  int every = 1;        ///< forces.csv's rows: every Nth tick
  /// The recording column by column (column c is rows values from c * rows): read back from
  /// the row file once, so that each column is a contiguous NumPy view.
  std::vector<double> block;
  std::size_t rows = 0;
};

// Throws the OSError a file operation stands for.
[[noreturn]] void raise_os_error(const std::exception& e) {
  PyErr_SetString(PyExc_OSError, e.what());
  throw py::error_already_set();
}

void read_columns(Result& r) {
  const scenes::Recording& rec = r.run.recording;
  r.rows = rec.rows();
  const std::size_t columns = rec.columns();
  r.block.resize(r.rows * columns);
  for (std::size_t i = 0; i < r.rows; ++i) {
    const std::span<const double> row = rec.row(i);
    for (std::size_t c = 0; c < columns; ++c) r.block[c * r.rows + i] = row[c];
  }
}

std::unique_ptr<Result> run(const Scene& scene, std::optional<double> duration_s, std::optional<std::string> out,
                            std::optional<int> log_every) {
  scenes::SceneDescription description = scene.description;  // copied under the GIL
  if (duration_s) {
    if (!std::isfinite(*duration_s) || *duration_s < 0.0) {
      throw scenes::SceneError("run(duration_s=" + haptics::format_number(*duration_s) + "): give a number of seconds, 0 or more");
    }
    description.duration_s = *duration_s;
  }
  auto r = std::make_unique<Result>();
  r->every = log_every.value_or(description.outputs.log_every);
  if (r->every < 1 || r->every > 1000000) {
    throw scenes::SceneError("run(log_every=" + std::to_string(r->every) + "): give every how many ticks, 1 to 1000000");
  }
  const haptics::Registry registry = haptics::default_registry();  // offline: no hardware backends
  scenes::RunOptions options;
  options.compile.data_dir = data_dir();
  options.registry = &registry;
  if (out) {
    try {
      haptics::prepare_output_dir(*out, "out");
    } catch (const std::runtime_error& e) {
      raise_os_error(e);
    }
    // as `graspsim run --out`: forces.csv streamed as the run goes, the row file beside it
    options.forces_csv_path = (std::filesystem::path(*out) / "forces.csv").string();
    options.log_every = r->every;
    options.recording_dir = *out;
  }
  std::string write_error;
  {
    py::gil_scoped_release release;
    r->run = scenes::run_scene(std::move(description), options);
    r->expectations = scenes::evaluate_expectations(*r->run.model, r->run.recording);
    if (out) {
      try {
        scenes::write_outputs(*out, r->run, r->expectations, r->every);
      } catch (const std::runtime_error& e) {
        write_error = e.what();
      }
    }
    r->summary = scenes::summary_json(r->run, r->expectations);
    read_columns(*r);
  }
  if (!write_error.empty()) raise_os_error(std::runtime_error(write_error));
  return r;
}

// Why the run did not finish as asked, in the words `graspsim run` exits with; "" when it did.
std::string error_of(const Result& r) {
  const scenes::RunResult& run = r.run;
  if (!run.recording_error.empty()) return "the recording could not be written: " + run.recording_error;
  if (run.loop.reason != haptics::StopReason::requested || !run.session_error.empty()) {
    return "the run stopped early: " + run.loop.message + (run.session_error.empty() ? "" : "; " + run.session_error);
  }
  return "";
}

py::dict columns_of(const py::object& self) {
  const Result& r = self.cast<const Result&>();
  py::dict out;
  const std::vector<std::string>& names = r.run.recording.column_names();
  for (std::size_t c = 0; c < names.size(); ++c) {
    // a view on the block, which keeps the Result alive; read-only, as a recording is
    py::array_t<double> column({static_cast<py::ssize_t>(r.rows)}, {static_cast<py::ssize_t>(sizeof(double))},
                               r.block.data() + c * r.rows, self);
    column.attr("flags").attr("writeable") = false;
    out[py::str(names[c])] = std::move(column);
  }
  return out;
}

}  // namespace

void bind_result(py::module_& m) {
  py::class_<Result>(m, "Result", "What graspsim.run gives: the summary, the expectations, the state hash, the recording")
      .def_property_readonly("summary", [](const Result& r) { return to_python(nlohmann::ordered_json::parse(r.summary)); },
                             "summary.json as a dict")
      .def_property_readonly("expectations",
                             [](const Result& r) {
                               py::list l;
                               for (const scenes::ExpectationResult& e : r.expectations) l.append(to_python(scenes::expectation_json(e)));
                               return l;
                             },
                             "Each expectation as `graspsim check` reports it")
      .def_property_readonly("passed",
                             [](const Result& r) {
                               for (const scenes::ExpectationResult& e : r.expectations)
                                 if (!e.passed) return false;
                               return true;
                             },
                             "Every expectation passed")
      .def_property_readonly("state_hash", [](const Result& r) { return r.run.final_hash; }, "The session state's hash at the end")
      .def_property_readonly("columns", &columns_of, "Column name -> 1-D float64 array, a view on the recording this Result holds")
      .def_property_readonly("column_names", [](const Result& r) { return r.run.recording.column_names(); })
      .def_property_readonly("rows", [](const Result& r) { return r.rows; })
      .def_property_readonly("ticks", [](const Result& r) { return r.run.loop.ticks; })
      .def_property_readonly("wall_s", [](const Result& r) { return r.run.wall_s; })
      .def_property_readonly("error", [](const Result& r) -> std::optional<std::string> {
        std::string e = error_of(r);
        if (e.empty()) return std::nullopt;
        return e;
      }, "Why the run stopped early or lost rows (as `graspsim run` says it), or None")
      .def_property_readonly("forces_csv_path", [](const Result& r) -> std::optional<std::string> {
        if (r.run.forces_csv_path.empty()) return std::nullopt;
        return r.run.forces_csv_path;
      }, "forces.csv as run(out=DIR) wrote it, or None")
      .def("forces_csv", [](const Result& r) { return py::bytes(scenes::forces_csv(*r.run.model, r.run.recording, r.every)); },
           "forces.csv's bytes, as `graspsim run` writes them")
      .def("write", [](const Result& r, const std::string& dir) {
        try {
          haptics::prepare_output_dir(dir, "write()");
          scenes::write_outputs(dir, r.run, r.expectations, r.every);
        } catch (const std::runtime_error& e) {
          raise_os_error(e);
        }
      }, py::arg("dir"), "Writes forces.csv (unless run(out=) streamed it) and summary.json into dir");

  m.def("run", &run, py::arg("scene"), py::arg("duration_s") = py::none(), py::arg("out") = py::none(),
        py::arg("log_every") = py::none(),
        "Runs the scene offline, as `graspsim run` does, with the GIL released; out=DIR also writes forces.csv and "
        "summary.json there");
}

}  // namespace graspsim::python
