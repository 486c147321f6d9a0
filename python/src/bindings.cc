#include "bindings.h"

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
