#pragma once
// The pruned compile of one octree cell (region_tapes.cpp): compilePrunedTapes
// without the distance-only twin (a cell's map tape run without ids serves as
// its distance tape).
#include <cstdint>
#include <vector>

#include "scene_file/program.hpp"

namespace sdfmarch::detail {

// The map tape for points inside [lo, hi] and the combination children it
// keeps (ascending node indices), from the kept set of a box holding this one
// (null: the whole scene): compilePrunedTapes's tape and kept set. The tape
// is the calling thread's buffer, valid until its next compile.
const std::vector<TapeInstr>& compileCellTape(const SceneProgram& prog, const Float3& lo, const Float3& hi,
                                              const std::vector<int32_t>* parentKept, std::vector<int32_t>& kept);

}  // namespace sdfmarch::detail
