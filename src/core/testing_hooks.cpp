// The test hooks' state (sdfmarch/detail/testing_hooks.hpp): as shipped.
#include "sdfmarch/detail/testing_hooks.hpp"

namespace sdfmarch::detail::testing {
ShadowExitHooks shadowExit;
float partGateFarScale = 1.0f;
float pruneMargin = 0.0f;
bool oracleTieToLater = false;
bool sortHitsByPlace = true;
}  // namespace sdfmarch::detail::testing
