// xsimd has a few ordinary inline functions (no architecture in their names),
// such as the large-argument reduction behind sin and cos. Every per-ISA unit
// emits its own copy and the linker keeps the first one it meets, so an AVX2
// copy could end up running from the SSE4 kernels. This unit is compiled with
// the portable flags and comes first in link order: its copies are the ones kept.
#include <xsimd/xsimd.hpp>

namespace {
[[maybe_unused]] __attribute__((used)) auto* const keepKernelRemPio2 = &xsimd::detail::__kernel_rem_pio2;
[[maybe_unused]] __attribute__((used)) auto* const keepIeeeRemPio2 = &xsimd::detail::__ieee754_rem_pio2;
}  // namespace
