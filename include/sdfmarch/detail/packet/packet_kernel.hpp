#pragma once
// The packet kernel: the march, shadow and surface steps of W lanes, shared by
// both ways of feeding packets (plain_packets.hpp, stream_packets.hpp).
#include <cstdint>
#include <limits>

#include "sdfmarch/detail/packet/lane_ops.hpp"  // xsimd first, as the kernels expect batches
#include "sdfmarch/detail/shading/shading.hpp"
#include "sdfmarch/detail/shading/pixel_out.hpp"  // materialIdInt
#include "sdfmarch/detail/packet/shadow_exit.hpp"
#include "sdfmarch/detail/testing_hooks.hpp"

SDFMARCH_KERNEL_BEGIN
namespace packet {
using detail::FrameContext;

// The march and shading steps both packet feeds share.
template <class Scene, class Arch>
struct PacketKernel {
    using B = xsimd::batch<float, Arch>;
    using M = xsimd::batch_bool<float, Arch>;
    static constexpr int W = int(B::size);
    // Plain packets cover a block of neighbouring pixels: 2x2, 4x2 or 4x4.
    static constexpr int BW = W >= 8 ? 4 : 2;
    static constexpr int BH = W / BW;

    const Scene& scene;
    const FrameContext& ctx;
    RenderStats& stats;

    static B count(const M& m) { return select(m, B(1.0f), B(0.0f)); }

    // A scene that picks the code a packet runs by the region its points span
    // (a scene file's pruned tapes, sdf.hpp's PicksCodeByRegion) is handed the
    // live lanes' points only: a finished lane keeps its last point (a miss
    // far past the scene, a shadow ray stopped high above it), which would
    // stretch the region over empty space and lengthen every live lane's
    // code. Such a lane takes the first live lane's point instead; its
    // result is never read (steps change live lanes only), and each live
    // lane's value comes from code valid at its own point, so no bit moves.
    SDFMARCH_INLINE Vec3<B> liveLanePoints(const Vec3<B>& p, const M& active) const {
        if constexpr (PicksCodeByRegion<Scene>::value) {
            const unsigned bits = laneBits<Arch>(active);
            if (bits != (1u << W) - 1u && bits != 0u && scene.picksCodeByRegion()) {
                const int l = __builtin_ctz(bits);
                alignas(64) float a[3][W];
                p.x.store_aligned(a[0]); p.y.store_aligned(a[1]); p.z.store_aligned(a[2]);
                return Vec3<B>(select(active, p.x, B(a[0][l])), select(active, p.y, B(a[1][l])),
                               select(active, p.z, B(a[2][l])));
            }
        }
        return p;
    }

    // Skipped parts (sdf.hpp's gate, docs/bounds.md "Skipped parts"). For
    // each of the scene's NP parts a lane keeps reach = d + t' from its last
    // evaluation of the part (value d at ray parameter t'). The plain march's
    // t only grows, and a 1-Lipschitz part changes by no more than the point
    // moves, so at a later t the part is at least reach - t; the float slack
    // (rounding of the points, of the parts, of reach itself, |rd| != 1) is
    // the margin: the gate compares reach - (t * grow + margin).
    static constexpr int NP = SkippablePartsOf<Scene>::value;
    struct PartBounds {
        B reach[NP > 0 ? NP : 1];
        uint64_t evaluated = 0, skipped = 0;  // packet evaluations of a part made / left out
        // Nothing known yet (new rays): every part is evaluated at their next sample.
        SDFMARCH_INLINE void forget(const M& lanes) {
            for (int i = 0; i < NP; ++i) reach[i] = select(lanes, B(-std::numeric_limits<float>::infinity()), reach[i]);
        }
    };
    // The gate a packet's sample passes the scene's parts through: part i is
    // skipped (+inf) when on every active lane its lower bound exceeds the
    // union so far, so it can neither be the nearest nor tie with it; the
    // union's value and first id are then those of the full evaluation.
    struct PartGate {
        PartBounds& pb;
        const B t, far;  // far: t * grow + margin
        const M active;
        // grow: |rd| != 1 and the rounding of t; kErr: a part's float error
        // allowed at a point q, kErr (1 + |q|_1), twice over (docs/bounds.md).
        static constexpr float kGrow = 1.0f + 1.0f / 4096.0f;
        static constexpr float kErr = 1.0f / 16384.0f;
        SDFMARCH_INLINE PartGate(PartBounds& bounds, const B& rayT, const B& farT, const M& live)
            : pb(bounds), t(rayT), far(farT), active(live) {}
        template <class Part>
        SDFMARCH_INLINE B operator()(int i, const B& soFar, Part&& part) {
            if (xsimd::all(((pb.reach[i] - far) > soFar) || !active)) {
                ++pb.skipped;
                return B(std::numeric_limits<float>::infinity());
            }
            ++pb.evaluated;
            const B v = part();
            pb.reach[i] = v + t;
            return v;
        }
    };

    // State of the primary march of W lanes.
    struct MarchLanes {
        B t, steps, prevD, stepLen, omega;
        PartBounds parts;
    };
    void startMarch(MarchLanes& m, const B& t0) const {
        m.parts.forget(M(true));
        m.t = t0;
        m.steps = B(0.0f);
        m.prevD = m.stepLen = B(0.0f);
        m.omega = B(ctx.s.march == MarchMode::Relaxed ? ctx.s.relaxOmega : 1.0f);
    }

    // The march's settings as batches, made once per loop: kept in locals,
    // they stay in registers (a load through ctx could alias every store the
    // loop makes, so the compiler would reload and broadcast them each step).
    struct MarchConsts {
        B surfEps, tmax, maxSteps, recover, omegaMax;
        B partGrow, partMargin;  // the gate's float slack (PartBounds)
        bool relaxed;
    };
    MarchConsts marchConsts() const {
        // A sample point p = ro + rd t has |p|_1 <= |ro|_1 + 1.8 t, so twice
        // kErr (1 + |p|_1) is within the margin plus the growth of t.
        const Float3& ro = ctx.cam.ro;
        const float roSize = std::fabs(ro.x) + std::fabs(ro.y) + std::fabs(ro.z);
        const float farScale = ::sdfmarch::detail::testing::partGateFarScale;  // 1 (tests only: < 1 is unsound)
        return {B(ctx.s.surfEps), B(ctx.s.tmax), B(float(ctx.s.maxSteps)), B(ctx.s.relaxRecover), B(ctx.s.relaxOmega),
                B(PartGate::kGrow * farScale), B(2.0f * PartGate::kErr * (1.0f + roSize) * farScale),
                ctx.s.march == MarchMode::Relaxed};
    }
    // The march's gate is for the plain march of scenes with parts (the relaxed march can step back).
    bool skipParts() const { return NP > 0 && ctx.s.skipParts && ctx.s.march == MarchMode::Plain && hasParts(); }
    // A scene whose parts follow its data (a scene file's) says whether it has
    // any with hasSkippableParts(); for the others, NP says.
    bool hasParts() const { return hasPartsOf<Scene>(0); }
    template <class S>
    auto hasPartsOf(int) const -> decltype(bool(std::declval<const S&>().hasSkippableParts())) {
        return scene.hasSkippableParts();
    }
    template <class S>
    bool hasPartsOf(long) const { return NP > 0; }

    // One sphere-tracing step on the active lanes (plain, or relaxed as in
    // scalar::marchRelaxed). Returns the lanes that hit now and, in `done`, the
    // lanes that are finished (hit or miss); `id` takes the sample's material.
    // `slots` counts the lanes evaluated.
    // Relaxed is a template parameter so that the plain march keeps none of the
    // relaxed state alive: with several packets in flight, registers are scarce.
    // Skip: pass the parts through the gate (plain march only, see skipParts).
    template <bool Relaxed, bool Skip = false>
    SDFMARCH_INLINE M marchStep(const MarchConsts& c, MarchLanes& m, const Vec3<B>& ro, const Vec3<B>& rd,
                                const M& active, M& done, B& id, uint64_t& slots) const {
        static_assert(!(Skip && Relaxed), "the gate's bounds need a t that only grows");
        Dist<B> h;
        if constexpr (Skip && NP > 0) {
            PartGate gate(m.parts, m.t, m.t * c.partGrow + c.partMargin, active);
            h = scene.mapGated(ro + rd * m.t, gate);
        } else {
            h = scene.map(liveLanePoints(ro + rd * m.t, active));
        }
        slots += W;
        m.steps = m.steps + count(active);
        M hit, go;
        if constexpr (!Relaxed) {
            hit = active && (h.d < c.surfEps * m.t);
            go = active && !hit;
            m.t = select(go, m.t + h.d, m.t);
        } else {
            const M relaxing = m.omega > B(1.0f);
            const M fail = active && relaxing && ((h.d < B(0.0f)) || (h.d + m.prevD < m.stepLen));
            const M ok = active && !fail;
            hit = ok && (h.d < c.surfEps * m.t);
            go = ok && !hit;
            B step = m.omega * h.d;
            step = select(relaxing && (m.t + step > c.tmax), h.d, step);
            const B tBack = m.t - m.stepLen + m.prevD;
            m.t = select(fail, tBack, select(go, m.t + step, m.t));
            m.stepLen = select(fail, m.prevD, select(go, step, m.stepLen));
            m.prevD = select(go, h.d, m.prevD);
            m.omega = select(fail, B(1.0f), select(go, min(m.omega + c.recover, c.omegaMax), m.omega));
        }
        id = h.id;
        done = hit || (go && (m.t > c.tmax)) || (active && !hit && (m.steps >= c.maxSteps));
        return hit;
    }

    // State of the shadow march of W lanes.
    struct ShadowLanes {
        B t, res, samples;
        M blocked;
    };
    void startShadow(ShadowLanes& s) const {
        s.t = B(ctx.s.shadowMint);
        s.res = B(1.0f);
        s.samples = B(0.0f);
        s.blocked = M(false);
    }
    // The shadow march's settings as batches, made once per loop (see MarchConsts).
    struct ShadowConsts {
        B tmax, hitEps, k, stop, stepMin, stepMax, maxSteps;
        bool hard;
    };
    ShadowConsts shadowConsts() const {
        return {B(ctx.s.shadowTmax), B(ctx.s.shadowHitEps), B(ctx.s.shadowK), B(ctx.s.softStop), B(ctx.s.softStepMin),
                B(ctx.s.softStepMax), B(float(ctx.s.shadowSteps)), ctx.s.stages.shadows == ShadowMode::Hard};
    }

    // One shadow step (hard or soft, docs/renderer.md section 6); returns the lanes that are finished.
    SDFMARCH_INLINE M shadowStep(const ShadowConsts& c, ShadowLanes& s, const Vec3<B>& o, const Vec3<B>& lig,
                                 const M& active, uint64_t& slots) const {
        B h = fieldDistance(scene, liveLanePoints(o + lig * s.t, active));
        slots += W;
        s.samples = s.samples + count(active);
        // t advances on every active lane, also on one that stops now (its t is
        // never read again): so the next step's sample does not wait for the
        // stop test, which in the soft shadow waits for a division.
        M stop;
        if (c.hard) {
            const M nowBlocked = active && (h < c.hitEps);
            s.blocked = s.blocked || nowBlocked;
            s.t = select(active, s.t + h, s.t);
            stop = nowBlocked || (active && (s.t > c.tmax));
        } else {
            s.res = select(active, min(s.res, c.k * h / s.t), s.res);
            s.t = select(active, s.t + min(max(h, c.stepMin), c.stepMax), s.t);
            stop = active && ((s.res < c.stop) || (s.t > c.tmax));
        }
        return stop || (active && (s.samples >= c.maxSteps));
    }
    // The lanes whose shadow result the exit table proves final (shadow_exit.hpp):
    // every later sample of their march leaves it as it is. `row` holds each
    // lane's row offset into the table (int32 bits, from ShadowExitTable::rowOf).
    SDFMARCH_INLINE M shadowProven(const ShadowExitTable& x, const ShadowConsts& c, const ShadowLanes& s, const B& row) const {
        using I = xsimd::batch<int32_t, Arch>;
        I key = xsimd::bitwise_cast<I>(s.t) >> ShadowExitTable::kKeyShift;
        key = min(max(key, I(x.base)), I(x.top)) - I(x.base);
        const B bound = gatherLanes<Arch>(x.entries, xsimd::bitwise_cast<I>(row) + key);
        return bound >= (c.hard ? c.hitEps : s.res);
    }
    SDFMARCH_INLINE B shadowValue(const ShadowLanes& s) const {
        if (ctx.s.stages.shadows == ShadowMode::Hard) return select(s.blocked, B(0.0f), B(1.0f));
        B v = clamp01(s.res);
        return v * v * (B(3.0f) - B(2.0f) * v);
    }

    // Normal, albedo and ambient occlusion at hit points p (lanes of `hit`).
    SDFMARCH_INLINE void surface(const Vec3<B>& p, const B& id, Vec3<B>& n, Vec3<B>& alb, B& ao) const {
        const RenderSettings& s = ctx.s;
        auto stages = [&](auto&& field) SDFMARCH_LAMBDA_INLINE {
            if (ctx.needNormal) {
                n = surfaceNormalOf(field, ctx, p);
                stats.stage[StageNormal].laneSlots += uint64_t(W) * uint64_t(normalSamples(ctx));
            }
            alb = s.stages.materials ? scene.albedoAt(p, id) : Vec3<B>(s.stages.lit() ? s.unlitAlbedo : Float3{1, 1, 1});
            ao = B(1.0f);
            if (ctx.needAO) {
                ao = calcAOOf(field, ctx, p, n);
                stats.stage[StageAO].laneSlots += uint64_t(W) * uint64_t(s.aoSamples);
            }
        };
        if constexpr (NP > 0) {
            // With parts to skip, the hit's normal and AO samples pass the gate
            // too, with one state per hit: shading.hpp's path length s bounds
            // how far apart two of them are, as t does along a ray. The samples
            // lie within 1 of p, so |q|_1 <= |p|_1 + 1.
            if (s.skipParts && hasParts()) {
                PartBounds pb;
                pb.forget(M(true));
                const float farScale = ::sdfmarch::detail::testing::partGateFarScale;  // 1 (tests only: < 1 is unsound)
                const B margin = B(2.0f * PartGate::kErr * farScale) * (B(2.0f) + abs(p.x) + abs(p.y) + abs(p.z));
                stages([&](const Vec3<B>& q, float sp) SDFMARCH_LAMBDA_INLINE {
                    PartGate gate(pb, B(sp), B(sp * PartGate::kGrow * farScale) + margin, M(true));
                    return gatedDistance(scene, q, gate);
                });
                stats.partsEvaluated += pb.evaluated;
                stats.partsSkipped += pb.skipped;
                return;
            }
        }
        stages(SceneField<Scene>{scene});
    }

    SDFMARCH_INLINE Vec3<B> hitColor(const Vec3<B>& n, const Vec3<B>& rd, const Vec3<B>& alb, const B& sha, const B& ao, const B& t,
                     const B& steps) const {
        switch (ctx.s.view) {
            case View::Beauty: return applyGamma(ctx, applyFog(ctx, shadeHit(ctx, n, rd, alb, sha, ao), t));
            case View::Normals: return Vec3<B>(0.5f, 0.5f, 0.5f) + n * B(0.5f);
            case View::Steps: return stepsRamp(ctx, steps);
            case View::Depth: { B g = t / B(ctx.s.tmax); return Vec3<B>(g, g, g); }
        }
        return Vec3<B>();
    }

    SDFMARCH_INLINE Vec3<B> missColor(const Vec3<B>& rd, const B& steps) const {
        if (ctx.s.view == View::Beauty) return applyGamma(ctx, shadeMiss(ctx, rd));
        if (ctx.s.view == View::Steps) return stepsRamp(ctx, steps);
        return Vec3<B>();
    }

    // A packet's results as rows of W lanes, read back lane by lane as sample
    // records. The rows are named: store() writes each once, fill() reads it.
    struct LaneRecords {
        enum Row { ColR, ColG, ColB, T, Nx, Ny, Nz, Ar, Ag, Ab, Shadow, AO, Id, Steps, ShadowSamples, Rows };
        alignas(64) float v[Rows][W];
        void put(Row row, const B& b) { b.store_aligned(v[row]); }
        void store(const Vec3<B>& col, const B& t, const Vec3<B>& n, const Vec3<B>& alb, const B& sha, const B& ao,
                   const B& id, const B& steps, const B& shadowSamples) {
            put(ColR, col.x); put(ColG, col.y); put(ColB, col.z);
            put(T, t);
            put(Nx, n.x); put(Ny, n.y); put(Nz, n.z);
            put(Ar, alb.x); put(Ag, alb.y); put(Ab, alb.z);
            put(Shadow, sha);
            put(AO, ao);
            put(Id, id);
            put(Steps, steps);
            put(ShadowSamples, shadowSamples);
        }
        // Lane l as a sample record.
        void fill(int l, bool hit, SampleRecord& r, unsigned ns, unsigned nao) const {
            r = SampleRecord();
            r.color[0] = v[ColR][l]; r.color[1] = v[ColG][l]; r.color[2] = v[ColB][l];
            r.steps = unsigned(v[Steps][l]);
            r.samples[StagePrimary] = r.steps;
            if (!hit) {
                r.t = std::numeric_limits<float>::infinity();
                return;
            }
            r.t = v[T][l];
            r.normal[0] = v[Nx][l]; r.normal[1] = v[Ny][l]; r.normal[2] = v[Nz][l];
            r.albedo[0] = v[Ar][l]; r.albedo[1] = v[Ag][l]; r.albedo[2] = v[Ab][l];
            r.shadow = v[Shadow][l];
            r.ao = v[AO][l];
            r.id = materialIdInt(v[Id][l]);
            r.samples[StageNormal] = ns;
            r.samples[StageShadow] = unsigned(v[ShadowSamples][l]);
            r.samples[StageAO] = nao;
        }
    };
    unsigned normalCount() const { return ctx.needNormal ? unsigned(normalSamples(ctx)) : 0u; }
    unsigned aoCount() const { return ctx.needAO ? unsigned(ctx.s.aoSamples) : 0u; }

    // The tile's BW x BH pixel blocks in row order, the one walk every packet
    // feed makes: f(bx, by, cols, rows) with the block's corner and how many of
    // its columns and rows lie inside the tile.
    template <class F>
    static SDFMARCH_INLINE void forBlocks(const Tile& tile, F&& f) {
        for (int by = tile.y0; by < tile.y1; by += BH)
            for (int bx = tile.x0; bx < tile.x1; bx += BW)
                f(bx, by, tile.x1 - bx < BW ? tile.x1 - bx : BW, tile.y1 - by < BH ? tile.y1 - by : BH);
    }

    // Per-lane constants: f(l) on lane l.
    template <class F>
    static B lanesOf(F&& f) {
        alignas(64) float v[W];
        for (int l = 0; l < W; ++l) v[l] = float(f(l));
        return B::load_aligned(v);
    }
    static B laneIndex() { return lanesOf([](int l) { return l; }); }
    static B laneOffsetX() { return lanesOf([](int l) { return l % BW; }); }
    static B laneOffsetY() { return lanesOf([](int l) { return l / BW; }); }
};

}  // namespace packet
SDFMARCH_KERNEL_END
