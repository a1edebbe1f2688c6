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
// kCellPixels pixels at the hit's primary distance, and its corners are
// multiples of that size. Every entry, and so every lane's decision, is a
// function of the hit alone: the sample counts are the same for every tile
// size, tile order and thread count, as everything else the renderer writes.
//
// The distances [mint, tmax] are cut where the float bits of t change their
// exponent: octaves, so a lane finds its piece from t's bits exactly, with no
// rounding at the edges. For piece i of cell V the table holds the suffix
// minimum over pieces j >= i of
//   hard: L_j, the lower bound of the field over piece j's box;
//   soft: the lower bound of the float value k*h/t on piece j, from L_j > 0 and
//         t <= b_j (-inf when L_j <= 0).
// A hard lane stops when the entry is >= shadowHitEps (no later sample can
// block), a soft lane when it is >= res (min(res, k*h/t) keeps res).
//
// Far pieces are first tried on the cell's parent 2^kParentShift times larger
// (many cells share it): while the parent's entries reach `full` (enough to
// stop every lane) they stand for the cell's, which would be larger still, and
// would give the same decisions. Entries below `floor` prove nothing to any
// lane still marching, and are stored as -inf.
//
// Memory: per-thread scratch (threadScratch slot 1); no std containers, as in
// every kernel unit.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "sdfmarch/bounds.hpp"
#include "sdfmarch/detail/frame.hpp"

SDFMARCH_KERNEL_BEGIN
namespace packet {
using detail::FrameContext;

struct ShadowExitTable {
    static constexpr int kMaxPieces = 64;
    static constexpr float kCellPixels = 8.0f;  // a cell is about this many pixels wide at its distance (4 to 8)
    static constexpr int kParentShift = 3;      // the parent cell is 8 cells wide
    int base = 0, top = 0, pieces = 0;          // piece i: t's exponent bits == base + i (clamped to [base, top])
    const float* entries = nullptr;             // [row + piece]
    const float* rowOf = nullptr;               // per hit (queue order): its cell's row offset into entries, as int32 bits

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

namespace exit_detail {
// A grid cell: its size is 2^level, its corner (ix, iy, iz) * 2^level.
struct Cell {
    int level, ix, iy, iz;
    bool operator==(const Cell& o) const { return level == o.level && ix == o.ix && iy == o.iy && iz == o.iz; }
};
inline uint32_t hashCell(const Cell& c) {
    uint32_t h = uint32_t(c.level) * 0x9E3779B1u;
    h = (h ^ uint32_t(c.ix)) * 0x85EBCA77u;
    h = (h ^ uint32_t(c.iy)) * 0xC2B2AE3Du;
    h = (h ^ uint32_t(c.iz)) * 0x27D4EB2Fu;
    return h ^ (h >> 15);
}
// The cell of size 2^level holding v, or false if its index leaves int range.
inline bool cellIndex(float v, int level, int& i) {
    const float q = std::floor(std::ldexp(v, -level));  // exact: scaling by a power of two
    if (!(q >= -16777216.0f && q <= 16777216.0f)) return false;  // |index| <= 2^24: corners stay exact
    i = int(q);
    return true;
}
inline Vec3<Interval> cellBox(const Cell& c) {
    const float s = std::ldexp(1.0f, c.level);
    return {Interval(float(c.ix) * s, float(c.ix + 1) * s), Interval(float(c.iy) * s, float(c.iy + 1) * s),
            Interval(float(c.iz) * s, float(c.iz + 1) * s)};
}
// Open addressing over `cap` (a power of two) slots; `slotRow` -1 is empty.
struct CellMap {
    Cell* cells;
    int* slotRow;
    int cap;
    int count = 0;
    // The cell's row number, inserting it (row = count) when new; `fresh` says which.
    int find(const Cell& c, bool& fresh) {
        uint32_t k = hashCell(c) & uint32_t(cap - 1);
        for (;;) {
            const int r = slotRow[k];
            if (r < 0) {
                slotRow[k] = count;
                cells[count] = c;
                fresh = true;
                return count++;
            }
            if (cells[r] == c) {
                fresh = false;
                return r;
            }
            k = (k + 1) & uint32_t(cap - 1);
        }
    }
};
}  // namespace exit_detail

// Fills `x` for the n hits with shadow origins (ox, oy, oz) at primary
// distances pt; returns false (no exit) when the settings leave nothing to prove.
template <class Scene>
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

    // Scratch: rowOf[n], then the fine and parent cell maps, then the entries
    // (row 0: the row of -inf for hits outside the grid).
    int cap = 16;
    while (cap < 2 * n) cap *= 2;
    // (in floats: rowOf, 2 x (cells + slots), entries, parentShared, parentEntry, alignment)
    const std::size_t need = std::size_t(n) + 2 * (std::size_t(n) * 4 + std::size_t(cap)) + (std::size_t(n) + 1) * std::size_t(P) +
                             std::size_t(n) + std::size_t(n) * std::size_t(P) + 256;
    float* mem = detail::threadScratch(need, 1);
    float* rowOf = mem;
    char* cur = reinterpret_cast<char*>(mem + n);
    auto take = [&](std::size_t bytes) {
        char* p = cur;
        cur += (bytes + 63) / 64 * 64;
        return p;
    };
    CellMap fine{reinterpret_cast<Cell*>(take(sizeof(Cell) * std::size_t(n))), reinterpret_cast<int*>(take(sizeof(int) * std::size_t(cap))), cap};
    CellMap parent{reinterpret_cast<Cell*>(take(sizeof(Cell) * std::size_t(n))), reinterpret_cast<int*>(take(sizeof(int) * std::size_t(cap))), cap};
    for (int k = 0; k < cap; ++k) fine.slotRow[k] = parent.slotRow[k] = -1;
    float* entries = reinterpret_cast<float*>(take(sizeof(float) * (std::size_t(n) + 1) * std::size_t(P)));
    // Per parent: how many top pieces reach `full`, and their suffix entries.
    int* parentShared = reinterpret_cast<int*>(take(sizeof(int) * std::size_t(n)));
    float* parentEntry = reinterpret_cast<float*>(take(sizeof(float) * std::size_t(n) * std::size_t(P)));

    const float minusInf = -std::numeric_limits<float>::infinity();
    const float floor_ = hard ? s.shadowHitEps : s.softStop;  // entries below this prove nothing for any lane
    const float full = hard ? s.shadowHitEps : 1.0f;          // an entry at or above this stops every lane (soft: res <= 1)
    const Interval k(s.shadowK);
    const Vec3<Interval> lig{Interval(ctx.lig.x), Interval(ctx.lig.y), Interval(ctx.lig.z)};
    // One piece's entry for the origins' box o: the bound of what the lanes
    // compute on the samples o + lig * t, t in the piece (interval.hpp).
    auto entry = [&](const Vec3<Interval>& o, int i) {
        const float a = ShadowExitTable::keyStart(x.base + i);
        const float b = i == P - 1 ? s.shadowTmax : ShadowExitTable::keyStart(x.base + i + 1);
        const Interval span(a, b);
        const Vec3<Interval> box{o.x + lig.x * span, o.y + lig.y * span, o.z + lig.z * span};
        const float L = fieldDistance(scene, box).lo;
        return hard ? L : (L > 0.0f ? (k * Interval(L) / Interval(b)).lo : minusInf);
    };
    for (int i = 0; i < P; ++i) entries[i] = minusInf;
    // A pixel's angle (screen v spans 2 / fl over the height), times the cell's width in pixels.
    const float cellPerT = 2.0f / (ctx.cam.fl * float(s.height)) * ShadowExitTable::kCellPixels;
    for (int e = 0; e < n; ++e) {
        const int32_t noExit = 0;  // row 0: -inf, nothing proven
        std::memcpy(rowOf + e, &noExit, 4);
        const float size = pt[e] * cellPerT;
        if (!(size > 0.0f) || !std::isfinite(size)) continue;
        const int level = std::ilogb(size);
        if (level < -100 || level > 100) continue;  // the cell's corners and its parent's stay finite normal floats
        Cell c{level, 0, 0, 0};
        if (!cellIndex(ox[e], level, c.ix) || !cellIndex(oy[e], level, c.iy) || !cellIndex(oz[e], level, c.iz)) continue;
        bool fresh;
        const int row = fine.find(c, fresh);
        const int32_t offset = (row + 1) * P;  // rows <= n, pieces <= 64
        std::memcpy(rowOf + e, &offset, 4);
        if (!fresh) continue;
        float* out = entries + std::size_t(row + 1) * std::size_t(P);
        // The parent: its far pieces, once for all its cells.
        const Cell pc{level + ShadowExitTable::kParentShift, c.ix >> ShadowExitTable::kParentShift,
                      c.iy >> ShadowExitTable::kParentShift, c.iz >> ShadowExitTable::kParentShift};
        bool pfresh;
        const int prow = parent.find(pc, pfresh);
        float* pe = parentEntry + std::size_t(prow) * std::size_t(P);
        if (pfresh) {
            const Vec3<Interval> pbox = cellBox(pc);
            int shared = P;
            float suffix = std::numeric_limits<float>::infinity();
            while (shared > 0) {
                const float v = entry(pbox, shared - 1);
                if (!(v >= full)) break;
                --shared;
                suffix = std::fmin(suffix, v);
                pe[shared] = suffix;
            }
            parentShared[prow] = shared;
        }
        const int shared = parentShared[prow];
        for (int i = shared; i < P; ++i) out[i] = pe[i];
        float suffix = shared < P ? pe[shared] : std::numeric_limits<float>::infinity();
        int i = shared - 1;
        if (i >= 0 && suffix >= floor_) {
            const Vec3<Interval> box = cellBox(c);
            for (; i >= 0; --i) {
                suffix = std::fmin(suffix, entry(box, i));
                out[i] = suffix;
                if (!(suffix >= floor_)) break;
            }
            --i;
        }
        for (; i >= 0; --i) out[i] = minusInf;
    }
    x.entries = entries;
    x.rowOf = rowOf;
    return true;
}

}  // namespace packet
SDFMARCH_KERNEL_END
