// The bare-field and bare-march loops, included by one translation unit per
// ISA. The including file defines BENCH_BARE_FN and BENCH_MARCH_FN (the
// functions' names) and, for packet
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

// Four packets side by side, as the renderer's stream keeps in flight.
template <class Scene>
float march(const Scene& scene, const MarchParams& m, const float* dx, const float* dy, const float* dz, std::size_t n,
            int steps) {
    using sdfmarch::select;  // the one-lane select (packets find xsimd's by argument-dependent lookup)
    const sdfmarch::Vec3<Lane> ro{Lane(m.ro[0]), Lane(m.ro[1]), Lane(m.ro[2])};
    const Lane tmin(m.tmin), tmax(m.tmax), eps(m.surfEps), maxSteps(float(m.maxSteps)), one(1.0f), zero(0.0f);
    Lane acc(0.0f);
    for (std::size_t base = 0; base + 4 * kLanes <= n; base += 4 * kLanes) {
        sdfmarch::Vec3<Lane> rd[4];
        Lane t[4], count[4], id[4];
        for (int p = 0; p < 4; ++p) {
            const std::size_t i = base + std::size_t(p) * kLanes;
            rd[p] = sdfmarch::Vec3<Lane>(loadLane(dx + i), loadLane(dy + i), loadLane(dz + i));
            t[p] = tmin;
            count[p] = id[p] = zero;
        }
        for (int s = 0; s < steps; ++s)
            for (int p = 0; p < 4; ++p) {
                const sdfmarch::Dist<Lane> h = scene.map(ro + rd[p] * t[p]);
                count[p] = count[p] + one;
                const auto hit = h.d < eps * t[p];
                const Lane next = t[p] + h.d;
                id[p] = select(hit, h.id, id[p]);
                const auto done = hit || (next > tmax) || (count[p] >= maxSteps);
                t[p] = select(done, tmin, next);
                count[p] = select(done, zero, count[p]);
            }
        for (int p = 0; p < 4; ++p) acc = acc + t[p] + id[p];
    }
    return laneSum(acc);
}

}  // namespace

float BENCH_MARCH_FN(sdfmarch::SceneId id, const MarchParams& m, const float* dx, const float* dy, const float* dz,
                     std::size_t n, int steps) {
    return sdfmarch::withBuiltinScene(id, [&](const auto& scene) { return march(scene, m, dx, dy, dz, n, steps); });
}

float BENCH_BARE_FN(sdfmarch::SceneId id, const float* x, const float* y, const float* z, std::size_t n, int passes) {
    return sdfmarch::withBuiltinScene(id, [&](const auto& scene) { return run(scene, x, y, z, n, passes); });
}

}  // namespace sdfmarch_bench
