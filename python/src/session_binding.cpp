// graspsim.Session: a scene compiled once, then ticked from Python with device samples, for
// scripted experiments and learning. Each tick is the session's combined tick (session_tick.cpp)
// on the samples given: no devices, no haptic loop (so none of its force clamp or ramp-in), the
// commands as the tick computed them. The recording is in memory, room for the scene's duration.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cstring>
#include <stdexcept>

#include "python/src/bindings.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/session/session.hpp"
#include "scenes/session/session_bytes.hpp"
#include "sim/hash.hpp"

namespace graspsim::python {
namespace {

// The scene a save belongs to: FNV-1a of its JSON document's text (the loader's input, so two
// Sessions of the same file or dict agree, in any process).
std::uint64_t scene_hash(const Scene& scene) {
  const std::string text = scene.doc.dump();
  sim::Fnv1a h;
  h.bytes(text.data(), text.size());
  return h.value;
}

struct SessionError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Session {
 public:
  Session(const Scene& scene, bool record) {
    scenes::SceneDescription description = scene.description;
    {
      py::gil_scoped_release release;
      model_ = scenes::compile_session(std::move(description), scenes::CompileOptions{data_dir()});
      state_ = std::make_unique<scenes::SessionState>(*model_);
      recording_ = record ? scenes::make_recording(*model_) : scenes::Recording(model_->column_names, 0);
      scenes::size_snapshots(*model_, snapshots_);
    }
    samples_.resize(model_->devices());
    commands_.resize(model_->devices());
    scene_hash_ = scene_hash(scene);
  }

  std::size_t fingers() const { return model_->fingers.size(); }
  // Rows of a tick's samples and commands: one per haptic finger, then the wrist device's (a
  // scene's "wrist_from": {"device"}; its rotation is zero from here, its command always zero).
  std::size_t devices() const { return model_->devices(); }
  std::string rows_words() const {
    return std::to_string(devices()) + (model_->wrist_device ? " devices (the haptic fingers, then the wrist)" : " haptic fingers");
  }

  // The samples as (n, 3) metres, each device's position; buttons: one mask per device.
  void read_samples(const py::handle& positions, const py::handle& buttons) {
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(positions);
    if (!a) {
      PyErr_Clear();
      throw py::type_error("tick: give the device positions as an (n, 3) array or list of metres, n = " + rows_words());
    }
    const bool empty = devices() == 0 && a.size() == 0;
    if (!empty && (a.ndim() != 2 || static_cast<std::size_t>(a.shape(0)) != devices() || a.shape(1) != 3)) {
      std::string shape;
      for (py::ssize_t d = 0; d < a.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(a.shape(d));
      throw py::value_error("tick: the positions have shape (" + shape + "); the scene has " + rows_words() + ": give (" +
                            std::to_string(devices()) + ", 3) metres, one row per finger in the scene's order" +
                            (model_->wrist_device ? ", then the wrist's" : ""));
    }
    const double* p = a.data();
    const double t = static_cast<double>(state_->tick) * model_->dt_s;
    for (std::size_t i = 0; i < devices(); ++i) {
      haptics::DeviceSample& s = samples_[i];
      s.position_m = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
      s.timestamp_s = t;
      s.sequence = state_->tick;
      s.status = haptics::DeviceStatus::ok;
      s.buttons = 0;
    }
    if (!buttons.is_none()) {
      const auto masks = buttons.cast<std::vector<std::uint32_t>>();
      if (masks.size() != devices()) {
        throw py::value_error("tick: " + std::to_string(masks.size()) + " button masks for " + rows_words() +
                              ": give one per device (bit i = button i)");
      }
      for (std::size_t i = 0; i < devices(); ++i) samples_[i].buttons = masks[i];
    }
  }

  scenes::SessionStatus tick_once() {
    return scenes::tick(*model_, *state_, samples_, commands_, recording_, snapshots_);
  }

  void raise_on(scenes::SessionStatus status) const {
    if (status != scenes::SessionStatus::ok) throw SessionError(scenes::explain_status(*model_, *state_));
  }

  py::array_t<double> tick(const py::handle& positions, const py::handle& buttons) {
    read_samples(positions, buttons);
    raise_on(tick_once());
    py::array_t<double> out({static_cast<py::ssize_t>(devices()), py::ssize_t{3}});
    double* o = out.mutable_data();
    for (std::size_t i = 0; i < devices(); ++i) std::memcpy(o + 3 * i, &commands_[i].force_n.x, 3 * sizeof(double));
    return out;
  }

  // The C++ side of the Python-versus-C++ tick measurement (bench/python/tick_cost.py): ticks on
  // positions[k] (k ticks of (n, 3)), each timed alone on the steady clock, in nanoseconds.
  py::array_t<std::int64_t> time_ticks(const py::array_t<double, py::array::c_style | py::array::forcecast>& positions) {
    if (positions.ndim() != 3 || static_cast<std::size_t>(positions.shape(1)) != devices() || positions.shape(2) != 3) {
      throw py::value_error("_time_ticks: give (ticks, " + std::to_string(devices()) + ", 3) positions");
    }
    const std::size_t ticks = static_cast<std::size_t>(positions.shape(0));
    py::array_t<std::int64_t> ns(static_cast<py::ssize_t>(ticks));
    std::int64_t* out = ns.mutable_data();
    const double* p = positions.data();
    for (std::size_t k = 0; k < ticks; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      for (std::size_t i = 0; i < devices(); ++i) {
        const double* q = p + (k * devices() + i) * 3;
        samples_[i].position_m = {q[0], q[1], q[2]};
        samples_[i].timestamp_s = static_cast<double>(state_->tick) * model_->dt_s;
        samples_[i].sequence = state_->tick;
        samples_[i].status = haptics::DeviceStatus::ok;
      }
      const scenes::SessionStatus s = tick_once();
      const auto t1 = std::chrono::steady_clock::now();
      raise_on(s);
      out[k] = std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
    }
    return ns;
  }

  // The whole state as bytes (scenes/session/session_bytes.hpp): they restore into any Session of
  // the same scene, in this process or another.
  py::bytes save() const {
    const std::vector<std::uint8_t> bytes = scenes::save_session(*model_, *state_, scene_hash_);
    return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  }

  void restore(const py::bytes& data) {
    const std::string_view bytes = data;
    try {
      scenes::restore_session(*model_, {reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, scene_hash_, *state_);
    } catch (const std::invalid_argument& e) {
      throw py::value_error(e.what());
    }
  }

  std::uint64_t state_hash() const { return scenes::hash_session(*state_); }
  std::uint64_t tick_index() const { return state_->tick; }
  const scenes::SessionModel& model() const { return *model_; }
  const scenes::Recording& recording() const { return recording_; }
  void reset() {
    scenes::reset_session(*model_, *state_);
    recording_.clear();
  }

 private:
  std::unique_ptr<scenes::SessionModel> model_;
  std::unique_ptr<scenes::SessionState> state_;
  scenes::Recording recording_;
  scenes::SnapshotBuffer snapshots_;
  std::vector<haptics::DeviceSample> samples_;
  std::vector<haptics::DeviceCommand> commands_;
  std::uint64_t scene_hash_ = 0;  ///< what save() writes and restore() asks of the bytes
};

// The rows ticked so far, column by column: strided views on the in-memory recording.
py::dict columns_of(const py::object& self) {
  const Session& s = self.cast<const Session&>();
  const scenes::Recording& rec = s.recording();
  py::dict out;
  const std::size_t rows = rec.rows(), columns = rec.columns();
  for (std::size_t c = 0; c < columns; ++c) {
    const double* base = rec.capacity() == 0 ? nullptr : rec.row(0).data() + c;
    py::array_t<double> column({static_cast<py::ssize_t>(rows)}, {static_cast<py::ssize_t>(columns * sizeof(double))}, base, self);
    column.attr("flags").attr("writeable") = false;
    out[py::str(rec.column_names()[c])] = std::move(column);
  }
  return out;
}

}  // namespace

void bind_session(py::module_& m) {
  py::register_exception<SessionError>(m, "SessionError", PyExc_RuntimeError);
  py::class_<Session>(m, "Session", "A scene compiled once, ticked step by step with device samples from Python")
      .def(py::init<const Scene&, bool>(), py::arg("scene"), py::arg("record") = true)
      .def("tick", &Session::tick, py::arg("positions"), py::arg("buttons") = py::none(),
           "One tick on the devices' positions ((n, 3) metres: the fingers', then the wrist device's if any); returns the commands, (n, 3) newtons in each "
           "device's frame. Raises SessionError when the tick refused its inputs (zero force was sent)")
      .def("save", &Session::save, "The whole state now, as bytes that restore() takes in any Session of the same scene (any process)")
      .def("restore", &Session::restore, py::arg("save"), "Back to the state save() gave")
      .def("reset", &Session::reset, "Back to the scene's start")
      .def("state_hash", &Session::state_hash, "The session state's hash (as graspsim.run's state_hash)")
      .def_property_readonly("tick_index", &Session::tick_index, "Ticks done")
      .def_property_readonly("finger_count", &Session::fingers)
      .def_property_readonly("device_count", &Session::devices,
                             "Rows of tick()'s positions and commands: the haptic fingers, then the wrist device if the scene has one")
      .def_property_readonly("dt_s", [](const Session& s) { return s.model().dt_s; })
      .def_property_readonly("ticks", [](const Session& s) { return s.model().ticks; }, "The scene's duration in ticks")
      .def_property_readonly("column_names", [](const Session& s) { return s.recording().column_names(); })
      .def_property_readonly("columns", &columns_of, "The rows recorded so far: column name -> float64 view")
      .def("_time_ticks", &Session::time_ticks, py::arg("positions"), "Times each C++ tick on positions[k] (ns)");
}

}  // namespace graspsim::python
