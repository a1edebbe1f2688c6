#pragma once
// Tile-started primary rays (RenderSettings::tileStart, stream packets): the
// image is cut into fixed blocks of kBlock x kBlock pixels; for each block a
// cone march on bounds of the field (interval.hpp) finds the largest t up to
// which no camera ray of the block can hit, and every ray of the block starts
// its sphere tracing there instead of at tmin. See docs/bounds.md.
//
// What is proven. The box of every sample point ro + rd * t that a lane of
// the block computes for t in [a, b] is ro + RD * [a, b], where RD encloses
// the float camera rays of every sample position inside the block (camRay on
// intervals of u and v). If the lower bound L of map(p).d over that box is
// above surfEps * b, no sample of the plain march in [a, b] can pass the hit
// test d < surfEps * t. A ray started at the proven t finds the same surface
// as one started at tmin, but through other sample points, so its hit moves
// within the surface epsilon and its step count drops: the image is not
// bit-identical (docs/renderer.md section 10 has the measured agreement).
//
// The blocks are a grid of the image, not of the render tiles: a ray's start
// depends on its pixel alone, so images and counts are the same for every
// tile size, tile order and thread count. A block that several tiles overlap
// is worked out by each of them (with the same result).
#include "sdfmarch/bounds.hpp"
#include "sdfmarch/detail/frame_context.hpp"
#include "sdfmarch/detail/shading/shading.hpp"

SDFMARCH_KERNEL_BEGIN
namespace packet {
using detail::FrameContext;

struct TileStart {
    static constexpr int kBlock = 32;    // pixels a side
    static constexpr int kMaxEvals = 10;  // interval evaluations per block
};

// The proven start of the camera rays of block (gx, gy): tmin when nothing
// could be proven.
template <class Scene>
float blockStart(const Scene& scene, const FrameContext& ctx, int gx, int gy) {
    const RenderSettings& s = ctx.s;
    constexpr int S = TileStart::kBlock;
    const int px1 = (gx + 1) * S < s.width ? (gx + 1) * S : s.width;
    const int py1 = (gy + 1) * S < s.height ? (gy + 1) * S : s.height;
    // x + ox of every sample of the block (ox in (0, 1), rounded inside the ends).
    const Interval X(float(gx * S), float(px1)), Y(float(gy * S), float(py1));
    Interval u, v;
    screenUV(X, Y, 0.0f, 0.0f, s.width, s.height, u, v);
    const Vec3<Interval> rd = camRay(ctx.cam, u, v);
    const Vec3<Interval> ro{Interval(ctx.cam.ro.x), Interval(ctx.cam.ro.y), Interval(ctx.cam.ro.z)};
    // (dist, which every scene must keep equal to map(p).d: sdf.hpp)
    auto lower = [&](float a, float b) { return fieldDistance(scene, ro + rd * Interval(a, b)).lo; };
    float a = s.tmin;
    // The first probe, at tmin alone, guesses the first step.
    float len = lower(a, a);
    if (!(len > s.surfEps * a)) return s.tmin;
    for (int e = 1; e < TileStart::kMaxEvals && a < s.tmax; ++e) {
        const float b = a + len < s.tmax ? a + len : s.tmax;
        if (!(b > a)) break;
        const float L = lower(a, b);
        if (L > s.surfEps * b) {
            a = b;
            len = len * 2.0f > L ? len * 2.0f : L;
        } else {
            len *= 0.25f;
        }
    }
    return a;
}

// The starts of the blocks a tile overlaps, in per-thread scratch (slot 2,
// free until the shadow march of the same tile reuses it).
struct TileStarts {
    int gx0 = 0, gy0 = 0, nx = 0;
    const float* v = nullptr;  // null: the setting is off
    float at(int px, int py) const {
        return v[(py / TileStart::kBlock - gy0) * nx + (px / TileStart::kBlock - gx0)];
    }
};
template <class Scene>
TileStarts tileStarts(const Scene& scene, const FrameContext& ctx, const Tile& tile) {
    TileStarts ts;
    if (!ctx.s.tileStart || tile.x1 <= tile.x0 || tile.y1 <= tile.y0) return ts;
    constexpr int S = TileStart::kBlock;
    ts.gx0 = tile.x0 / S;
    ts.gy0 = tile.y0 / S;
    ts.nx = (tile.x1 - 1) / S - ts.gx0 + 1;
    const int ny = (tile.y1 - 1) / S - ts.gy0 + 1;
    float* v = detail::threadScratch(std::size_t(ts.nx) * std::size_t(ny) + 16, 2);
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < ts.nx; ++i) v[j * ts.nx + i] = blockStart(scene, ctx, ts.gx0 + i, ts.gy0 + j);
    ts.v = v;
    return ts;
}

}  // namespace packet
SDFMARCH_KERNEL_END
