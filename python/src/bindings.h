// Shared pieces of the Python bindings: numpy conversions, keyword-argument options that
// name the field in their ValueError, and the guard that runs a long call without the GIL
// while Ctrl-C and a Python progress callback can still stop it.
#pragma once

#include <pybind11/complex.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "sailtraj/lib/kepler_elements.h"
#include "sailtraj/lib/sail_model.h"
#include "sailtraj/scenarios/formats/field_reader.h"
#include "sailtraj/scenarios/formats/mission.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"

namespace sailtraj::python {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Rows of fixed-size vectors <-> an (n, k) array.
template <typename Vec>
Array RowsToArray(const std::vector<Vec>& rows, int k) {
  Array a({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(k)});
  auto m = a.mutable_unchecked<2>();
  for (size_t i = 0; i < rows.size(); ++i)
    for (int j = 0; j < k; ++j) m(i, j) = rows[i](j);
  return a;
}
Array VectorToArray(const std::vector<double>& v);
// `a` marked read-only: for arrays that copy an object's data, where a write would be lost.
template <typename A>
A ReadOnly(A a) {
  a.attr("flags").attr("writeable") = false;
  return a;
}
// A (6,) state; ValueError naming `name` otherwise.
State6d StateFromArray(const Array& a, const std::string& name);
std::vector<double> ArrayToVector(const Array& a, const std::string& name);
// Osculating elements as a dict: a_km, e, i/raan/argp/ta in degrees, perigee and apogee
// altitudes [km].
py::dict ElementsDict(const KeplerElements& k);

// A Python value as the field reader's JSON: bool, int (or any __index__ but bool), float (or
// any __float__), str; anything else is JSON null, which every field refuses as a wrong type.
nlohmann::json JsonOf(const py::handle& value);
// A Python value checked against a field of the table (field_reader.h): the checked JSON value;
// TypeError (wrong type) or ValueError naming the field, the value as repr() shows it and what
// the field allows.
nlohmann::json CheckPyField(const FieldSpec& field, const py::handle& value);
// Sets a mission field from a Python value (as CheckPyField).
void SetMissionFieldPy(Mission* mission, const FieldSpec& field, const py::handle& value);
// Raises FileNotFoundError for `path` unless it names a readable file ("what: ..." message).
void RequireFile(const std::string& what, const py::handle& path);
// A path argument (str or os.PathLike) as text; TypeError naming `what` otherwise.
std::string PathOf(const std::string& what, const py::handle& path);

// Keyword arguments applied to an options struct: each known key sets its field, an unknown
// key raises ValueError naming it and listing the known ones.
class Kwargs {
 public:
  Kwargs(const py::kwargs& kwargs, std::string what) : kwargs_(kwargs), what_(std::move(what)) {}
  // A keyword that names a field of the table (field_reader.h, FindKeyword): checked there and
  // set in *mission.
  void Field(const char* keyword, Mission* mission);
  // The keyword's value checked against `field` (nullopt when the keyword is absent).
  std::optional<nlohmann::json> Checked(const char* keyword, const FieldSpec& field);
  template <typename T>
  void Set(const char* key, T* field) {
    known_.push_back(key);
    if (!kwargs_.contains(key)) return;
    const py::object v = kwargs_[key];
    // bool is not a number here (pybind11 would take True as 1).
    const bool bool_for_number =
        std::is_arithmetic_v<T> && !std::is_same_v<T, bool> && PyBool_Check(v.ptr());
    try {
      if (!bool_for_number) {
        *field = v.cast<T>();
        return;
      }
    } catch (const py::cast_error&) {
    }
    throw py::type_error(what_ + ": " + key + ": expected " + TypeName<T>() + ", got " +
                         std::string(py::repr(v)));
  }
  template <typename T>
  static const char* TypeName() {
    if constexpr (std::is_same_v<T, bool>)
      return "true or false";
    else if constexpr (std::is_integral_v<T>)
      return "an integer";
    else if constexpr (std::is_floating_point_v<T>)
      return "a number";
    else if constexpr (std::is_same_v<T, std::string>)
      return "a string";
    else
      return "another type";
  }
  // Raises ValueError for any key that no Set call named.
  void RejectUnknown() const;

 private:
  const py::kwargs& kwargs_;
  std::string what_;
  std::vector<std::string> known_;
};

// Runs a long library call with the GIL released. The library polls ShouldAbort(): it takes
// the GIL, checks for Ctrl-C (PyErr_CheckSignals) and reports whether the user's callback
// asked to stop. Python runs signal handlers in the main thread only, so Ctrl-C is seen when
// the polls come from the calling thread (the solvers' hooks, LoslMapOptions::should_abort);
// a poll from a worker thread only reports a stop already requested. Afterwards Rethrow()
// raises what Python raised (KeyboardInterrupt, an exception of the callback), if anything.
class InterruptibleCall {
 public:
  bool ShouldAbort();
  // Calls `callback(arg)`; the caller holds the GIL. False (or an exception) requests a stop.
  void Report(const py::object& callback, const py::object& arg);
  bool stopped_by_callback() const { return stopped_by_callback_; }
  void Rethrow();

 private:
  std::atomic<bool> abort_{false};  // read without the GIL by ShouldAbort's fast path
  bool stopped_by_callback_ = false;
  std::optional<py::error_already_set> error_;
};

// A Mission, a mission file path (read into *storage), or None (nullptr); bind_design.cc.
const Mission* MissionOf(const py::object& mission, std::optional<Mission>* storage);
// The target orbit: `sso` when given, else the mission's (read or generated); ValueError when
// neither is given.
// TypeError naming `name` when `sso` is neither None nor an Orbit.
OrbitTable TargetOf(const py::object& sso, const Mission* mission, const char* name = "sso");

void BindPhysics(py::module_& m);
void BindOrbits(py::module_& m);
void BindDesign(py::module_& m);
void BindOptimize(py::module_& m);
void BindStudy(py::module_& m);
void BindPoleSitter(py::module_& m);
void BindDgeo(py::module_& m);
void BindPoleSitterTransfer(py::module_& m);

}  // namespace sailtraj::python
