#pragma once
// The bare field: a scene's map evaluated on precomputed points in a tight
// loop, with no marching, masks or shading around it. It is the ceiling a
// renderer of that scene can reach on one core with one ISA.
#include <cstddef>

#include "sdfmarch/builtin.hpp"

namespace sdfmarch_bench {

// Evaluates map() at the n points (x[i], y[i], z[i]), `passes` times over, and
// returns a sum of the results so the work cannot be optimised away. n must
// be a multiple of 16 so every ISA evaluates full packets only.
//
// Each function lives in its own translation unit built with its ISA's flags.
// The names differ, and the arguments are plain pointers, so that no
// ISA-specific copy of a shared inline function (std::vector::size, say, in
// an unoptimised build) can be picked by the linker for another ISA's code.
float bareFieldScalar(sdfmarch::SceneId id, const float* x, const float* y, const float* z, std::size_t n, int passes);
float bareFieldSse4(sdfmarch::SceneId id, const float* x, const float* y, const float* z, std::size_t n, int passes);
float bareFieldAvx2(sdfmarch::SceneId id, const float* x, const float* y, const float* z, std::size_t n, int passes);
float bareFieldAvx512(sdfmarch::SceneId id, const float* x, const float* y, const float* z, std::size_t n, int passes);

}  // namespace sdfmarch_bench
