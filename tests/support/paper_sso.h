// The paper's target orbit (the SSO of Sec. 3.1, `sailtraj sso` defaults), generated once per
// test binary, for the tests that design guesses of the paper's grid.
#pragma once

#include <gtest/gtest.h>

#include "sailtraj/scenarios/orbits/orbit_table.h"
#include "sailtraj/scenarios/orbits/sso.h"

namespace sailtraj::testing {

inline const OrbitTable& PaperSso() {
  static const OrbitTable table = [] {
    const SsoResult r = GenerateSso(SsoOptions());
    EXPECT_TRUE(r.ok()) << r.message;
    return r.table;
  }();
  return table;
}

}  // namespace sailtraj::testing
