#pragma once
// The bound tree: a bounding-volume hierarchy over a loaded scene's units
// (the children of its nested sharp unions), for lower bounds of the field
// over boxes that cost what lies near the box, not what the box's cell keeps
// (docs/bounds.md, "The bound tree"). Each unit has its own distance tape
// (run on intervals where the box is near) and a floor: at every float point
// p, its value is at least
//     factor * dist(p, box) - slack - margin(p)
// where box holds the balls around its primitives (PrimBall), slack adds up
// what its smooth combinations and rounded or onion shells may dig below
// them, and margin covers the lanes' roundings. A node's floor is its units'
// worst case, so one test dismisses every unit below it.
// Plain data: the kernels read it, the base unit builds it. The arithmetic
// (bound_floor.inc) is included into each unit's own namespace, so that no
// ISA's copy of it serves another.
#include <cstdint>
#include <vector>

#include "scene_file/program.hpp"

namespace sdfmarch::detail {

// A primitive's ball (primBall, bound_floor.inc): its radius, the factor and
// whether it holds only outside.
struct PrimBall {
    float radius, factor;
    bool outsideOnly;
};

// What a floor needs: the box of the balls, and the terms of the formula
// above (for a node, its units' worst: the least factor, the largest rest).
struct BoundFloor {
    float lo[3], hi[3];
    float factor;  // at most 1 (ellipsoids: rmin / rmax)
    float slack;   // world units below the balls' distance the value may reach
    float amp;     // how much the lanes' roundings grow with the distance (ellipsoids: rmax / rmin)
    float size;    // the margin's fixed part: the box's diagonal, the transforms' pivots, the slack
    float ops;     // 1 + the combinations and modifiers it holds, for the margin
};

struct BoundTree {
    struct Unit {
        BoundFloor f;
        uint32_t code;  // offset into `code` of its distance tape (ending in OpEnd)
    };
    struct Node {
        BoundFloor f;
        int32_t first, count;  // a leaf: units[first, first + count); else count = -1, children first and `second`
        int32_t second;
    };
    std::vector<TapeInstr> code;
    std::vector<Unit> units;    // the units with a floor, in the leaves' order
    std::vector<uint32_t> always;  // code offsets of the units with none (an infinite plane, a repetition): always run
    std::size_t alwaysLength = 0;  // their instructions
    // Past this many instructions run for every box, the tree is not used:
    // the box's cell tape prunes those units, the tree would run them all.
    static constexpr std::size_t kMaxAlways = 64;
    std::vector<Node> nodes;    // nodes[0] the root (none when no unit has a floor)
    std::size_t bytes() const {
        return code.capacity() * sizeof(TapeInstr) + units.capacity() * sizeof(Unit) + always.capacity() * 4 +
               nodes.capacity() * sizeof(Node);
    }
};

// The tree of a program whose tapes are compiled (tape_compiler.cpp).
BoundTree buildBoundTree(const SceneProgram& prog);

// For tests: added to every unit's slack when a tree is built (tape_compiler.cpp;
// below 0 is unsound: the floors rise above the field).
extern float boundTreeSlackShift;

// For tests (tape_bounds.cpp, the base unit's code): the bound the shadow
// exit takes over [lo, hi] from the loaded scene's bound tree
// (TapeScene::boundBelow), or from its full tape when it has no pruned tapes.
float boundTreeBelow(const SceneProgram& prog, const Float3& lo, const Float3& hi, float giveUp, float enough);

}  // namespace sdfmarch::detail
