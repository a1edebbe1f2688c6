#pragma once
// Vec3<T>: three lanes of T, T = float or an xsimd batch.
#include "sdfmarch/lanes.hpp"
#include "sdfmarch/types.hpp"

SDFMARCH_KERNEL_BEGIN

template <class T>
struct Vec3 {
    T x, y, z;
    Vec3() : x(0.0f), y(0.0f), z(0.0f) {}
    Vec3(const T& x_, const T& y_, const T& z_) : x(x_), y(y_), z(z_) {}
    // Broadcast a plain vector to every lane.
    explicit Vec3(const Float3& v) : x(v.x), y(v.y), z(v.z) {}
    template <class U = T, class = std::enable_if_t<!std::is_same<U, float>::value>>
    Vec3(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}

    Vec3 operator-() const { return {-x, -y, -z}; }
    Vec3& operator+=(const Vec3& o) { x += o.x; y += o.y; z += o.z; return *this; }
};

template <class T> inline Vec3<T> operator+(const Vec3<T>& a, const Vec3<T>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class T> inline Vec3<T> operator-(const Vec3<T>& a, const Vec3<T>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class T> inline Vec3<T> operator*(const Vec3<T>& a, const Vec3<T>& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
// With a scalar on either side: a lane of T or anything that converts to one
// (Vec3<T> * 0.5f for every lane type; the scalar's type is not deduced).
template <class T> struct LaneArgOf { using type = T; };
template <class T> using LaneArg = typename LaneArgOf<T>::type;
template <class T> inline Vec3<T> operator*(const Vec3<T>& a, const LaneArg<T>& s) { return {a.x * s, a.y * s, a.z * s}; }
template <class T> inline Vec3<T> operator*(const LaneArg<T>& s, const Vec3<T>& a) { return {s * a.x, s * a.y, s * a.z}; }
template <class T> inline Vec3<T> operator/(const Vec3<T>& a, const LaneArg<T>& s) { return {a.x / s, a.y / s, a.z / s}; }
template <class T> inline Vec3<T> operator/(const LaneArg<T>& s, const Vec3<T>& a) { return {s / a.x, s / a.y, s / a.z}; }
template <class T> inline Vec3<T> operator+(const Vec3<T>& a, const LaneArg<T>& s) { return {a.x + s, a.y + s, a.z + s}; }
template <class T> inline Vec3<T> operator+(const LaneArg<T>& s, const Vec3<T>& a) { return {s + a.x, s + a.y, s + a.z}; }
template <class T> inline Vec3<T> operator-(const Vec3<T>& a, const LaneArg<T>& s) { return {a.x - s, a.y - s, a.z - s}; }
template <class T> inline Vec3<T> operator-(const LaneArg<T>& s, const Vec3<T>& a) { return {s - a.x, s - a.y, s - a.z}; }

template <class T> inline T dot(const Vec3<T>& a, const Vec3<T>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T> inline T length(const Vec3<T>& a) { return sqrt(dot(a, a)); }
template <class T> inline Vec3<T> normalize(const Vec3<T>& a) { return a / length(a); }
template <class T> inline Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T> inline Vec3<T> vabs(const Vec3<T>& a) { return {abs(a.x), abs(a.y), abs(a.z)}; }
template <class T> inline Vec3<T> vmax(const Vec3<T>& a, const LaneArg<T>& s) { return {max(a.x, s), max(a.y, s), max(a.z, s)}; }
template <class T> inline Vec3<T> vmin(const Vec3<T>& a, const LaneArg<T>& s) { return {min(a.x, s), min(a.y, s), min(a.z, s)}; }
template <class T> inline Vec3<T> vmix(const Vec3<T>& a, const Vec3<T>& b, const LaneArg<T>& t) {
    return {mix(a.x, b.x, t), mix(a.y, b.y, t), mix(a.z, b.z, t)};
}
template <class T> inline Vec3<T> vpowPositive(const Vec3<T>& a, const LaneArg<T>& e) {
    return {powPositive(a.x, e), powPositive(a.y, e), powPositive(a.z, e)};
}
template <class T> inline Vec3<T> vexp(const Vec3<T>& a) { return {exp(a.x), exp(a.y), exp(a.z)}; }
template <class T> inline Vec3<T> vcos(const Vec3<T>& a) { return {cos(a.x), cos(a.y), cos(a.z)}; }
template <class T, class M> inline Vec3<T> vselect(const M& m, const Vec3<T>& a, const Vec3<T>& b) {
    return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

SDFMARCH_KERNEL_END
