// Embeds sailtraj: generates (or loads) the paper's target orbit, designs the transfer of
// initial guess 52 through the library's API, verifies it by re-propagation and prints the
// transfer time. Usage: embed_transfer [ORBIT.json] [GUESS]
#include <sailtraj/scenarios/orbits/orbit_io.h>
#include <sailtraj/scenarios/orbits/sso.h>
#include <sailtraj/scenarios/transfer/transfer_pipeline.h>
#include <sailtraj/scenarios/transfer/verify.h>

#include <cstdlib>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  using namespace sailtraj;
  try {
    // The target orbit: a sailtraj.orbit.v1 file, or the paper's SSO generated here (~5 s).
    OrbitTable sso;
    if (argc > 1) {
      sso = ReadOrbitFile(argv[1]);
    } else {
      const SsoResult r = GenerateSso(SsoOptions());
      if (!r.ok()) {
        std::cerr << "embed_transfer: the target orbit did not converge\n";
        return 1;
      }
      sso = r.table;
    }
    // Guess K of the paper's grid: arrival phase (K mod 40)/40 of the period, window K div 40.
    const int guess = argc > 2 ? std::atoi(argv[2]) : 52;
    const TransferOptions options;  // the paper's choices: 20 deg/day, 250 km perigee, ...
    const TransferResult t = DesignTransfer(
        sso, (guess % 40) / 40.0, guess / 40, options, [](const TransferStepRecord& s) {
          std::cerr << "  " << ToString(s.stage) << " " << s.step
                    << (s.converged ? " ok" : " failed") << "\n";
        });
    if (t.stage != TransferStage::kHeo) {
      std::cerr << "embed_transfer: stopped after stage '" << ToString(t.stage)
                << "': " << t.message << "\n";
      return 1;
    }
    const VerificationReport report = VerifyTransfer(*t.heo, sso);
    std::cout << "guess " << guess << ": transfer " << t.transfer_days << " days, perigee "
              << report.perigee_altitude_km << " km, verification "
              << (report.ok() ? "PASSED" : "FAILED") << "\n";
    return report.ok() ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "embed_transfer: " << e.what() << "\n";
    return 2;
  }
}
