#pragma once
// Bounds of a scene's distance over an axis-aligned box: the scene's own
// dist(p) (or map(p).d) evaluated with the Interval lane type (interval.hpp),
// so every scene, built-in or embedded, has them with no extra code.
#include "sdfmarch/interval.hpp"
#include "sdfmarch/sdf.hpp"

SDFMARCH_KERNEL_BEGIN

// The box [lo, hi] (per axis, lo <= hi) as a point of intervals.
inline Vec3<Interval> boxPoint(const Float3& lo, const Float3& hi) {
    return {Interval(lo.x, hi.x), Interval(lo.y, hi.y), Interval(lo.z, hi.z)};
}

// [lower, upper] bound of the distance the renderer's lanes compute at any
// point of the box [lo, hi] (see interval.hpp for what "bound" covers).
template <class Scene>
inline Interval fieldBounds(const Scene& scene, const Float3& lo, const Float3& hi) {
    return fieldDistance(scene, boxPoint(lo, hi));
}

SDFMARCH_KERNEL_END
