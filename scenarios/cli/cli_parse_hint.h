// What the CLI says after a command-line parse error: which subcommand the words belong to,
// the unknown flags among them with the closest known flag of that subcommand, and the help to
// read ("sailtraj transfer --help", not only the top-level one).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace sailtraj::cli {

// Levenshtein distance between two strings.
int EditDistance(const std::string& a, const std::string& b);

// The lines to print after CLI11's own message for a parse error of `args` (argv without the
// program name), each ending in '\n': "unknown flag --guesss (did you mean --guess?)" for
// every word that looks like a flag the subcommand does not know (a suggestion when a long
// flag is within edit distance 2), then "(run 'sailtraj transfer --help')", or the generic
// hint when no subcommand was named.
std::string ParseErrorHint(const CLI::App& app, const std::vector<std::string>& args);

}  // namespace sailtraj::cli
