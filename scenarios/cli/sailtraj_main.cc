// sailtraj: command-line entry point. Subcommands are registered from scenarios/cli_*.cc.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_parse_hint.h"
#include "sailtraj/scenarios/cli/cli_util.h"

int main(int argc, char** argv) {
  CLI::App app{
      "sailtraj: solar-sail trajectory design in the Earth-Moon system (circular restricted "
      "three-body problem with an ideal solar sail), and the hybrid sail/SEP pole-sitter in the "
      "Sun-Earth system (pole-sitter).\nUnits are the paper's dimensionless "
      "ones unless a flag says otherwise: 1 DU = 384,400 km, 1 TU = 377,500 s = 4.369 days."};
  app.require_subcommand(1);
  // SAILTRAJ_VERSION is the project(VERSION) of the top-level CMakeLists.txt.
  app.set_version_flag("--version", std::string("sailtraj ") + SAILTRAJ_VERSION,
                       "print the version (sailtraj X.Y.Z) and exit");
  int exit_code = 0;
  sailtraj::cli::RegisterPropagateCommand(app, &exit_code);
  sailtraj::cli::RegisterElementsCommand(app, &exit_code);
  sailtraj::cli::RegisterCollocateCommand(app, &exit_code);
  sailtraj::cli::RegisterSsoCommand(app, &exit_code);
  sailtraj::cli::RegisterFamilyCommand(app, &exit_code);
  sailtraj::cli::RegisterMassCommand(app, &exit_code);
  sailtraj::cli::RegisterLoslMapCommand(app, &exit_code);
  sailtraj::cli::RegisterTransferCommand(app, &exit_code);
  sailtraj::cli::RegisterPairCommand(app, &exit_code);
  sailtraj::cli::RegisterBatchCommand(app, &exit_code);
  sailtraj::cli::RegisterVerifyCommand(app, &exit_code);
  sailtraj::cli::RegisterExportCommand(app, &exit_code);
  sailtraj::cli::RegisterOptimizeCommand(app, &exit_code);
  sailtraj::cli::RegisterPoleSitterCommand(app, &exit_code);
  sailtraj::cli::RegisterDgeoCommand(app, &exit_code);
  sailtraj::cli::RegisterEphemerisCommand(app, &exit_code);
  sailtraj::cli::RegisterEphemerisOrbitCommand(app, &exit_code);
  sailtraj::cli::RegisterPoleSitterTransferCommand(app, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "sailtraj: error: " << e.what() << "\n"
              << sailtraj::cli::ParseErrorHint(app,
                                               std::vector<std::string>(argv + 1, argv + argc));
    return sailtraj::cli::kExitBadInput;
  } catch (const sailtraj::cli::InputError& e) {
    std::cerr << "sailtraj: error: " << e.what() << "\n";
    return sailtraj::cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "sailtraj: failed: " << e.what() << "\n";
    return sailtraj::cli::kExitFailure;
  }
  return exit_code;
}
