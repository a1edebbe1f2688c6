// Region tapes: the octree of pruned tapes (region_tapes.hpp). Built for the
// portable baseline; the kernels only read the cells.
#include "tape/region_tapes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>

#include <sys/mman.h>

#include "tape/cell_compile.hpp"

namespace sdfmarch::detail {

namespace {
uint64_t hashOf(const std::vector<TapeInstr>& code, const std::vector<int32_t>& kept) {
    // FNV-1a's step over the tape's and the kept set's 8-byte words (a byte
    // at a time, a cell's hash cost about a tenth of its compile: the
    // multiplies form one chain). Only equal tapes share: makeCell compares them.
    static_assert(sizeof(TapeInstr) % 8 == 0, "whole words");
    uint64_t h = 1469598103934665603ull;
    auto add = [&](const void* p, std::size_t bytes) {
        const unsigned char* b = static_cast<const unsigned char*>(p);
        std::size_t i = 0;
        for (; i + 8 <= bytes; i += 8) {
            uint64_t w;
            std::memcpy(&w, b + i, 8);
            h = (h ^ w) * 1099511628211ull;
        }
        for (; i < bytes; ++i) h = (h ^ b[i]) * 1099511628211ull;
    };
    add(code.data(), code.size() * sizeof(TapeInstr));
    add(kept.data(), kept.size() * sizeof(int32_t));
    return h ^ (h >> 32);
}

// The octree's depth for a scene of n primitives: 64 leaves an axis up to a
// few hundred (what field.json's 299 were tuned on), one level more for each
// fourfold growth (a field of n objects is sqrt(n) a side), so that a leaf
// covers about as many of them whatever the scene's size.
int maxLevelFor(std::size_t n) {
    const double extra = std::round(0.5 * std::log2(std::max(1.0, double(n) / 300.0)));
    return RegionTapes::kDenseLevels + int(std::min(extra, double(RegionTapes::kMaxLevels - RegionTapes::kDenseLevels)));
}
}  // namespace

std::shared_ptr<RegionTapes> RegionTapes::forScene(const SceneProgram& prog) {
    if (prog.primitives < kMinPrimitives) return nullptr;
    Float3 lo, hi;
    if (!finiteCoreBounds(prog, lo, hi)) return nullptr;
    // A cube on the finite parts' centre, four times their largest extent on
    // a side: a camera looking at the scene from a few sizes away has its rays
    // inside it from the start. Packets with a point outside take the outer
    // octree's cells (8x as wide, from 8 times coarser leaves: rays that leave
    // the scene, shadow rays rising to the sky); beyond it, the full tape.
    const float extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-3f});
    const float size = 4.0f * extent;
    const Float3 centre{0.5f * (lo.x + hi.x), 0.5f * (lo.y + hi.y), 0.5f * (lo.z + hi.z)};
    auto corner = [&](float side) {
        return Float3{centre.x - 0.5f * side, centre.y - 0.5f * side, centre.z - 0.5f * side};
    };
    const int levels = maxLevelFor(prog.primitives);
    const std::size_t cap = kMaxInstructions + 128 * prog.tape.size();
    auto r = std::make_shared<RegionTapes>(prog, corner(size), size, levels, cap);
    const float outer = kOuterScale * size;
    r->outer_ = std::make_unique<RegionTapes>(prog, corner(outer), outer, std::max(kDenseLevels, levels - 3), cap / 4);
    r->outerPtr_ = r->outer_.get();
    return r;
}

RegionTapes::RegionTapes(const SceneProgram& prog, const Float3& origin, float size, int maxLevel,
                         std::size_t maxInstructions)
    : prog_(prog), size_(size), maxInstructions_(maxInstructions) {
    maxLevel_ = std::min(std::max(maxLevel, int(kDenseLevels)), int(kMaxLevels));
    leaves_ = float(1 << maxLevel_);
    scale_ = leaves_ / size;
    origin_[0] = origin.x;
    origin_[1] = origin.y;
    origin_[2] = origin.z;
    const std::size_t n = levelStart(kDenseLevels + 1);
    slotStore_.reset(new std::atomic<const RegionCell*>[n]);
    slots_ = slotStore_.get();
    for (std::size_t i = 0; i < n; ++i) slots_[i].store(nullptr, std::memory_order_relaxed);
}

RegionTapes::~RegionTapes() = default;

void RegionTapes::cellBox(int level, int ix, int iy, int iz, Float3& lo, Float3& hi) const {
    // findCell() puts a point in leaf floor((x - origin) * scale): two roundings,
    // each within 2^-24 of the value, so within 2^-11 of a leaf each even at
    // 8192 leaves an axis. A margin of 2^-10 of the cell plus 2^-18 of the
    // coordinates' size (2^-5 of a leaf or more) is far outside them.
    const float cell = size_ / float(1 << level);
    const int idx[3] = {ix, iy, iz};
    float l[3], h[3];
    for (int a = 0; a < 3; ++a) {
        const float c0 = origin_[a] + cell * float(idx[a]), c1 = c0 + cell;
        const float m = cell * 0x1p-10f + (std::fabs(origin_[a]) + size_) * 0x1p-18f;
        l[a] = c0 - m;
        h[a] = c1 + m;
    }
    lo = {l[0], l[1], l[2]};
    hi = {h[0], h[1], h[2]};
}

CodeArena::~CodeArena() {
    for (void* b : blocks_) std::free(b);
}

TapeInstr* CodeArena::take(std::size_t n) {
    const std::size_t bytes = std::max<std::size_t>(n, 1) * sizeof(TapeInstr);
    auto block = [&](std::size_t size) {
        void* p = nullptr;
        if (posix_memalign(&p, kChunk, size) != 0) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
        madvise(p, size, MADV_HUGEPAGE);  // (advice: where the kernel has none to give, 4 KB pages serve)
#endif
        blocks_.push_back(p);
        return static_cast<char*>(p);
    };
    if (bytes > kChunk / 4) return reinterpret_cast<TapeInstr*>(block((bytes + kChunk - 1) / kChunk * kChunk));
    if (bytes > left_) {
        at_ = block(kChunk);
        left_ = kChunk;
    }
    char* p = at_;
    at_ += bytes;
    left_ -= bytes;
    return reinterpret_cast<TapeInstr*>(p);
}

// The tape of a cell whose parent cell runs `parent`, compiled without the
// lock (threads build cells side by side) into the thread's buffer `code`;
// null when the parent's serves: a parent that kept little leaves little to
// prune (and its tape is valid here: the parent holds this cell), and so past the cap.
std::unique_ptr<RegionTape> RegionTapes::compileCell(const RegionTape* parent, int level, int ix, int iy, int iz,
                                                     const std::vector<TapeInstr>*& code) const {
    code = nullptr;
    if (parent && (parent->tape.size() <= kShortTape || capped_.load(std::memory_order_relaxed))) return nullptr;
    auto t = std::make_unique<RegionTape>();
    Float3 lo, hi;
    cellBox(level, ix, iy, iz, lo, hi);
    code = &compileCellTape(prog_, lo, hi, parent ? &parent->kept : nullptr, t->kept);
    return t;
}

// Under the lock: the cell (level, ix, iy, iz) inside parent (null at the
// root) with tape t (null: the parent's).
RegionCell* RegionTapes::makeCell(const RegionCell* parent, int level, int ix, int iy, int iz,
                                  std::unique_ptr<RegionTape> t, const std::vector<TapeInstr>* code) const {
    const RegionTape* tape = parent ? parent->tape : nullptr;
    // compileCell gives no tape below a short one (which then serves, and is
    // short) or past the cap: then the parent's serves and the look-ups stop here.
    const bool capped = !t && parent && parent->tape->tape.size() > kShortTape;
    // A tape not a quarter shorter than the parent's is not kept: the
    // parent's serves (valid here), and the children, which may prune far
    // more, are compiled from it. Coarse cells of a large scene keep nearly
    // all of it, and would fill the memory cap with copies of the full tape.
    if (t && parent && 4 * code->size() >= 3 * parent->tape->tape.size()) t.reset();
    if (t) {
        // Neighbouring cells often keep the same children: one copy of each
        // distinct tape (less memory, and more of it in cache).
        const uint64_t h = hashOf(*code, t->kept);
        tape = nullptr;
        for (auto [it, end] = byHash_.equal_range(h); it != end; ++it) {
            const RegionTape* same = it->second;
            if (same->tape.size() == code->size() && same->kept == t->kept &&
                std::memcmp(same->tape.data(), code->data(), code->size() * sizeof(TapeInstr)) == 0) {
                tape = same;
                break;
            }
        }
        if (!tape) {
            TapeInstr* at = arena_.take(code->size());
            std::memcpy(static_cast<void*>(at), code->data(), code->size() * sizeof(TapeInstr));
            t->tape = {at, code->size()};
            // The map tape run without ids computes the distance-only tape's
            // very operations (the interpreter drops the id selects): one tape
            // serves both, at half the memory.
            t->mapCode = at;
            t->distCode = at;
            byHash_.emplace(h, t.get());
            instructions_ += t->tape.size();
            keptEntries_ += t->kept.size();
            if (instructions_ > maxInstructions_) capped_.store(true, std::memory_order_relaxed);
            tape = t.get();
            built_.push_back(std::move(t));
        }
    }
    auto c = std::make_unique<RegionCell>();
    c->level = level, c->ix = ix, c->iy = iy, c->iz = iz;
    c->tape = tape;
    // A leaf, a short tape, or the parent's tape past the cap ends the look-ups.
    c->final = level >= maxLevel_ || tape->tape.size() <= kShortTape || capped;
    deepest_ = std::max(deepest_, level);
    RegionCell* r = c.get();
    cells_.push_back(std::move(c));
    return r;
}

const RegionCell* RegionTapes::buildDense(int level, int ix, int iy, int iz) const {
    const std::size_t index = slotIndex(level, ix, iy, iz);
    if (const RegionCell* c = slots_[index].load(std::memory_order_acquire)) return c;
    // The parent first: the children it left out need no look here, which
    // makes a small cell cost about what its parent kept.
    const RegionCell* parent = level > 0 ? buildDense(level - 1, ix >> 1, iy >> 1, iz >> 1) : nullptr;
    const std::vector<TapeInstr>* code;
    std::unique_ptr<RegionTape> t = compileCell(parent ? parent->tape : nullptr, level, ix, iy, iz, code);
    std::lock_guard<std::mutex> lock(mutex_);
    if (const RegionCell* c = slots_[index].load(std::memory_order_acquire)) return c;  // another thread's
    RegionCell* c = makeCell(parent, level, ix, iy, iz, std::move(t), code);
    slots_[index].store(c, std::memory_order_release);
    return c;
}

const RegionCell* RegionTapes::buildChild(const RegionCell* parent, int k) const {
    const int level = parent->level + 1;
    const int ix = 2 * parent->ix + ((k >> 2) & 1), iy = 2 * parent->iy + ((k >> 1) & 1), iz = 2 * parent->iz + (k & 1);
    const std::vector<TapeInstr>* code;
    std::unique_ptr<RegionTape> t = compileCell(parent->tape, level, ix, iy, iz, code);
    std::lock_guard<std::mutex> lock(mutex_);
    std::atomic<const RegionCell*>* kids = parent->kids.load(std::memory_order_acquire);
    if (!kids) {
        kidBlocks_.emplace_back(new std::atomic<const RegionCell*>[8]);
        kids = kidBlocks_.back().get();
        for (int i = 0; i < 8; ++i) kids[i].store(nullptr, std::memory_order_relaxed);
        parent->kids.store(kids, std::memory_order_release);
    }
    if (const RegionCell* c = kids[k].load(std::memory_order_acquire)) return c;  // another thread's
    RegionCell* c = makeCell(parent, level, ix, iy, iz, std::move(t), code);
    kids[k].store(c, std::memory_order_release);
    return c;
}

const BoundTree& RegionTapes::buildTree() const {
    // One thread builds it, the others wait for it (they need it next; two
    // builds of a large scene's tree would hold twice its memory at once).
    std::lock_guard<std::mutex> lock(treeMutex_);
    if (!treeStore_) {
        treeStore_ = std::make_unique<BoundTree>(buildBoundTree(prog_));
        tree_.store(treeStore_.get(), std::memory_order_release);
    }
    return *treeStore_;
}

RegionTapeStats RegionTapes::stats() const {
    std::lock_guard<std::mutex> lock(mutex_);
    RegionTapeStats s;
    s.cells = cells_.size();
    s.distinct = built_.size();
    s.instructions = instructions_;
    s.fullLength = prog_.tape.size();
    s.bytes = instructions_ * sizeof(TapeInstr) + keptEntries_ * sizeof(int32_t) +
              built_.size() * (sizeof(RegionTape) + 64) + cells_.size() * (sizeof(RegionCell) + 16) +
              kidBlocks_.size() * 8 * sizeof(void*) + levelStart(kDenseLevels + 1) * sizeof(void*);
    if (const BoundTree* t = tree_.load(std::memory_order_acquire)) s.bytes += t->bytes();
    s.maxLevel = maxLevel_;
    s.deepest = deepest_;
    if (outer_) {
        const RegionTapeStats o = outer_->stats();
        s.cells += o.cells;
        s.distinct += o.distinct;
        s.instructions += o.instructions;
        s.bytes += o.bytes;
        s.outerCells = o.cells;
    }
    return s;
}

}  // namespace sdfmarch::detail
