#pragma once
// The packet renderer: W neighbouring rays marched together in xsimd batches,
// with an `active` mask that only ever narrows. Include this header only in a
// translation unit compiled for one ISA (see SDFMARCH_INSTANTIATE_PACKET and
// the CMake function sdfmarch_add_packet_scene).
#include <limits>

#include <xsimd/xsimd.hpp>

#include "sdfmarch/kernels.hpp"
#include "sdfmarch/render.hpp"

#if defined(__AVX512BW__)
#define SDFMARCH_ARCH xsimd::avx512bw
#define SDFMARCH_ARCH_ISA ::sdfmarch::Isa::AVX512
#elif defined(__AVX2__) && defined(__FMA__)
#define SDFMARCH_ARCH xsimd::fma3<xsimd::avx2>
#define SDFMARCH_ARCH_ISA ::sdfmarch::Isa::AVX2
#elif defined(__SSE4_2__)
#define SDFMARCH_ARCH xsimd::sse4_2
#define SDFMARCH_ARCH_ISA ::sdfmarch::Isa::SSE4
#else
#error "packet_renderer.hpp needs -msse4.2, -mavx2 -mfma or -mavx512bw (see sdfmarch_add_packet_scene)"
#endif

SDFMARCH_KERNEL_BEGIN
namespace packet {

template <class Scene, class Arch>
struct PacketRenderer {
    using B = xsimd::batch<float, Arch>;
    using M = xsimd::batch_bool<float, Arch>;
    static constexpr int W = int(B::size);
    // Lanes cover a block of neighbouring pixels: 2x2, 4x2 or 4x4.
    static constexpr int BW = W >= 8 ? 4 : 2;
    static constexpr int BH = W / BW;

    const Scene& scene;
    const FrameContext& ctx;
    RenderStats& stats;

    static B laneOffsetX() {
        alignas(64) float v[W];
        for (int l = 0; l < W; ++l) v[l] = float(l % BW);
        return B::load_aligned(v);
    }
    static B laneOffsetY() {
        alignas(64) float v[W];
        for (int l = 0; l < W; ++l) v[l] = float(l / BW);
        return B::load_aligned(v);
    }
    static B count(const M& m) { return select(m, B(1.0f), B(0.0f)); }

    // Sphere tracing on a packet: each lane leaves when it hits or misses.
    void march(const Vec3<B>& ro, const Vec3<B>& rd, B t, M active, M& hit, B& hitT, B& hitId, B& steps) const {
        hit = M(false);
        hitId = B(-1.0f);
        steps = B(0.0f);
        const B surfEps(ctx.s.surfEps), tmax(ctx.s.tmax);
        for (int i = 0; i < ctx.s.maxSteps; ++i) {
            if (!any(active)) break;
            Dist<B> h = scene.map(ro + rd * t);
            stats.stage[StagePrimary].laneSlots += W;
            steps = steps + count(active);
            M nowHit = active && (h.d < surfEps * t);
            hit = hit || nowHit;
            hitId = select(nowHit, h.id, hitId);
            active = active && !nowHit;
            t = select(active, t + h.d, t);
            active = active && !(t > tmax);
        }
        hitT = t;
    }

    B hardShadow(const Vec3<B>& o, const Vec3<B>& lig, M active, B& samples) const {
        B t(ctx.s.shadowMint);
        M blocked(false);
        const B eps(ctx.s.shadowHitEps), tmax(ctx.s.shadowTmax);
        for (int i = 0; i < ctx.s.shadowSteps; ++i) {
            if (!any(active)) break;
            B h = scene.map(o + lig * t).d;
            stats.stage[StageShadow].laneSlots += W;
            samples = samples + count(active);
            M nowBlocked = active && (h < eps);
            blocked = blocked || nowBlocked;
            active = active && !nowBlocked;
            t = select(active, t + h, t);
            active = active && !(t > tmax);
        }
        return select(blocked, B(0.0f), B(1.0f));
    }

    B softShadow(const Vec3<B>& o, const Vec3<B>& lig, M active, B& samples) const {
        B res(1.0f), t(ctx.s.shadowMint);
        const B k(ctx.s.shadowK), stop(ctx.s.softStop), tmax(ctx.s.shadowTmax);
        for (int i = 0; i < ctx.s.shadowSteps; ++i) {
            if (!any(active)) break;
            B h = scene.map(o + lig * t).d;
            stats.stage[StageShadow].laneSlots += W;
            samples = samples + count(active);
            res = select(active, min(res, k * h / t), res);
            active = active && !(res < stop);
            t = select(active, t + clamp(h, ctx.s.softStepMin, ctx.s.softStepMax), t);
            active = active && !(t > tmax);
        }
        B s = clamp01(res);
        return s * s * (B(3.0f) - B(2.0f) * s);
    }

    // One camera sample for every lane of a pixel block; results go to out[lane].
    void renderSamples(const B& x, const B& y, const M& valid, float ox, float oy, SampleRecord* out) const {
        const RenderSettings& s = ctx.s;
        B u, v;
        screenUV(x, y, ox, oy, s.width, s.height, u, v);
        Vec3<B> ro(ctx.cam.ro);
        Vec3<B> rd = camRay(ctx.cam, u, v);
        B t0(s.tmin);
        if (s.dither > 0) t0 = t0 + B(s.dither) * ign(x, y);

        M hit;
        B hitT, hitId, steps;
        march(ro, rd, t0, valid, hit, hitT, hitId, steps);

        Vec3<B> missCol;
        if (s.view == View::Beauty) missCol = applyGamma(ctx, shadeMiss(ctx, rd));
        else if (s.view == View::Steps) missCol = stepsRamp(ctx, steps);

        Vec3<B> col = missCol, n, alb;
        B sha(1.0f), ao(1.0f), shadowSamples(0.0f);
        const bool anyHit = any(hit);
        if (anyHit) {
            Vec3<B> p = ro + rd * hitT;
            if (ctx.needNormal) {
                n = surfaceNormal(scene, ctx, p);
                stats.stage[StageNormal].laneSlots += uint64_t(W) * normalSamples(ctx);
            }
            alb = s.stages.materials ? scene.albedoAt(p, hitId)
                                     : Vec3<B>(s.stages.lit() ? s.unlitAlbedo : Float3{1, 1, 1});
            if (ctx.needShadow) {
                Vec3<B> o = p + n * B(s.shadowOffset);
                Vec3<B> lig(ctx.lig);
                sha = s.stages.shadows == ShadowMode::Hard ? hardShadow(o, lig, hit, shadowSamples)
                                                           : softShadow(o, lig, hit, shadowSamples);
            }
            if (ctx.needAO) {
                ao = calcAO(scene, ctx, p, n);
                stats.stage[StageAO].laneSlots += uint64_t(W) * uint64_t(s.aoSamples);
            }
            Vec3<B> hitCol;
            switch (s.view) {
                case View::Beauty: hitCol = applyGamma(ctx, applyFog(ctx, shadeHit(ctx, n, rd, alb, sha, ao), hitT)); break;
                case View::Normals: hitCol = Vec3<B>(0.5f, 0.5f, 0.5f) + n * B(0.5f); break;
                case View::Steps: hitCol = stepsRamp(ctx, steps); break;
                case View::Depth: { B g = hitT / B(s.tmax); hitCol = Vec3<B>(g, g, g); } break;
            }
            col = vselect(hit, hitCol, missCol);
        }

        alignas(64) float a[16][W];
        B hitF = select(hit, B(1.0f), B(0.0f));
        const B batches[16] = {col.x, col.y, col.z, hitT, n.x, n.y, n.z, alb.x, alb.y, alb.z, sha, ao, hitId, steps, shadowSamples, hitF};
        for (int k = 0; k < 16; ++k) batches[k].store_aligned(a[k]);
        const unsigned ns = ctx.needNormal ? unsigned(normalSamples(ctx)) : 0u;
        const unsigned nao = ctx.needAO ? unsigned(s.aoSamples) : 0u;
        for (int l = 0; l < W; ++l) {
            SampleRecord& r = out[l];
            r = SampleRecord();
            r.color[0] = a[0][l]; r.color[1] = a[1][l]; r.color[2] = a[2][l];
            r.steps = unsigned(a[13][l]);
            r.samples[StagePrimary] = r.steps;
            if (a[15][l] != 0.0f) {
                r.t = a[3][l];
                r.normal[0] = a[4][l]; r.normal[1] = a[5][l]; r.normal[2] = a[6][l];
                r.albedo[0] = a[7][l]; r.albedo[1] = a[8][l]; r.albedo[2] = a[9][l];
                r.shadow = a[10][l];
                r.ao = a[11][l];
                r.id = int32_t(a[12][l]);
                r.samples[StageNormal] = ns;
                r.samples[StageShadow] = unsigned(a[14][l]);
                r.samples[StageAO] = nao;
            } else {
                r.t = std::numeric_limits<float>::infinity();
            }
        }
    }

    void renderTile(const Tile& tile, const RenderTarget& target) const {
        const int n = ctx.s.aa;
        const B offX = laneOffsetX(), offY = laneOffsetY();
        const B x1 = B(float(tile.x1)), y1 = B(float(tile.y1));
        SampleRecord lanes[W];
        PixelAccum acc[W];
        for (int by = tile.y0; by < tile.y1; by += BH)
            for (int bx = tile.x0; bx < tile.x1; bx += BW) {
                const B x = B(float(bx)) + offX, y = B(float(by)) + offY;
                const M valid = (x < x1) && (y < y1);
                for (int l = 0; l < W; ++l) acc[l] = PixelAccum();
                for (int j = 0; j < n; ++j)
                    for (int i = 0; i < n; ++i) {
                        renderSamples(x, y, valid, (float(i) + 0.5f) / float(n), (float(j) + 0.5f) / float(n), lanes);
                        for (int l = 0; l < W; ++l) acc[l].add(lanes[l]);
                        if (target.samples)
                            for (int l = 0; l < W; ++l) {
                                int px = bx + l % BW, py = by + l / BW;
                                if (px < tile.x1 && py < tile.y1) storeSampleRecord(ctx, target, px, py, j * n + i, lanes[l]);
                            }
                    }
                for (int l = 0; l < W; ++l) {
                    int px = bx + l % BW, py = by + l / BW;
                    if (px < tile.x1 && py < tile.y1) {
                        finishPixel(ctx, target, px, py, acc[l]);
                        countPixel(stats, acc[l]);
                    }
                }
            }
    }
};

}  // namespace packet
SDFMARCH_KERNEL_END

namespace sdfmarch {
namespace detail {
template <class Scene, Isa I>
void packetTile(const Scene& scene, const FrameContext& ctx, const Tile& tile, const RenderTarget& target,
                RenderStats& stats) {
    static_assert(I == SDFMARCH_ARCH_ISA, "a packet kernel is instantiated only for its own translation unit's ISA");
    packet::PacketRenderer<Scene, SDFMARCH_ARCH> r{scene, ctx, stats};
    r.renderTile(tile, target);
}
}  // namespace detail
}  // namespace sdfmarch

// Explicit instantiation of the packet kernel of `Scene` for this translation unit's ISA.
#define SDFMARCH_INSTANTIATE_PACKET(Scene)                                                          \
    template void sdfmarch::detail::packetTile<Scene, SDFMARCH_ARCH_ISA>(                           \
        const Scene&, const sdfmarch::FrameContext&, const sdfmarch::Tile&, const sdfmarch::RenderTarget&, \
        sdfmarch::RenderStats&);
