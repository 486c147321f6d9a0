#include "bindings.h"

#include <cerrno>
#include <cstring>
#include <fstream>

#include "sailtraj/lib/constants.h"

namespace sailtraj::python {

Array VectorToArray(const std::vector<double>& v) {
  Array a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

State6d StateFromArray(const Array& a, const std::string& name) {
  if (a.ndim() != 1 || a.shape(0) != 6)
    throw py::value_error(name + ": expected 6 numbers [x, y, z, vx, vy, vz], got shape " +
                          std::string(py::str(a.attr("shape"))));
  State6d x;
  for (int i = 0; i < 6; ++i) {
    x(i) = a.at(i);
    if (!std::isfinite(x(i)))
      throw py::value_error(name + "[" + std::to_string(i) + "] = " + std::to_string(x(i)) +
                            " is not finite");
  }
  return x;
}

std::vector<double> ArrayToVector(const Array& a, const std::string& name) {
  if (a.ndim() != 1) throw py::value_error(name + ": expected a 1-D array");
  std::vector<double> v(a.data(), a.data() + a.size());
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw py::value_error(name + "[" + std::to_string(i) + "] is not finite");
  return v;
}

py::dict ElementsDict(const KeplerElements& k) {
  py::dict d;
  d["a_km"] = k.a_km;
  d["e"] = k.e;
  d["i_deg"] = k.i * kRadToDeg;
  d["raan_deg"] = k.raan * kRadToDeg;
  d["argp_deg"] = k.argp * kRadToDeg;
  d["ta_deg"] = k.ta * kRadToDeg;
  d["perigee_altitude_km"] = k.PerigeeRadiusKm() - kEarthRadiusKm;
  d["apogee_altitude_km"] = k.ApogeeRadiusKm() - kEarthRadiusKm;
  return d;
}

nlohmann::json JsonOf(const py::handle& v) {
  if (PyBool_Check(v.ptr())) return v.cast<bool>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (PyLong_Check(v.ptr()) || (!PyFloat_Check(v.ptr()) && PyIndex_Check(v.ptr()))) {
    const py::int_ i = py::reinterpret_steal<py::int_>(PyNumber_Index(v.ptr()));
    int overflow = 0;
    const long long x = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
    if (overflow == 0) return x;
    return overflow > 0 ? std::numeric_limits<double>::infinity()
                        : -std::numeric_limits<double>::infinity();
  }
  if (PyFloat_Check(v.ptr()) || py::hasattr(v, "__float__")) {
    const double x = PyFloat_AsDouble(v.ptr());
    if (x == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      return nullptr;
    }
    return x;
  }
  return nullptr;
}

nlohmann::json CheckPyField(const FieldSpec& field, const py::handle& value) {
  const nlohmann::json j = JsonOf(value);
  // Quoted as the user typed it: repr() (True, 0.1), but a str as JSON quotes it, as the
  // mission reader and the command line do.
  // (a numpy scalar as the number it holds).
  const std::string shown = j.is_string() || j.is_number_integer() ? ""
                            : j.is_number_float()
                                ? std::string(py::repr(py::float_(j.get<double>())))
                                : std::string(py::repr(value));
  try {
    // A non-finite float is a number outside every range (JSON has none: CheckField sees it
    // only from here and from flags).
    return CheckField(field, j, shown);
  } catch (const FieldError& e) {
    if (e.wrong_type()) throw py::type_error(e.what());
    throw py::value_error(e.what());
  }
}

void SetMissionFieldPy(Mission* mission, const FieldSpec& field, const py::handle& value) {
  SetMissionField(mission, field, CheckPyField(field, value));
}

std::string PathOf(const std::string& what, const py::handle& path) {
  if (py::isinstance<py::str>(path)) return path.cast<std::string>();
  const py::object os = py::module_::import("os");
  if (py::isinstance(path, os.attr("PathLike"))) {
    const py::object s = os.attr("fspath")(path);
    if (py::isinstance<py::str>(s)) return s.cast<std::string>();
  }
  throw py::type_error(what + ": expected a file path (str or os.PathLike), got " +
                       std::string(py::repr(path)));
}

void RequireFile(const std::string& what, const py::handle& path) {
  const std::string p = PathOf(what, path);
  std::ifstream in(p);
  if (in) return;
  const int err = errno != 0 ? errno : ENOENT;
  const std::string text = what + ": " + std::strerror(err);
  PyObject* args = Py_BuildValue("(iss)", err, text.c_str(), p.c_str());
  PyErr_SetObject(err == ENOENT ? PyExc_FileNotFoundError : PyExc_OSError, args);
  Py_XDECREF(args);
  throw py::error_already_set();
}

void Kwargs::Field(const char* keyword, Mission* mission) {
  const FieldSpec* f = FindKeyword(keyword);
  if (!f) throw std::logic_error(std::string("no field for the keyword ") + keyword);
  if (const auto v = Checked(keyword, *f)) SetMissionField(mission, *f, *v);
}

std::optional<nlohmann::json> Kwargs::Checked(const char* keyword, const FieldSpec& field) {
  known_.push_back(keyword);
  if (!kwargs_.contains(keyword)) return std::nullopt;
  return CheckPyField(field, kwargs_[keyword]);
}

void Kwargs::RejectUnknown() const {
  for (const auto& item : kwargs_) {
    const std::string key = py::str(item.first);
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    std::string list;
    for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
    throw py::value_error(what_ + ": unknown option '" + key + "' (known: " + list + ")");
  }
}

bool InterruptibleCall::ShouldAbort() {
  if (abort_) return true;
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) {
    error_.emplace();  // takes the pending KeyboardInterrupt
    abort_ = true;
  }
  return abort_;
}

void InterruptibleCall::Report(const py::object& callback, const py::object& arg) {
  if (callback.is_none() || abort_) return;
  try {
    const py::object r = callback(arg);
    if (!r.is_none() && !r.cast<bool>()) abort_ = stopped_by_callback_ = true;
  } catch (py::error_already_set& e) {
    error_.emplace(std::move(e));
    abort_ = true;
  }
}

void InterruptibleCall::Rethrow() {
  if (error_) {
    py::error_already_set e = std::move(*error_);
    error_.reset();
    throw e;
  }
}

}  // namespace sailtraj::python
