// One ISA's check of the gamma table; the including unit defines
// GAMMA_LANES_FN (the function's name). The architecture follows the unit's
// flags (packet_arch.hpp), as in the library's kernel units.
#include <chrono>
#include <cstring>

#include "sdfmarch/detail/frame_context.hpp"
#include "sdfmarch/detail/packet/gamma_bytes.hpp"
#include "sdfmarch/detail/shading/shading.hpp"
#include "gamma_lanes.hpp"

namespace gamma_lanes {

Check GAMMA_LANES_FN(float gamma, uint32_t from, uint32_t to, uint32_t stride, uint32_t scalarStride, const float* extra,
                     int nExtra, int neighbourhood) {
    using Arch = SDFMARCH_ARCH;
    using B = xsimd::batch<float, Arch>;
    using I = xsimd::batch<int32_t, Arch>;
    using G = sdfmarch::packet::GammaBytes<Arch>;
    constexpr int W = int(B::size);
    Check out;
    // The old path, run directly: the beauty colour's gamma stage, then its 8-bit rule.
    sdfmarch::detail::FrameContext ctx;
    ctx.s.gammaValue = gamma;
    ctx.s.stages.gamma = true;
    auto oldBytes = [&](const B& c) {
        const sdfmarch::Vec3<B> g = sdfmarch::applyGamma(ctx, sdfmarch::Vec3<B>(c, c, c));
        return xsimd::batch_cast<int32_t>(sdfmarch::packet::BlockStore<Arch, 1, 1>::byteLanes(g.x));
    };
    const auto t0 = std::chrono::steady_clock::now();
    const G gb = G::forExponent(1.0f / ctx.s.gammaValue);
    out.makeSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.ready = gb.ready();
    if (!out.ready) return out;
    alignas(64) int32_t lanes[W];
    for (int l = 0; l < W; ++l) lanes[l] = l;
    const I laneIdx = I::load_aligned(lanes);
    auto check = [&](const I& bits, int live) {
        const B c = xsimd::bitwise_cast<B>(bits);
        const I want = oldBytes(c), got = gb.bytes(c);
        out.checked += uint64_t(live);
        if (!xsimd::all(want == got)) {
            alignas(64) int32_t w[W], g[W], b[W];
            want.store_aligned(w);
            got.store_aligned(g);
            bits.store_aligned(b);
            for (int l = 0; l < live; ++l)
                if (w[l] != g[l]) {
                    if (out.wrong == 0 && out.wrongScalar == 0) out.firstWrong = uint32_t(b[l]);
                    ++out.wrong;
                }
        }
    };
    auto checkScalar = [&](uint32_t bits) {
        float c;
        std::memcpy(&c, &bits, sizeof c);
        alignas(64) int32_t w[W];
        oldBytes(B(c)).store_aligned(w);
        if (gb.byte(c) != w[0]) {
            if (out.wrong == 0 && out.wrongScalar == 0) out.firstWrong = bits;
            ++out.wrongScalar;
        }
    };
    // The range, a packet of consecutive (or strided) floats at a time.
    const I step = laneIdx * I(int32_t(stride));
    for (uint64_t b = from; b <= to; b += uint64_t(stride) * W) {
        const uint64_t left = (uint64_t(to) - b) / stride + 1;
        const int live = left < uint64_t(W) ? int(left) : W;
        I bits = I(int32_t(uint32_t(b))) + step;
        if (live < W) bits = xsimd::select(laneIdx < I(live), bits, I(int32_t(uint32_t(b))));
        check(bits, live);
        if (scalarStride && (b / stride) % scalarStride < uint64_t(W)) checkScalar(uint32_t(b));
    }
    for (int i = 0; i < nExtra; ++i) {
        uint32_t bits;
        std::memcpy(&bits, &extra[i], sizeof bits);
        check(I(int32_t(bits)), 1);
        checkScalar(bits);
    }
    // Every float within `neighbourhood` of each threshold (where a byte changes).
    for (int k = 0; k < 255; ++k) {
        // The thresholds, as the table sees them: the first float of each byte.
        int32_t lo = 0, hi = 0x7f800000;
        for (int it = 0; it < 31; ++it) {
            const int32_t mid = lo + ((hi - lo) >> 1);
            float c;
            std::memcpy(&c, &mid, sizeof c);
            alignas(64) int32_t w[W];
            oldBytes(B(c)).store_aligned(w);
            if (w[0] >= k + 1) hi = mid;
            else lo = mid;
        }
        out.thresholds[k] = hi;
        for (int64_t b = int64_t(hi) - neighbourhood; b < int64_t(hi) + neighbourhood; b += W) {
            I bits = laneIdx + I(int32_t(b));
            bits = xsimd::min(xsimd::max(bits, I(0)), I(0x7f800000));
            check(bits, W);
        }
        for (int64_t b = int64_t(hi) - 4; b < int64_t(hi) + 4; ++b) checkScalar(uint32_t(b < 0 ? 0 : b));
    }
    return out;
}

}  // namespace gamma_lanes
