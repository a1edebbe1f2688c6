// The test hooks' state (sdfmarch/detail/testing_hooks.hpp): all off.
#include "sdfmarch/detail/testing_hooks.hpp"

namespace sdfmarch::detail::testing {
ShadowExitHooks shadowExit;
float partGateFarScale = 1.0f;
float pruneMargin = 0.0f;
bool oracleTieToLater = false;
}  // namespace sdfmarch::detail::testing
