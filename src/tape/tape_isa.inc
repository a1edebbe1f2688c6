// Included by each per-ISA unit (tape_sse4.cpp, ...): the tape scene's packet
// kernels and its field sampler, compiled with that unit's target flags.
#include "sdfmarch/detail/packet/packet_renderer.hpp"
#include "tape/tape_interpreter.hpp"

SDFMARCH_INSTANTIATE_PACKET(sdfmarch::detail::TapeScene)

SDFMARCH_KERNEL_BEGIN
using detail::SceneProgram;
using detail::TapeScene;

namespace {
using B = xsimd::batch<float, SDFMARCH_ARCH>;
constexpr std::size_t W = B::size;

// Loads lanes i.. of a (the last packet padded with its first point).
B loadPadded(const float* a, std::size_t i, std::size_t n) {
    alignas(64) float v[W];
    for (std::size_t l = 0; l < W; ++l) v[l] = a[i + l < n ? i + l : i];
    return B::load_aligned(v);
}
void storePartial(const B& b, float* out, std::size_t i, std::size_t n) {
    alignas(64) float v[W];
    b.store_aligned(v);
    for (std::size_t l = 0; l < W && i + l < n; ++l) out[i + l] = v[l];
}
}  // namespace

void tapeSample(const SceneProgram& prog, const float* x, const float* y, const float* z, std::size_t n,
                             float* d, float* id, float* dist, bool pruned, bool jit) {
    TapeScene scene(prog, pruned);
    if (jit) scene.useJit(detail::jitTargetOfLanes(W));
    for (std::size_t i = 0; i < n; i += W) {
        const Vec3<B> p(loadPadded(x, i, n), loadPadded(y, i, n), loadPadded(z, i, n));
        const Dist<B> r = scene.map(p);
        storePartial(r.d, d, i, n);
        storePartial(r.id, id, i, n);
        if (dist) storePartial(scene.dist(p), dist, i, n);
    }
}

void tapeAlbedo(const SceneProgram& prog, const float* x, const float* y, const float* z, const float* id,
                             std::size_t n, float* rgb) {
    const TapeScene scene(prog);
    for (std::size_t i = 0; i < n; i += W) {
        const Vec3<B> p(loadPadded(x, i, n), loadPadded(y, i, n), loadPadded(z, i, n));
        const Vec3<B> a = scene.albedoAt(p, loadPadded(id, i, n));
        alignas(64) float v[3][W];
        a.x.store_aligned(v[0]);
        a.y.store_aligned(v[1]);
        a.z.store_aligned(v[2]);
        for (std::size_t l = 0; l < W && i + l < n; ++l)
            for (int c = 0; c < 3; ++c) rgb[(i + l) * 3 + c] = v[c][l];
    }
}

SDFMARCH_KERNEL_END
