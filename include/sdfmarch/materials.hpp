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

// The same materials with their parameters (docs/sdf-vocabulary.md). With the
// fixed versions' parameters each gives the fixed version's bits: the
// arithmetic is written in the same order.

// Checker on the xz plane with cells 1/scale wide: a where
// floor(x*scale) + floor(z*scale) is even, else b. Fixed: a = 0.30, b = 0.12 (grey), scale = 1.
template <class T>
SDFMARCH_INLINE Vec3<T> checkerAlbedo(const Vec3<T>& p, const Float3& a, const Float3& b, float scale) {
    const T c = floor(p.x * T(scale)) + floor(p.z * T(scale));
    const T parity = c - T(2.0f) * floor(c / T(2.0f));
    const auto even = parity == T(0.0f);
    return {select(even, T(a.x), T(b.x)), select(even, T(a.y), T(b.y)), select(even, T(a.z), T(b.z))};
}

// Stripes across dir: a where sin(freq * dot(p, dir)) > 0, else b.
// Fixed: a = (0.40, 0.12, 0.06), b = (0.42, 0.36, 0.22), freq = 14, dir = (1, 1, 0).
template <class T>
SDFMARCH_INLINE Vec3<T> stripesAlbedo(const Vec3<T>& p, const Float3& a, const Float3& b, float freq, const Float3& dir) {
    const auto onA = sin(T(freq) * dot(p, Vec3<T>(dir))) > T(0.0f);
    return {select(onA, T(a.x), T(b.x)), select(onA, T(a.y), T(b.y)), select(onA, T(a.z), T(b.z))};
}

// Cosine palette gain * (a + b * cos(2*pi*(c*s + d))) per channel, s = dot(p, dir).
// Fixed: a = b = (0.5, 0.5, 0.5), c = (1, 1, 1), d = (0, 0.33, 0.67), dir = (0.25, 0.6, 0), gain = 0.35.
template <class T>
SDFMARCH_INLINE Vec3<T> paletteAlbedo(const Vec3<T>& p, const Float3& a, const Float3& b, const Float3& c,
                                      const Float3& d, const Float3& dir, float gain) {
    const float twoPi = 6.28318530717958647692f;
    const T s = dot(p, Vec3<T>(dir));
    const Vec3<T> phase(T(c.x) * s + T(d.x), T(c.y) * s + T(d.y), T(c.z) * s + T(d.z));
    const Vec3<T> w = vcos(phase * T(twoPi));
    const T g(gain);
    return {g * (T(a.x) + T(b.x) * w.x), g * (T(a.y) + T(b.y) * w.y), g * (T(a.z) + T(b.z) * w.z)};
}

// acc = f() on the lanes of m; f runs only when some lane needs it.
template <class T, class M, class F>
inline void blendWhere(Vec3<T>& acc, const M& m, F&& f) {
    if (any(m)) acc = vselect(m, f(), acc);
}

SDFMARCH_KERNEL_END
