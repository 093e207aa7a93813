// JSON values to Python objects and back, for scenes given as dicts and summaries returned as
// dicts. Booleans are tested before integers: Python's bool is an int.
#include <cmath>

#include "python/src/bindings.hpp"

namespace graspsim::python {

py::object to_python(const nlohmann::ordered_json& value) {
  switch (value.type()) {
    case nlohmann::ordered_json::value_t::object: {
      py::dict d;
      for (const auto& [key, item] : value.items()) d[py::str(key)] = to_python(item);
      return d;
    }
    case nlohmann::ordered_json::value_t::array: {
      py::list l;
      for (const auto& item : value) l.append(to_python(item));
      return l;
    }
    case nlohmann::ordered_json::value_t::string:
      return py::str(value.get_ref<const std::string&>());
    case nlohmann::ordered_json::value_t::boolean:
      return py::bool_(value.get<bool>());
    case nlohmann::ordered_json::value_t::number_integer:
      return py::int_(value.get<std::int64_t>());
    case nlohmann::ordered_json::value_t::number_unsigned:
      return py::int_(value.get<std::uint64_t>());
    case nlohmann::ordered_json::value_t::number_float:
      return py::float_(value.get<double>());
    default:
      return py::none();
  }
}

nlohmann::ordered_json to_json(const py::handle& value, const std::string& where) {
  const std::string at = where.empty() ? "the scene" : where;
  if (value.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::int_>(value)) {
    try {
      return value.cast<std::int64_t>();
    } catch (const py::cast_error&) {
    }
    try {
      return value.cast<std::uint64_t>();
    } catch (const py::cast_error&) {
    }
    throw py::value_error(at + ": " + py::repr(value).cast<std::string>() + " does not fit in 64 bits");
  }
  if (py::isinstance<py::float_>(value)) {
    const double v = value.cast<double>();
    if (!std::isfinite(v)) throw py::value_error(at + ": " + py::repr(value).cast<std::string>() + " is not a JSON number: give a finite one");
    return v;
  }
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::dict>(value)) {
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    for (const auto& [k, v] : value.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k)) throw py::type_error(at + ": a key " + py::repr(k).cast<std::string>() + ": keys are strings");
      const std::string key = k.cast<std::string>();
      out[key] = to_json(v, where + "/" + key);
    }
    return out;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    std::size_t i = 0;
    for (const auto& item : value) out.push_back(to_json(item, where + "/" + std::to_string(i++)));
    return out;
  }
  // numpy scalars and arrays: as the Python numbers and lists they stand for
  if (py::hasattr(value, "tolist")) return to_json(value.attr("tolist")(), where);
  throw py::type_error(at + ": a " + py::str(value.get_type().attr("__name__")).cast<std::string>() +
                       " is not a JSON value: give a dict, list, str, number, bool or None");
}

}  // namespace graspsim::python
