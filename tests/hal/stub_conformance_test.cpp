#include "backend_conformance.hpp"

namespace tactex::hal::testing {
INSTANTIATE_TEST_SUITE_P(Stub, BackendConformance,
                         ::testing::Values(ConformanceCase{"stub", "time_scale: 0"}));
}  // namespace tactex::hal::testing
