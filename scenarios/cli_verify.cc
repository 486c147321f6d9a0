// sailtraj verify: placeholder until the command lands (exits 1 saying so).
#include <iostream>

#include "scenarios/cli_commands.h"
#include "scenarios/cli_util.h"

namespace sailtraj::cli {

void RegisterVerifyCommand(CLI::App& app, int* exit_code) {
  auto* sub = app.add_subcommand("verify", "(not yet available)");
  sub->callback([exit_code] {
    std::cerr << "sailtraj verify: not implemented yet\n";
    *exit_code = kExitFailure;
  });
}

}  // namespace sailtraj::cli
