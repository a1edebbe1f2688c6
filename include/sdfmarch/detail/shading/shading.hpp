#pragma once
// Per-point formulas shared by the scalar oracle and the packet renderer:
// camera rays, normals, ambient occlusion and shading. No control flow that
// depends on the lanes lives here; marching loops are each backend's own.
#include "sdfmarch/detail/frame_context.hpp"
#include "sdfmarch/sdf.hpp"

SDFMARCH_KERNEL_BEGIN

// Screen coordinates of pixel (x, y) at sub-pixel offset (ox, oy) (docs/renderer.md section 1).
template <class T>
SDFMARCH_INLINE void screenUV(const T& x, const T& y, float ox, float oy, int W, int H, T& u, T& v) {
    const T fw = T(float(W)), fh = T(float(H));
    u = (T(2.0f) * (x + T(ox)) - fw) / fh;
    v = (fh - T(2.0f) * (y + T(oy))) / fh;
}

// rd = normalize(u*right + v*up + fl*forward).
template <class T>
SDFMARCH_INLINE Vec3<T> camRay(const CameraBasis& cb, const T& u, const T& v) {
    return normalize(Vec3<T>(cb.right) * u + Vec3<T>(cb.up) * v + Vec3<T>(cb.forward) * T(cb.fl));
}

// Interleaved gradient noise on integer pixel coordinates (for the start dither).
template <class T>
SDFMARCH_INLINE T ign(const T& x, const T& y) {
    return fract(T(52.9829189f) * fract(T(0.06711056f) * x + T(0.00583715f) * y));
}

template <class T>
SDFMARCH_INLINE Vec3<T> normalizeOrUp(const Vec3<T>& n) {
    T l2 = dot(n, n);
    auto zero = l2 == T(0.0f);
    T inv = T(1.0f) / sqrt(select(zero, T(1.0f), l2));
    return {select(zero, T(0.0f), n.x * inv), select(zero, T(1.0f), n.y * inv), select(zero, T(0.0f), n.z * inv)};
}

// The hit stages' field samples as f(q, s): s is a path length with |s - s'|
// at least the distance between the samples q and q' of one hit's normal and
// AO (a packet's part gate reads it, docs/bounds.md); SceneField ignores it.
template <class Scene>
struct SceneField {
    const Scene& scene;
    template <class T>
    SDFMARCH_INLINE T operator()(const Vec3<T>& q, float) const {
        return fieldDistance(scene, q);
    }
};

// Tetrahedron normal: 4 field samples (2.83 e apart).
template <class Field, class T>
SDFMARCH_INLINE Vec3<T> calcNormalOf(Field&& f, const Vec3<T>& p, float normalEps) {
    const float e = 0.5773f * normalEps;
    T d0 = f(p + Vec3<T>(Float3{e, -e, -e}), 0.0f);
    T d1 = f(p + Vec3<T>(Float3{-e, -e, e}), 3.0f * e);
    T d2 = f(p + Vec3<T>(Float3{-e, e, -e}), 6.0f * e);
    T d3 = f(p + Vec3<T>(Float3{e, e, e}), 9.0f * e);
    Vec3<T> n(d0 - d1 - d2 + d3, -d0 - d1 + d2 + d3, -d0 + d1 - d2 + d3);
    return normalizeOrUp(n);
}
template <class Scene, class T>
SDFMARCH_INLINE Vec3<T> calcNormal(const Scene& scene, const Vec3<T>& p, float normalEps) {
    return calcNormalOf(SceneField<Scene>{scene}, p, normalEps);
}

// Central differences: 6 field samples (at most 2 h apart).
template <class Field, class T>
SDFMARCH_INLINE Vec3<T> calcNormalCentralOf(Field&& f, const Vec3<T>& p, float h) {
    const T xp = f(p + Vec3<T>(Float3{h, 0, 0}), 0.0f), xm = f(p - Vec3<T>(Float3{h, 0, 0}), 2.0f * h);
    const T yp = f(p + Vec3<T>(Float3{0, h, 0}), 4.0f * h), ym = f(p - Vec3<T>(Float3{0, h, 0}), 6.0f * h);
    const T zp = f(p + Vec3<T>(Float3{0, 0, h}), 8.0f * h), zm = f(p - Vec3<T>(Float3{0, 0, h}), 10.0f * h);
    return normalizeOrUp(Vec3<T>(xp - xm, yp - ym, zp - zm));
}
template <class Scene, class T>
SDFMARCH_INLINE Vec3<T> calcNormalCentral(const Scene& scene, const Vec3<T>& p, float h) {
    return calcNormalCentralOf(SceneField<Scene>{scene}, p, h);
}

inline int normalSamples(const detail::FrameContext& ctx) { return ctx.s.normals == NormalMethod::Central ? 6 : 4; }

template <class Field, class T>
SDFMARCH_INLINE Vec3<T> surfaceNormalOf(Field&& f, const detail::FrameContext& ctx, const Vec3<T>& p) {
    return ctx.s.normals == NormalMethod::Central ? calcNormalCentralOf(f, p, ctx.s.normalEps)
                                                  : calcNormalOf(f, p, ctx.s.normalEps);
}
template <class Scene, class T>
SDFMARCH_INLINE Vec3<T> surfaceNormal(const Scene& scene, const detail::FrameContext& ctx, const Vec3<T>& p) {
    return surfaceNormalOf(SceneField<Scene>{scene}, ctx, p);
}

// Ambient occlusion: the shortfall of the field against the distance walked
// along the normal, over aoSamples steps (docs/renderer.md section 7). Its
// path lengths start at s0, past the normal's samples (12 normalEps covers both methods).
template <class Field, class T>
SDFMARCH_INLINE T calcAOOf(Field&& f, const detail::FrameContext& ctx, const Vec3<T>& p, const Vec3<T>& n) {
    const float s0 = 12.0f * ctx.s.normalEps;
    T occ(0.0f);
    float sca = 1.0f;
    for (int i = 0; i < ctx.s.aoSamples; ++i) {
        float h = ctx.s.aoStart + ctx.aoStep * float(i);
        occ += (T(h) - f(p + n * T(h), s0 + h)) * T(sca);
        sca *= ctx.s.aoFalloff;
    }
    return clamp01(T(1.0f) - T(ctx.s.aoStrength) * occ);
}
template <class Scene, class T>
SDFMARCH_INLINE T calcAO(const Scene& scene, const detail::FrameContext& ctx, const Vec3<T>& p, const Vec3<T>& n) {
    return calcAOOf(SceneField<Scene>{scene}, ctx, p, n);
}

// Lighting of a hit (docs/renderer.md section 8.2), before fog and gamma. `alb` is the albedo in use.
template <class T>
SDFMARCH_INLINE Vec3<T> shadeHit(const detail::FrameContext& ctx, const Vec3<T>& n, const Vec3<T>& rd, const Vec3<T>& alb,
                        const T& sha, const T& ao) {
    const Stages& st = ctx.s.stages;
    Vec3<T> lig(ctx.lig);
    if (!st.lit()) return alb * (sha * ao);
    T dif = clamp01(dot(n, lig));
    Vec3<T> lin;
    if (st.diffuse)
        lin = Vec3<T>(ctx.s.sunCol) * (T(ctx.s.sunStrength) * dif * sha) +
              Vec3<T>(ctx.s.skyCol) * (T(ctx.s.skyStrength) * (T(0.5f) + T(0.5f) * n.y) * ao);
    Vec3<T> col = alb * lin;
    if (st.specular) {
        Vec3<T> hal = normalize(lig - rd);
        T spe = powPositive(clamp01(dot(n, hal)), T(ctx.s.specPower));
        col += Vec3<T>(ctx.s.sunCol) * (T(ctx.s.specStrength) * spe * dif * sha);
    }
    return col;
}

template <class T>
SDFMARCH_INLINE Vec3<T> applyFog(const detail::FrameContext& ctx, const Vec3<T>& col, const T& t) {
    if (!ctx.s.stages.fog) return col;
    return vmix(col, Vec3<T>(ctx.s.fogCol), T(1.0f) - exp(T(-ctx.s.fogDensity) * t * t * t));
}

template <class T>
SDFMARCH_INLINE Vec3<T> shadeMiss(const detail::FrameContext& ctx, const Vec3<T>& rd) {
    if (!ctx.s.stages.lit()) return Vec3<T>();
    return Vec3<T>(ctx.s.bgCol) - Vec3<T>(Float3{1, 1, 1}) * (T(ctx.s.bgFade) * max(rd.y, T(0.0f)));
}

template <class T>
SDFMARCH_INLINE Vec3<T> applyGamma(const detail::FrameContext& ctx, const Vec3<T>& col) {
    if (!ctx.s.stages.gamma) return col;
    return vpowPositive(vmax(col, T(0.0f)), T(1.0f / ctx.s.gammaValue));
}

// The steps view's fixed colour ramp: x = clamp(steps / stepsRampMax, 0, 1)
// through black, deep blue, magenta, orange and white at x = 0, .25, .5, .75, 1.
template <class T>
SDFMARCH_INLINE Vec3<T> stepsRamp(const detail::FrameContext& ctx, const T& steps) {
    static const Float3 stops[5] = {{0, 0, 0}, {0.10f, 0.10f, 0.60f}, {0.80f, 0.10f, 0.50f}, {1.00f, 0.60f, 0.00f}, {1, 1, 1}};
    T x = clamp01(steps / T(float(ctx.s.stepsRampMax))) * T(4.0f);
    Vec3<T> col(stops[0]);
    for (int i = 0; i < 4; ++i) {
        T f = clamp01(x - T(float(i)));
        col = vmix(col, Vec3<T>(stops[i + 1]), f);
    }
    return col;
}

SDFMARCH_KERNEL_END
