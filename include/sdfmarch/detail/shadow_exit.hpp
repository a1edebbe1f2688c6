#pragma once
// Shadow early exit (stream packets): per stream, bounds of the field over
// boxes that cover the rest of every hit's shadow segment, as a table a lane
// reads each step to learn whether the rest of its march can still change its
// result. See docs/bounds.md for the proof that the shadow factor is
// bit-identical with and without it.
//
// Layout. The light is directional, so the samples of hit e at distances t in
// [a, b] lie in the box O_g + lig * [a, b], where O_g is the bounding box of
// the shadow origins of e's group (G consecutive hits of the queue, which are
// neighbouring pixels). The distances [mint, tmax] are cut where the float
// bits of t change in their top 10 bits (exponent and first mantissa bit):
// half octaves, so a lane finds its piece from t's bits exactly, with no
// rounding at the edges. For piece i of group g the table holds the suffix
// minimum over pieces j >= i of
//   hard: L_j, the lower bound of the field over piece j's box;
//   soft: the lower bound of the float value k*h/t on piece j, from L_j > 0 and
//         t <= b_j (-inf when L_j <= 0).
// A hard lane stops when the entry is >= shadowHitEps (no later sample can
// block), a soft lane when it is >= res (min(res, k*h/t) keeps res).
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "sdfmarch/bounds.hpp"
#include "sdfmarch/detail/frame.hpp"

SDFMARCH_KERNEL_BEGIN
namespace packet {
using detail::FrameContext;

struct ShadowExitTable {
    static constexpr int kGroupShift = 7;   // G = 128 hits a group
    static constexpr int kMaxPieces = 64;
    int base = 0, top = 0, pieces = 0;      // piece i: t's bits >> 22 == base + i (clamped to [base, top])
    const float* entries = nullptr;         // [group * pieces + piece]

    static constexpr int kKeyShift = 23;  // pieces are octaves of t: its exponent bits
    static int key(float t) {
        uint32_t b;
        std::memcpy(&b, &t, 4);
        return int(b >> kKeyShift);
    }
    static float keyStart(int k) {
        const uint32_t b = uint32_t(k) << kKeyShift;
        float f;
        std::memcpy(&f, &b, 4);
        return f;
    }
};

// Fills `t` for the n shadow origins (ox, oy, oz); returns false (no exit) when
// the settings leave nothing to prove. `store` is the table's memory.
template <class Scene>
bool buildShadowExit(const Scene& scene, const FrameContext& ctx, const float* ox, const float* oy, const float* oz,
                     int n, std::vector<float>& store, ShadowExitTable& t) {
    const RenderSettings& s = ctx.s;
    const bool hard = s.stages.shadows == ShadowMode::Hard;
    if (!s.shadowEarlyExit || n <= 0 || !(s.shadowMint > 0.0f) || !(s.shadowTmax < std::numeric_limits<float>::infinity()))
        return false;
    t.base = ShadowExitTable::key(s.shadowMint);
    t.top = ShadowExitTable::key(s.shadowTmax);
    t.pieces = t.top - t.base + 1;
    if (t.pieces > ShadowExitTable::kMaxPieces) return false;
    const int G = 1 << ShadowExitTable::kGroupShift, groups = (n + G - 1) / G;
    store.resize(std::size_t(groups) * std::size_t(t.pieces));
    const float minusInf = -std::numeric_limits<float>::infinity();
    const float floor_ = hard ? s.shadowHitEps : s.softStop;  // entries below this prove nothing for any lane
    const Interval k(s.shadowK);
    const Vec3<Interval> lig{Interval(ctx.lig.x), Interval(ctx.lig.y), Interval(ctx.lig.z)};
    // One piece's entry for the origins' box o: the bound of what the lanes
    // compute on the samples o + lig * t, t in the piece (interval.hpp).
    auto entry = [&](const Vec3<Interval>& o, int i) {
        const float a = ShadowExitTable::keyStart(t.base + i);
        const float b = i == t.pieces - 1 ? s.shadowTmax : ShadowExitTable::keyStart(t.base + i + 1);
        const Interval span(a, b);
        const Vec3<Interval> box{o.x + lig.x * span, o.y + lig.y * span, o.z + lig.z * span};
        const float L = fieldDistance(scene, box).lo;
        return hard ? L : (L > 0.0f ? (k * Interval(L) / Interval(b)).lo : minusInf);
    };
    // An entry at or above `full` proves every lane done (soft: res <= 1;
    // hard: the entry is compared with hitEps).
    const float full = hard ? s.shadowHitEps : 1.0f;
    auto originBox = [&](int e0, int e1) {
        Float3 lo{ox[e0], oy[e0], oz[e0]}, hi = lo;
        for (int e = e0 + 1; e < e1; ++e) {
            lo = {std::fmin(lo.x, ox[e]), std::fmin(lo.y, oy[e]), std::fmin(lo.z, oz[e])};
            hi = {std::fmax(hi.x, ox[e]), std::fmax(hi.y, oy[e]), std::fmax(hi.z, oz[e])};
        }
        return boxPoint(lo, hi);
    };
    // The far pieces first, once for the whole stream's box: while they prove
    // every lane done, no group needs its own (a group's box is inside the
    // stream's, so its entry would also be >= full: the same decisions).
    const Vec3<Interval> all = originBox(0, n);
    int shared = t.pieces;  // pieces shared..pieces-1 take the stream's entries
    float sharedSuffix = std::numeric_limits<float>::infinity();
    std::vector<float> sharedEntry(std::size_t(t.pieces), minusInf);
    while (shared > 0) {
        const float c = entry(all, shared - 1);
        if (!(c >= full)) break;
        --shared;
        sharedSuffix = std::fmin(sharedSuffix, c);
        sharedEntry[std::size_t(shared)] = sharedSuffix;
    }
    for (int g = 0; g < groups; ++g) {
        const int e0 = g * G, e1 = e0 + G < n ? e0 + G : n;
        float* row = store.data() + std::size_t(g) * std::size_t(t.pieces);
        for (int i = shared; i < t.pieces; ++i) row[i] = sharedEntry[std::size_t(i)];
        float suffix = sharedSuffix;
        int i = shared - 1;
        if (i >= 0 && suffix >= floor_) {
            const Vec3<Interval> o = originBox(e0, e1);
            for (; i >= 0; --i) {
                suffix = std::fmin(suffix, entry(o, i));
                row[i] = suffix;
                if (!(suffix >= floor_)) break;
            }
            --i;
        }
        for (; i >= 0; --i) row[i] = minusInf;
    }
    t.entries = store.data();
    return true;
}

}  // namespace packet
SDFMARCH_KERNEL_END
