#pragma once
// Signed distance vocabulary (docs/renderer.md section 2; the whole list: docs/sdf-vocabulary.md),
// one template for every lane type.
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>

#include <emmintrin.h>  // SSE2, every x86-64 unit: opTransform on intervals

#include "sdfmarch/interval.hpp"
#include "sdfmarch/transform.hpp"
#include "sdfmarch/vec3.hpp"

SDFMARCH_KERNEL_BEGIN

// A field sample: distance to the nearest object and that object's material id
// (ids are small whole numbers carried as floats, so they blend with select).
template <class T>
struct Dist {
    T d;
    T id;
};

// In the portable units (the scalar oracle's) the primitives and operators are
// forced inline: GCC's default limits leave some out of line once a scene's
// one-lane type is ScalarLane, 14% more instructions a hero frame (callgrind).
// The per-ISA units, built with raised limits, inline them all already and
// keep plain inline, so their code is unchanged.
#if defined(__AVX512BW__) || (defined(__AVX2__) && defined(__FMA__)) || defined(__SSE4_2__)
#define SDFMARCH_SDF_INLINE inline
#else
#define SDFMARCH_SDF_INLINE SDFMARCH_INLINE
#endif

// Union: the nearer object wins; on a tie the first argument (give it the lower id) wins.
template <class T>
SDFMARCH_SDF_INLINE Dist<T> opU(const Dist<T>& a, const Dist<T>& b) {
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
// Skippable parts (docs/bounds.md "Skipped parts"). A scene may declare
//   static constexpr int skippableParts = N;
//   template <class T, class Gate> Dist<T> mapGated(const Vec3<T>& p, Gate& gate) const;
// where each of its N parts enters the union as gate(i, soFar, [&] { return part_i(p); }),
// soFar being the union of what came before it, and write map as mapGated
// with EveryPart, which evaluates every part (the scalar renderer, bounds, and
// packets with the setting off); the built-in scenes write dist the same way
// (a distGated). A part must be an exact distance or a bound (1-Lipschitz: it
// changes no faster than the point moves), so that the packet march's gate
// may skip it (give +inf) where that proves it is farther than the union's
// result on every lane.
struct EveryPart {
    template <class T, class Part>
    SDFMARCH_SDF_INLINE T operator()(int, const T&, Part&& part) const {
        return part();
    }
};
template <class Scene, class = void>
struct SkippablePartsOf : std::integral_constant<int, 0> {};
template <class Scene>
struct SkippablePartsOf<Scene, std::void_t<decltype(Scene::skippableParts)>>
    : std::integral_constant<int, Scene::skippableParts> {};

// Which field a scene object is, for caches of bounds that outlive a frame
// (the shadow exit's cells, docs/bounds.md): a scene may give
//   uint64_t fieldKey() const;  // equal keys (of one scene type): the same field; 0: no promise
// A scene without one gets 0, and its bounds are worked out again every
// frame (even a type with no data members may read state elsewhere, an
// animation's clock say). The built-in scenes give 1; scene files their load's serial.
template <class Scene, class = void>
struct HasFieldKey : std::false_type {};
template <class Scene>
struct HasFieldKey<Scene, std::void_t<decltype(std::declval<const Scene&>().fieldKey())>> : std::true_type {};
template <class Scene>
SDFMARCH_INLINE uint64_t fieldKeyOf(const Scene& scene) {
    if constexpr (HasFieldKey<Scene>::value) return uint64_t(scene.fieldKey());
    else return 0;
}

// The lane type a scene is called with: ScalarLane for the scalar renderer's
// float (see scalar_lane.hpp), the batch itself for packets.
template <class T>
struct SceneLaneOf {
    using type = T;
};
template <>
struct SceneLaneOf<float> {
    using type = ScalarLane;
};
template <class T>
using SceneLane = typename SceneLaneOf<T>::type;

// A scene whose packets run code picked by the region their points span
// says so with `bool picksCodeByRegion() const` (true when it does, for the
// settings it was made with): the packet kernels then hand it the live
// lanes' points only (PacketKernel::liveLanePoints). The loaded scene's
// pruned tapes do; a compiled scene's code is the same everywhere.
template <class Scene, class = void>
struct PicksCodeByRegion : std::false_type {};
template <class Scene>
struct PicksCodeByRegion<Scene, std::void_t<decltype(std::declval<const Scene&>().picksCodeByRegion())>>
    : std::true_type {};

template <class Scene, class T>
SDFMARCH_INLINE T fieldDistance(const Scene& scene, const Vec3<T>& p) {
    if constexpr (std::is_same<T, float>::value) {
        const Vec3<ScalarLane> q(p.x, p.y, p.z);
        if constexpr (HasDist<Scene, ScalarLane>::value) return scene.dist(q).v;
        else return scene.map(q).d.v;
    } else if constexpr (HasDist<Scene, T>::value) {
        return scene.dist(p);
    } else {
        return scene.map(p).d;
    }
}

// The distance alone through a gate (skippable parts): the scene's distGated
// when it has one, else mapGated(p, gate).d (a scene of its own may give mapGated alone).
template <class Scene, class T, class Gate, class = void>
struct HasDistGated : std::false_type {};
template <class Scene, class T, class Gate>
struct HasDistGated<Scene, T, Gate,
                    std::void_t<decltype(std::declval<const Scene&>().distGated(std::declval<const Vec3<T>&>(),
                                                                                std::declval<Gate&>()))>>
    : std::true_type {};
template <class Scene, class T, class Gate>
SDFMARCH_INLINE T gatedDistance(const Scene& scene, const Vec3<T>& p, Gate& gate) {
    if constexpr (HasDistGated<Scene, T, Gate>::value) return scene.distGated(p, gate);
    else return scene.mapGated(p, gate).d;
}

// scene.map(p) and scene.albedoAt(p, id), the scalar renderer's float through ScalarLane.
template <class Scene, class T>
SDFMARCH_INLINE Dist<T> sceneMap(const Scene& scene, const Vec3<T>& p) {
    if constexpr (std::is_same<T, float>::value) {
        const Dist<ScalarLane> h = scene.map(Vec3<ScalarLane>(p.x, p.y, p.z));
        return {h.d.v, h.id.v};
    } else {
        return scene.map(p);
    }
}
template <class Scene, class T>
SDFMARCH_INLINE Vec3<T> sceneAlbedo(const Scene& scene, const Vec3<T>& p, const T& id) {
    if constexpr (std::is_same<T, float>::value) {
        const Vec3<ScalarLane> a = scene.albedoAt(Vec3<ScalarLane>(p.x, p.y, p.z), ScalarLane(id));
        return {a.x.v, a.y.v, a.z.v};
    } else {
        return scene.albedoAt(p, id);
    }
}

template <class T> SDFMARCH_SDF_INLINE T sdSphere(const Vec3<T>& p, float r) { return length(p) - T(r); }
template <class T> SDFMARCH_SDF_INLINE T sdPlaneY(const Vec3<T>& p) { return p.y; }

template <class T>
SDFMARCH_SDF_INLINE T sdRoundBox(const Vec3<T>& p, const Float3& b, float rr) {
    Vec3<T> q = vabs(p) - Vec3<T>(b) + Vec3<T>(Float3{rr, rr, rr});
    return length(vmax(q, T(0.0f))) + min(max(q.x, max(q.y, q.z)), T(0.0f)) - T(rr);
}

template <class T>
SDFMARCH_SDF_INLINE T sdTorusY(const Vec3<T>& p, float R, float rr) {
    T qx = sqrt(p.x * p.x + p.z * p.z) - T(R);
    return sqrt(qx * qx + p.y * p.y) - T(rr);
}

template <class T>
SDFMARCH_SDF_INLINE T sdCapsule(const Vec3<T>& p, const Float3& a, const Float3& b, float rr) {
    Vec3<T> pa = p - Vec3<T>(a);
    Vec3<T> ba(Float3{b.x - a.x, b.y - a.y, b.z - a.z});
    T h = clamp01(dot(pa, ba) / dot(ba, ba));
    return length(pa - ba * h) - T(rr);
}

// Polynomial smooth minimum: never above min(a, b), at most k/4 below it.
template <class T>
SDFMARCH_SDF_INLINE T smin(const T& a, const T& b, float k) {
    T h = clamp01(T(0.5f) + T(0.5f) * (b - a) / T(k));
    if constexpr (std::is_same<T, Interval>::value)  // bounds (interval.hpp): also what the formula forgets
        return intersect(mix(b, a, h) - T(k) * h * (T(1.0f) - h), sminBound(a, b, k));
    return mix(b, a, h) - T(k) * h * (T(1.0f) - h);
}

// Domain repetition: the cell-local coordinate of p for cells of size c centred on multiples of c.
template <class T>
SDFMARCH_SDF_INLINE T opRep(const T& p, float c) {
    return p - T(c) * floor(p / T(c) + T(0.5f));
}

// ---------------------------------------------------------------------------
// The rest of the vocabulary (docs/sdf-vocabulary.md lists every function with
// its parameters and whether it is exact or a bound). Primitives are centred at
// the origin with Y up; parameters are plain floats, broadcast to the lanes.
// Lane-dependent choices are selects, never branches.

// Box of half size b (exact).
template <class T>
SDFMARCH_INLINE T sdBox(const Vec3<T>& p, const Float3& b) {
    Vec3<T> q = vabs(p) - Vec3<T>(b);
    return length(vmax(q, T(0.0f))) + min(max(q.x, max(q.y, q.z)), T(0.0f));
}

// The twelve edges of a box of half size b, as square bars 2*e thick flush
// with the box's faces (e is the bars' half thickness). Exact outside; inside
// a bar it is the depth in the deepest of the three bar families (a bound
// where bars overlap at the corners).
template <class T>
SDFMARCH_INLINE T sdBoxFrame(const Vec3<T>& p0, const Float3& b, float e) {
    const Vec3<T> p = vabs(p0) - Vec3<T>(b);
    const T E(e);
    const Vec3<T> q(abs(p.x + E) - E, abs(p.y + E) - E, abs(p.z + E) - E);
    const T zero(0.0f);
    const T dx = length(vmax(Vec3<T>(p.x, q.y, q.z), zero)) + min(max(p.x, max(q.y, q.z)), zero);
    const T dy = length(vmax(Vec3<T>(q.x, p.y, q.z), zero)) + min(max(q.x, max(p.y, q.z)), zero);
    const T dz = length(vmax(Vec3<T>(q.x, q.y, p.z), zero)) + min(max(q.x, max(q.y, p.z)), zero);
    return min(min(dx, dy), dz);
}

// Cylinder around the y axis, radius r, from y = -h to y = +h (exact).
template <class T>
SDFMARCH_INLINE T sdCappedCylinderY(const Vec3<T>& p, float h, float r) {
    const T dx = sqrt(p.x * p.x + p.z * p.z) - T(r);
    const T dy = abs(p.y) - T(h);
    const T ox = max(dx, T(0.0f)), oy = max(dy, T(0.0f));
    return min(max(dx, dy), T(0.0f)) + sqrt(ox * ox + oy * oy);
}

// Cone frustum around the y axis: radius r1 at y = -h, r2 at y = +h (exact;
// h > 0, r1, r2 >= 0).
template <class T>
SDFMARCH_INLINE T sdCappedConeY(const Vec3<T>& p, float h, float r1, float r2) {
    const T qx = sqrt(p.x * p.x + p.z * p.z), qy = p.y;
    const float k2x = r2 - r1, k2y = 2.0f * h;
    const float k2k2 = k2x * k2x + k2y * k2y;
    // distance to the caps (a: the flat discs) and to the slanted side (b)
    const T capR = select(qy < T(0.0f), T(r1), T(r2));
    const T cax = qx - min(qx, capR), cay = abs(qy) - T(h);
    const T t = clamp01(((T(r2) - qx) * T(k2x) + (T(h) - qy) * T(k2y)) / T(k2k2));
    const T cbx = qx - T(r2) + T(k2x) * t, cby = qy - T(h) + T(k2y) * t;
    const T s = select((cbx < T(0.0f)) && (cay < T(0.0f)), T(-1.0f), T(1.0f));
    return s * sqrt(min(cax * cax + cay * cay, cbx * cbx + cby * cby));
}

// Regular octahedron |x| + |y| + |z| = s (exact): Inigo Quilez's formula with
// its three branches turned into selects.
template <class T>
SDFMARCH_INLINE T sdOctahedron(const Vec3<T>& p0, float s) {
    const Vec3<T> p = vabs(p0);
    const T S(s);
    const T m = p.x + p.y + p.z - S;
    const auto mx = T(3.0f) * p.x < m;
    const auto my = T(3.0f) * p.y < m;
    const auto mz = T(3.0f) * p.z < m;
    if constexpr (std::is_same<T, Interval>::value) {
        // Bounds: a box leaves the branches undecided, and the hull of the
        // permuted components below forgets that they go together (it bounds
        // the edge distance by 0 everywhere). Each branch's edge on its own,
        // the same operations on the same values as the lanes' branch.
        const auto edgeOf = [&](const T& a, const T& b, const T& c) {
            const T kk = clamp(T(0.5f) * (c - b + S), 0.0f, s);
            return length(Vec3<T>(a, b - S + kk, c - kk));
        };
        // 3a < m compares a with itself: as 2a < b + c - s the box often
        // decides it. The lanes compute 3a and m with four roundings, so the
        // rewritten test decides only outside a margin of 2^-18 of the terms.
        const auto branch = [&](const IntervalMask& lanes, const T& a, const T& b, const T& c) {
            if (lanes.decided()) return lanes;
            const T lhs = T(2.0f) * a, rhs = b + c - S;
            const float margin = 0x1p-18f * (3.0f * a.hi + b.hi + c.hi + s);  // a, b, c >= 0 here
            if (lhs.hi + margin < rhs.lo) return IntervalMask(true);
            if (lhs.lo > rhs.hi + margin) return IntervalMask(false);
            return lanes;
        };
        const IntervalMask bx = branch(mx, p.x, p.y, p.z), by = branch(my, p.y, p.z, p.x), bz = branch(mz, p.z, p.x, p.y);
        return select(bx, edgeOf(p.x, p.y, p.z),
                      select(by, edgeOf(p.y, p.z, p.x), select(bz, edgeOf(p.z, p.x, p.y), m * T(0.57735027f))));
    }
    // q = p.xyz where mx, else p.yzx where my, else p.zxy
    const T qx = select(mx, p.x, select(my, p.y, p.z));
    const T qy = select(mx, p.y, select(my, p.z, p.x));
    const T qz = select(mx, p.z, select(my, p.x, p.y));
    const T k = clamp(T(0.5f) * (qz - qy + S), 0.0f, s);
    const T edge = length(Vec3<T>(qx, qy - S + k, qz - k));
    return select(mx || my || mz, edge, m * T(0.57735027f));
}

// Plane through the points with dot(p, n) = -h, n a unit normal (exact).
template <class T>
SDFMARCH_INLINE T sdPlane(const Vec3<T>& p, const Float3& n, float h) {
    return dot(p, Vec3<T>(n)) + T(h);
}

// Ellipsoid with semi-axes r (NOT exact: Inigo Quilez's k0*(k0-1)/k1
// approximation, exact on the axes and for a sphere; see docs/sdf-vocabulary.md
// for how far it strays). At the centre, where the formula is 0/0, it gives
// -min(r), the exact value.
template <class T>
SDFMARCH_INLINE T sdEllipsoid(const Vec3<T>& p, const Float3& r) {
    const Vec3<T> q(p.x / T(r.x), p.y / T(r.y), p.z / T(r.z));
    const Vec3<T> q2(q.x / T(r.x), q.y / T(r.y), q.z / T(r.z));
    const T k0 = length(q), k1 = length(q2);
    const float rmin = std::fmin(r.x, std::fmin(r.y, r.z));
    T f = k0 * (k0 - T(1.0f)) / k1;
    if constexpr (std::is_same<T, Interval>::value) {
        // Bounds: k0 and k1 are lengths of one point scaled two ways, and the
        // interval quotient forgets that (far from a small ellipsoid it gave
        // under a third of the distance). At every point k0 / k1 lies in
        // [rmin, rmax] (each term of k0^2 is r_i^2 times k1^2's), so outside
        // (k0 >= 1) the value lies in (k0 - 1) * [rmin, rmax], up to the
        // lanes' few roundings of k0, k1 and the quotient (downD and upD
        // widen by 2^-16 of the value, far more).
        if (k0.lo >= 1.0f) {
            const float rmax = std::fmax(r.x, std::fmax(r.y, r.z));
            f = intersect(f, Interval(interval_detail::downD((double(k0.lo) - 1.0) * double(rmin)),
                                      interval_detail::upD((double(k0.hi) - 1.0) * double(rmax))));
        }
    }
    return select(k1 > T(0.0f), f, T(-rmin));
}

// Combinations of two distances.
template <class T> SDFMARCH_INLINE T opUnion(const T& a, const T& b) { return min(a, b); }
template <class T> SDFMARCH_INLINE T opIntersection(const T& a, const T& b) { return max(a, b); }
// a minus b.
template <class T> SDFMARCH_INLINE T opSubtraction(const T& a, const T& b) { return max(a, -b); }
// Smooth maximum: never below max(a, b), at most k/4 above it.
template <class T>
SDFMARCH_INLINE T smax(const T& a, const T& b, float k) {
    return -smin(-a, -b, k);
}
// a minus b with a blend of size k: never below max(a, -b), at most k/4 above it.
template <class T>
SDFMARCH_INLINE T opSmoothSubtraction(const T& a, const T& b, float k) {
    return smax(a, -b, k);
}

// Point transforms: each returns the point at which to evaluate the child.
// Translate the child by t.
template <class T>
SDFMARCH_INLINE Vec3<T> opTranslate(const Vec3<T>& p, const Float3& t) {
    return p - Vec3<T>(t);
}
// A child rotated by R (a Mat3 of transform.hpp) then moved by t: pass
// inv = transpose(R), the inverse rotation; the point is inv * (p - t).
template <class T>
SDFMARCH_INLINE Vec3<T> opTransform(const Vec3<T>& p, const Mat3& inv, const Float3& t) {
    const Vec3<T> q = p - Vec3<T>(t);
    return {dot(Vec3<T>(inv.r0), q), dot(Vec3<T>(inv.r1), q), dot(Vec3<T>(inv.r2), q)};
}
// Interval ends in SSE lanes, for the overloads below: the same steps as
// interval.hpp's scalar ones, lane by lane.
namespace interval_sse {
// down(x): -inf for NaN, -inf stays, 0 gives -denorm_min, else one step of the bits towards -inf.
SDFMARCH_INLINE __m128 down(__m128 x) {
    const __m128 zero = _mm_setzero_ps();
    const __m128 minusInf = _mm_set1_ps(-std::numeric_limits<float>::infinity());
    const __m128 pos = _mm_cmpgt_ps(x, zero);
    // x > 0: bits - 1; x < 0: bits + 1.
    __m128 r = _mm_castsi128_ps(_mm_add_epi32(_mm_castps_si128(x), _mm_or_si128(_mm_castps_si128(pos), _mm_set1_epi32(1))));
    const __m128 isZero = _mm_cmpeq_ps(x, zero);
    r = _mm_or_ps(_mm_and_ps(isZero, _mm_set1_ps(-std::numeric_limits<float>::denorm_min())), _mm_andnot_ps(isZero, r));
    const __m128 keep = _mm_cmpeq_ps(x, minusInf);
    r = _mm_or_ps(_mm_and_ps(keep, x), _mm_andnot_ps(keep, r));
    const __m128 nan = _mm_cmpunord_ps(x, x);
    return _mm_or_ps(_mm_and_ps(nan, minusInf), _mm_andnot_ps(nan, r));
}
SDFMARCH_INLINE __m128 up(__m128 x) {
    const __m128 zero = _mm_setzero_ps();
    return _mm_sub_ps(zero, down(_mm_sub_ps(zero, x)));
}
// a + b: NaN ends (inf - inf) become the infinite ones, then rounded outward.
SDFMARCH_INLINE void add(__m128& lo, __m128& hi, __m128 lo2, __m128 hi2) {
    const __m128 inf = _mm_set1_ps(std::numeric_limits<float>::infinity());
    const __m128 l = _mm_add_ps(lo, lo2), h = _mm_add_ps(hi, hi2);
    const __m128 ln = _mm_cmpunord_ps(l, l), hn = _mm_cmpunord_ps(h, h);
    lo = _mm_or_ps(_mm_andnot_ps(ln, down(l)), _mm_and_ps(ln, _mm_sub_ps(_mm_setzero_ps(), inf)));
    hi = _mm_or_ps(_mm_andnot_ps(hn, up(h)), _mm_and_ps(hn, inf));
}
// interval.hpp's fmin2(x, y) = y < x ? y : x and fmax2(x, y) = x < y ? y : x, lane by lane.
SDFMARCH_INLINE __m128 fmin2(__m128 x, __m128 y) {
    const __m128 m = _mm_cmplt_ps(y, x);
    return _mm_or_ps(_mm_and_ps(m, y), _mm_andnot_ps(m, x));
}
SDFMARCH_INLINE __m128 fmax2(__m128 x, __m128 y) {
    const __m128 m = _mm_cmplt_ps(x, y);
    return _mm_or_ps(_mm_and_ps(m, y), _mm_andnot_ps(m, x));
}
// interval.hpp's mulEnd: a * b, with 0 times anything 0.
SDFMARCH_INLINE __m128 mulEnd(__m128 a, __m128 b) {
    const __m128 zero = _mm_setzero_ps();
    return _mm_andnot_ps(_mm_or_ps(_mm_cmpeq_ps(a, zero), _mm_cmpeq_ps(b, zero)), _mm_mul_ps(a, b));
}
// (lane 0 + lane 1) + lane 2, as a.x + a.y + a.z adds them.
SDFMARCH_INLINE Interval sum3(__m128 lo, __m128 hi) {
    __m128 l = lo, h = hi;
    add(l, h, _mm_shuffle_ps(lo, lo, _MM_SHUFFLE(1, 1, 1, 1)), _mm_shuffle_ps(hi, hi, _MM_SHUFFLE(1, 1, 1, 1)));
    add(l, h, _mm_shuffle_ps(lo, lo, _MM_SHUFFLE(2, 2, 2, 2)), _mm_shuffle_ps(hi, hi, _MM_SHUFFLE(2, 2, 2, 2)));
    return Interval(_mm_cvtss_f32(l), _mm_cvtss_f32(h));
}
// x * x of one value, lane by lane (interval.hpp's sqr): never negative.
SDFMARCH_INLINE void sqr(__m128 lo, __m128 hi, __m128& outLo, __m128& outHi) {
    const __m128 zero = _mm_setzero_ps();
    const __m128 l2 = _mm_mul_ps(lo, lo), h2 = _mm_mul_ps(hi, hi);
    const __m128 nonNeg = _mm_cmpge_ps(lo, zero), nonPos = _mm_andnot_ps(nonNeg, _mm_cmple_ps(hi, zero));
    const __m128 across = _mm_andnot_ps(_mm_or_ps(nonNeg, nonPos), _mm_castsi128_ps(_mm_set1_epi32(-1)));
    // fmax2(down(.), 0) = down(.) < 0 ? 0 : down(.) (fmax2(a, b) = a < b ? b : a)
    auto atLeast0 = [&](__m128 v) SDFMARCH_LAMBDA_INLINE {
        const __m128 m = _mm_cmplt_ps(v, zero);
        return _mm_andnot_ps(m, v);
    };
    const __m128 mx = fmax2(l2, h2);
    const __m128 loNonNeg = atLeast0(down(l2)), loNonPos = atLeast0(down(h2));
    outLo = _mm_or_ps(_mm_and_ps(nonNeg, loNonNeg), _mm_and_ps(nonPos, loNonPos));  // across: 0
    outHi = _mm_or_ps(_mm_or_ps(_mm_and_ps(nonNeg, up(h2)), _mm_and_ps(nonPos, up(l2))), _mm_and_ps(across, up(mx)));
}
}  // namespace interval_sse

// dot on intervals, the three products side by side in SSE lanes: the ends
// Interval's operators give, bit for bit (tests/test_interval.cpp). A product
// is [down(min), up(max)] of its four end products (0 times anything is 0; a
// point's fewer products are among the four); dot(v, v) squares each axis as
// x * x does. Capsules and rotated primitives make this most of a large
// scene's interval time.
SDFMARCH_INLINE Interval dot(const Vec3<Interval>& a, const Vec3<Interval>& b) {
    if (&a == &b) {  // each axis a square, as Interval's operator* makes x * x
        __m128 lo, hi;
        interval_sse::sqr(_mm_setr_ps(a.x.lo, a.y.lo, a.z.lo, 0.0f), _mm_setr_ps(a.x.hi, a.y.hi, a.z.hi, 0.0f), lo, hi);
        return interval_sse::sum3(lo, hi);
    }
    using namespace interval_sse;
    const __m128 alo = _mm_setr_ps(a.x.lo, a.y.lo, a.z.lo, 0.0f), ahi = _mm_setr_ps(a.x.hi, a.y.hi, a.z.hi, 0.0f);
    const __m128 blo = _mm_setr_ps(b.x.lo, b.y.lo, b.z.lo, 0.0f), bhi = _mm_setr_ps(b.x.hi, b.y.hi, b.z.hi, 0.0f);
    const __m128 p0 = mulEnd(alo, blo), p1 = mulEnd(alo, bhi), p2 = mulEnd(ahi, blo), p3 = mulEnd(ahi, bhi);
    // (no NaN among the products: fmin2 and fmax2 as interval.hpp's)
    return sum3(down(fmin2(fmin2(p0, p1), fmin2(p2, p3))), up(fmax2(fmax2(p0, p1), fmax2(p2, p3))));
}
// length on intervals: sqrt of the squares' sum (vec3.hpp's length, bit for bit).
SDFMARCH_INLINE Interval length(const Vec3<Interval>& a) { return sqrt(dot(a, a)); }

// The same on intervals (bounds over boxes: the shadow exit, pruned tapes),
// the three rows side by side in SSE lanes. Every end is the one the
// template above computes through Interval's operators, bit for bit
// (tests/test_interval.cpp checks it): each product c * [lo, hi] is
// [down(min), up(max)] of the two end products (0 times anything is 0), each
// sum rounds its ends outward (a NaN end, from inf - inf, is the infinite
// one). A large scene's interval runs spend most of their time here.
SDFMARCH_INLINE Vec3<Interval> opTransform(const Vec3<Interval>& p, const Mat3& inv, const Float3& t) {
    using interval_sse::down;
    using interval_sse::up;
    const Vec3<Interval> q = p - Vec3<Interval>(t);
    // Column j of the rows times q_j: the product's ends, rounded outward (no NaN among them).
    auto product = [&](const Interval& v, float c0, float c1, float c2, __m128& lo, __m128& hi) SDFMARCH_LAMBDA_INLINE {
        const __m128 c = _mm_setr_ps(c0, c1, c2, 0.0f);
        const __m128 p0 = interval_sse::mulEnd(c, _mm_set1_ps(v.lo)), p1 = interval_sse::mulEnd(c, _mm_set1_ps(v.hi));
        lo = down(interval_sse::fmin2(p0, p1));
        hi = up(interval_sse::fmax2(p0, p1));
    };
    __m128 lo, hi, lo1, hi1, lo2, hi2;
    product(q.x, inv.r0.x, inv.r1.x, inv.r2.x, lo, hi);
    product(q.y, inv.r0.y, inv.r1.y, inv.r2.y, lo1, hi1);
    product(q.z, inv.r0.z, inv.r1.z, inv.r2.z, lo2, hi2);
    interval_sse::add(lo, hi, lo1, hi1);
    interval_sse::add(lo, hi, lo2, hi2);
    alignas(16) float l[4], h[4];
    _mm_store_ps(l, lo);
    _mm_store_ps(h, hi);
    return {Interval(l[0], h[0]), Interval(l[1], h[1]), Interval(l[2], h[2])};
}
// Uniform scale by s > 0: evaluate the child at opScalePoint(p, s) and multiply
// its distance by s (exact children stay exact).
template <class T>
SDFMARCH_INLINE Vec3<T> opScalePoint(const Vec3<T>& p, float s) {
    return p / T(s);
}
// Mirror: the child's half on the positive side of the axis, reflected onto the other.
template <class T> SDFMARCH_INLINE Vec3<T> opMirrorX(const Vec3<T>& p) { return {abs(p.x), p.y, p.z}; }
template <class T> SDFMARCH_INLINE Vec3<T> opMirrorY(const Vec3<T>& p) { return {p.x, abs(p.y), p.z}; }
template <class T> SDFMARCH_INLINE Vec3<T> opMirrorZ(const Vec3<T>& p) { return {p.x, p.y, abs(p.z)}; }
// Mirror on several axes at once: bit 0 of axisMask is x, bit 1 y, bit 2 z.
template <class T>
SDFMARCH_INLINE Vec3<T> opSymmetry(const Vec3<T>& p, int axisMask) {
    return {(axisMask & 1) ? abs(p.x) : p.x, (axisMask & 2) ? abs(p.y) : p.y, (axisMask & 4) ? abs(p.z) : p.z};
}

// Distance modifiers.
// The surface moved outward by r, which rounds the child's edges (opRound of an
// exact distance is exact outside the new surface).
template <class T> SDFMARCH_INLINE T opRound(const T& d, float r) { return d - T(r); }
// A shell of half thickness `thickness` around the surface.
template <class T> SDFMARCH_INLINE T opOnion(const T& d, float thickness) { return abs(d) - T(thickness); }

// Finite repetition: like opRep, but only the cells -n..n (2n+1 of them) repeat;
// beyond them the outermost cell's coordinate continues.
template <class T>
SDFMARCH_INLINE T opRepLimited(const T& x, float c, float n) {
    return x - T(c) * clamp(floor(x / T(c) + T(0.5f)), -n, n);
}

SDFMARCH_KERNEL_END
