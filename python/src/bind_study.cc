// What a distributed study needs from the extension: one guess as a task (the record
// `sailtraj batch` writes and the solution files' text). (Mission, Orbit and Solution pickle
// through their JSON text, defined with their classes, so that Dask can send them to workers.)
#include <nlohmann/json.hpp>

#include "bindings.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/design/guess_task.h"
#include "sailtraj/scenarios/design/mission.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"

namespace sailtraj::python {
namespace {

py::dict RunGuessTaskPy(const OrbitTable& target, const Mission& mission, int guess, bool pair,
                        double time_limit_s, const std::string& file_prefix,
                        const std::string& orbit_file) {
  if (!(time_limit_s >= 0))
    throw py::value_error("time_limit_s: value " + std::to_string(time_limit_s) +
                          " must be >= 0 (0: no limit)");
  GuessTaskOptions o;
  o.pair = pair;
  o.time_limit_s = time_limit_s;
  o.file_prefix = file_prefix;
  o.orbit_file = orbit_file;
  std::string record;
  std::vector<std::pair<std::string, std::string>> files;
  std::string outcome;
  {
    // Without the GIL: a Dask worker's event loop (heartbeats) runs on while the task does.
    py::gil_scoped_release release;
    GuessTaskResult r = RunGuessTask(target, mission, guess, o);
    record = r.record.dump();
    for (const auto& [name, solution] : r.files) files.emplace_back(name, SolutionToText(solution));
    outcome = std::move(r.outcome);
  }
  py::dict d;
  d["record"] = py::module_::import("json").attr("loads")(record);
  d["files"] = files;
  d["outcome"] = outcome;
  return d;
}

}  // namespace

void BindStudy(py::module_& m) {
  using namespace py::literals;
  m.def("run_guess_task", &RunGuessTaskPy,
        "One guess of a study, as `sailtraj batch` runs it: the design process, verification\n"
        "of every stage's solution, spacecraft 2 when pair and the transfer verified.\n"
        "Returns a dict: record (the batch's results.jsonl record without id and wall_s),\n"
        "files (list of (file name, sailtraj.solution.v1 text), the names file_prefix +\n"
        "'guess_K_<stage>.json' as the record gives them) and outcome (a progress line).\n"
        "time_limit_s > 0 stops the design at the first solver iteration past it and records\n"
        "stage 'timeout'. Runs without the GIL.",
        "target"_a, "mission"_a, "guess"_a, "pair"_a = true, "time_limit_s"_a = 0.0,
        "file_prefix"_a = "", "orbit_file"_a = "");
}

}  // namespace sailtraj::python
