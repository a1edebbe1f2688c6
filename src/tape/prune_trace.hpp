#pragma once
// What a pruned compile decides, for the tests of the pruning rule
// (tests/test_proofs.cpp): each sharp combination's children with the
// intervals the decision used, and a packet sampler for any tape.
#include <vector>

#include "scene_file/program.hpp"
#include "sdfmarch/types.hpp"

namespace sdfmarch::detail {

// One sharp combination (union, intersection, subtraction) of a pruned compile.
struct PruneFold {
    int node = 0;  // the combination's node index
    NodeKind kind = NodeKind::Union;
    Float3 lo, hi;  // the box the point register holds at the fold, for every point of the region
    // Union: the enclosing unions' bound (their result is at most this
    // everywhere in the box), +inf otherwise; `enclosing` the fold it came from (-1: none).
    float outer = 0;
    int enclosing = -1;
    struct Child {
        int node = 0;
        bool examined = false;  // false: left out by the region holding this one, unexamined
        bool kept = false;
        TapeRange range{0, 0};  // the child's value over the box (examined children)
        float upper = 0;        // union: what its one-instruction leaves promise (+inf: nothing)
        std::vector<TapeInstr> code;  // the child's code for the box, ending in OpEnd (empty: nothing kept)
        // Its code unpruned (its value: the pruned code can be larger where
        // the enclosing unions' bound dropped its leaves), ending in OpEnd.
        std::vector<TapeInstr> fullCode;
    };
    std::vector<Child> children;
};

// compilePrunedTapes, also listing every fold's decision (in the order the folds are compiled).
void compilePrunedTapesTraced(const SceneProgram& prog, const Float3& lo, const Float3& hi, std::vector<TapeInstr>& tape,
                              std::vector<TapeInstr>& distTape, std::vector<PruneFold>& trace);

// The distance-only twin of a tape: the same program without the ids.
std::vector<TapeInstr> distanceOnly(const std::vector<TapeInstr>& tape);

// `tape` run at n points on the packets of `isa` (SSE4, AVX2 or AVX512): its
// distance and id, and the distance of its distance-only twin (the ids
// stripped as the compiler strips them). `prog` gives the materials.
void sampleTape(const SceneProgram& prog, const std::vector<TapeInstr>& tape, Isa isa, const float* x, const float* y,
                const float* z, std::size_t n, float* d, float* id, float* dist);

}  // namespace sdfmarch::detail
