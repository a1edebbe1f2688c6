#pragma once
// Region tapes: a loaded scene's tape pruned to the cells of an octree over
// the part of space its surfaces occupy (docs/bounds.md, "Pruned tapes").
// A packet of points runs the tape of the smallest cell that holds all of its
// points; cells are built on first use and kept. At every point of a cell its
// tape gives the same bits as the full tape, so which cell a packet takes
// never shows in an image, a sample count or a thread's share of the work.
//
// The octree's depth follows the scene: levels 0 to kDenseLevels sit in one
// array of slots per level (a look-up is one load), and below them a cell
// whose tape is still long splits into eight, down to maxLevel(), which grows
// with the number of primitives. So a cell keeps about as many primitives in
// a scene of 100,000 as in one of 300, and a sample costs what lies near it.
// findCell() is inline for the kernel units: plain arithmetic and atomic loads,
// no library code; building a cell is out of line (region_tapes.cpp).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "scene_file/program.hpp"
#include "tape/bound_tree.hpp"
#include "sdfmarch/config.hpp"

namespace sdfmarch::detail {

// A cell's instructions, in its octree's code arena (CodeArena).
struct TapeCode {
    const TapeInstr* ptr = nullptr;
    std::size_t n = 0;
    std::size_t size() const { return n; }
    const TapeInstr* data() const { return ptr; }
};

// Where the cells' tapes live: chunks of 2 MB, advised to the kernel as huge
// pages, filled one tape after another. A first frame writes tens of
// megabytes of fresh tapes (field96: 106 MB), and faulting them in 4 KB
// pages through malloc cost a tenth of it. Taken from under the octree's lock.
class CodeArena {
public:
    CodeArena() = default;
    CodeArena(const CodeArena&) = delete;
    CodeArena& operator=(const CodeArena&) = delete;
    ~CodeArena();
    TapeInstr* take(std::size_t n);

private:
    static constexpr std::size_t kChunk = std::size_t(1) << 21;
    std::vector<void*> blocks_;
    char* at_ = nullptr;
    std::size_t left_ = 0;
};

struct RegionTape {
    TapeCode tape;                // the map tape; run without ids it is the distance tape too
    std::vector<int32_t> kept;    // the combination children kept (node indices, ascending), for the cells inside
    const TapeInstr* mapCode = nullptr;  // tape.data() (both): read by the kernels
    const TapeInstr* distCode = nullptr;
};

// One cell of the octree: its tape (its own, or an ancestor's when that is
// short), and below the dense levels its eight children once it has split.
struct RegionCell {
    const RegionTape* tape = nullptr;
    int level = 0, ix = 0, iy = 0, iz = 0;
    bool final = false;  // no child would run a shorter tape: look-ups stop here
    mutable std::atomic<std::atomic<const RegionCell*>*> kids{nullptr};
};

// What the cache holds (for `sdfmarch scene check`, benchmarks and tests).
struct RegionTapeStats {
    std::size_t cells = 0;         // cells built
    std::size_t distinct = 0;      // distinct tapes among them (cells with the same tape share one)
    std::size_t instructions = 0;  // map-tape instructions over the distinct tapes
    std::size_t fullLength = 0;    // the full map tape's
    std::size_t outerCells = 0;    // of the cells, those of the outer octree (included above)
    std::size_t bytes = 0;         // memory held by cells, tapes and slots
    int maxLevel = 0;              // the deepest level a cell may have
    int deepest = 0;               // the deepest level built
};

class RegionTapes {
public:
    static constexpr int kDenseLevels = 6;  // levels 0..6 in arrays: 64 cells an axis at level 6
    static constexpr int kMaxLevels = 13;   // at most 8192 cells an axis (exact in float cell arithmetic)
    // Scenes with fewer primitives run the full tape: a short tape gains less than the look-up costs.
    static constexpr std::size_t kMinPrimitives = 24;
    // A cell whose tape is at most this long does not split.
    static constexpr std::size_t kShortTape = 16;

    // Cells stop being built past this many instructions in all (96 bytes
    // each: about 100 MB, and a quarter of it for the outer octree), plus 128
    // per instruction of the full tape, so the cap grows with the scene;
    // coarser cells serve then.
    static constexpr std::size_t kMaxInstructions = std::size_t(1) << 20;

    // Null when the scene is too small to gain, or has no finite part to grid.
    static std::shared_ptr<RegionTapes> forScene(const SceneProgram& prog);
    RegionTapes(const SceneProgram& prog, const Float3& origin, float size, int maxLevel, std::size_t maxInstructions);
    ~RegionTapes();

    // The cell for points inside [lo, hi] (per axis): the deepest cell that
    // holds the box, or a coarser one where nothing below is shorter; null
    // when the box leaves the octree's root cube.
    SDFMARCH_INLINE const RegionCell* findCell(const float lo[3], const float hi[3]) const {
        int cell[3];
        unsigned diff = 0;
        for (int a = 0; a < 3; ++a) {
            const float f0 = (lo[a] - origin_[a]) * scale_, f1 = (hi[a] - origin_[a]) * scale_;
            if (!(f0 >= 0.0f && f1 < leaves_)) return nullptr;  // NaN fails too
            cell[a] = int(f0);
            diff |= unsigned(cell[a] ^ int(f1));
        }
        const int up = diff ? 32 - __builtin_clz(diff) : 0;  // levels above the leaves
        return cellAt(maxLevel_ - up, cell[0] >> up, cell[1] >> up, cell[2] >> up);
    }

    // The cell (level, ix, iy, iz) or the ancestor look-ups stop at.
    SDFMARCH_INLINE const RegionCell* cellAt(int level, int ix, int iy, int iz) const {
        const int top = level < kDenseLevels ? level : kDenseLevels;
        const int down = level - top;
        const RegionCell* c = slots_[slotIndex(top, ix >> down, iy >> down, iz >> down)].load(std::memory_order_acquire);
        if (!c) c = buildDense(top, ix >> down, iy >> down, iz >> down);
        for (int d = down - 1; d >= 0 && !c->final; --d) {
            const std::atomic<const RegionCell*>* kids = c->kids.load(std::memory_order_acquire);
            const int k = (((ix >> d) & 1) << 2) | (((iy >> d) & 1) << 1) | ((iz >> d) & 1);
            const RegionCell* next = kids ? kids[k].load(std::memory_order_acquire) : nullptr;
            c = next ? next : buildChild(c, k);
        }
        return c;
    }

    // A coarser octree on the same centre, kOuterScale times as wide, for
    // packets with a point outside this one's root (rays leaving the scene,
    // shadow rays rising to the sky); null on the outer octree itself.
    static constexpr float kOuterScale = 8.0f;
    const RegionTapes* outer() const { return outerPtr_; }
    float origin(int axis) const { return origin_[axis]; }
    float scale() const { return scale_; }  // leaves of maxLevel() per unit length
    int maxLevel() const { return maxLevel_; }
    // Bounds over boxes (the shadow exit) use cells of this level or deeper
    // (0: any; a coarse cell's tape is never longer than the full tape).
    int boundLevel() const { return boundLevel_; }

    // The box a cell's tape is valid in: its cube, grown by a margin that
    // covers the rounding of findCell()'s cell arithmetic.
    void cellBox(int level, int ix, int iy, int iz, Float3& lo, Float3& hi) const;
    RegionTapeStats stats() const;

    // The scene's bound tree (bound_tree.hpp), built on first use: lower
    // bounds over boxes (the shadow exit) from the units near the box.
    const BoundTree& boundTree() const {
        const BoundTree* t = tree_.load(std::memory_order_acquire);
        return t ? *t : buildTree();
    }

private:
    static std::size_t levelStart(int level) { return ((std::size_t(1) << (3 * level)) - 1) / 7; }
    // The slot of cell (ix, iy, iz) of a dense level: the levels one after another, each x-major.
    SDFMARCH_INLINE static std::size_t slotIndex(int level, int ix, int iy, int iz) {
        const std::size_t n = std::size_t(1) << level;
        return levelStart(level) + (std::size_t(ix) * n + std::size_t(iy)) * n + std::size_t(iz);
    }
    const RegionCell* buildDense(int level, int ix, int iy, int iz) const;
    const BoundTree& buildTree() const;
    const RegionCell* buildChild(const RegionCell* parent, int k) const;
    // Compiles into the calling thread's buffer (`code`), which makeCell copies into the arena if it keeps it.
    std::unique_ptr<RegionTape> compileCell(const RegionTape* parent, int level, int ix, int iy, int iz,
                                            const std::vector<TapeInstr>*& code) const;
    RegionCell* makeCell(const RegionCell* parent, int level, int ix, int iy, int iz, std::unique_ptr<RegionTape> t,
                         const std::vector<TapeInstr>* code) const;

    const SceneProgram& prog_;
    float origin_[3];
    float size_, scale_, leaves_;  // the root cube's side; leaves of maxLevel_ per unit length; an axis
    int maxLevel_ = kDenseLevels;
    int boundLevel_ = 0;
    std::unique_ptr<std::atomic<const RegionCell*>[]> slotStore_;
    std::atomic<const RegionCell*>* slots_;
    mutable std::mutex mutex_;
    mutable std::vector<std::unique_ptr<RegionTape>> built_;
    mutable CodeArena arena_;
    mutable std::vector<std::unique_ptr<RegionCell>> cells_;
    mutable std::vector<std::unique_ptr<std::atomic<const RegionCell*>[]>> kidBlocks_;
    mutable std::size_t instructions_ = 0, keptEntries_ = 0;
    mutable int deepest_ = 0;
    mutable std::unordered_multimap<uint64_t, const RegionTape*> byHash_;
    const std::size_t maxInstructions_;
    mutable std::atomic<bool> capped_{false};
    mutable std::mutex treeMutex_;
    mutable std::unique_ptr<BoundTree> treeStore_;
    mutable std::atomic<const BoundTree*> tree_{nullptr};
    std::unique_ptr<RegionTapes> outer_;
    const RegionTapes* outerPtr_ = nullptr;  // outer_.get(): the kernels read a plain pointer
};

}  // namespace sdfmarch::detail
