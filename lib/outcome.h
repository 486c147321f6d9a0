// The one shape of a result in sailtraj (after Ceres' Solver::Summary and Drake's
// SolutionResult): a status, a message in words, the wall time and ok(). A result struct either
// derives from Outcome (its status is the shared Status) or, where it has a finer status enum of
// its own (GaussNewtonTermination, CorrectionStatus, ...), has members of the same names and
// meaning. The concept ResultShape states the shape; tests/lib/outcome_test.cc checks it for
// every result type of the library.
#pragma once

#include <concepts>
#include <string>
#include <string_view>

namespace sailtraj {

// What became of a call. A numerical failure is a status and a message, never an exception;
// bad input is kInvalidInput with a message naming the field and its value.
enum class Status {
  kNotRun,        // the call has not run (a result's initial state)
  kOk,            // done: the result is usable
  kNotConverged,  // a solve or a continuation ended without reaching its target
  kInvalidInput,  // an option or input was refused; message names the field and the value
  kAborted,       // stopped by the caller (callback, Ctrl-C)
  kFailed,        // anything else that went wrong (a propagation, a file); message says what
};
std::string ToString(Status status);  // "not-run", "ok", "not-converged", "invalid-input", ...
bool FromString(std::string_view text, Status* status);

struct Outcome {
  Status status = Status::kNotRun;
  std::string message;  // what happened, in words (empty or a summary when ok)
  double wall_s = 0.0;  // wall time of the call [s]
  bool ok() const { return status == Status::kOk; }
};

// status, message, wall_s and ok(), whatever the status enum.
template <typename T>
concept ResultShape = requires(const T& r) {
  r.status;
  { r.message } -> std::convertible_to<std::string>;
  { r.wall_s } -> std::convertible_to<double>;
  { r.ok() } -> std::same_as<bool>;
};

}  // namespace sailtraj
