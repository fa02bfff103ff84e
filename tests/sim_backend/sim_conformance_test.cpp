// The HAL conformance suite, run against the ODE backend loaded by name.
#include "backend_conformance.hpp"

namespace tactex::hal::testing {
INSTANTIATE_TEST_SUITE_P(Sim, BackendConformance, ::testing::Values(ConformanceCase{"sim", ""}));
}  // namespace tactex::hal::testing
