#pragma once
// Signed distance vocabulary (docs/renderer.md section 2), one template for every lane type.
#include "sdfmarch/vec3.hpp"

SDFMARCH_KERNEL_BEGIN

// A field sample: distance to the nearest object and that object's material id
// (ids are small whole numbers carried as floats, so they blend with select).
template <class T>
struct Dist {
    T d;
    T id;
};

// Union: the nearer object wins; on a tie the first argument (give it the lower id) wins.
template <class T>
inline Dist<T> opU(const Dist<T>& a, const Dist<T>& b) {
    auto nearer = b.d < a.d;
    return {select(nearer, b.d, a.d), select(nearer, b.id, a.id)};
}

// The distance alone, where no material is needed (normals, shadows, AO): a
// scene's dist(p) when it has one (it must equal map(p).d), else map(p).d.
template <class Scene, class T, class = void>
struct HasDist : std::false_type {};
template <class Scene, class T>
struct HasDist<Scene, T, std::void_t<decltype(std::declval<const Scene&>().dist(std::declval<const Vec3<T>&>()))>>
    : std::true_type {};
template <class Scene, class T>
SDFMARCH_INLINE T fieldDistance(const Scene& scene, const Vec3<T>& p) {
    if constexpr (HasDist<Scene, T>::value) return scene.dist(p);
    else return scene.map(p).d;
}

template <class T> inline T sdSphere(const Vec3<T>& p, float r) { return length(p) - T(r); }
template <class T> inline T sdPlaneY(const Vec3<T>& p) { return p.y; }

template <class T>
inline T sdRoundBox(const Vec3<T>& p, const Float3& b, float rr) {
    Vec3<T> q = vabs(p) - Vec3<T>(b) + Vec3<T>(Float3{rr, rr, rr});
    return length(vmax(q, T(0.0f))) + min(max(q.x, max(q.y, q.z)), T(0.0f)) - T(rr);
}

template <class T>
inline T sdTorusY(const Vec3<T>& p, float R, float rr) {
    T qx = sqrt(p.x * p.x + p.z * p.z) - T(R);
    return sqrt(qx * qx + p.y * p.y) - T(rr);
}

template <class T>
inline T sdCapsule(const Vec3<T>& p, const Float3& a, const Float3& b, float rr) {
    Vec3<T> pa = p - Vec3<T>(a);
    Vec3<T> ba(Float3{b.x - a.x, b.y - a.y, b.z - a.z});
    T h = clamp01(dot(pa, ba) / dot(ba, ba));
    return length(pa - ba * h) - T(rr);
}

// Polynomial smooth minimum: never above min(a, b), at most k/4 below it.
template <class T>
inline T smin(const T& a, const T& b, float k) {
    T h = clamp01(T(0.5f) + T(0.5f) * (b - a) / T(k));
    return mix(b, a, h) - T(k) * h * (T(1.0f) - h);
}

// Domain repetition: the cell-local coordinate of p for cells of size c centred on multiples of c.
template <class T>
inline T opRep(const T& p, float c) {
    return p - T(c) * floor(p / T(c) + T(0.5f));
}

SDFMARCH_KERNEL_END
