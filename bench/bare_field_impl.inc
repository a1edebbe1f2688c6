// The bare-field loop, included by one translation unit per ISA. The
// including file defines BENCH_BARE_FN (the function's name) and, for packet
// ISAs, BENCH_BARE_ARCH (the xsimd architecture its flags allow). Only
// templates over the lane type and kernel code (in the ISA's own inline
// namespace, see config.hpp) are instantiated here.
#include "bare_field.hpp"

#ifdef BENCH_BARE_ARCH
#include <xsimd/xsimd.hpp>
#endif

#include "sdfmarch/scenes.hpp"

namespace sdfmarch_bench {
namespace {

#ifdef BENCH_BARE_ARCH
using Lane = xsimd::batch<float, BENCH_BARE_ARCH>;
constexpr std::size_t kLanes = Lane::size;
inline Lane loadLane(const float* p) { return Lane::load_unaligned(p); }
inline float laneSum(const Lane& v) { return xsimd::hadd(v); }
#else
using Lane = float;
constexpr std::size_t kLanes = 1;
inline Lane loadLane(const float* p) { return *p; }
inline float laneSum(float v) { return v; }
#endif

template <class Scene>
inline Lane sample(const Scene& scene, const float* xs, const float* ys, const float* zs, std::size_t i) {
    sdfmarch::Dist<Lane> h = scene.map(sdfmarch::Vec3<Lane>(loadLane(xs + i), loadLane(ys + i), loadLane(zs + i)));
    return h.d + h.id;  // both halves of map() are used, so neither is dead code
}

template <class Scene>
float run(const Scene& scene, const float* xs, const float* ys, const float* zs, std::size_t n, int passes) {
    n -= n % kLanes;
    // Four independent sums: one accumulator would chain every packet to the
    // previous one's add and cap a cheap field at the add latency.
    Lane a0(0.0f), a1(0.0f), a2(0.0f), a3(0.0f);
    for (int pass = 0; pass < passes; ++pass) {
        std::size_t i = 0;
        for (; i + 4 * kLanes <= n; i += 4 * kLanes) {
            a0 = a0 + sample(scene, xs, ys, zs, i);
            a1 = a1 + sample(scene, xs, ys, zs, i + kLanes);
            a2 = a2 + sample(scene, xs, ys, zs, i + 2 * kLanes);
            a3 = a3 + sample(scene, xs, ys, zs, i + 3 * kLanes);
        }
        for (; i < n; i += kLanes) a0 = a0 + sample(scene, xs, ys, zs, i);
    }
    return laneSum((a0 + a1) + (a2 + a3));
}

}  // namespace

float BENCH_BARE_FN(sdfmarch::SceneId id, const float* x, const float* y, const float* z, std::size_t n, int passes) {
    switch (id) {
        case sdfmarch::SceneId::Hero: return run(sdfmarch::HeroScene{}, x, y, z, n, passes);
        case sdfmarch::SceneId::Grid: return run(sdfmarch::SphereGridScene{}, x, y, z, n, passes);
        case sdfmarch::SceneId::Rings: return run(sdfmarch::RingsScene{}, x, y, z, n, passes);
    }
    return 0.0f;
}

}  // namespace sdfmarch_bench
