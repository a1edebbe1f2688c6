#pragma once
// ScalarLane: the one-lane type a scene sees from the scalar renderer.
//
// The scalar renderer works in float, but it calls a scene's map, dist and
// albedoAt with T = ScalarLane (a float in a struct), not with float. Two
// reasons:
// - A scene written in its own namespace that calls abs(x), sqrt(x), min(a, b)
//   unqualified finds the same functions for both lane types by
//   argument-dependent lookup: xsimd's for batches, these for ScalarLane.
//   With T = float it would find C's int abs(int) (or double sqrt(double)) in
//   the global namespace, and the scalar oracle would silently render another
//   scene than the packets.
// - It accepts what xsimd::batch<float, A> accepts and rejects what it rejects,
//   so a plain build of a scene fails where the per-ISA units would: no
//   conversion to float or bool (`if (d < 0.0f)` on a lane, std::sqrt(x),
//   `float f = x`), comparisons and math functions take lanes, not a lane and
//   a float (min(x, 0.5f); write min(x, T(0.5f))), and comparisons yield a
//   ScalarMask that only select, any, all and the mask operators take.
// Its operations are float's, inlined: the oracle's arithmetic is unchanged.
#include <cmath>
#include <type_traits>

#include "sdfmarch/config.hpp"

SDFMARCH_KERNEL_BEGIN

// The result of comparing lanes: one bool, like xsimd::batch_bool.
struct ScalarMask {
    bool m;
    ScalarMask() = default;
    explicit ScalarMask(bool b) : m(b) {}
    ScalarMask operator==(ScalarMask o) const { return ScalarMask(m == o.m); }
    ScalarMask operator!=(ScalarMask o) const { return ScalarMask(m != o.m); }
    ScalarMask operator~() const { return ScalarMask(!m); }
    ScalarMask operator!() const { return ScalarMask(!m); }
    ScalarMask operator&(ScalarMask o) const { return ScalarMask(m && o.m); }
    ScalarMask operator|(ScalarMask o) const { return ScalarMask(m || o.m); }
    ScalarMask operator^(ScalarMask o) const { return ScalarMask(m != o.m); }
    ScalarMask operator&&(ScalarMask o) const { return ScalarMask(m && o.m); }
    ScalarMask operator||(ScalarMask o) const { return ScalarMask(m || o.m); }
    ScalarMask& operator&=(ScalarMask o) { m = m && o.m; return *this; }
    ScalarMask& operator|=(ScalarMask o) { m = m || o.m; return *this; }
    ScalarMask& operator^=(ScalarMask o) { m = m != o.m; return *this; }
};

struct ScalarLane {
    float v;  // the value (the renderer's; a scene has no need of it)
    ScalarLane() = default;
    ScalarLane(float x) : v(x) {}  // implicit, as xsimd::batch(float) is

    // Comparisons are members, as batch's are: lane < 0.5f works, 0.5f < lane does not.
    ScalarMask operator==(ScalarLane o) const { return ScalarMask(v == o.v); }
    ScalarMask operator!=(ScalarLane o) const { return ScalarMask(v != o.v); }
    ScalarMask operator<(ScalarLane o) const { return ScalarMask(v < o.v); }
    ScalarMask operator<=(ScalarLane o) const { return ScalarMask(v <= o.v); }
    ScalarMask operator>(ScalarLane o) const { return ScalarMask(v > o.v); }
    ScalarMask operator>=(ScalarLane o) const { return ScalarMask(v >= o.v); }
    ScalarMask operator!() const { return ScalarMask(v == 0.0f); }

    ScalarLane operator-() const { return ScalarLane(-v); }
    ScalarLane operator+() const { return *this; }
    ScalarLane& operator+=(ScalarLane o) { v += o.v; return *this; }
    ScalarLane& operator-=(ScalarLane o) { v -= o.v; return *this; }
    ScalarLane& operator*=(ScalarLane o) { v *= o.v; return *this; }
    ScalarLane& operator/=(ScalarLane o) { v /= o.v; return *this; }

    // Friends, as batch's: a float converts on either side.
    friend ScalarLane operator+(ScalarLane a, ScalarLane b) { return ScalarLane(a.v + b.v); }
    friend ScalarLane operator-(ScalarLane a, ScalarLane b) { return ScalarLane(a.v - b.v); }
    friend ScalarLane operator*(ScalarLane a, ScalarLane b) { return ScalarLane(a.v * b.v); }
    friend ScalarLane operator/(ScalarLane a, ScalarLane b) { return ScalarLane(a.v / b.v); }
};

// Math functions take ScalarLane exactly (deduced, as xsimd's templates deduce
// batch<T, A>): min(x, 0.5f) is rejected here as it is for batches.
template <class L>
using IfScalarLane = std::enable_if_t<std::is_same<L, ScalarLane>::value, ScalarLane>;

#define SDFMARCH_LANE_UNARY(name, expr)                           \
    template <class L>                                            \
    SDFMARCH_INLINE IfScalarLane<L> name(const L& x) {            \
        return ScalarLane(expr);                                  \
    }
#define SDFMARCH_LANE_BINARY(name, expr)                          \
    template <class L>                                            \
    SDFMARCH_INLINE IfScalarLane<L> name(const L& a, const L& b) { \
        return ScalarLane(expr);                                  \
    }
SDFMARCH_LANE_UNARY(abs, std::fabs(x.v))
SDFMARCH_LANE_UNARY(fabs, std::fabs(x.v))
SDFMARCH_LANE_UNARY(sqrt, std::sqrt(x.v))
SDFMARCH_LANE_UNARY(cbrt, std::cbrt(x.v))
SDFMARCH_LANE_UNARY(floor, std::floor(x.v))
SDFMARCH_LANE_UNARY(ceil, std::ceil(x.v))
SDFMARCH_LANE_UNARY(round, std::round(x.v))
SDFMARCH_LANE_UNARY(trunc, std::trunc(x.v))
SDFMARCH_LANE_UNARY(nearbyint, std::nearbyint(x.v))
SDFMARCH_LANE_UNARY(sin, std::sin(x.v))
SDFMARCH_LANE_UNARY(cos, std::cos(x.v))
SDFMARCH_LANE_UNARY(tan, std::tan(x.v))
SDFMARCH_LANE_UNARY(asin, std::asin(x.v))
SDFMARCH_LANE_UNARY(acos, std::acos(x.v))
SDFMARCH_LANE_UNARY(atan, std::atan(x.v))
SDFMARCH_LANE_UNARY(sinh, std::sinh(x.v))
SDFMARCH_LANE_UNARY(cosh, std::cosh(x.v))
SDFMARCH_LANE_UNARY(tanh, std::tanh(x.v))
SDFMARCH_LANE_UNARY(exp, std::exp(x.v))
SDFMARCH_LANE_UNARY(exp2, std::exp2(x.v))
SDFMARCH_LANE_UNARY(expm1, std::expm1(x.v))
SDFMARCH_LANE_UNARY(log, std::log(x.v))
SDFMARCH_LANE_UNARY(log2, std::log2(x.v))
SDFMARCH_LANE_UNARY(log10, std::log10(x.v))
SDFMARCH_LANE_UNARY(log1p, std::log1p(x.v))
SDFMARCH_LANE_BINARY(atan2, std::atan2(a.v, b.v))
SDFMARCH_LANE_BINARY(pow, std::pow(a.v, b.v))
SDFMARCH_LANE_BINARY(hypot, std::hypot(a.v, b.v))
SDFMARCH_LANE_BINARY(fmod, std::fmod(a.v, b.v))
SDFMARCH_LANE_BINARY(copysign, std::copysign(a.v, b.v))
// GLSL's min and max (lanes.hpp's float ones): the second argument wins only when strictly smaller / larger.
SDFMARCH_LANE_BINARY(min, b.v < a.v ? b.v : a.v)
SDFMARCH_LANE_BINARY(max, a.v < b.v ? b.v : a.v)
SDFMARCH_LANE_BINARY(fmin, std::fmin(a.v, b.v))
SDFMARCH_LANE_BINARY(fmax, std::fmax(a.v, b.v))
#undef SDFMARCH_LANE_UNARY
#undef SDFMARCH_LANE_BINARY

template <class L>
SDFMARCH_INLINE IfScalarLane<L> select(ScalarMask m, const L& a, const L& b) {
    return m.m ? a : b;
}
SDFMARCH_INLINE bool any(ScalarMask m) { return m.m; }
SDFMARCH_INLINE bool all(ScalarMask m) { return m.m; }
SDFMARCH_INLINE bool none(ScalarMask m) { return !m.m; }

// x^e for x >= 0, as lanes.hpp's float powPositive (std::pow on one lane).
SDFMARCH_INLINE ScalarLane powPositive(ScalarLane x, ScalarLane e) { return ScalarLane(std::pow(x.v, e.v)); }

SDFMARCH_KERNEL_END
