#pragma once
// Packet pixel output: a whole BW x BH block of colours rounded and stored
// lane-parallel, with the scalar rule's operations (so the same bytes).
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "sdfmarch/detail/frame_context.hpp"
#include "sdfmarch/detail/packet/packet_arch.hpp"
#include "sdfmarch/vec3.hpp"

SDFMARCH_KERNEL_BEGIN
namespace packet {
using detail::FrameContext;

template <class Arch, int BW, int BH>
struct BlockStore {
    using B = xsimd::batch<float, Arch>;
    static constexpr int W = int(B::size);

    // toByte8 on every lane, with the same operations (so the same bytes): lanes of whole numbers 0..255.
    static B byteLanes(const B& c) {
        const B v = select(c > B(0.0f), select(c < B(1.0f), c, B(1.0f)), B(0.0f));  // NaN gives 0
        const B x = B(255.0f) * v;
        const B whole = floor(x);  // x >= 0: the same as the scalar int(x)
        return whole + select(x - whole >= B(0.5f), B(1.0f), B(0.0f));
    }

    // The colour of a whole block (W pixels, BW x BH, lane order) into the target's buffers.
    static void storeBlock(const FrameContext& ctx, int bx, int by, const Vec3<B>& c, const RenderTarget& tg) {
        const std::size_t width = std::size_t(ctx.s.width);
        if (tg.rgba8) {
            using I = xsimd::batch<int32_t, Arch>;
            const I rgba = xsimd::batch_cast<int32_t>(byteLanes(c.x)) | (xsimd::batch_cast<int32_t>(byteLanes(c.y)) << 8) |
                           (xsimd::batch_cast<int32_t>(byteLanes(c.z)) << 16) | I(int32_t(0xFF000000u));
            alignas(64) int32_t v[W];
            rgba.store_aligned(v);
            const std::size_t stride = tg.rgba8Stride ? tg.rgba8Stride : width * 4;
            for (int row = 0; row < BH; ++row)
                std::memcpy(tg.rgba8 + std::size_t(by + row) * stride + std::size_t(bx) * 4, v + row * BW, sizeof(int32_t) * BW);
        }
        if (tg.rgb) {
            alignas(64) float v[3][W];
            c.x.store_aligned(v[0]); c.y.store_aligned(v[1]); c.z.store_aligned(v[2]);
            const std::size_t stride = tg.rgbStride ? tg.rgbStride : width * 3;
            for (int l = 0; l < W; ++l) {
                float* q = tg.rgb + std::size_t(by + l / BW) * stride + std::size_t(bx + l % BW) * 3;
                q[0] = v[0][l]; q[1] = v[1][l]; q[2] = v[2][l];
            }
        }
    }
};

}  // namespace packet
SDFMARCH_KERNEL_END
