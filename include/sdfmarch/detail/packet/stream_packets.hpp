#pragma once
// Streamed packets: the tile's rays are fed to the packets from a queue (a
// packet takes the next W once all its lanes are done, or, with
// RenderSettings::laneRefill, a lane the next ray as soon as its own is done),
// hits are compacted into dense queues for shading, and the shadow march is
// fed from the hit queue the same way.
#include <limits>

#include "sdfmarch/detail/packet/gamma_bytes.hpp"
#include "sdfmarch/detail/packet/packet_kernel.hpp"
#include "sdfmarch/detail/packet/packet_pixels.hpp"
#include "sdfmarch/detail/packet/packet_stream.hpp"
#include "sdfmarch/detail/shading/pixel_out.hpp"
#include "sdfmarch/detail/hit_order.hpp"
#include "sdfmarch/detail/testing_hooks.hpp"
#include "sdfmarch/detail/packet/stream_queues.hpp"
#include "sdfmarch/detail/packet/tile_start.hpp"

SDFMARCH_KERNEL_BEGIN
namespace packet {
using detail::PixelAccum;

// Streamed packets: packets (or lanes) are refilled from the tile's queue of
// rays, and shading runs on dense queues of hits.
template <class Scene, class Arch>
struct StreamPackets : PacketKernel<Scene, Arch> {
    using K = PacketKernel<Scene, Arch>;
    using typename K::B;
    using typename K::M;
    using K::W; using K::BW; using K::BH; using K::ctx; using K::scene; using K::stats;
    using L = LaneOps<Arch>;
    using Q = StreamQueues<Arch>;
    using F = PacketStream<Arch>;
    using Rays = typename Q::Rays;
    using Hits = typename Q::Hits;
    using G = GammaBytes<Arch>;
    static constexpr int P = F::P;

    // Camera rays for every block and sample of the tile, in packets.
    void generate(const Tile& tile, Rays& r) const {
        const int spp = ctx.s.aa * ctx.s.aa;
        const B lanes = K::laneIndex();
        const B offX = K::laneOffsetX(), offY = K::laneOffsetY();
        const B x1 = B(float(tile.x1)), y1 = B(float(tile.y1));
        int n = 0;
        const TileStarts starts = tileStarts(scene, ctx, tile);  // (null when the setting is off)
        K::forBlocks(tile, [&](int bx, int by, int, int) SDFMARCH_LAMBDA_INLINE {
            const B x = B(float(bx)) + offX, y = B(float(by)) + offY;
            const unsigned valid = laneBits<Arch>((x < x1) && (y < y1));
            B dither(0.0f);
            if (ctx.s.dither > 0) dither = B(ctx.s.dither) * ign(x, y);
            B t0 = B(ctx.s.tmin) + dither;
            if (starts.v) t0 = xsimd::max(t0, blockStarts(starts, tile, bx, by));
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
        });
        r.n = n;
    }

    // The tile start of each lane of the packet block at (bx, by) (tile_start.hpp).
    static B blockStarts(const TileStarts& ts, const Tile& tile, int bx, int by) {
        constexpr int S = TileStart::kBlock;
        if (bx / S == (bx + BW - 1) / S && by / S == (by + BH - 1) / S) return B(ts.at(bx, by));
        alignas(64) float v[W];  // a block across the edge of a start block (tiles not aligned to it)
        for (int l = 0; l < W; ++l) {
            const int px = bx + l % BW, py = by + l / BW;
            v[l] = ts.at(px < tile.x1 ? px : tile.x1 - 1, py < tile.y1 ? py : tile.y1 - 1);
        }
        return B::load_aligned(v);
    }

    // A queue the primary march runs over: the rays' directions, start t and
    // steps so far (null: 0), and where the results go (march results are
    // stored in place at each packet's first ray, into the padding past n).
    struct MarchQueue {
        int n;
        const float *rdx, *rdy, *rdz, *t0, *steps0, *item;
        float *t, *id, *steps, *hit;
    };

    // Rays still marching after this many steps are parked (hit flag -1) and
    // marched on in rounds, each in the Morton order of the points they have
    // reached, so that a packet's lanes lie close together again (scenes on
    // pruned tapes, whole-packet refills, the plain march). A lane's march is
    // its own (t and steps carry over), so no bit or count moves.
    static constexpr int kParkSteps = 24;

    // Whether packets are regrouped by place (parked rays, hits in Morton
    // order): for scenes that pick their code by the region of their points.
    bool regroupsByPlace() const {
        if constexpr (PicksCodeByRegion<Scene>::value) return scene.picksCodeByRegion() && detail::testing::sortHitsByPlace;
        else return false;
    }

    // The primary march as a stream over the tile's rays (PacketStream::runStream).
    // Skip: the scene's parts go through the gate (PacketKernel::skipParts).
    template <bool Relaxed, bool Skip>
    void marchStream(Rays& r) const {
        const int park = !Relaxed && !Skip && !ctx.s.laneRefill && regroupsByPlace() ? kParkSteps : 0;
        marchQueue<Relaxed, Skip>(r, {r.n, r.rdx, r.rdy, r.rdz, r.t0, nullptr, r.item, r.t, r.id, r.steps, r.hit}, park);
        if (!park) return;
        uint32_t* parked = reinterpret_cast<uint32_t*>(detail::threadScratch(5 * std::size_t(r.n) + 16, 4));
        uint32_t* order = parked + r.n;  // and 3n of placeOrder's scratch
        for (int round = 2;; ++round) {
            int n = 0;
            for (int i = 0; i < r.n; ++i)
                if (r.hit[i] < 0.0f) parked[n++] = uint32_t(i);
            if (!n) break;
            // The parked rays' points go to the log arrays for the sort; then,
            // in Morton order, their directions to the colour arrays and their
            // t, steps and ray index to the log arrays (all unused till later).
            for (int j = 0; j < n; ++j) {
                const uint32_t i = parked[j];
                r.logT[j] = ctx.cam.ro.x + r.rdx[i] * r.t[i];
                r.logId[j] = ctx.cam.ro.y + r.rdy[i] * r.t[i];
                r.logSteps[j] = ctx.cam.ro.z + r.rdz[i] * r.t[i];
            }
            if (!detail::placeOrder(n, r.logT, r.logId, r.logSteps, order, order + n))
                for (int j = 0; j < n; ++j) order[j] = uint32_t(j);
            for (int j = 0; j < n; ++j) {
                const uint32_t i = parked[order[j]];
                r.cr[j] = r.rdx[i]; r.cg[j] = r.rdy[i]; r.cb[j] = r.rdz[i];
                r.logT[j] = r.t[i];
                r.logSteps[j] = r.steps[i];
                r.logItem[j] = float(i);
            }
            for (int j = n; j < int(Q::roundUp(std::size_t(n))); ++j) {  // padding for full loads
                r.cr[j] = r.cr[0]; r.cg[j] = r.cg[0]; r.cb[j] = r.cb[0];
                r.logT[j] = r.logT[0]; r.logSteps[j] = r.logSteps[0]; r.logItem[j] = r.logItem[0];
            }
            // t and steps are read at a packet's refill and written at its
            // retire, over its own rays only: one array serves both.
            marchQueue<Relaxed, Skip>(r, {n, r.cr, r.cg, r.cb, r.logT, r.logSteps, r.logItem, r.logT, r.logId, r.logSteps, r.logHit},
                                      park * round);
            for (int j = 0; j < n; ++j) {
                const int i = int(r.logItem[j]);
                r.t[i] = r.logT[j]; r.id[i] = r.logId[j]; r.steps[i] = r.logSteps[j]; r.hit[i] = r.logHit[j];
            }
        }
    }

    // The march over queue q; with parkAt > 0, a lane still marching at
    // parkAt steps stops with hit flag -1 (whole-packet refills only).
    template <bool Relaxed, bool Skip>
    void marchQueue(Rays& r, const MarchQueue& q, int parkAt) const {
        const Vec3<B> ro(ctx.cam.ro);
        const B omega0(ctx.s.march == MarchMode::Relaxed ? ctx.s.relaxOmega : 1.0f);
        const B parkSteps(parkAt > 0 ? float(parkAt) : std::numeric_limits<float>::infinity());
        typename K::MarchLanes m[P];
        Vec3<B> rd[P];
        B item[P], hitId[P];  // hitId: the material of the lane's hit (meaningful where hitMask is set)
        M hitMask[P];         // the lanes that hit: the flag travels on its own, any id is a hit's
        M parkMask[P];        // the lanes parked
        int from[P];          // whole-packet refills: the packet's first ray (its lanes hold from.. in lane order)
        F::forPackets([&](auto pc) SDFMARCH_LAMBDA_INLINE {
            constexpr int p = decltype(pc)::value;
            this->startMarch(m[p], B(0.0f));
            rd[p] = Vec3<B>(B(0.0f), B(0.0f), B(1.0f));
            item[p] = hitId[p] = B(0.0f);
            hitMask[p] = parkMask[p] = M(false);
            from[p] = 0;
        });
        auto refill = [&](auto pc, unsigned take, const M& fresh, int first) SDFMARCH_LAMBDA_INLINE {
            constexpr int p = decltype(pc)::value;
            from[p] = first;
            rd[p].x = L::expand(rd[p].x, take, q.rdx + first);
            rd[p].y = L::expand(rd[p].y, take, q.rdy + first);
            rd[p].z = L::expand(rd[p].z, take, q.rdz + first);
            m[p].t = L::expand(m[p].t, take, q.t0 + first);
            item[p] = L::expand(item[p], take, q.item + first);
            m[p].steps = q.steps0 ? L::expand(m[p].steps, take, q.steps0 + first) : select(fresh, B(0.0f), m[p].steps);
            if constexpr (Skip) m[p].parts.forget(fresh);
            hitMask[p] = hitMask[p] && !fresh;
            parkMask[p] = parkMask[p] && !fresh;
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
            const M hit = this->template marchStep<Relaxed, Skip>(mc, m[p], ro, rd[p], active, done, id, slots);
            hitId[p] = select(hit, id, hitId[p]);
            hitMask[p] = hitMask[p] || hit;
            const M parked = active && !done && (m[p].steps >= parkSteps);
            parkMask[p] = parkMask[p] || parked;
            return done || parked;
        };
        // Whole-packet refills retire a packet once all its lanes are done, and
        // its lanes hold the rays from[p].. in lane order: their results are
        // stored in place (past q.n, at the queue's end, into the padding).
        // Lane refills log the lanes in the order they finish (unlogMarch).
        auto retire = [&](auto pc, unsigned bits) SDFMARCH_LAMBDA_INLINE {
            constexpr int p = decltype(pc)::value;
            if (!ctx.s.laneRefill) {
                if (!bits) return;
                const int at = from[p];
                m[p].t.store_unaligned(q.t + at);
                hitId[p].store_unaligned(q.id + at);
                m[p].steps.store_unaligned(q.steps + at);
                select(parkMask[p], B(-1.0f), select(hitMask[p], B(1.0f), B(0.0f))).store_unaligned(q.hit + at);
                return;
            }
            Q::logMarch(r, logged, bits, item[p], m[p].t, hitId[p], m[p].steps, select(hitMask[p], B(1.0f), B(0.0f)));
            logged += __builtin_popcount(bits);
        };
        F::runStream(q.n, ctx.s.laneRefill, refill, step, retire);
        stats.stage[StagePrimary].laneSlots += slots;
        if constexpr (Skip)
            F::forPackets([&](auto pc) SDFMARCH_LAMBDA_INLINE {
                stats.partsEvaluated += m[decltype(pc)::value].parts.evaluated;
                stats.partsSkipped += m[decltype(pc)::value].parts.skipped;
            });
        Q::unlogMarch(r, logged);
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

    // The shadow march as a stream over the hit queue; with Exit, a lane also
    // stops when the exit table proves its result final (shadow_exit.hpp).
    void shadowStream(Hits& h) const {
        ShadowExitTable x;
        if (buildShadowExit<Arch>(scene, ctx, h.ox, h.oy, h.oz, h.t, h.n, x)) shadowStream<true>(h, x);
        else shadowStream<false>(h, x);
    }
    template <bool Exit>
    void shadowStream(Hits& h, const ShadowExitTable& x) const {
        const Vec3<B> lig(ctx.lig);
        const B mint(ctx.s.shadowMint);
        typename K::ShadowLanes s[P];
        Vec3<B> o[P];
        B item[P], row[P];  // row: the exit table's row offset (int32 bits), with Exit
        int from[P];        // whole-packet refills: the packet's first hit (as in marchStream)
        F::forPackets([&](auto pc) SDFMARCH_LAMBDA_INLINE {
            constexpr int p = decltype(pc)::value;
            this->startShadow(s[p]);
            o[p] = Vec3<B>();
            item[p] = B(0.0f);
            row[p] = B(0.0f);  // int32 0: the row of -inf
            from[p] = 0;
        });
        auto refill = [&](auto pc, unsigned take, const M& fresh, int first) SDFMARCH_LAMBDA_INLINE {
            constexpr int p = decltype(pc)::value;
            from[p] = first;
            o[p].x = L::expand(o[p].x, take, h.ox + first);
            o[p].y = L::expand(o[p].y, take, h.oy + first);
            o[p].z = L::expand(o[p].z, take, h.oz + first);
            item[p] = L::expand(item[p], take, h.item + first);
            if constexpr (Exit) row[p] = L::expand(row[p], take, x.rowOf + first);
            s[p].t = select(fresh, mint, s[p].t);
            s[p].res = select(fresh, B(1.0f), s[p].res);
            s[p].samples = select(fresh, B(0.0f), s[p].samples);
            s[p].blocked = s[p].blocked && !fresh;
        };
        const typename K::ShadowConsts sc = this->shadowConsts();
        uint64_t slots = 0;
        int logged = 0;
        auto step = [&](auto pc, const M& active) SDFMARCH_LAMBDA_INLINE {
            constexpr int p = decltype(pc)::value;
            if constexpr (Exit) {
                const M proven = active && this->shadowProven(x, sc, s[p], row[p]);
                return proven || this->shadowStep(sc, s[p], o[p], lig, active && !proven, slots);
            } else {
                return this->shadowStep(sc, s[p], o[p], lig, active, slots);
            }
        };
        auto retire = [&](auto pc, unsigned bits) SDFMARCH_LAMBDA_INLINE {
            constexpr int p = decltype(pc)::value;
            if (!ctx.s.laneRefill) {  // in place, as in marchStream
                if (!bits) return;
                this->shadowValue(s[p]).store_unaligned(h.sha + from[p]);
                s[p].samples.store_unaligned(h.shs + from[p]);
                return;
            }
            Q::logShadow(h, logged, bits, item[p], this->shadowValue(s[p]), s[p].samples);
            logged += __builtin_popcount(bits);
        };
        F::runStream(h.n, ctx.s.laneRefill, refill, step, retire);
        stats.stage[StageShadow].laneSlots += slots;
        Q::unlogShadow(h, logged);
    }

    // Colours: every ray's miss colour, then the hits' colours from the queue.
    // Linear: the beauty colour before the gamma stage (the bytes are made
    // from it by the gamma table, writeColours).
    template <bool Linear>
    void colourStream(Rays& r, const Hits& h) const {
        for (int k = 0; k < r.n; k += W) {
            // A packet of hits only is coloured from the hit queue below: most
            // packets are, and the sky's gamma is three pows a lane. (Past r.n
            // the flags are not set, so the last packet always takes the sky.)
            if (k + W <= r.n && all(B::load_aligned(r.hit + k) > B(0.0f))) continue;
            const Vec3<B> rd(B::load_aligned(r.rdx + k), B::load_aligned(r.rdy + k), B::load_aligned(r.rdz + k));
            Vec3<B> c;
            if constexpr (Linear) c = shadeMiss(ctx, rd);
            else c = this->missColor(rd, B::load_aligned(r.steps + k));
            c.x.store_aligned(r.cr + k); c.y.store_aligned(r.cg + k); c.z.store_aligned(r.cb + k);
        }
        for (int k = 0; k < h.n; k += W) {
            const Vec3<B> rd(B::load_aligned(h.rdx + k), B::load_aligned(h.rdy + k), B::load_aligned(h.rdz + k));
            const B t = B::load_aligned(h.t + k), steps = B::load_aligned(h.steps + k);
            const Vec3<B> n(B::load_aligned(h.nx + k), B::load_aligned(h.ny + k), B::load_aligned(h.nz + k));
            const Vec3<B> alb(B::load_aligned(h.ar + k), B::load_aligned(h.ag + k), B::load_aligned(h.ab + k));
            const B sha = B::load_aligned(h.sha + k), ao = B::load_aligned(h.ao + k);
            Vec3<B> c;
            if constexpr (Linear) c = applyFog(ctx, shadeHit(ctx, n, rd, alb, sha, ao), t);
            else c = this->hitColor(n, rd, alb, sha, ao, t, steps);
            alignas(64) float cc[3][W];
            c.x.store_aligned(cc[0]); c.y.store_aligned(cc[1]); c.z.store_aligned(cc[2]);
            const int m = h.n - k < W ? h.n - k : W;
            for (int l = 0; l < m; ++l) {
                const int q = h.ray[k + l];
                r.cr[q] = cc[0][l]; r.cg[q] = cc[1][l]; r.cb[q] = cc[2][l];
            }
        }
    }

    // Colour only (the target wants no records or channels): a whole block is
    // one packet of each sample's colours, summed and rounded lane-parallel;
    // blocks cut by the tile's edge go lane by lane. With a gamma table (gb
    // ready: bytes only, aa 1), the colours are linear and the table makes
    // their bytes. The cost comes from the queues.
    void writeColours(const Tile& tile, const Rays& r, const Hits& h, const RenderTarget& target, const G& gb) const {
        const int spp = ctx.s.aa * ctx.s.aa;
        int base = 0;  // stream index of the block's first ray
        K::forBlocks(tile, [&](int bx, int by, int cols, int rows) SDFMARCH_LAMBDA_INLINE {
            const int lanes = cols * rows;
            if (gb.ready()) {
                const std::size_t stride = target.rgba8Stride ? target.rgba8Stride : std::size_t(ctx.s.width) * 4;
                if (lanes == W) {
                    using I = typename G::I;
                    const B cr = B::load_unaligned(r.cr + base), cg = B::load_unaligned(r.cg + base), cb = B::load_unaligned(r.cb + base);
                    const I rgba = gb.bytes(cr) | (gb.bytes(cg) << 8) | (gb.bytes(cb) << 16) | I(int32_t(0xFF000000u));
                    alignas(64) int32_t v[W];
                    rgba.store_aligned(v);
                    for (int row = 0; row < BH; ++row)
                        std::memcpy(target.rgba8 + std::size_t(by + row) * stride + std::size_t(bx) * 4, v + row * BW,
                                    sizeof(int32_t) * BW);
                } else {
                    for (int rank = 0; rank < lanes; ++rank) {
                        const int q = base + rank;
                        uint8_t* p = target.rgba8 + std::size_t(by + rank / cols) * stride + std::size_t(bx + rank % cols) * 4;
                        p[0] = gb.byte(r.cr[q]);
                        p[1] = gb.byte(r.cg[q]);
                        p[2] = gb.byte(r.cb[q]);
                        p[3] = 255;
                    }
                }
            } else if (lanes == W) {
                Vec3<B> sum(B(0.0f), B(0.0f), B(0.0f));  // in sample order from 0, as the lane-by-lane sum
                for (int s = 0; s < spp; ++s) {
                    const int q = base + s * W;
                    sum = sum + Vec3<B>(B::load_unaligned(r.cr + q), B::load_unaligned(r.cg + q), B::load_unaligned(r.cb + q));
                }
                if (spp > 1) sum = Vec3<B>(sum.x / B(float(spp)), sum.y / B(float(spp)), sum.z / B(float(spp)));
                BlockStore<Arch, BW, BH>::storeBlock(ctx, bx, by, sum, target);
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
        });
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
    void writePixels(const Tile& tile, Rays& r, const Hits& h, const RenderTarget& target, const G& gb) const {
        if (!wantsRecords(target)) return writeColours(tile, r, h, target, gb);
        Q::indexHits(r, h);
        const int spp = ctx.s.aa * ctx.s.aa;
        const unsigned ns = this->normalCount(), nao = this->aoCount();
        int base = 0;  // stream index of the block's first ray
        K::forBlocks(tile, [&](int bx, int by, int cols, int rows) SDFMARCH_LAMBDA_INLINE {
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
                        rec.id = materialIdInt(h.id[e]);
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
        });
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
        Q::allocate(blocks * W * ctx.s.aa * ctx.s.aa, r, h);
        generate(tile, r);
        // (the gated copy of the march is compiled only for scenes with parts)
        if (ctx.s.march == MarchMode::Relaxed) marchStream<true, false>(r);
        else if constexpr (K::NP > 0) {
            if (this->skipParts()) marchStream<false, true>(r);
            else marchStream<false, false>(r);
        } else marchStream<false, false>(r);
        Q::gatherHits(r, h);
        if (regroupsByPlace()) {  // packets of hits near each other in space run short region code
            const float ro[3] = {ctx.cam.ro.x, ctx.cam.ro.y, ctx.cam.ro.z};
            Q::sortHitsByPlace(h, ro);
        }
        if (h.n) {
            surfaceStream(h);
            if (ctx.needShadow) shadowStream(h);
        }
        // Only bytes kept, one sample a pixel: the gamma table makes them
        // (the same bytes as the pow, gamma_bytes.hpp) when this gamma has one.
        G gb;
        if (ctx.s.view == View::Beauty && ctx.s.stages.gamma && ctx.s.aa == 1 && target.rgba8 && !target.rgb &&
            !wantsRecords(target))
            gb = G::forExponent(1.0f / ctx.s.gammaValue);
        if (gb.ready()) colourStream<true>(r, h);
        else colourStream<false>(r, h);
        writePixels(tile, r, h, target, gb);
    }
};

}  // namespace packet
SDFMARCH_KERNEL_END
