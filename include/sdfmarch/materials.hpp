#pragma once
// Materials as functions of position (docs/renderer.md section 3.4).
#include "sdfmarch/vec3.hpp"

SDFMARCH_KERNEL_BEGIN

template <class T>
inline Vec3<T> checkerAlbedo(const Vec3<T>& p) {
    T c = floor(p.x) + floor(p.z);
    T parity = c - T(2.0f) * floor(c / T(2.0f));
    auto even = parity == T(0.0f);
    return {select(even, T(0.30f), T(0.12f)), select(even, T(0.30f), T(0.12f)), select(even, T(0.30f), T(0.12f))};
}

// Cosine palette a + b*cos(2*pi*(c*s + d)), scaled by 0.35.
template <class T>
inline Vec3<T> paletteAlbedo(const Vec3<T>& p) {
    const float twoPi = 6.28318530717958647692f;
    T s = T(0.6f) * p.y + T(0.25f) * p.x;
    Vec3<T> phase(s, s + T(0.33f), s + T(0.67f));
    Vec3<T> c = vcos(phase * T(twoPi));
    T a(0.5f), b(0.5f), k(0.35f);
    return {k * (a + b * c.x), k * (a + b * c.y), k * (a + b * c.z)};
}

template <class T>
inline Vec3<T> stripesAlbedo(const Vec3<T>& p) {
    auto red = sin(T(14.0f) * (p.x + p.y)) > T(0.0f);
    return {select(red, T(0.40f), T(0.42f)), select(red, T(0.12f), T(0.36f)), select(red, T(0.06f), T(0.22f))};
}

template <class T>
inline Vec3<T> solidAlbedo(const Vec3<T>&, const Float3& c) {
    return Vec3<T>(c);
}

// acc = f() on the lanes of m; f runs only when some lane needs it.
template <class T, class M, class F>
inline void blendWhere(Vec3<T>& acc, const M& m, F&& f) {
    if (any(m)) acc = vselect(m, f(), acc);
}

SDFMARCH_KERNEL_END
