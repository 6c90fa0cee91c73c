// Test helper: the bundled programs' descriptions in memory (no process is started), taken
// from the schema libraries of gas_solver, solid_solver and the linear-ode test participant.
#pragma once

#include "common/config/describe.hpp"
#include "gas_solver/schema.hpp"
#include "solid_solver/schema.hpp"
#include "tests/coupling/participants/linear_ode_schema.hpp"

namespace blast::config::test {

/// gas_solver, solid_solver, blast_test_linear_solid, blast_test_linear_gas; and
/// "multi_gas", one program with two models (linear-ode and porous-flow).
inline const Describer& bundled() {
  static const InProcessDescriber describer = [] {
    Description multi = gas::description();
    multi.merge(blast::testing::linear_ode_description("gas"));
    return InProcessDescriber({{"gas_solver", gas::description()},
                               {"solid_solver", solid::description()},
                               {"blast_test_linear_solid", blast::testing::linear_ode_description("solid")},
                               {"blast_test_linear_gas", blast::testing::linear_ode_description("gas")},
                               {"multi_gas", std::move(multi)}});
  }();
  return describer;
}

}  // namespace blast::config::test
