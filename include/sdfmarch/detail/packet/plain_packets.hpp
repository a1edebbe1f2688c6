#pragma once
// Plain packets: a packet is a block of neighbouring pixels (2x2, 4x2, 4x4)
// marched until its slowest ray is done.
#include <type_traits>

#include "sdfmarch/detail/packet/packet_kernel.hpp"
#include "sdfmarch/detail/shading/pixel_out.hpp"

SDFMARCH_KERNEL_BEGIN
namespace packet {
using detail::PixelAccum;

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
        rec.store(col, m.t, n, alb, sha, ao, hitId, m.steps, sl.samples);
        const unsigned hitBits = laneBits<Arch>(hit), ns = this->normalCount(), nao = this->aoCount();
        for (int l = 0; l < W; ++l) rec.fill(l, (hitBits >> l) & 1u, out[l], ns, nao);
    }

    void renderTile(const Tile& tile, const RenderTarget& target) const {
        const int n = ctx.s.aa;
        const B offX = K::laneOffsetX(), offY = K::laneOffsetY();
        const B x1 = B(float(tile.x1)), y1 = B(float(tile.y1));
        SampleRecord lanes[W];
        PixelAccum acc[W];
        K::forBlocks(tile, [&](int bx, int by, int, int) SDFMARCH_LAMBDA_INLINE {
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
        });
    }
};

}  // namespace packet
SDFMARCH_KERNEL_END
