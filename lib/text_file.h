// Whole-file text I/O shared by every reader and writer of sailtraj's files: a file is
// written beside its target and renamed onto it, so that a reader (or a crash) never sees
// half a file.
#pragma once

#include <string>

namespace sailtraj {

// The whole file; std::runtime_error naming the path when it cannot be read.
std::string ReadTextFile(const std::string& path);

// Writes `text` to `path` through a temporary in the same folder and a rename. On any error
// the temporary is removed, `path` is left as it was, and std::runtime_error names the path.
void WriteTextFileAtomically(const std::string& path, const std::string& text);

// `value` as text that reads back to the same double (17 significant digits), for messages
// that quote a field's value.
std::string RoundTripText(double value);

// The number to write for `value` in other units (radians as degrees: to_units = 180/pi,
// from_units = pi/180) such that a reader's `written * from_units` gives `value` back bit for
// bit: value * to_units when it does, else a neighbour a few ulps away (value * to_units when
// none within 64 ulps does).
double ConvertedThatRoundTrips(double value, double to_units, double from_units);

}  // namespace sailtraj
