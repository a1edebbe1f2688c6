#pragma once
// The gamma table (include/sdfmarch/detail/packet/gamma_bytes.hpp) against
// the pow path it replaces, on packets of each ISA. Each function is in its
// own unit built with its ISA's flags; call it only on a CPU that has the ISA
// (sdfmarch::cpuHasIsa).
#include <cstdint>

namespace gamma_lanes {

struct Check {
    bool ready = false;        // the table was made for this gamma (else the pow path stays)
    uint64_t checked = 0;      // floats compared
    uint64_t wrong = 0;        // floats whose table byte is not the pow path's
    uint64_t wrongScalar = 0;  // the same for the one-lane lookup (edge pixels)
    uint32_t firstWrong = 0;   // bits of the first wrong float
    int32_t thresholds[255] = {};  // t_k bits: the smallest float whose pow byte is >= k (when ready)
    double makeSeconds = 0;        // the time this thread took to make (or fail to make) the table
};

// Every float whose bits lie in [from, to] (stepping by `stride` floats, in
// packets) and the floats of `extra`, table against the pow path
// (applyGamma of shading.hpp, then the 8-bit rule), for display gamma `gamma`.
// The one-lane lookup is compared on every `scalarStride`-th float.
#define GAMMA_LANES_DECLARE(fn)                                                                              \
    Check fn(float gamma, uint32_t from, uint32_t to, uint32_t stride, uint32_t scalarStride, const float* extra, \
             int nExtra, int neighbourhood);
GAMMA_LANES_DECLARE(checkSse4)
GAMMA_LANES_DECLARE(checkAvx2)
GAMMA_LANES_DECLARE(checkAvx512)
#undef GAMMA_LANES_DECLARE

}  // namespace gamma_lanes
