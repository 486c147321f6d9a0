// sailtraj batch: placeholder until the command lands (exits 1 saying so).
#include <iostream>

#include "scenarios/cli_commands.h"
#include "scenarios/cli_util.h"

namespace sailtraj::cli {

void RegisterBatchCommand(CLI::App& app, int* exit_code) {
  auto* sub = app.add_subcommand("batch", "(not yet available)");
  sub->callback([exit_code] {
    std::cerr << "sailtraj batch: not implemented yet\n";
    *exit_code = kExitFailure;
  });
}

}  // namespace sailtraj::cli
