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

}  // namespace sailtraj
