#pragma once
// Interval: one more lane type of the scene templates. A scene's dist(p) (or
// map(p).d) evaluated on a Vec3<Interval> box gives a lower and an upper bound
// of the distance the float lanes compute anywhere in the box, with no code in
// the scene: every operation of the lane vocabulary has an interval twin.
//
// What is bounded: the value that float arithmetic (ScalarLane, or any xsimd
// batch, with or without fused multiply-add) gives at any point of the box,
// not only the real-number value. Each interval operation's exact real range
// encloses the exact result of the float operation on any float inputs inside
// its operands; rounding to nearest is monotone, so the float result lies
// between the rounded-to-nearest endpoints; each endpoint is then moved one
// float outward (nextafter), which also covers the real range. A fused
// multiply-add rounds once where the interval code rounds twice, and is
// enclosed the same way. Exact operations (negation, abs, min, max, floor,
// select, comparisons) are not widened.
//
// Margins: +, -, *, /, sqrt are IEEE correctly rounded in every lane type, so
// one float outward is enough. The transcendental functions (sin, cos, exp,
// log, ...) of xsimd are approximations within a few ulps; their intervals are
// computed in double and widened by a relative 2^-16 plus an absolute 2^-40
// (sin/cos: absolute 2^-16), far more than any such error.
//
// Conditions: comparing intervals gives an IntervalMask, a tri-state mask
// (certainly true, certainly false, or undecided). select on an undecided mask
// returns the hull of both sides; any(m) is "possibly true" (so blendWhere runs
// its branch), all(m) is "certainly true", none(m) "certainly false".
//
// Outside the model: points where the float evaluation gives NaN (an interval
// never contains NaN; an operation whose endpoints would be NaN gives the
// whole line).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "sdfmarch/config.hpp"

SDFMARCH_KERNEL_BEGIN

// The tri-state result of comparing intervals.
struct IntervalMask {
    bool canTrue, canFalse;  // some point makes it true / some point makes it false
    IntervalMask() : canTrue(false), canFalse(true) {}
    explicit IntervalMask(bool b) : canTrue(b), canFalse(!b) {}
    IntervalMask(bool t, bool f) : canTrue(t), canFalse(f) {}
    bool decided() const { return canTrue != canFalse; }

    IntervalMask operator!() const { return {canFalse, canTrue}; }
    IntervalMask operator~() const { return {canFalse, canTrue}; }
    friend IntervalMask operator&&(IntervalMask a, IntervalMask b) { return {a.canTrue && b.canTrue, a.canFalse || b.canFalse}; }
    friend IntervalMask operator||(IntervalMask a, IntervalMask b) { return {a.canTrue || b.canTrue, a.canFalse && b.canFalse}; }
    friend IntervalMask operator&(IntervalMask a, IntervalMask b) { return a && b; }
    friend IntervalMask operator|(IntervalMask a, IntervalMask b) { return a || b; }
    friend IntervalMask operator^(IntervalMask a, IntervalMask b) {
        return {(a.canTrue && b.canFalse) || (a.canFalse && b.canTrue), (a.canTrue && b.canTrue) || (a.canFalse && b.canFalse)};
    }
    friend IntervalMask operator!=(IntervalMask a, IntervalMask b) { return a ^ b; }
    friend IntervalMask operator==(IntervalMask a, IntervalMask b) { return !(a ^ b); }
    IntervalMask& operator&=(IntervalMask o) { return *this = *this && o; }
    IntervalMask& operator|=(IntervalMask o) { return *this = *this || o; }
    IntervalMask& operator^=(IntervalMask o) { return *this = *this ^ o; }
    // any: possibly true (blendWhere runs its branch); all: certainly true; none: certainly false.
    friend bool any(const IntervalMask& m) { return m.canTrue; }
    friend bool all(const IntervalMask& m) { return !m.canFalse; }
    friend bool none(const IntervalMask& m) { return !m.canTrue; }
    friend IntervalMask select(const IntervalMask& m, const IntervalMask& a, const IntervalMask& b) {
        if (!m.canFalse) return a;
        if (!m.canTrue) return b;
        return {a.canTrue || b.canTrue, a.canFalse || b.canFalse};
    }
};

namespace interval_detail {
constexpr float kInf = std::numeric_limits<float>::infinity();
// The float below x (x itself for -inf; NaN gives -inf: the conservative end).
inline float down(float x) {
    if (!(x == x)) return -kInf;
    if (x == -kInf) return x;
    if (x == 0.0f) return -std::numeric_limits<float>::denorm_min();
    uint32_t b;
    std::memcpy(&b, &x, 4);
    b = x > 0.0f ? b - 1u : b + 1u;
    std::memcpy(&x, &b, 4);
    return x;
}
inline float up(float x) { return -down(-x); }
// A double-precision endpoint of a transcendental function, made a float on the safe side.
inline float downD(double v, double absMargin = 0x1p-40) {
    if (!(v == v)) return -kInf;
    v -= std::fabs(v) * 0x1p-16 + absMargin;
    const float f = float(v);
    return double(f) <= v ? f : down(f);
}
inline float upD(double v, double absMargin = 0x1p-40) { return -downD(-v, absMargin); }
// min and max of non-NaN floats (std::fmin is a library call where NaN rules apply).
inline float fmin2(float a, float b) { return b < a ? b : a; }
inline float fmax2(float a, float b) { return a < b ? b : a; }
// a * b with 0 * inf = 0 (an endpoint product; the interval's values are finite or its ends).
inline float mulEnd(float a, float b) { return (a == 0.0f || b == 0.0f) ? 0.0f : a * b; }
}  // namespace interval_detail

struct Interval {
    float lo, hi;  // lo <= hi; -inf / +inf for unbounded ends; never NaN
    Interval() = default;  // uninitialised, like a batch (the tape keeps stacks of lanes it never clears)
    Interval(float x) : lo(x), hi(x) {}  // implicit, as batch(float): a point
    Interval(float l, float h) : lo(l), hi(h) {}
    static Interval entire() { return {-interval_detail::kInf, interval_detail::kInf}; }
    bool contains(float x) const { return lo <= x && x <= hi; }
    float width() const { return hi - lo; }

    // Comparisons: a < b is certainly true when a.hi < b.lo, certainly false when a.lo >= b.hi.
    IntervalMask operator<(const Interval& b) const { return {lo < b.hi, hi >= b.lo}; }
    IntervalMask operator<=(const Interval& b) const { return {lo <= b.hi, hi > b.lo}; }
    IntervalMask operator>(const Interval& b) const { return b < *this; }
    IntervalMask operator>=(const Interval& b) const { return b <= *this; }
    IntervalMask operator==(const Interval& b) const {
        return {lo <= b.hi && b.lo <= hi, !(lo == hi && b.lo == b.hi && lo == b.lo)};
    }
    IntervalMask operator!=(const Interval& b) const { return !(*this == b); }

    Interval operator-() const { return {-hi, -lo}; }
    Interval operator+() const { return *this; }
    Interval& operator+=(const Interval& o) { return *this = *this + o; }
    Interval& operator-=(const Interval& o) { return *this = *this - o; }
    Interval& operator*=(const Interval& o) { return *this = *this * o; }
    Interval& operator/=(const Interval& o) { return *this = *this / o; }

    SDFMARCH_INLINE friend Interval operator+(const Interval& a, const Interval& b) {
        using namespace interval_detail;
        const float l = a.lo + b.lo, h = a.hi + b.hi;  // NaN only from inf + -inf
        return {l == l ? down(l) : -kInf, h == h ? up(h) : kInf};
    }
    friend Interval operator-(const Interval& a, const Interval& b) { return a + (-b); }
    SDFMARCH_INLINE friend Interval operator*(const Interval& a, const Interval& b) {
        using namespace interval_detail;
        if (&a == &b) return sqr(a);  // x * x of one value: never negative
        if (a.lo == a.hi && b.lo == b.hi) {  // two points (constants): one product
            const float p = mulEnd(a.lo, b.lo);
            return {down(p), up(p)};
        }
        if (a.lo == a.hi || b.lo == b.hi) {  // a point times an interval: two products
            const float c = a.lo == a.hi ? a.lo : b.lo;
            const Interval& v = a.lo == a.hi ? b : a;
            const float p0 = mulEnd(c, v.lo), p1 = mulEnd(c, v.hi);
            return {down(fmin2(p0, p1)), up(fmax2(p0, p1))};
        }
        const float p0 = mulEnd(a.lo, b.lo), p1 = mulEnd(a.lo, b.hi), p2 = mulEnd(a.hi, b.lo), p3 = mulEnd(a.hi, b.hi);
        const float l = fmin2(fmin2(p0, p1), fmin2(p2, p3)), h = fmax2(fmax2(p0, p1), fmax2(p2, p3));
        return {down(l), up(h)};
    }
    SDFMARCH_INLINE friend Interval operator/(const Interval& a, const Interval& b) {
        using namespace interval_detail;
        if (!(b.lo > 0.0f || b.hi < 0.0f)) return entire();  // the divisor may be 0
        const float q0 = a.lo / b.lo, q1 = a.lo / b.hi, q2 = a.hi / b.lo, q3 = a.hi / b.hi;
        if (!(q0 == q0 && q1 == q1 && q2 == q2 && q3 == q3)) return entire();
        return {down(fmin2(fmin2(q0, q1), fmin2(q2, q3))), up(fmax2(fmax2(q0, q1), fmax2(q2, q3)))};
    }
    SDFMARCH_INLINE friend Interval sqr(const Interval& a) {
        using namespace interval_detail;
        const float l2 = a.lo * a.lo, h2 = a.hi * a.hi;
        if (a.lo >= 0.0f) return {fmax2(down(l2), 0.0f), up(h2)};
        if (a.hi <= 0.0f) return {fmax2(down(h2), 0.0f), up(l2)};
        return {0.0f, up(fmax2(l2, h2))};
    }
    // Where both hold (two bounds of one value: never empty).
    friend Interval intersect(const Interval& a, const Interval& b) {
        return {interval_detail::fmax2(a.lo, b.lo), interval_detail::fmin2(a.hi, b.hi)};
    }
    friend Interval hull(const Interval& a, const Interval& b) {
        return {interval_detail::fmin2(a.lo, b.lo), interval_detail::fmax2(a.hi, b.hi)};
    }

    // The lane vocabulary (scalar_lane.hpp's list), found by argument-dependent lookup.
    SDFMARCH_INLINE friend Interval abs(const Interval& a) {
        if (a.lo >= 0.0f) return a;
        if (a.hi <= 0.0f) return -a;
        return {0.0f, interval_detail::fmax2(-a.lo, a.hi)};
    }
    friend Interval fabs(const Interval& a) { return abs(a); }
    // GLSL min and max are monotone in each argument: the ends are the ends' min / max.
    SDFMARCH_INLINE friend Interval min(const Interval& a, const Interval& b) {
        return {interval_detail::fmin2(a.lo, b.lo), interval_detail::fmin2(a.hi, b.hi)};
    }
    SDFMARCH_INLINE friend Interval max(const Interval& a, const Interval& b) {
        return {interval_detail::fmax2(a.lo, b.lo), interval_detail::fmax2(a.hi, b.hi)};
    }
    friend Interval fmin(const Interval& a, const Interval& b) { return min(a, b); }
    friend Interval fmax(const Interval& a, const Interval& b) { return max(a, b); }
    SDFMARCH_INLINE friend Interval sqrt(const Interval& a) {
        using namespace interval_detail;
        const float l = std::sqrt(fmax2(a.lo, 0.0f)), h = std::sqrt(fmax2(a.hi, 0.0f));
        return {l == 0.0f ? 0.0f : fmax2(down(l), 0.0f), up(h)};
    }
    // Monotone and exact: the ends' values.
    friend Interval floor(const Interval& a) { return {std::floor(a.lo), std::floor(a.hi)}; }
    friend Interval ceil(const Interval& a) { return {std::ceil(a.lo), std::ceil(a.hi)}; }
    friend Interval round(const Interval& a) { return {std::round(a.lo), std::round(a.hi)}; }
    friend Interval trunc(const Interval& a) { return {std::trunc(a.lo), std::trunc(a.hi)}; }
    friend Interval nearbyint(const Interval& a) { return {std::nearbyint(a.lo), std::nearbyint(a.hi)}; }
    // Monotone increasing approximations: the ends in double, widened.
    template <class F>
    static Interval increasing(const Interval& a, F&& f) {
        using namespace interval_detail;
        return {downD(f(double(a.lo))), upD(f(double(a.hi)))};
    }
    friend Interval cbrt(const Interval& a) { return increasing(a, [](double x) { return std::cbrt(x); }); }
    friend Interval exp(const Interval& a) { return increasing(a, [](double x) { return std::exp(x); }); }
    friend Interval exp2(const Interval& a) { return increasing(a, [](double x) { return std::exp2(x); }); }
    friend Interval expm1(const Interval& a) { return increasing(a, [](double x) { return std::expm1(x); }); }
    friend Interval sinh(const Interval& a) { return increasing(a, [](double x) { return std::sinh(x); }); }
    friend Interval tanh(const Interval& a) { return increasing(a, [](double x) { return std::tanh(x); }); }
    friend Interval atan(const Interval& a) { return increasing(a, [](double x) { return std::atan(x); }); }
    // Increasing on their domain; below it the lower end is unbounded.
    template <class F>
    static Interval increasingFrom(const Interval& a, double from, F&& f) {
        using namespace interval_detail;
        return {a.lo > from ? downD(f(double(a.lo))) : -kInf, a.hi > from ? upD(f(double(a.hi))) : -kInf};
    }
    friend Interval log(const Interval& a) { return increasingFrom(a, 0.0, [](double x) { return std::log(x); }); }
    friend Interval log2(const Interval& a) { return increasingFrom(a, 0.0, [](double x) { return std::log2(x); }); }
    friend Interval log10(const Interval& a) { return increasingFrom(a, 0.0, [](double x) { return std::log10(x); }); }
    friend Interval log1p(const Interval& a) { return increasingFrom(a, -1.0, [](double x) { return std::log1p(x); }); }
    friend Interval asin(const Interval& a) {
        using namespace interval_detail;
        return {downD(std::asin(std::fmax(-1.0, std::fmin(1.0, double(a.lo))))), upD(std::asin(std::fmax(-1.0, std::fmin(1.0, double(a.hi)))))};
    }
    friend Interval acos(const Interval& a) {  // decreasing
        using namespace interval_detail;
        return {downD(std::acos(std::fmax(-1.0, std::fmin(1.0, double(a.hi))))), upD(std::acos(std::fmax(-1.0, std::fmin(1.0, double(a.lo)))))};
    }
    friend Interval cosh(const Interval& a) {
        using namespace interval_detail;
        const double l = std::cosh(double(a.lo)), h = std::cosh(double(a.hi));
        return {(a.lo <= 0.0f && a.hi >= 0.0f) ? 1.0f : downD(std::fmin(l, h)), upD(std::fmax(l, h))};
    }
    // sin(x + phase) over the interval: the ends, and +-1 where a crest or trough lies inside.
    static Interval sinShifted(const Interval& a, double phase) {
        using namespace interval_detail;
        const double pi = 3.14159265358979323846;
        if (!(a.hi - a.lo < 2.0 * pi) || !std::isfinite(a.lo) || !std::isfinite(a.hi)) return {-1.0f, 1.0f};
        const double l = double(a.lo) + phase, h = double(a.hi) + phase;
        double lo = std::fmin(std::sin(l), std::sin(h)), hi = std::fmax(std::sin(l), std::sin(h));
        // crests at pi/2 + 2k*pi, troughs at -pi/2 + 2k*pi
        if (std::floor((h - pi / 2) / (2 * pi)) > std::floor((l - pi / 2) / (2 * pi)) || std::fmod(l - pi / 2, 2 * pi) == 0) hi = 1.0;
        if (std::floor((h + pi / 2) / (2 * pi)) > std::floor((l + pi / 2) / (2 * pi)) || std::fmod(l + pi / 2, 2 * pi) == 0) lo = -1.0;
        return {std::fmax(-1.0f, downD(lo, 0x1p-16)), std::fmin(1.0f, upD(hi, 0x1p-16))};
    }
    friend Interval sin(const Interval& a) { return sinShifted(a, 0.0); }
    friend Interval cos(const Interval& a) { return sinShifted(a, 3.14159265358979323846 / 2); }
    friend Interval tan(const Interval& a) {
        const double pi = 3.14159265358979323846;
        if (!std::isfinite(a.lo) || !std::isfinite(a.hi) ||
            std::floor((double(a.hi) - pi / 2) / pi) != std::floor((double(a.lo) - pi / 2) / pi))
            return entire();  // a pole inside
        return increasing(a, [](double x) { return std::tan(x); });
    }
    friend Interval atan2(const Interval& y, const Interval& x) {
        const float pi = 3.14159274f;  // above pi
        if (x.lo > 0.0f) return atan(y / x);
        if (y.lo > 0.0f) return Interval(0.0f, pi);
        if (y.hi < 0.0f) return Interval(-pi, 0.0f);
        return Interval(-pi, pi);
    }
    friend Interval pow(const Interval& a, const Interval& b) {
        if (a.lo > 0.0f) return exp(b * log(a));
        return entire();
    }
    friend Interval hypot(const Interval& a, const Interval& b) { return sqrt(sqr(a) + sqr(b)); }
    friend Interval fmod(const Interval& a, const Interval& b) {
        const float m = std::fmax(std::fabs(b.lo), std::fabs(b.hi));
        if (a.lo >= 0.0f) return {0.0f, std::fmin(m, a.hi)};
        if (a.hi <= 0.0f) return {std::fmax(-m, a.lo), 0.0f};
        return {-m, m};
    }
    friend Interval copysign(const Interval& a, const Interval& b) {
        const Interval m = abs(a);
        if (b.lo > 0.0f) return m;
        if (b.hi < 0.0f) return -m;
        return hull(m, -m);
    }

    friend Interval select(const IntervalMask& m, const Interval& a, const Interval& b) {
        if (!m.canFalse) return a;
        if (!m.canTrue) return b;
        return hull(a, b);
    }
    // x^e for x >= 0 (lanes.hpp's powPositive).
    friend Interval powPositive(const Interval& x, const Interval& e) {
        if (x.lo > 0.0f) return exp(e * log(x));
        if (!(e.lo > 0.0f)) return entire();
        // 0 <= x <= hi and e > 0: x^e is increasing in x, so in [0, hi^e]
        return x.hi > 0.0f ? hull(Interval(0.0f), exp(e * log(Interval(x.hi)))) : Interval(0.0f);
    }
};

// The polynomial smooth minimum of sdf.hpp over intervals. Its formula,
// evaluated on intervals, forgets that the blend lies between a and b (a box
// far from both objects would get a bound below 0). The value is
// f(h) = mix(b, a, h) - k*h*(1-h) at h = clamp01(0.5 + 0.5*(b-a)/k), the
// minimiser of f over [0, 1], so min(a, b) - k/4 <= f(h) <= min(a, b); a
// float h off by rounding only raises f by k*dh^2, and the float evaluation's
// own rounding is far below the margin 2^-18 * (|a| + |b| + k).
inline Interval sminBound(const Interval& a, const Interval& b, float k) {
    using namespace interval_detail;
    const Interval m = min(a, b);
    const float mag = std::fmax(std::fmax(std::fabs(a.lo), std::fabs(a.hi)), std::fmax(std::fabs(b.lo), std::fabs(b.hi)));
    const float margin = up(up(2.0f * mag + k) * 0x1p-18f) + 0x1p-100f;
    return {down(down(m.lo - 0.25f * k) - margin), up(m.hi + margin)};
}

SDFMARCH_KERNEL_END
