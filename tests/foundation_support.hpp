#pragma once
// Shared by the foundation unit tests: plain double-precision vector maths
// (independent of the library's Vec3 templates, so expected figures are not
// computed with the code under test) and small custom scenes with exactly
// known geometry for the scalar oracle.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sdfmarch/image.hpp"
#include "sdfmarch/materials.hpp"
#include "sdfmarch/render.hpp"

namespace fdn {

constexpr double kPi = 3.14159265358979323846;

struct D3 {
    double x = 0, y = 0, z = 0;
};
inline D3 d3(const sdfmarch::Float3& f) { return {f.x, f.y, f.z}; }
inline D3 operator+(D3 a, D3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline D3 operator-(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline D3 operator*(D3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline D3 operator*(double s, D3 a) { return a * s; }
inline D3 mul(D3 a, D3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline double len(D3 a) { return std::sqrt(dot(a, a)); }
inline D3 norm(D3 a) { return a * (1.0 / len(a)); }
inline D3 cross(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double clamp01(double x) { return x < 0 ? 0 : (x > 1 ? 1 : x); }
inline D3 mixv(D3 a, D3 b, double t) { return a + (b - a) * t; }
inline D3 gammaV(D3 c, double g) {
    return {std::pow(std::max(c.x, 0.0), 1 / g), std::pow(std::max(c.y, 0.0), 1 / g), std::pow(std::max(c.z, 0.0), 1 / g)};
}
// Angle between two directions, radians (robust near 0).
inline double angleBetween(D3 a, D3 b) { return std::atan2(len(cross(a, b)), dot(a, b)); }

// The 8-bit rule of the contract, round(255 * clamp(c, 0, 1)), in the contract's
// 32-bit float arithmetic (in double, 255*c can fall on the other side of a half).
inline int byteOf(double c) {
    const float v = float(clamp01(c));
    return int(std::lround(255.0f * v));
}

// The camera frame of docs/renderer.md section 1, in double, from ro, ta and world-up.
struct RefBasis {
    D3 ro, f, r, u;
    double fl = 1;
};
inline RefBasis refBasis(D3 ro, D3 ta, D3 worldUp, double fovDeg) {
    RefBasis b;
    b.ro = ro;
    b.f = norm(ta - ro);
    b.r = norm(cross(b.f, worldUp));
    b.u = cross(b.r, b.f);
    b.fl = 1.0 / std::tan(fovDeg * kPi / 360.0);
    return b;
}
inline D3 orbitPosition(D3 ta, double r, double yawDeg, double pitchDeg) {
    const double y = yawDeg * kPi / 180, p = pitchDeg * kPi / 180;
    return ta + D3{std::cos(p) * std::sin(y), std::sin(p), std::cos(p) * std::cos(y)} * r;
}
// Ray of pixel (x, y) at offset (ox, oy) of a W x H image.
inline D3 refRay(const RefBasis& b, double x, double y, double ox, double oy, int W, int H) {
    const double u = (2 * (x + ox) - W) / H, v = (H - 2 * (y + oy)) / H;
    return norm(b.r * u + b.u * v + b.f * b.fl);
}

// Entry distance of the ray ro + t*rd (|rd| = 1) into the sphere (c, R);
// a negative result means the ray never enters it for t > 0.
inline double sphereEntry(D3 ro, D3 rd, D3 c, double R) {
    D3 oc = ro - c;
    double b = dot(oc, rd), cc = dot(oc, oc) - R * R;
    double disc = b * b - cc;
    if (disc < 0) return -1;
    double s = std::sqrt(disc);
    double t0 = -b - s, t1 = -b + s;
    if (t1 < 0) return -1;
    return t0 > 0 ? t0 : 0;  // inside counts as entry at 0
}

// ---- Small scenes with known geometry (material ids as the contract's hero uses them) ----

using sdfmarch::Dist;
using sdfmarch::Float3;
using sdfmarch::Vec3;

// Only the checker ground plane y = 0.
struct PlaneScene {
    template <class T>
    Dist<T> map(const Vec3<T>& p) const {
        return {sdfmarch::sdPlaneY(p), T(0.0f)};
    }
    template <class T>
    Vec3<T> albedoAt(const Vec3<T>& p, const T&) const {
        return sdfmarch::checkerAlbedo(p);
    }
};

// One sphere (id 1) in empty space.
struct SphereScene {
    Float3 c{0, 0, 0};
    float r = 1;
    template <class T>
    Dist<T> map(const Vec3<T>& p) const {
        return {sdfmarch::sdSphere(p - Vec3<T>(c), r), T(1.0f)};
    }
    template <class T>
    Vec3<T> albedoAt(const Vec3<T>&, const T&) const {
        return Vec3<T>(Float3{0.5f, 0.5f, 0.5f});
    }
};

// The ground plane (id 0) with a sharp box (id 1) of half size b centred at c.
struct BoxOnPlaneScene {
    Float3 c{0, 0.5f, 0};
    Float3 b{0.5f, 0.5f, 0.5f};
    float rr = 0;
    template <class T>
    Dist<T> map(const Vec3<T>& p) const {
        Dist<T> g{sdfmarch::sdPlaneY(p), T(0.0f)};
        return sdfmarch::opU(g, Dist<T>{sdfmarch::sdRoundBox(p - Vec3<T>(c), b, rr), T(1.0f)});
    }
    template <class T>
    Vec3<T> albedoAt(const Vec3<T>& p, const T&) const {
        return sdfmarch::checkerAlbedo(p);
    }
};

// A field that is the same everywhere: its gradient is zero.
struct ConstantScene {
    float value = 1;
    template <class T>
    Dist<T> map(const Vec3<T>&) const {
        return {T(value), T(0.0f)};
    }
    template <class T>
    Vec3<T> albedoAt(const Vec3<T>&, const T&) const {
        return Vec3<T>(Float3{1, 1, 1});
    }
};

// Scalar renders of any scene, single-threaded (small images only).
inline sdfmarch::RenderOptions scalarOptions() {
    sdfmarch::RenderOptions o;
    o.isaAuto = false;
    o.isa = sdfmarch::Isa::Scalar;
    o.threads = 1;
    return o;
}

template <class Scene>
sdfmarch::Framebuffer renderScalar(const Scene& scene, const sdfmarch::Camera& cam, const sdfmarch::RenderSettings& s,
                                   sdfmarch::RenderStats* stats = nullptr, bool withSamples = false) {
    sdfmarch::Framebuffer fb(s.width, s.height, true, withSamples, s.aa);
    sdfmarch::RenderStats st = sdfmarch::render(scene, cam, s, fb.target(), scalarOptions());
    if (stats) *stats = st;
    return fb;
}

}  // namespace fdn
