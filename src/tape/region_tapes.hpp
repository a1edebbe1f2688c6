#pragma once
// Region tapes: a loaded scene's tape pruned to the cells of an octree over
// the part of space its surfaces occupy (docs/bounds.md, "Pruned tapes").
// A packet of points runs the tape of the smallest cell that holds all of its
// points; cells are built on first use and kept. At every point of a cell its
// tape gives the same bits as the full tape, so which cell a packet takes
// never shows in an image, a sample count or a thread's share of the work.
// find() is inline for the kernel units: plain arithmetic and atomic loads,
// no library code; building a cell is out of line (region_tapes.cpp).
#include <atomic>
#include <cstddef>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "scene_file/program.hpp"
#include "sdfmarch/config.hpp"

namespace sdfmarch::detail {

struct RegionTape {
    std::vector<TapeInstr> tape;  // the map tape; run without ids it is the distance tape too
    std::vector<uint64_t> kept;  // the combination children kept (compilePrunedTapes), for the cells inside
    const TapeInstr* mapCode = nullptr;   // tape.data() (both): read by the kernels
    const TapeInstr* distCode = nullptr;
    int level = 0;  // the octree level of the cell it was built for
};

// What the cache holds (for `sdfmarch scene check`, benchmarks and tests).
struct RegionTapeStats {
    std::size_t cells = 0;         // cells built
    std::size_t distinct = 0;      // distinct tapes among them (cells with the same tape share one)
    std::size_t instructions = 0;  // map-tape instructions over the distinct tapes
    std::size_t fullLength = 0;    // the full map tape's
    std::size_t outerCells = 0;    // of the cells, those of the outer octree (included above)
};

class RegionTapes {
public:
    static constexpr int kMaxLevel = 6;  // leaves: 64 cells an axis
    static constexpr int kLeaves = 1 << kMaxLevel;
    // Scenes with fewer primitives run the full tape: a short tape gains less than the look-up costs.
    static constexpr std::size_t kMinPrimitives = 24;
    // Cells stop being built past this many instructions in all (96 bytes
    // each: about 100 MB, and a quarter of it for the outer octree); coarser
    // cells serve then. field.json at 640x360 needs some 220,000 (9,900 cells).
    static constexpr std::size_t kMaxInstructions = std::size_t(1) << 20;

    // Null when the scene is too small to gain, or has no finite part to grid.
    static std::shared_ptr<RegionTapes> forScene(const SceneProgram& prog);
    RegionTapes(const SceneProgram& prog, const Float3& origin, float size,
                std::size_t maxInstructions = kMaxInstructions);

    // The tape for points inside [lo, hi] (per axis): the deepest cell that
    // holds the box, or null when the box leaves the octree's root cube.
    SDFMARCH_INLINE const RegionTape* find(const float lo[3], const float hi[3]) const {
        int cell[3];
        unsigned diff = 0;
        for (int a = 0; a < 3; ++a) {
            const float f0 = (lo[a] - origin_[a]) * scale_, f1 = (hi[a] - origin_[a]) * scale_;
            if (!(f0 >= 0.0f && f1 < float(kLeaves))) return nullptr;  // NaN fails too
            cell[a] = int(f0);
            diff |= unsigned(cell[a] ^ int(f1));
        }
        const int up = diff ? 32 - __builtin_clz(diff) : 0;  // levels above the leaves
        const int level = kMaxLevel - up;
        const RegionTape* t = slots_[slotIndex(level, cell[0] >> up, cell[1] >> up, cell[2] >> up)].load(std::memory_order_acquire);
        return t ? t : build(level, cell[0] >> up, cell[1] >> up, cell[2] >> up);
    }

    // The tape of leaf (ix, iy, iz): leaf index floor((x - origin) * scale) on each axis.
    SDFMARCH_INLINE const RegionTape* leaf(int ix, int iy, int iz) const {
        const RegionTape* t = slots_[slotIndex(kMaxLevel, ix, iy, iz)].load(std::memory_order_acquire);
        return t ? t : build(kMaxLevel, ix, iy, iz);
    }
    // A coarser octree on the same centre, kOuterScale times as wide, for
    // packets with a point outside this one's root (rays leaving the scene,
    // shadow rays rising to the sky); null on the outer octree itself.
    static constexpr float kOuterScale = 8.0f;
    const RegionTapes* outer() const { return outerPtr_; }
    float origin(int axis) const { return origin_[axis]; }
    float scale() const { return scale_; }

    // The box a cell's tape is valid in: its cube, grown by a margin that
    // covers the rounding of find()'s cell arithmetic.
    void cellBox(int level, int ix, int iy, int iz, Float3& lo, Float3& hi) const;
    RegionTapeStats stats() const;

private:
    static std::size_t levelStart(int level) { return ((std::size_t(1) << (3 * level)) - 1) / 7; }
    // The slot of cell (ix, iy, iz) of a level: the levels one after another, each x-major.
    SDFMARCH_INLINE static std::size_t slotIndex(int level, int ix, int iy, int iz) {
        const std::size_t n = std::size_t(1) << level;
        return levelStart(level) + (std::size_t(ix) * n + std::size_t(iy)) * n + std::size_t(iz);
    }
    const RegionTape* build(int level, int ix, int iy, int iz) const;

    const SceneProgram& prog_;
    float origin_[3];
    float size_, scale_;  // the root cube's side; leaves per unit length
    std::unique_ptr<std::atomic<const RegionTape*>[]> slotStore_;
    std::atomic<const RegionTape*>* slots_;
    mutable std::mutex mutex_;
    mutable std::vector<std::unique_ptr<RegionTape>> built_;
    mutable std::size_t instructions_ = 0, cells_ = 0;
    mutable std::unordered_multimap<uint64_t, const RegionTape*> byHash_;
    const std::size_t maxInstructions_;
    mutable bool capped_ = false;
    std::unique_ptr<RegionTapes> outer_;
    const RegionTapes* outerPtr_ = nullptr;  // outer_.get(): the kernels read a plain pointer
};

}  // namespace sdfmarch::detail
