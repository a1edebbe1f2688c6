#pragma once
// Shadow early exit (stream packets): bounds of the field over boxes that
// cover the rest of each hit's shadow segment, as a table a lane reads each
// step to learn whether the rest of its march can still change its result.
// See docs/bounds.md for the proof that the shadow factor is bit-identical
// with and without it.
//
// Layout. The light is directional, so the samples of a hit whose shadow
// origin lies in the box V, at distances t in [a, b], lie in the box
// V + lig * [a, b]. V is a cell of a fixed grid in world space (not a group of
// the hits a tile happens to hold): its size is a power of two near
// RenderSettings::shadowExitCell pixels at the hit's primary distance, and its corners are
// multiples of that size. Every entry, and so every lane's decision, is a
// function of the hit alone: the sample counts are the same for every tile
// size, tile order and thread count, as everything else the renderer writes.
//
// The distances [mint, tmax] are cut where the float bits of t change their
// exponent or top mantissa bit: half octaves, so a lane finds its piece from
// t's bits exactly, with no rounding at the edges. (Octaves made the far
// pieces' boxes so large that on a big scene their bounds proved little and
// cost much; quarter octaves cost more rows than they save.) For piece i of cell V the table holds the suffix
// minimum over pieces j >= i of
//   hard: L_j, the lower bound of the field over piece j's box;
//   soft: the lower bound of the float value k*h/t on piece j, from L_j > 0 and
//         t <= b_j (-inf when L_j <= 0).
// A hard lane stops when the entry is >= shadowHitEps (no later sample can
// block), a soft lane when it is >= res (min(res, k*h/t) keeps res).
//
// Far pieces are first tried on the cell's ancestors 4 and 2 times wider
// (many cells share each), coarsest first: while an ancestor's entries reach
// `full` (enough to stop every lane) they stand for the cell's, which would
// be larger still, and would give the same decisions. Entries below `floor`
// prove nothing to any lane still marching, and are stored as -inf.
//
// Memory: per-thread scratch (threadScratch slot 1); no std containers, as in
// every kernel unit.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

#include "sdfmarch/bounds.hpp"
#include "sdfmarch/detail/frame_context.hpp"
#include "sdfmarch/detail/packet/lane_ops.hpp"
#include "sdfmarch/detail/testing_hooks.hpp"

SDFMARCH_KERNEL_BEGIN
namespace packet {
using detail::FrameContext;

struct ShadowExitTable {
    static constexpr int kMaxPieces = 128;
    // A cell is shadowExitCell / 2 to shadowExitCell pixels wide at its
    // distance, its parent 4 cells. Small cells prove more but cost more
    // interval evaluations than they save on the hero, and below a point the
    // kept cells overflow the table; the widths' figures per scene are in
    // docs/bounds.md ("The exit's cell width per scene").
    static constexpr int kParentShift = 1;
    static constexpr int kAncestors = 2;  // ancestors 2 and 4 cells a side
    int base = 0, top = 0, pieces = 0;          // piece i: t's exponent bits == base + i (clamped to [base, top])
    const float* entries = nullptr;             // [row + piece]
    const float* rowOf = nullptr;               // per hit (queue order): its cell's row offset into entries, as int32 bits

    static constexpr int kKeyShift = 22;  // pieces are half octaves of t: its exponent bits and the top mantissa bit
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

namespace exit_detail {
// A grid cell: its size is 2^level, its corner (ix, iy, iz) * 2^level.
struct Cell {
    int level, ix, iy, iz;
    int parent;  // a > 0: an ancestor 2^(a kParentShift) times wider (its row holds the far pieces only)
    bool operator==(const Cell& o) const {
        return level == o.level && ix == o.ix && iy == o.iy && iz == o.iz && parent == o.parent;
    }
};
inline uint32_t hashCell(const Cell& c) {
    uint32_t h = (uint32_t(c.level) * 2u + uint32_t(c.parent)) * 0x9E3779B1u;
    h = (h ^ uint32_t(c.ix)) * 0x85EBCA77u;
    h = (h ^ uint32_t(c.iy)) * 0xC2B2AE3Du;
    h = (h ^ uint32_t(c.iz)) * 0x27D4EB2Fu;
    return h ^ (h >> 15);
}
// 2^k as a float, for k in [-126, 127] (exact, from the exponent bits).
inline float pow2(int k) {
    const uint32_t b = uint32_t(k + 127) << 23;
    float f;
    std::memcpy(&f, &b, 4);
    return f;
}
inline Vec3<Interval> cellBox(const Cell& c) {
    const float s = pow2(c.level);
    return {Interval(float(c.ix) * s, float(c.ix + 1) * s), Interval(float(c.iy) * s, float(c.iy + 1) * s),
            Interval(float(c.iz) * s, float(c.iz + 1) * s)};
}
// The table of one thread, kept across the streams (tiles) the thread
// renders, and across frames of the same field and settings (Key): a cell's
// row is a function of the cell, the field and the light alone, so a cell seen
// by several tiles, or again in the next frame, is evaluated once (steady
// frames are faster: docs/bounds.md). Lives in threadScratch slot 1:
// header, open-addressing slots (-1: empty), cells, parents' shared counts,
// rows (row 0: all -inf, for hits that get no exit).
struct FrameCells {
    // What the rows are a function of. Rows made for another frame serve
    // this one when the scene object promises the same field (fieldKeyOf:
    // key != 0 and the same scene type) and the light and shadow settings
    // are the same bits: a cell's row depends on nothing else (not on the
    // camera, which only picks the cells). Otherwise they serve their frame only.
    struct Key {
        uint64_t frameId;  // the frame the rows were made for (reuse within a frame)
        uint64_t field;    // fieldKeyOf(scene); 0: none promised
        const void* type;  // the scene type (and this ISA unit, which made the rows)
        float lig[3], mint, tmax, k, hitEps, softStop;
        int32_t hard, pieces;
        // The rows' frame, or the same field and the same bits of the light and settings.
        bool sameRows(const Key& o) const {
            if (frameId == o.frameId) return pieces == o.pieces;
            return field != 0 && field == o.field && type == o.type &&
                   std::memcmp(lig, o.lig, sizeof(float) * 8) == 0 && hard == o.hard && pieces == o.pieces;
        }
    };
    static_assert(offsetof(Key, softStop) == offsetof(Key, lig) + 7 * sizeof(float), "sameRows compares 8 floats");
    struct Header {
        Key key;
        int count, maxCells, slotsCap;
    };
    static constexpr std::size_t kHeaderFloats = 32;
    static_assert(sizeof(Header) <= kHeaderFloats * sizeof(float), "the header fits its floats");
    Header* h;
    int* slots;
    Cell* cells;
    int* shared;
    float* rows;

    static std::size_t floatsFor(int maxCells, int slotsCap, int pieces) {
        return kHeaderFloats + std::size_t(slotsCap) + std::size_t(maxCells) * (sizeof(Cell) / 4 + 1) +
               (std::size_t(maxCells) + 1) * std::size_t(pieces) + 64;
    }
    void place(float* mem, int maxCells, int slotsCap, int pieces) {
        h = reinterpret_cast<Header*>(mem);
        slots = reinterpret_cast<int*>(mem + kHeaderFloats);
        cells = reinterpret_cast<Cell*>(mem + kHeaderFloats + slotsCap);
        shared = reinterpret_cast<int*>(mem + kHeaderFloats + slotsCap + std::size_t(maxCells) * (sizeof(Cell) / 4));
        rows = mem + kHeaderFloats + slotsCap + std::size_t(maxCells) * (sizeof(Cell) / 4 + 1);
        (void)pieces;
    }
    // The cell's row number (rows[(row + 1) * pieces ...]), inserting it when new.
    int find(const Cell& c, bool& fresh) {
        const uint32_t mask = uint32_t(h->slotsCap - 1);
        uint32_t k = hashCell(c) & mask;
        for (;;) {
            const int r = slots[k];
            if (r < 0) {
                slots[k] = h->count;
                cells[h->count] = c;
                fresh = true;
                return h->count++;
            }
            if (cells[r] == c) {
                fresh = false;
                return r;
            }
            k = (k + 1) & mask;
        }
    }
};
// One address per scene type and ISA unit (an inline variable of the unit's own namespace).
template <class Scene>
struct SceneTypeTag {
    static inline const char tag = 0;
};
}  // namespace exit_detail

// A scene that bounds its field over a box itself, told when to stop
// (TapeScene::boundBelow: float boundBelow(box, giveUp, enough)).
template <class Scene, class = void>
struct HasBoundBelow : std::false_type {};
template <class Scene>
struct HasBoundBelow<Scene, std::void_t<decltype(std::declval<const Scene&>().boundBelow(
                                std::declval<const Vec3<Interval>&>(), 0.0f, 0.0f))>> : std::true_type {};

// The cells of W hits at once: side 2^level just under pt * cellPerT, corner
// index (ix, iy, iz) = floor(o / side) (exact: scaling by a power of two). A
// hit gets no cell (so no exit) if the index leaves 24 bits or the cell's
// float corners would not hold o (o * inv underflowing, say). Bit l of the
// result: hit l has a cell.
template <class Arch>
inline unsigned cellsOfLanes(const float* pt, const float* ox, const float* oy, const float* oz, float cellPerT,
                             int32_t* level, int32_t* ix, int32_t* iy, int32_t* iz) {
    using B = xsimd::batch<float, Arch>;
    using I = xsimd::batch<int32_t, Arch>;
    const B size = B::load_unaligned(pt) * B(cellPerT);
    auto ok = (size >= B(1e-30f)) && (size <= B(1e30f));  // also NaN; the levels below stay in range
    // floor(log2(size)) from the exponent bits; clamped so that other lanes' 2^level stay normal floats.
    const I lv = xsimd::max(xsimd::min((xsimd::bitwise_cast<I>(size) >> 23) - I(127), I(99)), I(-100));
    const B side = xsimd::bitwise_cast<B>((lv + I(127)) << 23), inv = xsimd::bitwise_cast<B>((I(127) - lv) << 23);
    auto axis = [&](const float* v, int32_t* out) SDFMARCH_LAMBDA_INLINE {
        const B p = B::load_unaligned(v);
        const B q = xsimd::floor(p * inv);
        ok = ok && (q >= B(-16777216.0f)) && (q <= B(16777215.0f)) && (q * side <= p) && (p <= (q + B(1.0f)) * side);
        xsimd::batch_cast<int32_t>(xsimd::select(ok, q, B(0.0f))).store_aligned(out);
    };
    axis(ox, ix);
    axis(oy, iy);
    axis(oz, iz);
    lv.store_aligned(level);
    return laneBits<Arch>(ok);
}

// Fills `x` for the n hits with shadow origins (ox, oy, oz) at primary
// distances pt; returns false (no exit) when the settings leave nothing to prove.
template <class Arch, class Scene>
bool buildShadowExit(const Scene& scene, const FrameContext& ctx, const float* ox, const float* oy, const float* oz,
                     const float* pt, int n, ShadowExitTable& x) {
    using namespace exit_detail;
    const RenderSettings& s = ctx.s;
    const bool hard = s.stages.shadows == ShadowMode::Hard;
    if (!s.shadowEarlyExit || n <= 0 || !(s.shadowMint > 0.0f) || !(s.shadowTmax < std::numeric_limits<float>::infinity()))
        return false;
    x.base = ShadowExitTable::key(s.shadowMint);
    x.top = ShadowExitTable::key(s.shadowTmax);
    x.pieces = x.top - x.base + 1;
    if (x.pieces > ShadowExitTable::kMaxPieces) return false;
    const int P = x.pieces;

    // rowOf: per stream (slot 2); the cells and their rows: per thread (slot
    // 1), kept while they are rows of this field and these settings (Key),
    // reset otherwise, or when this stream's cells (at most 2 a hit: its cell
    // and its parent) might not fit.
    float* rowOf = detail::threadScratch(std::size_t(n) + 16, 2);
    FrameCells::Key key;
    std::memset(&key, 0, sizeof key);
    key.frameId = ctx.frameId;
    key.field = fieldKeyOf(scene);
    key.type = &SceneTypeTag<Scene>::tag;
    key.lig[0] = ctx.lig.x, key.lig[1] = ctx.lig.y, key.lig[2] = ctx.lig.z;
    key.mint = s.shadowMint, key.tmax = s.shadowTmax, key.k = s.shadowK;
    key.hitEps = s.shadowHitEps, key.softStop = s.softStop;
    key.hard = hard ? 1 : 0;
    key.pieces = P;
    // The table holds at least 8,192 cells, and grows twofold (up to
    // kMaxTableCells) each time the cells that rows of the same field and
    // settings gathered overflow it: small cells on a large image then keep
    // their rows from tile to tile and frame to frame instead of being bounded
    // anew by every tile. Which cells are kept changes no row, so no byte.
    // (A fresh scratch block is zeros: frame 0 and field 0 match nothing.)
    constexpr int kMaxTableCells = 1 << 18;
    constexpr int kRowsPerHit = 1 + ShadowExitTable::kAncestors;  // at most: its cell's and its ancestors'
    const int base = n * kRowsPerHit + 16 > 8192 ? n * kRowsPerHit + 16 : 8192;
    const FrameCells::Header* before = reinterpret_cast<const FrameCells::Header*>(detail::threadScratch(FrameCells::kHeaderFloats, 1));
    int wantCells = before->maxCells > base ? before->maxCells : base;
    if (before->key.sameRows(key) && before->count + kRowsPerHit * n > before->maxCells && 2 * before->maxCells <= kMaxTableCells)
        wantCells = 2 * before->maxCells > base ? 2 * before->maxCells : base;
    int slotsCap = 16;
    while (slotsCap < 2 * wantCells) slotsCap *= 2;
    float* mem = detail::threadScratch(FrameCells::floatsFor(wantCells, slotsCap, P), 1);
    FrameCells fc;
    fc.h = reinterpret_cast<FrameCells::Header*>(mem);
    const bool reuse = fc.h->key.sameRows(key) && fc.h->count + kRowsPerHit * n <= fc.h->maxCells;
    if (reuse) {
        fc.place(mem, fc.h->maxCells, fc.h->slotsCap, P);
        fc.h->key.frameId = ctx.frameId;
    } else {
        fc.place(mem, wantCells, slotsCap, P);
        *fc.h = {key, 0, wantCells, slotsCap};
        for (int k = 0; k < slotsCap; ++k) fc.slots[k] = -1;
        for (int i = 0; i < P; ++i) fc.rows[i] = -std::numeric_limits<float>::infinity();
    }
    float* const entries = fc.rows;

    const float minusInf = -std::numeric_limits<float>::infinity();
    const float floor_ = hard ? s.shadowHitEps : s.softStop;  // entries below this prove nothing for any lane
    const float full = hard ? s.shadowHitEps : 1.0f;          // an entry at or above this stops every lane (soft: res <= 1)
    const Interval k(s.shadowK);
    const Vec3<Interval> lig{Interval(ctx.lig.x), Interval(ctx.lig.y), Interval(ctx.lig.z)};
    // One piece's entry for the origins' box o: the bound of what the lanes
    // compute on the samples o + lig * t, t in the piece (interval.hpp).
    // `ancestor`: only whether the entry reaches `full` matters.
    //
    // A scene with a bound of its own (HasBoundBelow: the pruned scene files'
    // bound tree) is told, per piece, what is enough and when to give up, and
    // may stop there: a bound of at least `enough` gives an entry of at least
    // `full` (it stops every lane, as any larger bound would), and one below
    // `giveUp` an entry below `floor_` (it stops no lane still marching: hard
    // lanes need h >= hitEps, soft ones march while res >= softStop), so the
    // decisions, and every sample, are the same as with the exact bound.
    // With a probe installed (tests), the bound is worked out in full.
    const auto& hook = ::sdfmarch::detail::testing::shadowExit;
    auto pieceEnd = [&](int i) { return i == P - 1 ? s.shadowTmax : ShadowExitTable::keyStart(x.base + i + 1); };
    [[maybe_unused]] float enoughOf[ShadowExitTable::kMaxPieces], giveUpOf[ShadowExitTable::kMaxPieces],
        ancestorGiveUpOf[ShadowExitTable::kMaxPieces];
    if constexpr (HasBoundBelow<Scene>::value) {
        const float inf = std::numeric_limits<float>::infinity();
        for (int i = 0; i < P; ++i) {
            float enough = inf, giveUp = -inf, ancestorGiveUp = -inf;
            const float b = pieceEnd(i);
            if (hook.probe) {
                // (the defaults: worked out in full)
            } else if (hard) {
                enough = giveUp = ancestorGiveUp = s.shadowHitEps;
            } else if (s.shadowK > 0.0f && b > 0.0f) {
                // The least bound whose entry k L / b reaches 1 (found upward from b / k).
                float c = (Interval(b) / k).hi;
                for (int tries = 0; tries < 8 && !((k * Interval(c) / Interval(b)).lo >= 1.0f); ++tries) c *= 1.0f + 0x1p-16f;
                if ((k * Interval(c) / Interval(b)).lo >= 1.0f) enough = c;
                double g = double(s.softStop) * double(b) / double(s.shadowK);
                g -= std::fabs(g) * 0x1p-12;  // float(g) rounds by 2^-24 of it at most
                giveUp = float(g);
                ancestorGiveUp = enough;
            }
            enoughOf[i] = enough, giveUpOf[i] = giveUp, ancestorGiveUpOf[i] = ancestorGiveUp;
        }
    }
    auto entry = [&](const Vec3<Interval>& o, int i, bool ancestor) {
        const float a = ShadowExitTable::keyStart(x.base + i);
        const float b = pieceEnd(i);
        const Interval span(a, b);
        const Vec3<Interval> box{o.x + lig.x * span, o.y + lig.y * span, o.z + lig.z * span};
        float L;
        if constexpr (HasBoundBelow<Scene>::value)
            L = scene.boundBelow(box, ancestor ? ancestorGiveUpOf[i] : giveUpOf[i], enoughOf[i]);
        else
            L = fieldDistance(scene, box).lo;
        if (hook.boundScale != 1.0f) L = L > 0.0f ? L * hook.boundScale : L / hook.boundScale;  // unsound: tests only
        if (hook.probe) hook.probe(hook.user, {box.x.lo, box.y.lo, box.z.lo}, {box.x.hi, box.y.hi, box.z.hi}, L);
        return hard ? L : (L > 0.0f ? (k * Interval(L) / Interval(b)).lo : minusInf);
    };
    // A pixel's angle (screen v spans 2 / fl over the height), times the cell's width in pixels.
    const int pshift = ShadowExitTable::kParentShift;
    const float cellPerT = 2.0f / (ctx.cam.fl * float(s.height)) * float(s.shadowExitCell);
    Cell last{0, 0, 0, 0, 0};
    int lastRow = -1;  // neighbouring hits of the queue mostly share a cell
    constexpr int W = int(xsimd::batch<float, Arch>::size);
    alignas(64) int32_t lvl[W], cix[W], ciy[W], ciz[W];
    unsigned has = 0;
    // The row offset of lane l's cell, the row worked out when the cell is new.
    auto rowOfLane = [&](int l) -> int32_t {
        const int level = lvl[l];
        const Cell c{level, cix[l], ciy[l], ciz[l], 0};
        if (lastRow >= 0 && c == last) return lastRow;
        bool fresh;
        const int row = fc.find(c, fresh);
        const int32_t offset = (row + 1) * P;  // rows <= n, pieces <= 64
        last = c;
        lastRow = offset;
        if (!fresh) return offset;
        float* out = entries + std::size_t(row + 1) * std::size_t(P);
        // The ancestors, coarsest first, each shared by all the cells inside:
        // each takes the far pieces the one above it proved and goes on down
        // on its own, smaller box while its entries reach `full`.
        int shared = P;
        const float* pe = nullptr;
        for (int a = ShadowExitTable::kAncestors; a >= 1; --a) {
            const int shift = a * pshift;
            const Cell pc{level + shift, c.ix >> shift, c.iy >> shift, c.iz >> shift, a};
            bool pfresh;
            const int prow = fc.find(pc, pfresh);
            float* arow = entries + std::size_t(prow + 1) * std::size_t(P);
            if (pfresh) {
                for (int i = shared; i < P; ++i) arow[i] = pe[i];
                float suffix = shared < P ? arow[shared] : std::numeric_limits<float>::infinity();
                const Vec3<Interval> pbox = cellBox(pc);
                int own = shared;
                while (own > 0) {
                    const float v = entry(pbox, own - 1, true);
                    if (!(v >= full)) break;
                    --own;
                    suffix = std::fmin(suffix, v);
                    arow[own] = suffix;
                }
                fc.shared[prow] = own;
            }
            shared = fc.shared[prow];
            pe = arow;
        }
        for (int i = shared; i < P; ++i) out[i] = pe[i];
        float suffix = shared < P ? pe[shared] : std::numeric_limits<float>::infinity();
        int i = shared - 1;
        if (i >= 0 && suffix >= floor_) {
            const Vec3<Interval> box = cellBox(c);
            for (; i >= 0; --i) {
                suffix = std::fmin(suffix, entry(box, i, false));
                out[i] = suffix;
                if (!(suffix >= floor_)) break;
            }
            --i;
        }
        for (; i >= 0; --i) out[i] = minusInf;
        return offset;
    };
    for (int e = 0; e < n; e += W) {
        const int m = n - e < W ? n - e : W;
        if (m == W) {
            has = cellsOfLanes<Arch>(pt + e, ox + e, oy + e, oz + e, cellPerT, lvl, cix, ciy, ciz);
        } else {  // the last, partial group: padded with its first hit, the padding's bits dropped
            alignas(64) float pad[4][W];
            const float* src[4] = {pt, ox, oy, oz};
            for (int a = 0; a < 4; ++a)
                for (int l = 0; l < W; ++l) pad[a][l] = src[a][e + (l < m ? l : 0)];
            has = cellsOfLanes<Arch>(pad[0], pad[1], pad[2], pad[3], cellPerT, lvl, cix, ciy, ciz) & ((1u << m) - 1u);
        }
        // One look-up per distinct cell of the group: neighbouring hits of the
        // queue (a pixel block) mostly share one, misses and edges aside.
        // (Compared as floats: levels and indices are below 2^24, so exact.)
        using I = xsimd::batch<int32_t, Arch>;
        using F = xsimd::batch<float, Arch>;
        const F gl = xsimd::batch_cast<float>(I::load_aligned(lvl)), gx = xsimd::batch_cast<float>(I::load_aligned(cix)),
                gy = xsimd::batch_cast<float>(I::load_aligned(ciy)), gz = xsimd::batch_cast<float>(I::load_aligned(ciz));
        // The rows' int32 bits as lanes: 0 (the row of -inf: nothing proven) for a hit with no cell.
        F rows = xsimd::bitwise_cast<F>(I(0));
        unsigned todo = has;
        while (todo) {
            const int l = __builtin_ctz(todo);
            const auto same = (gl == F(float(lvl[l]))) && (gx == F(float(cix[l]))) && (gy == F(float(ciy[l]))) &&
                              (gz == F(float(ciz[l]))) && LaneOps<Arch>::fromBits(todo);
            rows = xsimd::select(same, xsimd::bitwise_cast<F>(I(rowOfLane(l))), rows);
            todo &= ~laneBits<Arch>(same);
        }
        if (m == W) {
            rows.store_unaligned(rowOf + e);
        } else {
            alignas(64) float r[W];
            rows.store_aligned(r);
            std::memcpy(rowOf + e, r, std::size_t(m) * 4);
        }
    }
    x.entries = entries;
    x.rowOf = rowOf;
    return true;
}

}  // namespace packet
SDFMARCH_KERNEL_END
