#pragma once
// The packet renderer: W rays marched together in xsimd batches, with an
// `active` mask that only ever narrows. Two ways to feed the lanes:
//   plain  - a packet is a block of neighbouring pixels (2x2, 4x2, 4x4) and
//            marches until its slowest ray is done;
//   stream - a lane whose ray is done takes the next ray of the tile at once,
//            hits are compacted into dense queues for shading, and the shadow
//            march refills its lanes the same way.
// Include this header only in a translation unit compiled for one ISA (see
// SDFMARCH_INSTANTIATE_PACKET and the CMake function sdfmarch_add_packet_scene).
#include <cstring>
#include <limits>
#include <utility>

#include <immintrin.h>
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

// One bit per lane of a mask.
template <class Arch>
inline unsigned laneBits(const xsimd::batch_bool<float, Arch>& m) {
    constexpr std::size_t W = xsimd::batch<float, Arch>::size;
    if constexpr (W == 16) {
        return unsigned(typename xsimd::batch_bool<float, Arch>::register_type(m));
    } else if constexpr (W == 8) {
        return unsigned(_mm256_movemask_ps(typename xsimd::batch_bool<float, Arch>::register_type(m)));
    } else {
        return unsigned(_mm_movemask_ps(typename xsimd::batch_bool<float, Arch>::register_type(m)));
    }
}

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

    // State of the primary march of W lanes.
    struct MarchLanes {
        B t, steps, prevD, stepLen, omega;
    };
    void startMarch(MarchLanes& m, const B& t0) const {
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
        bool relaxed;
    };
    MarchConsts marchConsts() const {
        return {B(ctx.s.surfEps), B(ctx.s.tmax), B(float(ctx.s.maxSteps)), B(ctx.s.relaxRecover), B(ctx.s.relaxOmega),
                ctx.s.march == MarchMode::Relaxed};
    }

    // One sphere-tracing step on the active lanes (plain, or relaxed as in
    // scalar::marchRelaxed). Returns the lanes that hit now and, in `done`, the
    // lanes that are finished (hit or miss); `id` takes the sample's material.
    // `slots` counts the lanes evaluated.
    // Relaxed is a template parameter so that the plain march keeps none of the
    // relaxed state alive: with several packets in flight, registers are scarce.
    template <bool Relaxed>
    SDFMARCH_INLINE M marchStep(const MarchConsts& c, MarchLanes& m, const Vec3<B>& ro, const Vec3<B>& rd,
                                const M& active, M& done, B& id, uint64_t& slots) const {
        Dist<B> h = scene.map(ro + rd * m.t);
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
        B h = fieldDistance(scene, o + lig * s.t);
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
    SDFMARCH_INLINE B shadowValue(const ShadowLanes& s) const {
        if (ctx.s.stages.shadows == ShadowMode::Hard) return select(s.blocked, B(0.0f), B(1.0f));
        B v = clamp01(s.res);
        return v * v * (B(3.0f) - B(2.0f) * v);
    }

    // Normal, albedo and ambient occlusion at hit points p (lanes of `hit`).
    SDFMARCH_INLINE void surface(const Vec3<B>& p, const B& id, Vec3<B>& n, Vec3<B>& alb, B& ao) const {
        const RenderSettings& s = ctx.s;
        if (ctx.needNormal) {
            n = surfaceNormal(scene, ctx, p);
            stats.stage[StageNormal].laneSlots += uint64_t(W) * uint64_t(normalSamples(ctx));
        }
        alb = s.stages.materials ? scene.albedoAt(p, id) : Vec3<B>(s.stages.lit() ? s.unlitAlbedo : Float3{1, 1, 1});
        ao = B(1.0f);
        if (ctx.needAO) {
            ao = calcAO(scene, ctx, p, n);
            stats.stage[StageAO].laneSlots += uint64_t(W) * uint64_t(s.aoSamples);
        }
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

    // Lane l of the packet as a sample record.
    struct LaneRecords {
        alignas(64) float v[16][W];
        void fill(int l, bool hit, SampleRecord& r, unsigned ns, unsigned nao) const {
            r = SampleRecord();
            r.color[0] = v[0][l]; r.color[1] = v[1][l]; r.color[2] = v[2][l];
            r.steps = unsigned(v[13][l]);
            r.samples[StagePrimary] = r.steps;
            if (!hit) {
                r.t = std::numeric_limits<float>::infinity();
                return;
            }
            r.t = v[3][l];
            r.normal[0] = v[4][l]; r.normal[1] = v[5][l]; r.normal[2] = v[6][l];
            r.albedo[0] = v[7][l]; r.albedo[1] = v[8][l]; r.albedo[2] = v[9][l];
            r.shadow = v[10][l];
            r.ao = v[11][l];
            r.id = int32_t(v[12][l]);
            r.samples[StageNormal] = ns;
            r.samples[StageShadow] = unsigned(v[14][l]);
            r.samples[StageAO] = nao;
        }
    };
    unsigned normalCount() const { return ctx.needNormal ? unsigned(normalSamples(ctx)) : 0u; }
    unsigned aoCount() const { return ctx.needAO ? unsigned(ctx.s.aoSamples) : 0u; }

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

// Plain packets: one block of neighbouring pixels per packet.
template <class Scene, class Arch>
struct PlainPackets : PacketKernel<Scene, Arch> {
    using K = PacketKernel<Scene, Arch>;
    using typename K::B;
    using typename K::M;
    using K::W; using K::BW; using K::BH; using K::ctx; using K::scene; using K::stats;

    void renderSamples(const B& x, const B& y, const M& valid, float ox, float oy, SampleRecord* out) const {
        const RenderSettings& s = ctx.s;
        B u, v;
        screenUV(x, y, ox, oy, s.width, s.height, u, v);
        const Vec3<B> ro(ctx.cam.ro);
        const Vec3<B> rd = camRay(ctx.cam, u, v);
        B t0(s.tmin);
        if (s.dither > 0) t0 = t0 + B(s.dither) * ign(x, y);

        typename K::MarchLanes m;
        this->startMarch(m, t0);
        M active = valid, hit(false);
        B hitId(-1.0f), id;
        const typename K::MarchConsts mc = this->marchConsts();
        uint64_t slots = 0;
        auto march = [&](auto relaxed) SDFMARCH_LAMBDA_INLINE {
            while (any(active)) {
                M done;
                const M nowHit = this->template marchStep<decltype(relaxed)::value>(mc, m, ro, rd, active, done, id, slots);
                hitId = select(nowHit, id, hitId);
                hit = hit || nowHit;
                active = active && !done;
            }
        };
        if (mc.relaxed) march(std::true_type{});
        else march(std::false_type{});
        stats.stage[StagePrimary].laneSlots += slots;

        Vec3<B> col = this->missColor(rd, m.steps), n, alb;
        B sha(1.0f), ao(1.0f);
        typename K::ShadowLanes sl;
        this->startShadow(sl);
        if (any(hit)) {
            const Vec3<B> p = ro + rd * m.t;
            this->surface(p, hitId, n, alb, ao);
            if (ctx.needShadow) {
                const Vec3<B> o = p + n * B(s.shadowOffset), lig(ctx.lig);
                M act = hit;
                const typename K::ShadowConsts sc = this->shadowConsts();
                uint64_t shadowSlots = 0;
                while (any(act)) act = act && !this->shadowStep(sc, sl, o, lig, act, shadowSlots);
                stats.stage[StageShadow].laneSlots += shadowSlots;
                sha = this->shadowValue(sl);
            }
            col = vselect(hit, this->hitColor(n, rd, alb, sha, ao, m.t, m.steps), col);
        }

        typename K::LaneRecords rec;
        const B batches[15] = {col.x, col.y, col.z, m.t, n.x, n.y, n.z, alb.x, alb.y, alb.z, sha, ao, hitId, m.steps, sl.samples};
        for (int k = 0; k < 15; ++k) batches[k].store_aligned(rec.v[k]);
        const unsigned hitBits = laneBits<Arch>(hit), ns = this->normalCount(), nao = this->aoCount();
        for (int l = 0; l < W; ++l) rec.fill(l, (hitBits >> l) & 1u, out[l], ns, nao);
    }

    void renderTile(const Tile& tile, const RenderTarget& target) const {
        const int n = ctx.s.aa;
        const B offX = K::laneOffsetX(), offY = K::laneOffsetY();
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
                        for (int l = 0; l < W; ++l) {
                            const int px = bx + l % BW, py = by + l / BW;
                            if (px >= tile.x1 || py >= tile.y1) continue;
                            accumulate(acc[l], lanes[l]);
                            storeSampleRecord(ctx, target, px, py, j * n + i, lanes[l]);
                        }
                    }
                for (int l = 0; l < W; ++l) {
                    const int px = bx + l % BW, py = by + l / BW;
                    if (px >= tile.x1 || py >= tile.y1) continue;
                    finishPixel(ctx, target, px, py, acc[l]);
                    countPixel(stats, acc[l]);
                }
            }
    }
};

// Lane refills without a round trip through memory: AVX-512 has expand
// loads; AVX2 and SSE4 permute a plain load with a table of lane orders.
template <class Arch>
struct LaneOps {
    using B = xsimd::batch<float, Arch>;
    using M = xsimd::batch_bool<float, Arch>;
    static constexpr int W = int(B::size);

    // Lane order tables for masks of W bits (AVX2 and SSE4; AVX-512 has the
    // instructions): expand[m][l] = rank of lane l among the set bits of m,
    // compress[m][k] = the lane of the k-th set bit of m.
    struct Table {
        static constexpr unsigned N = W < 16 ? W : 1;
        alignas(64) int32_t expand[1u << N][N];
        alignas(64) int32_t compress[1u << N][N];
        Table() {
            if constexpr (W < 16)
                for (unsigned m = 0; m < (1u << W); ++m) {
                    int rank = 0;
                    for (int l = 0; l < W; ++l) expand[m][l] = compress[m][l] = 0;
                    for (int l = 0; l < W; ++l)
                        if ((m >> l) & 1u) {
                            compress[m][rank] = l;
                            expand[m][l] = rank++;
                        }
                }
        }
    };
    static const Table& table() {
        static const Table t;
        return t;
    }

    // SSE4 has no variable dword permute: dword indices become a byte shuffle control, 4*i + (0,1,2,3).
    static __m128 permute4(const __m128& v, const int32_t* idx4) {
        const __m128i idx = _mm_load_si128(reinterpret_cast<const __m128i*>(idx4));
        const __m128i bytes = _mm_add_epi8(_mm_shuffle_epi8(_mm_slli_epi32(idx, 2),
                                                            _mm_setr_epi8(0, 0, 0, 0, 4, 4, 4, 4, 8, 8, 8, 8, 12, 12, 12, 12)),
                                           _mm_setr_epi8(0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3));
        return _mm_castsi128_ps(_mm_shuffle_epi8(_mm_castps_si128(v), bytes));
    }

    static M fromBits(unsigned bits) {
        if constexpr (W == 16) {
            return M(typename M::register_type(bits));
        } else if constexpr (W == 8) {
            const __m256i lane = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
            return M(_mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(int(bits)), lane), lane)));
        } else {
            const __m128i lane = _mm_setr_epi32(1, 2, 4, 8);
            return M(_mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(_mm_set1_epi32(int(bits)), lane), lane)));
        }
    }

    // `old` with the lanes of `bits` replaced, in lane order, by src[0], src[1], ...
    // Reads W floats from src (arrays are padded for it).
    static B expand(const B& old, unsigned bits, const float* src) {
        if constexpr (W == 16) {
            // A plain load and the register form: the memory form is microcoded on
            // AMD's cores, and GCC folds the load into it unless the empty asm
            // hides where the register came from.
#if defined(__AVX512F__)  // (clang checks the asm operand even where this branch is discarded)
            __m512 v = _mm512_loadu_ps(src);
            asm("" : "+v"(v));
            return B(_mm512_mask_expand_ps(old, __mmask16(bits), v));
#endif
        } else if constexpr (W == 8) {
            const __m256i idx = _mm256_load_si256(reinterpret_cast<const __m256i*>(table().expand[bits]));
            const __m256 v = _mm256_permutevar8x32_ps(_mm256_loadu_ps(src), idx);
            return B(_mm256_blendv_ps(old, v, typename M::register_type(fromBits(bits))));
        } else {
            const __m128 v = permute4(_mm_loadu_ps(src), table().expand[bits]);
            return B(_mm_blendv_ps(old, v, typename M::register_type(fromBits(bits))));
        }
    }

    // The lanes of `bits` of v, in lane order, in the lowest lanes (the others unspecified).
    static B compress(const B& v, unsigned bits) {
        if constexpr (W == 16) {
            return B(_mm512_maskz_compress_ps(__mmask16(bits), v));  // register form (the store form is microcoded)
        } else if constexpr (W == 8) {
            const __m256i idx = _mm256_load_si256(reinterpret_cast<const __m256i*>(table().compress[bits]));
            return B(_mm256_permutevar8x32_ps(v, idx));
        } else {
            return B(permute4(v, table().compress[bits]));
        }
    }

    // Appends the lanes of `bits` of every v[k], in lane order, to log[k] at
    // `at`, without a branch: a whole vector is stored (logs are padded by W)
    // and the caller advances `at` by the number of lanes. Lanes finish at
    // random, so a branch on them would be mispredicted about every other step.
    template <int K>
    static SDFMARCH_INLINE void append(float* const (&log)[K], int at, unsigned bits, const B (&v)[K]) {
        for (int k = 0; k < K; ++k) compress(v[k], bits).store_unaligned(log[k] + at);
    }

    // The free lanes a refill takes: all of them, or the lowest `left` at the queue's end.
    static unsigned takeLanes(unsigned freeBits, int left) {
        return __builtin_popcount(freeBits) <= left ? freeBits : lowestBits(freeBits, left);
    }

    // The lowest `n` set bits of `bits`.
    static unsigned lowestBits(unsigned bits, int n) {
#if defined(__BMI2__)
        return n >= 32 ? bits : _pdep_u32((1u << n) - 1u, bits);
#else
        unsigned out = 0;
        for (; bits && n > 0; --n, bits &= bits - 1) out |= bits & (0u - bits);
        return out;
#endif
    }
};

// Streamed packets: lanes are refilled from the tile's queue of rays as soon
// as their ray is done, and shading runs on dense queues of hits.
template <class Scene, class Arch>
struct StreamPackets : PacketKernel<Scene, Arch> {
    using K = PacketKernel<Scene, Arch>;
    using typename K::B;
    using typename K::M;
    using K::W; using K::BW; using K::BH; using K::ctx; using K::scene; using K::stats;
    using L = LaneOps<Arch>;

    // Packets marched side by side: a march step is a chain of dependent
    // operations (t += d), so one packet alone leaves the core waiting on
    // latencies; P independent packets in flight let it overlap them.
    // Measured A/B (hero, every stage): 4 beats 3 by 2-3% on avx512 and ~1% on
    // avx2 and sse4; 2 is 7% slower, 5 and 6 no better.
    static constexpr int P = 4;

    // The tile's rays in stream order (pixel blocks, then samples, then lanes,
    // skipping lanes outside the tile), structure of arrays.
    struct Rays {
        int n = 0;
        float *rdx, *rdy, *rdz, *t0, *item;   // camera ray; item[i] = i
        float *t, *id, *steps;                 // primary march result (id -1: miss)
        float *cr, *cg, *cb;                   // final colour
        float *logItem, *logT, *logId, *logSteps;  // march results in the order rays finished
        int* hitOf;                            // index in the hit queue, -1 for a miss
    };
    // Dense queue of hits: what shading needs, copied out of the rays once.
    struct Hits {
        int n = 0;
        int* ray;
        float *item, *rdx, *rdy, *rdz, *t, *id, *steps, *ox, *oy, *oz, *nx, *ny, *nz, *ar, *ag, *ab, *ao, *sha, *shs;
        float *logItem, *logSha, *logShs;  // shadow results in the order shadow rays finished
    };

    static std::size_t roundUp(std::size_t v) { return (v + std::size_t(W) - 1) / std::size_t(W) * std::size_t(W); }

    void allocate(int nRays, Rays& r, Hits& h) const {
        const std::size_t n = roundUp(std::size_t(nRays)) + std::size_t(W);  // padded for full loads
        float** rayPtrs[] = {&r.rdx, &r.rdy, &r.rdz, &r.t0, &r.item, &r.t, &r.id, &r.steps, &r.cr, &r.cg, &r.cb,
                             &r.logItem, &r.logT, &r.logId, &r.logSteps};
        float** hitPtrs[] = {&h.item, &h.rdx, &h.rdy, &h.rdz, &h.t, &h.id, &h.steps, &h.ox, &h.oy, &h.oz,
                             &h.nx, &h.ny, &h.nz, &h.ar, &h.ag, &h.ab, &h.ao, &h.sha, &h.shs,
                             &h.logItem, &h.logSha, &h.logShs};
        const std::size_t arrays = sizeof(rayPtrs) / sizeof(rayPtrs[0]) + sizeof(hitPtrs) / sizeof(hitPtrs[0]) + 2;
        float* mem = threadScratch(n * arrays);
        std::size_t k = 0;
        for (float** p : rayPtrs) *p = mem + n * k++;
        for (float** p : hitPtrs) *p = mem + n * k++;
        r.hitOf = reinterpret_cast<int*>(mem + n * k++);
        h.ray = reinterpret_cast<int*>(mem + n * k++);
    }

    // Camera rays for every block and sample of the tile, in packets.
    void generate(const Tile& tile, Rays& r) const {
        const int spp = ctx.s.aa * ctx.s.aa;
        const B lanes = K::laneIndex();
        const B offX = K::laneOffsetX(), offY = K::laneOffsetY();
        const B x1 = B(float(tile.x1)), y1 = B(float(tile.y1));
        int n = 0;
        for (int by = tile.y0; by < tile.y1; by += BH)
            for (int bx = tile.x0; bx < tile.x1; bx += BW) {
                const B x = B(float(bx)) + offX, y = B(float(by)) + offY;
                const unsigned valid = laneBits<Arch>((x < x1) && (y < y1));
                B dither(0.0f);
                if (ctx.s.dither > 0) dither = B(ctx.s.dither) * ign(x, y);
                const B t0 = B(ctx.s.tmin) + dither;
                for (int s = 0; s < spp; ++s) {
                    const int i = s % ctx.s.aa, j = s / ctx.s.aa;
                    B u, v;
                    screenUV(x, y, (float(i) + 0.5f) / float(ctx.s.aa), (float(j) + 0.5f) / float(ctx.s.aa),
                             ctx.s.width, ctx.s.height, u, v);
                    const Vec3<B> rd = camRay(ctx.cam, u, v);
                    if (valid == (1u << W) - 1u) {  // a whole block: lanes go to the stream as they are
                        rd.x.store_unaligned(r.rdx + n); rd.y.store_unaligned(r.rdy + n); rd.z.store_unaligned(r.rdz + n);
                        t0.store_unaligned(r.t0 + n);
                        (B(float(n)) + lanes).store_unaligned(r.item + n);
                        n += W;
                        continue;
                    }
                    alignas(64) float a[4][W];
                    rd.x.store_aligned(a[0]); rd.y.store_aligned(a[1]); rd.z.store_aligned(a[2]); t0.store_aligned(a[3]);
                    for (unsigned bits = valid; bits; bits &= bits - 1) {
                        const int l = __builtin_ctz(bits);
                        r.rdx[n] = a[0][l]; r.rdy[n] = a[1][l]; r.rdz[n] = a[2][l]; r.t0[n] = a[3][l];
                        r.item[n] = float(n);
                        ++n;
                    }
                }
            }
        r.n = n;
    }

    // Runs f(integral_constant<int, p>) for p = 0..P-1 as straight-line code,
    // so each packet's state has fixed names (registers, not a stack array).
    template <class F, int... I>
    static SDFMARCH_INLINE void forEachPacket(F&& f, std::integer_sequence<int, I...>) {
        (f(std::integral_constant<int, I>{}), ...);
    }
    template <class F>
    static SDFMARCH_INLINE void forPackets(F&& f) {
        forEachPacket(f, std::make_integer_sequence<int, P>{});
    }
    static constexpr unsigned allLanes = (1u << W) - 1u;

    // Feeds P packets from a queue of n items until the queue and the lanes
    // are empty. refill(p, take, fresh, first) loads items first.. into the
    // lanes `take` of packet p (`fresh` is their mask); step(p, active)
    // advances packet p one step and returns the lanes that finished;
    // retire(p, bits) records what the finished lanes `bits` of packet p found.
    // A lane that finishes is refilled before the next step. Finished lanes
    // keep their state (steps only change active lanes), so they are retired
    // just before they are refilled, and the rest at the end: retiring inside
    // the refill's branch costs nothing on the steps where no lane finished
    // (about half of them), where an unconditional retire would.
    template <class Refill, class Step, class Retire>
    SDFMARCH_INLINE void runStream(int n, Refill&& refill, Step&& step, Retire&& retire) const {
        M active[P];
        unsigned free[P], finished[P];
        forPackets([&](auto pc) SDFMARCH_LAMBDA_INLINE {
            active[decltype(pc)::value] = M(false);
            free[decltype(pc)::value] = allLanes;
            finished[decltype(pc)::value] = 0;
        });
        int next = 0;
        for (;;) {
            unsigned busy = 0;
            forPackets([&](auto pc) SDFMARCH_LAMBDA_INLINE {
                constexpr int p = decltype(pc)::value;
                if (free[p] && next < n) {  // refilling on every step without this test is slower
                    retire(pc, finished[p]);
                    finished[p] = 0;
                    const unsigned take = L::takeLanes(free[p], n - next);
                    const M fresh = L::fromBits(take);
                    refill(pc, take, fresh, next);
                    next += __builtin_popcount(take);
                    free[p] &= ~take;
                    active[p] = active[p] || fresh;
                }
                busy |= allLanes & ~free[p];
            });
            if (!busy) break;
            forPackets([&](auto pc) SDFMARCH_LAMBDA_INLINE {
                constexpr int p = decltype(pc)::value;
                if (free[p] == allLanes) return;
                const M done = step(pc, active[p]);
                const unsigned bits = laneBits<Arch>(done);
                free[p] |= bits;
                finished[p] |= bits;
                active[p] = active[p] && !done;
            });
        }
        forPackets([&](auto pc) SDFMARCH_LAMBDA_INLINE { retire(pc, finished[decltype(pc)::value]); });
    }

    // The primary march as a stream: a lane whose ray is done takes the next
    // ray at once, so every step works on W live rays until the queue runs out.
    template <bool Relaxed>
    void marchStream(Rays& r) const {
        const Vec3<B> ro(ctx.cam.ro);
        const B omega0(ctx.s.march == MarchMode::Relaxed ? ctx.s.relaxOmega : 1.0f);
        typename K::MarchLanes m[P];
        Vec3<B> rd[P];
        B item[P], hitId[P];  // hitId: the material of the lane's hit, -1 until it hits
        forPackets([&](auto pc) SDFMARCH_LAMBDA_INLINE {
            constexpr int p = decltype(pc)::value;
            this->startMarch(m[p], B(0.0f));
            rd[p] = Vec3<B>(B(0.0f), B(0.0f), B(1.0f));
            item[p] = hitId[p] = B(0.0f);
        });
        auto refill = [&](auto pc, unsigned take, const M& fresh, int first) SDFMARCH_LAMBDA_INLINE {
            constexpr int p = decltype(pc)::value;
            rd[p].x = L::expand(rd[p].x, take, r.rdx + first);
            rd[p].y = L::expand(rd[p].y, take, r.rdy + first);
            rd[p].z = L::expand(rd[p].z, take, r.rdz + first);
            m[p].t = L::expand(m[p].t, take, r.t0 + first);
            item[p] = L::expand(item[p], take, r.item + first);
            m[p].steps = select(fresh, B(0.0f), m[p].steps);
            hitId[p] = select(fresh, B(-1.0f), hitId[p]);
            if constexpr (Relaxed) {
                m[p].prevD = select(fresh, B(0.0f), m[p].prevD);
                m[p].stepLen = select(fresh, B(0.0f), m[p].stepLen);
                m[p].omega = select(fresh, omega0, m[p].omega);
            }
        };
        const typename K::MarchConsts mc = this->marchConsts();
        uint64_t slots = 0;
        int logged = 0;
        auto step = [&](auto pc, const M& active) SDFMARCH_LAMBDA_INLINE {
            constexpr int p = decltype(pc)::value;
            M done;
            B id;
            const M hit = this->template marchStep<Relaxed>(mc, m[p], ro, rd[p], active, done, id, slots);
            hitId[p] = select(hit, id, hitId[p]);
            return done;
        };
        auto retire = [&](auto pc, unsigned bits) SDFMARCH_LAMBDA_INLINE {
            constexpr int p = decltype(pc)::value;
            L::append({r.logItem, r.logT, r.logId, r.logSteps}, logged, bits, {item[p], m[p].t, hitId[p], m[p].steps});
            logged += __builtin_popcount(bits);
        };
        runStream(r.n, refill, step, retire);
        stats.stage[StagePrimary].laneSlots += slots;
        for (int i = 0; i < logged; ++i) {  // every ray finishes once: back to stream order
            const int q = int(r.logItem[i]);
            r.t[q] = r.logT[i];
            r.id[q] = r.logId[i];
            r.steps[q] = r.logSteps[i];
        }
    }

    // Compacts the hits into a dense queue, with their rays.
    void gatherHits(Rays& r, Hits& h) const {
        // A packet of rays at a time, its hits compressed onto the queue's end (in ray order).
        int n = 0;
        const B lanes = K::laneIndex();
        for (int k = 0; k < r.n; k += W) {
            const B id = B::load_aligned(r.id + k);
            const unsigned bits = laneBits<Arch>((id >= B(0.0f)) && (lanes < B(float(r.n - k))));
            L::append({h.item, h.rdx, h.rdy, h.rdz, h.t, h.id, h.steps}, n, bits,
                      {B::load_aligned(r.item + k), B::load_aligned(r.rdx + k), B::load_aligned(r.rdy + k),
                       B::load_aligned(r.rdz + k), B::load_aligned(r.t + k), id, B::load_aligned(r.steps + k)});
            n += __builtin_popcount(bits);
        }
        h.n = n;
        for (int i = 0; i < r.n; ++i) r.hitOf[i] = -1;
        for (int e = 0; e < n; ++e) {  // h.item held the ray's index; from here on, the hit's own
            h.ray[e] = int(h.item[e]);
            r.hitOf[h.ray[e]] = e;
            h.item[e] = float(e);
        }
        // Pad the last packet with copies of the first hit so full loads stay finite.
        for (int k = n; n && k < int(roundUp(std::size_t(n))); ++k) {
            h.ray[k] = h.ray[0];
            h.rdx[k] = h.rdx[0]; h.rdy[k] = h.rdy[0]; h.rdz[k] = h.rdz[0];
            h.t[k] = h.t[0]; h.id[k] = h.id[0]; h.steps[k] = h.steps[0];
        }
    }

    // Normals, albedo, AO and shadow origins on full packets of hits.
    void surfaceStream(Hits& h) const {
        const Vec3<B> ro(ctx.cam.ro);
        const B off(ctx.s.shadowOffset);
        for (int k = 0; k < h.n; k += W) {
            const Vec3<B> rd(B::load_aligned(h.rdx + k), B::load_aligned(h.rdy + k), B::load_aligned(h.rdz + k));
            const B t = B::load_aligned(h.t + k), id = B::load_aligned(h.id + k);
            const Vec3<B> p = ro + rd * t;
            Vec3<B> n, alb;
            B ao;
            this->surface(p, id, n, alb, ao);
            const Vec3<B> o = p + n * off;  // the shadow origin, as the plain renderer computes it
            o.x.store_aligned(h.ox + k); o.y.store_aligned(h.oy + k); o.z.store_aligned(h.oz + k);
            n.x.store_aligned(h.nx + k); n.y.store_aligned(h.ny + k); n.z.store_aligned(h.nz + k);
            alb.x.store_aligned(h.ar + k); alb.y.store_aligned(h.ag + k); alb.z.store_aligned(h.ab + k);
            ao.store_aligned(h.ao + k);
            B(1.0f).store_aligned(h.sha + k);
            B(0.0f).store_aligned(h.shs + k);
        }
    }

    // The shadow march as a stream over the hit queue.
    void shadowStream(Hits& h) const {
        const Vec3<B> lig(ctx.lig);
        const B mint(ctx.s.shadowMint);
        typename K::ShadowLanes s[P];
        Vec3<B> o[P];
        B item[P];
        forPackets([&](auto pc) SDFMARCH_LAMBDA_INLINE {
            constexpr int p = decltype(pc)::value;
            this->startShadow(s[p]);
            o[p] = Vec3<B>();
            item[p] = B(0.0f);
        });
        auto refill = [&](auto pc, unsigned take, const M& fresh, int first) SDFMARCH_LAMBDA_INLINE {
            constexpr int p = decltype(pc)::value;
            o[p].x = L::expand(o[p].x, take, h.ox + first);
            o[p].y = L::expand(o[p].y, take, h.oy + first);
            o[p].z = L::expand(o[p].z, take, h.oz + first);
            item[p] = L::expand(item[p], take, h.item + first);
            s[p].t = select(fresh, mint, s[p].t);
            s[p].res = select(fresh, B(1.0f), s[p].res);
            s[p].samples = select(fresh, B(0.0f), s[p].samples);
            s[p].blocked = s[p].blocked && !fresh;
        };
        const typename K::ShadowConsts sc = this->shadowConsts();
        uint64_t slots = 0;
        int logged = 0;
        auto step = [&](auto pc, const M& active) SDFMARCH_LAMBDA_INLINE {
            return this->shadowStep(sc, s[decltype(pc)::value], o[decltype(pc)::value], lig, active, slots);
        };
        auto retire = [&](auto pc, unsigned bits) SDFMARCH_LAMBDA_INLINE {
            constexpr int p = decltype(pc)::value;
            L::append({h.logItem, h.logSha, h.logShs}, logged, bits, {item[p], this->shadowValue(s[p]), s[p].samples});
            logged += __builtin_popcount(bits);
        };
        runStream(h.n, refill, step, retire);
        stats.stage[StageShadow].laneSlots += slots;
        for (int i = 0; i < logged; ++i) {  // back to queue order
            const int q = int(h.logItem[i]);
            h.sha[q] = h.logSha[i];
            h.shs[q] = h.logShs[i];
        }
    }

    // Colours: every ray's miss colour, then the hits' colours from the queue.
    void colourStream(Rays& r, const Hits& h) const {
        for (int k = 0; k < r.n; k += W) {
            // A packet of hits only is coloured from the hit queue below: most
            // packets are, and the sky's gamma is three pows a lane. (Past r.n
            // the ids are not set, so the last packet always takes the sky.)
            if (k + W <= r.n && !any(B::load_aligned(r.id + k) < B(0.0f))) continue;
            const Vec3<B> rd(B::load_aligned(r.rdx + k), B::load_aligned(r.rdy + k), B::load_aligned(r.rdz + k));
            const Vec3<B> c = this->missColor(rd, B::load_aligned(r.steps + k));
            c.x.store_aligned(r.cr + k); c.y.store_aligned(r.cg + k); c.z.store_aligned(r.cb + k);
        }
        for (int k = 0; k < h.n; k += W) {
            const Vec3<B> rd(B::load_aligned(h.rdx + k), B::load_aligned(h.rdy + k), B::load_aligned(h.rdz + k));
            const B t = B::load_aligned(h.t + k), steps = B::load_aligned(h.steps + k);
            const Vec3<B> n(B::load_aligned(h.nx + k), B::load_aligned(h.ny + k), B::load_aligned(h.nz + k));
            const Vec3<B> alb(B::load_aligned(h.ar + k), B::load_aligned(h.ag + k), B::load_aligned(h.ab + k));
            const B sha = B::load_aligned(h.sha + k), ao = B::load_aligned(h.ao + k);
            const Vec3<B> c = this->hitColor(n, rd, alb, sha, ao, t, steps);
            alignas(64) float cc[3][W];
            c.x.store_aligned(cc[0]); c.y.store_aligned(cc[1]); c.z.store_aligned(cc[2]);
            const int m = h.n - k < W ? h.n - k : W;
            for (int l = 0; l < m; ++l) {
                const int q = h.ray[k + l];
                r.cr[q] = cc[0][l]; r.cg[q] = cc[1][l]; r.cb[q] = cc[2][l];
            }
        }
    }

    // toByte8 on every lane, with the same operations (so the same bytes): lanes of whole numbers 0..255.
    static B byteLanes(const B& c) {
        const B v = select(c > B(0.0f), select(c < B(1.0f), c, B(1.0f)), B(0.0f));  // NaN gives 0
        const B x = B(255.0f) * v;
        const B whole = floor(x);  // x >= 0: the same as the scalar int(x)
        return whole + select(x - whole >= B(0.5f), B(1.0f), B(0.0f));
    }

    // The colour of a whole block (W pixels, BW x BH, lane order) into the target's buffers.
    void storeBlock(int bx, int by, const Vec3<B>& c, const RenderTarget& tg) const {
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

    // Colour only (the target wants no records or channels): a whole block is
    // one packet of each sample's colours, summed and rounded lane-parallel;
    // blocks cut by the tile's edge go lane by lane. The cost comes from the queues.
    void writeColours(const Tile& tile, const Rays& r, const Hits& h, const RenderTarget& target) const {
        const int spp = ctx.s.aa * ctx.s.aa;
        int base = 0;  // stream index of the block's first ray
        for (int by = tile.y0; by < tile.y1; by += BH)
            for (int bx = tile.x0; bx < tile.x1; bx += BW) {
                const int cols = tile.x1 - bx < BW ? tile.x1 - bx : BW, rows = tile.y1 - by < BH ? tile.y1 - by : BH;
                const int lanes = cols * rows;
                if (lanes == W) {
                    Vec3<B> sum(B(0.0f), B(0.0f), B(0.0f));  // in sample order from 0, as the lane-by-lane sum
                    for (int s = 0; s < spp; ++s) {
                        const int q = base + s * W;
                        sum = sum + Vec3<B>(B::load_unaligned(r.cr + q), B::load_unaligned(r.cg + q), B::load_unaligned(r.cb + q));
                    }
                    if (spp > 1) sum = Vec3<B>(sum.x / B(float(spp)), sum.y / B(float(spp)), sum.z / B(float(spp)));
                    storeBlock(bx, by, sum, target);
                } else {
                    for (int rank = 0; rank < lanes; ++rank) {
                        float sum[3] = {0.0f, 0.0f, 0.0f};
                        for (int s = 0; s < spp; ++s) {
                            const int q = base + s * lanes + rank;
                            sum[0] += r.cr[q]; sum[1] += r.cg[q]; sum[2] += r.cb[q];
                        }
                        writeColour(ctx, target, bx + rank % cols, by + rank / cols, sum, spp);
                    }
                }
                base += lanes * spp;
            }
        uint64_t steps = 0, shadowSamples = 0;
        for (int i = 0; i < r.n; ++i) steps += uint64_t(r.steps[i]);
        for (int e = 0; e < h.n; ++e) shadowSamples += uint64_t(h.shs[e]);
        const uint64_t pixels = uint64_t(tile.width()) * uint64_t(tile.height()), hits = uint64_t(h.n);
        stats.pixels += pixels;
        stats.raySamples += pixels * uint64_t(spp);
        stats.primarySteps += steps;
        stats.stage[StagePrimary].samples += steps;
        stats.stage[StageNormal].samples += hits * this->normalCount();
        stats.stage[StageShadow].samples += shadowSamples;
        stats.stage[StageAO].samples += hits * this->aoCount();
    }

    // Pixels in the order the rays were generated: block, sample, lane.
    void writePixels(const Tile& tile, const Rays& r, const Hits& h, const RenderTarget& target) const {
        if (!wantsRecords(target)) return writeColours(tile, r, h, target);
        const int spp = ctx.s.aa * ctx.s.aa;
        const unsigned ns = this->normalCount(), nao = this->aoCount();
        int base = 0;  // stream index of the block's first ray
        for (int by = tile.y0; by < tile.y1; by += BH)
            for (int bx = tile.x0; bx < tile.x1; bx += BW) {
                const int cols = tile.x1 - bx < BW ? tile.x1 - bx : BW, rows = tile.y1 - by < BH ? tile.y1 - by : BH;
                const int lanes = cols * rows;  // valid lanes of this block, in lane order
                int rank = 0;
                for (int l = 0; l < W; ++l) {
                    const int px = bx + l % BW, py = by + l / BW;
                    if (px >= tile.x1 || py >= tile.y1) continue;
                    PixelAccum acc;
                    for (int s = 0; s < spp; ++s) {
                        const int q = base + s * lanes + rank;
                        SampleRecord rec;
                        rec.color[0] = r.cr[q]; rec.color[1] = r.cg[q]; rec.color[2] = r.cb[q];
                        rec.steps = unsigned(r.steps[q]);
                        rec.samples[StagePrimary] = rec.steps;
                        const int e = r.hitOf[q];
                        if (e >= 0) {
                            rec.t = h.t[e];
                            rec.id = int32_t(h.id[e]);
                            rec.normal[0] = h.nx[e]; rec.normal[1] = h.ny[e]; rec.normal[2] = h.nz[e];
                            rec.albedo[0] = h.ar[e]; rec.albedo[1] = h.ag[e]; rec.albedo[2] = h.ab[e];
                            rec.shadow = h.sha[e];
                            rec.ao = h.ao[e];
                            rec.samples[StageNormal] = ns;
                            rec.samples[StageShadow] = unsigned(h.shs[e]);
                            rec.samples[StageAO] = nao;
                        } else {
                            rec.t = std::numeric_limits<float>::infinity();
                        }
                        accumulate(acc, rec);
                        storeSampleRecord(ctx, target, px, py, s, rec);
                    }
                    finishPixel(ctx, target, px, py, acc);
                    countPixel(stats, acc);
                    ++rank;
                }
                base += lanes * spp;
            }
    }

    // One stream covers at most 64x64 pixels at aa 1..4 (fewer at higher aa),
    // at most 65,536 rays: scratch stays near 10 MB a thread whatever the
    // tile size. Pixels do not depend on how the tile is cut.
    void renderTile(const Tile& tile, const RenderTarget& target) const {
        const int spp = ctx.s.aa * ctx.s.aa;
        const int side = spp <= 16 ? 64 : (spp <= 64 ? 32 : 16);
        for (int y = tile.y0; y < tile.y1; y += side)
            for (int x = tile.x0; x < tile.x1; x += side) {
                const Tile part{x, y, x + side < tile.x1 ? x + side : tile.x1, y + side < tile.y1 ? y + side : tile.y1};
                renderStream(part, target);
            }
    }

    void renderStream(const Tile& tile, const RenderTarget& target) const {
        const int blocks = ((tile.width() + BW - 1) / BW) * ((tile.height() + BH - 1) / BH);
        Rays r;
        Hits h;
        allocate(blocks * W * ctx.s.aa * ctx.s.aa, r, h);
        generate(tile, r);
        if (ctx.s.march == MarchMode::Relaxed) marchStream<true>(r);
        else marchStream<false>(r);
        gatherHits(r, h);
        if (h.n) {
            surfaceStream(h);
            if (ctx.needShadow) shadowStream(h);
        }
        colourStream(r, h);
        writePixels(tile, r, h, target);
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
    if (ctx.packets == PacketMode::Plain) {
        packet::PlainPackets<Scene, SDFMARCH_ARCH> r{{scene, ctx, stats}};
        r.renderTile(tile, target);
    } else {
        packet::StreamPackets<Scene, SDFMARCH_ARCH> r{{scene, ctx, stats}};
        r.renderTile(tile, target);
    }
}
}  // namespace detail
}  // namespace sdfmarch

// Explicit instantiation of the packet kernel of `Scene` for this translation unit's ISA.
#define SDFMARCH_INSTANTIATE_PACKET(Scene)                                                          \
    template void sdfmarch::detail::packetTile<Scene, SDFMARCH_ARCH_ISA>(                           \
        const Scene&, const sdfmarch::FrameContext&, const sdfmarch::Tile&, const sdfmarch::RenderTarget&, \
        sdfmarch::RenderStats&);
