// Morton order of points (sdfmarch/detail/hit_order.hpp), built for the
// baseline ISA and called from every kernel unit.
#include "sdfmarch/detail/hit_order.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace sdfmarch::detail {
namespace {

// The low 8 bits of v, each moved to every third bit (one axis of a Morton code).
uint32_t spread3(uint32_t v) {
    v &= 0xFFu;
    v = (v | (v << 8)) & 0x0000F00Fu;
    v = (v | (v << 4)) & 0x000C30C3u;
    v = (v | (v << 2)) & 0x00249249u;
    return v;
}

}  // namespace

bool placeOrder(int n, const float* x, const float* y, const float* z, uint32_t* order, uint32_t* scratch) {
    for (int i = 0; i < n; ++i) order[i] = uint32_t(i);
    const float* axes[3] = {x, y, z};
    float lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        lo[a] = INFINITY, hi[a] = -INFINITY;
        for (int i = 0; i < n; ++i) {
            const float v = axes[a][i];
            lo[a] = v < lo[a] ? v : lo[a];  // NaN compares false: left out
            hi[a] = v > hi[a] ? v : hi[a];
        }
    }
    const float side = std::max(hi[0] - lo[0], std::max(hi[1] - lo[1], hi[2] - lo[2]));
    if (n < 2 || !(side > 0.0f && side < INFINITY)) return false;
    const float scale = 255.0f / side;
    uint32_t *key = scratch, *key2 = scratch + n, *order2 = scratch + 2 * std::size_t(n);
    for (int i = 0; i < n; ++i) {
        uint32_t code = 0;
        for (int a = 0; a < 3; ++a) {
            const float f = (axes[a][i] - lo[a]) * scale;
            code |= spread3(f >= 0.0f && f <= 255.0f ? uint32_t(f) : 0u) << (2 - a);
        }
        key[i] = code;
    }
    // A stable radix sort of the 24-bit codes, 8 bits a pass.
    uint32_t* src = order;
    uint32_t* dst = order2;
    for (int shift = 0; shift < 24; shift += 8) {
        uint32_t count[257] = {};
        for (int i = 0; i < n; ++i) ++count[((key[i] >> shift) & 0xFFu) + 1];
        for (int b = 0; b < 256; ++b) count[b + 1] += count[b];
        for (int i = 0; i < n; ++i) {
            const uint32_t at = count[(key[i] >> shift) & 0xFFu]++;
            key2[at] = key[i];
            dst[at] = src[i];
        }
        std::swap(key, key2);
        std::swap(src, dst);
    }
    if (src != order) std::copy(src, src + n, order);  // three passes: the result is in order2
    return true;
}

}  // namespace sdfmarch::detail
