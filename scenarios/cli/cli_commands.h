// Registration of the sailtraj subcommands. Each subcommand lives in its own
// scenarios/cli_<name>.cc and adds itself to the CLI11 app; the callback it installs runs
// the command and stores the process exit status through *exit_code.
//
// Exit status convention (README.md): 0 success; 1 the computation ran but failed
// (no convergence, an impossible continuation step, a failed verification); 2 bad input
// (the message names the flag and the value; no output file is left behind).
#pragma once

#include <CLI/CLI.hpp>

namespace sailtraj::cli {

void RegisterPropagateCommand(CLI::App& app, int* exit_code);
void RegisterElementsCommand(CLI::App& app, int* exit_code);
void RegisterCollocateCommand(CLI::App& app, int* exit_code);
void RegisterSsoCommand(CLI::App& app, int* exit_code);
void RegisterFamilyCommand(CLI::App& app, int* exit_code);
void RegisterMassCommand(CLI::App& app, int* exit_code);
void RegisterLoslMapCommand(CLI::App& app, int* exit_code);
void RegisterTransferCommand(CLI::App& app, int* exit_code);
void RegisterPairCommand(CLI::App& app, int* exit_code);
void RegisterBatchCommand(CLI::App& app, int* exit_code);
void RegisterVerifyCommand(CLI::App& app, int* exit_code);
void RegisterExportCommand(CLI::App& app, int* exit_code);
void RegisterOptimizeCommand(CLI::App& app, int* exit_code);
void RegisterPoleSitterCommand(CLI::App& app, int* exit_code);
void RegisterDgeoCommand(CLI::App& app, int* exit_code);
void RegisterEphemerisCommand(CLI::App& app, int* exit_code);
void RegisterEphemerisOrbitCommand(CLI::App& app, int* exit_code);
void RegisterPoleSitterTransferCommand(CLI::App& app, int* exit_code);

}  // namespace sailtraj::cli
