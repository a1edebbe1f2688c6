#pragma once
// The lane vocabulary: the same kernel source is instantiated for T = float
// (one ray) and T = xsimd::batch<float, A> (one packet). For batches, the
// functions below are found in xsimd by argument-dependent lookup; these are
// their one-lane twins, with GLSL meanings. Scenes see one lane as ScalarLane
// (scalar_lane.hpp), whose functions are found the same way as xsimd's.
#include <cmath>
#include <type_traits>
#include <utility>

#include "sdfmarch/config.hpp"
#include "sdfmarch/scalar_lane.hpp"

SDFMARCH_KERNEL_BEGIN

inline float sqrt(float x) { return std::sqrt(x); }
inline float abs(float x) { return std::fabs(x); }
inline float floor(float x) { return std::floor(x); }
inline float sin(float x) { return std::sin(x); }
inline float cos(float x) { return std::cos(x); }
inline float exp(float x) { return std::exp(x); }
inline float pow(float x, float y) { return std::pow(x, y); }
inline float min(float a, float b) { return b < a ? b : a; }
inline float max(float a, float b) { return a < b ? b : a; }
inline float select(bool m, float a, float b) { return m ? a : b; }
inline bool any(bool m) { return m; }
inline bool all(bool m) { return m; }

// x^e for x >= 0 (gamma, specular). One lane uses std::pow; a lane type of
// its own gets exp(e*log(x)), which skips the general pow's sign and
// special-case work, and xsimd batches 2^(e log2 x) from two polynomials
// (detail/lane_ops.hpp's PowPositiveOf, as accurate as xsimd's exp and log
// here and about 1.4x as fast: they divide, it does not).
inline float powPositive(float x, float e) { return std::pow(x, e); }
template <class T, class = void>
struct IsXsimdBatch : std::false_type {};
template <class T>
struct IsXsimdBatch<T, std::void_t<typename T::arch_type, typename T::register_type>> : std::true_type {};
template <class T, class = void>
struct PowPositiveOf {
    static T apply(const T& x, const T& e) {
        // Two definitions of one batch's pow in one program would break the
        // one-definition rule: the batch version must be in sight.
        static_assert(!IsXsimdBatch<T>::value,
                      "powPositive on xsimd batches needs sdfmarch/detail/packet/lane_ops.hpp (the packet headers) included");
        return select(x > T(0.0f), exp(log(x) * e), T(0.0f));
    }
};
template <class T>
inline T powPositive(const T& x, const T& e) {
    return PowPositiveOf<T>::apply(x, e);
}

// The mask type that goes with a lane type: bool for float, batch_bool for batches.
template <class T>
using Mask = decltype(std::declval<T>() < std::declval<T>());

template <class T>
inline T clamp(const T& x, float lo, float hi) {
    return min(max(x, T(lo)), T(hi));
}
template <class T>
inline T clamp01(const T& x) {
    return clamp(x, 0.0f, 1.0f);
}
template <class T>
inline T mix(const T& a, const T& b, const T& t) {
    return a + (b - a) * t;
}
template <class T>
inline T fract(const T& x) {
    return x - floor(x);
}

SDFMARCH_KERNEL_END
