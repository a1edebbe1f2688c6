// Region tapes: the octree of pruned tapes (region_tapes.hpp). Built for the
// portable baseline; the kernels only read the cells.
#include "tape/region_tapes.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace sdfmarch::detail {

namespace {
// The cells inside a cell whose tape is this short share its tape (little is left to prune).
constexpr std::size_t kShortTape = 16;

uint64_t hashOf(const RegionTape& t) {
    uint64_t h = 1469598103934665603ull;  // FNV-1a over the tape's and the kept set's bytes
    auto add = [&](const void* p, std::size_t n) {
        const unsigned char* b = static_cast<const unsigned char*>(p);
        for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
    };
    add(t.tape.data(), t.tape.size() * sizeof(TapeInstr));
    add(t.kept.data(), t.kept.size() * sizeof(uint64_t));
    return h;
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
    auto r = std::make_shared<RegionTapes>(prog, corner(size), size);
    const float outer = kOuterScale * size;
    r->outer_ = std::make_unique<RegionTapes>(prog, corner(outer), outer, kMaxInstructions / 4);
    r->outerPtr_ = r->outer_.get();
    return r;
}

RegionTapes::RegionTapes(const SceneProgram& prog, const Float3& origin, float size, std::size_t maxInstructions)
    : prog_(prog), size_(size), scale_(float(kLeaves) / size), maxInstructions_(maxInstructions) {
    origin_[0] = origin.x;
    origin_[1] = origin.y;
    origin_[2] = origin.z;
    const std::size_t n = levelStart(kMaxLevel + 1);
    slotStore_.reset(new std::atomic<const RegionTape*>[n]);
    slots_ = slotStore_.get();
    for (std::size_t i = 0; i < n; ++i) slots_[i].store(nullptr, std::memory_order_relaxed);
}

void RegionTapes::cellBox(int level, int ix, int iy, int iz, Float3& lo, Float3& hi) const {
    // find() puts a point in leaf floor((x - origin) * scale): two roundings,
    // each within 2^-24 of the value. A margin of 2^-10 of the cell plus 2^-18
    // of the coordinates' size is far outside them.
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

const RegionTape* RegionTapes::build(int level, int ix, int iy, int iz) const {
    const std::size_t index = slotIndex(level, ix, iy, iz);
    if (const RegionTape* t = slots_[index].load(std::memory_order_acquire)) return t;
    // The parent first: the children it left out need no look here, which
    // makes a small cell cost about what its parent kept.
    const RegionTape* parent = level > 0 ? build(level - 1, ix >> 1, iy >> 1, iz >> 1) : nullptr;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (const RegionTape* t = slots_[index].load(std::memory_order_acquire)) return t;
        // A parent that kept little leaves little to prune: its tape serves
        // (valid here: the parent holds this cell), at no build cost.
        if (parent && parent->tape.size() <= kShortTape) {
            ++cells_;
            slots_[index].store(parent, std::memory_order_release);
            return parent;
        }
        if (!capped_ || level == 0) {
            auto t = std::make_unique<RegionTape>();
            Float3 lo, hi;
            cellBox(level, ix, iy, iz, lo, hi);
            std::vector<TapeInstr> distTape;
            compilePrunedTapes(prog_, lo, hi, t->tape, distTape, parent ? &parent->kept : nullptr, &t->kept);
            // The map tape run without ids computes the distance-only tape's
            // very operations (the interpreter drops the id selects): one tape
            // serves both, at half the memory.
            t->mapCode = t->tape.data();
            t->distCode = t->mapCode;
            t->level = level;
            // Neighbouring cells often keep the same children: one copy of
            // each distinct tape (less memory, and more of it in cache).
            const uint64_t h = hashOf(*t);
            for (auto [it, end] = byHash_.equal_range(h); it != end; ++it) {
                const RegionTape* same = it->second;
                if (same->tape.size() == t->tape.size() && same->kept == t->kept &&
                    std::memcmp(same->tape.data(), t->tape.data(), t->tape.size() * sizeof(TapeInstr)) == 0) {
                    ++cells_;
                    slots_[index].store(same, std::memory_order_release);
                    return same;
                }
            }
            ++cells_;
            byHash_.emplace(h, t.get());
            instructions_ += t->tape.size();
            if (instructions_ > maxInstructions_) capped_ = true;
            const RegionTape* r = t.get();
            built_.push_back(std::move(t));
            slots_[index].store(r, std::memory_order_release);
            return r;
        }
    }
    // Past the cap: the parent cell's tape (valid here too: the parent holds
    // this cell), kept in this cell's slot so the next look-up takes no lock.
    slots_[index].store(parent, std::memory_order_release);
    return parent;
}

RegionTapeStats RegionTapes::stats() const {
    std::lock_guard<std::mutex> lock(mutex_);
    RegionTapeStats s;
    s.cells = cells_;
    s.distinct = built_.size();
    s.instructions = instructions_;
    s.fullLength = prog_.tape.size();
    if (outer_) {
        const RegionTapeStats o = outer_->stats();
        s.cells += o.cells;
        s.distinct += o.distinct;
        s.instructions += o.instructions;
        s.outerCells = o.cells;
    }
    return s;
}

}  // namespace sdfmarch::detail
