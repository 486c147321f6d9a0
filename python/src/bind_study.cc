// What a distributed study needs from the extension: one guess as a task (the record
// `sailtraj batch` writes and the solution files' text), and which guesses pose the same
// problem, so that a task designs it once for all of them (D96). (Mission, Orbit and Solution
// pickle through their JSON text, defined with their classes, so that Dask can send them to
// workers; a GuessDesign stays in the process that made it.)
#include <nlohmann/json.hpp>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <cstdlib>

#include "bindings.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/formats/mission.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "sailtraj/scenarios/study/guess_task.h"
#include "sailtraj/scenarios/study/same_problem.h"

namespace sailtraj::python {
namespace {

py::dict RunGuessTaskPy(const OrbitTable& target, const Mission& mission, int guess, bool pair,
                        double time_limit_s, const std::string& file_prefix,
                        const std::string& orbit_file, std::shared_ptr<GuessDesign> same_problem) {
  if (!(time_limit_s >= 0))
    throw py::value_error("time_limit_s: value " + std::to_string(time_limit_s) +
                          " must be >= 0 (0: no limit)");
  GuessTaskOptions o;
  o.pair = pair;
  o.time_limit_s = time_limit_s;
  o.file_prefix = file_prefix;
  o.orbit_file = orbit_file;
  o.same_problem = std::move(same_problem);
  std::string record;
  std::shared_ptr<const GuessDesign> design;
  std::vector<std::pair<std::string, std::string>> files;
  std::string outcome;
  {
    // Without the GIL: a Dask worker's event loop (heartbeats) runs on while the task does.
    py::gil_scoped_release release;
    GuessTaskResult r = RunGuessTask(target, mission, guess, o);
    record = r.record.dump();
    for (const auto& [name, solution] : r.files) files.emplace_back(name, SolutionToText(solution));
    outcome = std::move(r.outcome);
    design = std::move(r.design);
  }
  py::dict d;
  d["record"] = py::module_::import("json").attr("loads")(record);
  d["files"] = files;
  d["outcome"] = outcome;
  d["design"] = design ? py::cast(std::const_pointer_cast<GuessDesign>(design)) : py::none();
  return d;
}

// Dask's nanny starts its workers with MALLOC_TRIM_THRESHOLD_=65536 (distributed's
// nanny.pre-spawn-environ). Setting it also switches off glibc's growing mmap threshold, so
// every block above 128 KiB (a design's Jacobian, factor and step vectors, allocated anew each
// iteration) is mapped and unmapped again, page faults and all: a design took 1.3-1.8x as long
// (D99). In such a process this restores what the growing threshold reaches by itself: blocks
// up to 32 MiB from the heap, trimmed beyond 64 MiB. True when it did so.
bool KeepLargeBlocksOnTheHeap() {
#if defined(__GLIBC__)
  if (std::getenv("MALLOC_TRIM_THRESHOLD_") == nullptr) return false;
  return mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1 && mallopt(M_TRIM_THRESHOLD, 64 << 20) == 1;
#else
  return false;
#endif
}

std::vector<int> SameProblemPy(const OrbitTable& target, const Mission& mission,
                               const std::vector<int>& guesses, int threads) {
  if (threads < 1)
    throw py::value_error("threads: value " + std::to_string(threads) + " must be >= 1");
  py::gil_scoped_release release;
  return SameProblemRepresentatives(target, mission, guesses, threads);
}

}  // namespace

void BindStudy(py::module_& m) {
  using namespace py::literals;
  py::class_<GuessDesign, std::shared_ptr<GuessDesign>>(
      m, "GuessDesign",
      "What run_guess_task designed (the transfer and spacecraft 2), for a later guess of the\n"
      "same problem in the same process (same_problem=). Opaque; not picklable.")
      .def_property_readonly(
          "guess", [](const GuessDesign& d) { return d.id; }, "the guess that designed it")
      .def("__repr__", [](const GuessDesign& d) {
        return "<sailtraj.GuessDesign of guess " + std::to_string(d.id) + ">";
      });
  m.def("_keep_large_blocks_on_the_heap", &KeepLargeBlocksOnTheHeap,
        "In a process started with MALLOC_TRIM_THRESHOLD_ set (a Dask nanny's worker), sets\n"
        "glibc's mmap threshold to 32 MiB and its trim threshold to 64 MiB, as glibc's own\n"
        "growing threshold would; True when it did (sailtraj.study's tasks call it, D99).");
  m.def("same_problem_representatives", &SameProblemPy,
        "For each guess of the mission's grid in `guesses`, the first guess of the list that\n"
        "poses the same problem (the same initial guess to the bit: two windows of one arrival\n"
        "phase whose LOSL arcs are cut at the same flyby), the guess itself when none does.\n"
        "Builds the initial guesses on `threads` threads (about 6 ms each). ValueError for a\n"
        "guess outside the grid.",
        "target"_a, "mission"_a, "guesses"_a, "threads"_a = 1);
  m.def("run_guess_task", &RunGuessTaskPy,
        "One guess of a study, as `sailtraj batch` runs it: the design process, verification\n"
        "of every stage's solution, spacecraft 2 when pair and the transfer verified.\n"
        "Returns a dict: record (the batch's results.jsonl record without id and wall_s),\n"
        "files (list of (file name, sailtraj.solution.v1 text), the names file_prefix +\n"
        "'guess_K_<stage>.json' as the record gives them) and outcome (a progress line).\n"
        "time_limit_s > 0 stops the design at the first solver iteration past it and records\n"
        "stage 'timeout'. design: a GuessDesign (None after a time limit); given as\n"
        "same_problem to the task of a guess with the same problem\n"
        "(same_problem_representatives), that task takes the design instead of solving it\n"
        "again and records it as its own, with same_problem_as and zero times.\n"
        "Runs without the GIL.",
        "target"_a, "mission"_a, "guess"_a, "pair"_a = true, "time_limit_s"_a = 0.0,
        "file_prefix"_a = "", "orbit_file"_a = "", "same_problem"_a = nullptr);
}

}  // namespace sailtraj::python
