// sailtraj collocate: placeholder until the command lands (exits 1 saying so).
#include <iostream>

#include "scenarios/cli_commands.h"
#include "scenarios/cli_util.h"

namespace sailtraj::cli {

void RegisterCollocateCommand(CLI::App& app, int* exit_code) {
  auto* sub = app.add_subcommand("collocate", "(not yet available)");
  sub->callback([exit_code] {
    std::cerr << "sailtraj collocate: not implemented yet\n";
    *exit_code = kExitFailure;
  });
}

}  // namespace sailtraj::cli
