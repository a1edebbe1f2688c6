// One ISA's evaluation of vocab_cases.hpp on packets; the including unit
// defines VOCAB_LANES_FN (the function's name) and VOCAB_LANES_ARCH (the xsimd
// architecture its flags allow), and VOCAB_LANES_POW_FN (powPositive on packets).
#include <xsimd/xsimd.hpp>

#include "sdfmarch/detail/packet/lane_ops.hpp"  // powPositive's batch version
#include "sdfmarch/materials.hpp"
#include "sdfmarch/sdf.hpp"
#include "vocab_lanes.hpp"

namespace {
#include "vocab_cases.hpp"
}  // namespace

namespace vocab_lanes {

void VOCAB_LANES_FN(const sdfmarch::Mat3& inv, const float* x, const float* y, const float* z, std::size_t n,
                    float* out) {
    using Lane = xsimd::batch<float, VOCAB_LANES_ARCH>;
    constexpr std::size_t W = Lane::size;
    const vocab_cases::Context cx{inv};
    for (std::size_t i = 0; i + W <= n; i += W) {
        const sdfmarch::Vec3<Lane> p(Lane::load_unaligned(x + i), Lane::load_unaligned(y + i),
                                     Lane::load_unaligned(z + i));
        std::size_t k = 0;
        vocab_cases::forEachOutput(cx, p, [&](const char*, int, const Lane& v, vocab_cases::Kind) {
            v.store_unaligned(out + k * n + i);
            ++k;
        });
    }
}

void VOCAB_LANES_POW_FN(const float* x, float e, std::size_t n, float* out) {
    using Lane = xsimd::batch<float, VOCAB_LANES_ARCH>;
    constexpr std::size_t W = Lane::size;
    for (std::size_t i = 0; i + W <= n; i += W) sdfmarch::powPositive(Lane::load_unaligned(x + i), Lane(e)).store_unaligned(out + i);
}

}  // namespace vocab_lanes
