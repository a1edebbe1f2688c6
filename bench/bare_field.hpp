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

// The bare march: the contract's primary march step (sample at ro + rd * t,
// hit test, advance, step count, tmax and step limits) on packets whose lanes
// never idle: a lane whose ray is done starts the same ray again at once, at
// no cost. No queue, refill, retire or output: the ceiling of any sphere
// tracer of this scene and ISA, between the bare field and the renderer.
// Rays (n of them, a multiple of 64) start at `ro`, directions (dx, dy, dz);
// every ray lane takes `steps` steps, so the call makes n * steps field samples.
struct MarchParams {
    float ro[3];
    float tmin, tmax, surfEps;
    int maxSteps;
};
float bareMarchScalar(sdfmarch::SceneId id, const MarchParams& m, const float* dx, const float* dy, const float* dz,
                      std::size_t n, int steps);
float bareMarchSse4(sdfmarch::SceneId id, const MarchParams& m, const float* dx, const float* dy, const float* dz,
                    std::size_t n, int steps);
float bareMarchAvx2(sdfmarch::SceneId id, const MarchParams& m, const float* dx, const float* dy, const float* dz,
                    std::size_t n, int steps);
float bareMarchAvx512(sdfmarch::SceneId id, const MarchParams& m, const float* dx, const float* dy, const float* dz,
                      std::size_t n, int steps);

}  // namespace sdfmarch_bench
