// Rotation matrices (transform.hpp). Built in double and rounded once to float.
#include "sdfmarch/transform.hpp"

#include <cmath>

namespace sdfmarch {
namespace {

// cos and sin of an angle in degrees, exact at whole multiples of 90.
void cosSinDegrees(double degrees, double& c, double& s) {
    double d = std::fmod(degrees, 360.0);
    if (d < 0) d += 360.0;
    if (d == 0.0) { c = 1; s = 0; return; }
    if (d == 90.0) { c = 0; s = 1; return; }
    if (d == 180.0) { c = -1; s = 0; return; }
    if (d == 270.0) { c = 0; s = -1; return; }
    const double r = d * (3.14159265358979323846 / 180.0);
    c = std::cos(r);
    s = std::sin(r);
}

struct D3x3 {
    double m[3][3];
};

Mat3 toFloat(const D3x3& a) {
    Mat3 r;
    r.r0 = {float(a.m[0][0]), float(a.m[0][1]), float(a.m[0][2])};
    r.r1 = {float(a.m[1][0]), float(a.m[1][1]), float(a.m[1][2])};
    r.r2 = {float(a.m[2][0]), float(a.m[2][1]), float(a.m[2][2])};
    return r;
}

D3x3 mul(const D3x3& a, const D3x3& b) {
    D3x3 r{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
    return r;
}

// Rodrigues: R = c I + s [k]x + (1 - c) k k^T, k a unit vector.
D3x3 axisAngle(double kx, double ky, double kz, double degrees) {
    double c, s;
    cosSinDegrees(degrees, c, s);
    const double t = 1.0 - c;
    D3x3 r{};
    r.m[0][0] = c + t * kx * kx;
    r.m[0][1] = t * kx * ky - s * kz;
    r.m[0][2] = t * kx * kz + s * ky;
    r.m[1][0] = t * ky * kx + s * kz;
    r.m[1][1] = c + t * ky * ky;
    r.m[1][2] = t * ky * kz - s * kx;
    r.m[2][0] = t * kz * kx - s * ky;
    r.m[2][1] = t * kz * ky + s * kx;
    r.m[2][2] = c + t * kz * kz;
    return r;
}

}  // namespace

Mat3 rotationAxisAngle(Float3 axis, float degrees) {
    const double x = axis.x, y = axis.y, z = axis.z;
    const double len = std::sqrt(x * x + y * y + z * z);
    if (!(len > 0.0) || !std::isfinite(len) || !std::isfinite(degrees)) return Mat3{};
    return toFloat(axisAngle(x / len, y / len, z / len, degrees));
}

Mat3 rotationEulerXYZ(Float3 degrees) {
    if (!std::isfinite(degrees.x) || !std::isfinite(degrees.y) || !std::isfinite(degrees.z)) return Mat3{};
    const D3x3 rx = axisAngle(1, 0, 0, degrees.x), ry = axisAngle(0, 1, 0, degrees.y), rz = axisAngle(0, 0, 1, degrees.z);
    return toFloat(mul(rz, mul(ry, rx)));
}

Mat3 operator*(const Mat3& a, const Mat3& b) {
    const Mat3 bt = transpose(b);
    const Float3* ar[3] = {&a.r0, &a.r1, &a.r2};
    Float3 rows[3];
    for (int i = 0; i < 3; ++i) rows[i] = bt * *ar[i];
    return Mat3{rows[0], rows[1], rows[2]};
}

Mat3 transpose(const Mat3& m) {
    return Mat3{{m.r0.x, m.r1.x, m.r2.x}, {m.r0.y, m.r1.y, m.r2.y}, {m.r0.z, m.r1.z, m.r2.z}};
}

Float3 operator*(const Mat3& m, const Float3& v) {
    auto row = [&](const Float3& r) { return r.x * v.x + r.y * v.y + r.z * v.z; };
    return {row(m.r0), row(m.r1), row(m.r2)};
}

}  // namespace sdfmarch
