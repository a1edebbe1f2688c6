#pragma once
// Writing finished samples and pixels into the caller's buffers. Inline and
// compiled per ISA like the kernels, because every backend calls it once per
// sample: an out-of-line call here costs as much as a march step.
#include <limits>

#include "sdfmarch/config.hpp"
#include "sdfmarch/detail/frame_context.hpp"

SDFMARCH_KERNEL_BEGIN

// round(255 * clamp(c, 0, 1)), halves away from zero; NaN gives 0.
inline uint8_t toByte8(float c) {
    const float v = c > 0.0f ? (c < 1.0f ? c : 1.0f) : 0.0f;
    const float x = 255.0f * v;
    const int r = int(x);
    return uint8_t(r + (x - float(r) >= 0.5f ? 1 : 0));
}

// The material id a record and the AOV id channel store (one rule for every
// backend; see materialIdToInt in types.hpp): truncated toward zero, clamped to
// the int32 range, NaN as INT32_MIN. No float-to-int conversion out of range
// (undefined behaviour) is left to the hardware.
inline int32_t materialIdInt(float id) {
    if (!(id > -2147483648.0f)) return std::numeric_limits<int32_t>::min();  // NaN and below
    if (id >= 2147483648.0f) return std::numeric_limits<int32_t>::max();
    return int32_t(id);
}

inline void accumulate(detail::PixelAccum& acc, const SampleRecord& r) {
    if (acc.count == 0) acc.first = r;
    for (int k = 0; k < 3; ++k) acc.colorSum[k] += r.color[k];
    acc.steps += r.steps;
    for (int k = 0; k < StageCount; ++k) acc.samples[k] += r.samples[k];
    ++acc.count;
}

// Writes the average colour of a pixel's samples (their sum over n) and its
// 8-bit form at pixel (x, y).
inline void writeColour(const detail::FrameContext& ctx, const RenderTarget& tg, int x, int y, const float* colorSum, int n) {
    const std::size_t W = std::size_t(ctx.s.width);
    float col[3];
    for (int k = 0; k < 3; ++k) col[k] = n == 1 ? colorSum[k] : colorSum[k] / float(n);  // x / 1 == x
    if (tg.rgba8) {
        uint8_t* p = tg.rgba8 + std::size_t(y) * (tg.rgba8Stride ? tg.rgba8Stride : W * 4) + std::size_t(x) * 4;
        p[0] = toByte8(col[0]);
        p[1] = toByte8(col[1]);
        p[2] = toByte8(col[2]);
        p[3] = 255;
    }
    if (tg.rgb) {
        float* p = tg.rgb + std::size_t(y) * (tg.rgbStride ? tg.rgbStride : W * 3) + std::size_t(x) * 3;
        p[0] = col[0];
        p[1] = col[1];
        p[2] = col[2];
    }
}

// True when the target wants more than colour: per-pixel channels or sample records.
inline bool wantsRecords(const RenderTarget& tg) {
    const AovBuffers& a = tg.aov;
    bool any = tg.samples || a.t || a.normal || a.id || a.albedo || a.shadow || a.ao || a.steps;
    for (int k = 0; k < StageCount; ++k) any = any || a.samples[k];
    return any;
}

// Writes every output the target asks for at pixel (x, y): the average
// colour, its 8-bit form and the per-pixel channels.
inline void finishPixel(const detail::FrameContext& ctx, const RenderTarget& tg, int x, int y, const detail::PixelAccum& acc) {
    writeColour(ctx, tg, x, y, acc.colorSum, acc.count);
    const std::size_t i = std::size_t(y) * std::size_t(ctx.s.width) + std::size_t(x);
    const AovBuffers& a = tg.aov;
    const SampleRecord& f = acc.first;
    if (a.t) a.t[i] = f.t;
    if (a.normal) for (int k = 0; k < 3; ++k) a.normal[i * 3 + k] = f.normal[k];
    if (a.id) a.id[i] = f.id;
    if (a.albedo) for (int k = 0; k < 3; ++k) a.albedo[i * 3 + k] = f.albedo[k];
    if (a.shadow) a.shadow[i] = f.shadow;
    if (a.ao) a.ao[i] = f.ao;
    if (a.steps) a.steps[i] = acc.steps;
    for (int k = 0; k < StageCount; ++k)
        if (a.samples[k]) a.samples[k][i] = acc.samples[k];
}

// Stores sample `s` of pixel (x, y) when the target keeps sample records.
inline void storeSampleRecord(const detail::FrameContext& ctx, const RenderTarget& tg, int x, int y, int s,
                              const SampleRecord& r) {
    if (!tg.samples) return;
    const std::size_t n = std::size_t(ctx.s.aa) * std::size_t(ctx.s.aa);
    tg.samples[(std::size_t(y) * std::size_t(ctx.s.width) + std::size_t(x)) * n + std::size_t(s)] = r;
}

// Sums a pixel's cost into tile statistics.
inline void countPixel(RenderStats& st, const detail::PixelAccum& acc) {
    st.pixels += 1;
    st.raySamples += uint64_t(acc.count);
    st.primarySteps += acc.steps;
    for (int k = 0; k < StageCount; ++k) st.stage[k].samples += acc.samples[k];
}

SDFMARCH_KERNEL_END
