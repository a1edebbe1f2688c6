// The SDF vocabulary of docs/sdf-vocabulary.md beyond docs/renderer.md's five
// primitives (those are in test_sdf.cpp): analytic distances, exact primitives
// against independent double-precision references, the 1-Lipschitz property,
// the ellipsoid's bound, the smooth operators' bounds, rotations, the
// parameterised materials against the fixed ones, and float against packets
// of every ISA the CPU runs (sdf_vocab/lanes_*.cpp, built with the ISA flags).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "sdfmarch/materials.hpp"
#include "sdfmarch/sdf.hpp"
#include "sdfmarch/transform.hpp"
#include "sdfmarch/types.hpp"
#include "vocab_lanes.hpp"

namespace {
#include "vocab_cases.hpp"
}  // namespace

using namespace sdfmarch;

namespace {

constexpr float kTol = 2e-6f;
Vec3<float> P(float x, float y, float z) { return {x, y, z}; }

// ---- independent double-precision references ----
struct D3 {
    double x, y, z;
};
D3 sub(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
D3 add(D3 a, D3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
D3 scale(D3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dotd(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double lend(D3 a) { return std::sqrt(dotd(a, a)); }
D3 crossd(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
D3 toD(const Vec3<float>& p) { return {p.x, p.y, p.z}; }
double clampd(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

// Axis-aligned box [c - h, c + h]: distance to the closest point (clamp) outside,
// minus the distance to the nearest face inside.
double refBox(D3 p, D3 c, D3 h) {
    D3 q = sub(p, c);
    D3 cl{clampd(q.x, -h.x, h.x), clampd(q.y, -h.y, h.y), clampd(q.z, -h.z, h.z)};
    double out = lend(sub(q, cl));
    if (out > 0) return out;
    return -std::min({h.x - std::fabs(q.x), h.y - std::fabs(q.y), h.z - std::fabs(q.z)});
}

// 2-D segment distance.
double segDist2(double px, double py, double ax, double ay, double bx, double by) {
    double dx = bx - ax, dy = by - ay;
    double t = clampd(((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy), 0, 1);
    return std::hypot(px - ax - t * dx, py - ay - t * dy);
}

// Capped cone as a solid of revolution of the trapezoid (0,-h) (r1,-h) (r2,h) (0,h):
// the distance to its three outer edges, signed by a point-in-trapezoid test.
double refCone(D3 p, double h, double r1, double r2) {
    double rho = std::hypot(p.x, p.z), y = p.y;
    double d = std::min({segDist2(rho, y, 0, -h, r1, -h), segDist2(rho, y, r1, -h, r2, h), segDist2(rho, y, r2, h, 0, h)});
    bool inside = std::fabs(y) <= h && rho <= r1 + (r2 - r1) * (y + h) / (2 * h);
    return inside ? -d : d;
}

// Point-triangle distance (closest point by Voronoi regions, Ericson's RTCD 5.1.5).
double triDist(D3 p, D3 a, D3 b, D3 c) {
    D3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
    double d1 = dotd(ab, ap), d2 = dotd(ac, ap);
    if (d1 <= 0 && d2 <= 0) return lend(ap);
    D3 bp = sub(p, b);
    double d3 = dotd(ab, bp), d4 = dotd(ac, bp);
    if (d3 >= 0 && d4 <= d3) return lend(bp);
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return lend(sub(p, add(a, scale(ab, d1 / (d1 - d3)))));
    D3 cp = sub(p, c);
    double d5 = dotd(ab, cp), d6 = dotd(ac, cp);
    if (d6 >= 0 && d5 <= d6) return lend(cp);
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return lend(sub(p, add(a, scale(ac, d2 / (d2 - d6)))));
    double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return lend(sub(p, add(b, scale(sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6))))));
    double den = 1 / (va + vb + vc);
    return lend(sub(p, add(a, add(scale(ab, vb * den), scale(ac, vc * den)))));
}

// Octahedron |x|+|y|+|z| = s: outside, the nearest of its 8 triangles; inside,
// the nearest face plane.
double refOctahedron(D3 p, double s) {
    D3 a{std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)};
    double m = a.x + a.y + a.z - s;
    if (m <= 0) return m / std::sqrt(3.0);
    return triDist(a, {s, 0, 0}, {0, s, 0}, {0, 0, s});  // by symmetry, the first octant's face
}

// Box frame: the union of 12 bars (2e thick, flush with the faces). Outside, the
// nearest bar; inside, minus the depth in the deepest bar.
double refBoxFrame(D3 p, D3 b, double e) {
    std::vector<std::pair<D3, D3>> bars;  // centre, half size
    for (int s1 : {-1, 1})
        for (int s2 : {-1, 1}) {
            bars.push_back({{0, s1 * (b.y - e), s2 * (b.z - e)}, {b.x, e, e}});
            bars.push_back({{s1 * (b.x - e), 0, s2 * (b.z - e)}, {e, b.y, e}});
            bars.push_back({{s1 * (b.x - e), s2 * (b.y - e), 0}, {e, e, b.z}});
        }
    double best = 1e30;
    for (auto& bar : bars) best = std::min(best, refBox(p, bar.first, bar.second));
    return best;  // min over boxes: outside the nearest, inside minus the deepest
}

// Exact distance to the ellipsoid with semi-axes r (Eberly's bisection on the
// closest point's Lagrange parameter), signed.
double refEllipsoid(D3 p, D3 r) {
    const double e[3] = {r.x, r.y, r.z};
    const double y[3] = {std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)};
    auto F = [&](double t) {
        double s = 0;
        for (int i = 0; i < 3; ++i) {
            double v = e[i] * y[i] / (t + e[i] * e[i]);
            s += v * v;
        }
        return s - 1;
    };
    const double emin = std::min({e[0], e[1], e[2]});
    double lo = -emin * emin + 1e-15, hi = 1;
    while (F(hi) > 0) hi *= 2;
    for (int it = 0; it < 200; ++it) {
        double mid = 0.5 * (lo + hi);
        (F(mid) > 0 ? lo : hi) = mid;
    }
    const double t = 0.5 * (lo + hi);
    double d2 = 0;
    for (int i = 0; i < 3; ++i) {
        double x = e[i] * e[i] * y[i] / (t + e[i] * e[i]);
        d2 += (x - y[i]) * (x - y[i]);
    }
    const double k = (y[0] / e[0]) * (y[0] / e[0]) + (y[1] / e[1]) * (y[1] / e[1]) + (y[2] / e[2]) * (y[2] / e[2]);
    return k >= 1 ? std::sqrt(d2) : -std::sqrt(d2);
}

std::vector<Vec3<float>> randomPoints(int n, float lo, float hi, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(lo, hi);
    std::vector<Vec3<float>> v;
    for (int i = 0; i < n; ++i) v.push_back(P(u(rng), u(rng), u(rng)));
    return v;
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

// ---------------------------------------------------------------- primitives

TEST(SdfVocab, BoxAnalytic) {
    const Float3 b{1, 2, 3};
    EXPECT_NEAR(sdBox(P(0, 0, 0), b), -1.0f, kTol);          // centre: nearest face x = 1
    EXPECT_NEAR(sdBox(P(0, 1.5f, 0.5f), b), -0.5f, kTol);    // nearest face y = 2
    EXPECT_NEAR(sdBox(P(1.5f, 0, 0), b), 0.5f, kTol);        // x face, on the axis
    EXPECT_NEAR(sdBox(P(0, -2.75f, 0), b), 0.75f, kTol);
    EXPECT_NEAR(sdBox(P(0, 0, 3), b), 0.0f, kTol);           // on a face
    EXPECT_NEAR(sdBox(P(1, 2, 3), b), 0.0f, kTol);           // on a corner
    EXPECT_NEAR(sdBox(P(1.3f, 2.4f, 0), b), 0.5f, kTol);     // edge: 0.3-0.4-0.5
    EXPECT_NEAR(sdBox(P(-2, 4, -5), b), 3.0f, kTol);         // corner region: |(1,2,2)|
}

TEST(SdfVocab, BoxFrameAnalytic) {
    const Float3 b{1, 1, 1};
    const float e = 0.1f;  // bars 0.2 thick: |x|, |y|, |z| in [0.8, 1]
    EXPECT_NEAR(sdBoxFrame(P(1, 1, 0), b, e), 0.0f, kTol);         // outer edge of the z bar
    EXPECT_NEAR(sdBoxFrame(P(0.9f, 0.9f, 0), b, e), -0.1f, kTol);  // the bar's centre line
    EXPECT_NEAR(sdBoxFrame(P(1.5f, 0.9f, 0.2f), b, e), 0.5f, kTol);
    EXPECT_NEAR(sdBoxFrame(P(0, 0, 0), b, e), float(std::sqrt(2.0) * 0.8), kTol);  // centre: to a bar's inner edge
    EXPECT_NEAR(sdBoxFrame(P(0, 0, 1), b, e), float(0.8), kTol);     // middle of a face (a hole)
    EXPECT_NEAR(sdBoxFrame(P(0.5f, 0.5f, 1), b, e), 0.3f, kTol);     // the face's hole, 0.3 from the bars
    EXPECT_NEAR(sdBoxFrame(P(2, 2, 2), b, e), float(std::sqrt(3.0)), kTol);  // beyond the corner
}

TEST(SdfVocab, CappedCylinderAnalytic) {
    // radius 0.5, y in [-1, 1]
    EXPECT_NEAR(sdCappedCylinderY(P(0, 0, 0), 1.0f, 0.5f), -0.5f, kTol);
    EXPECT_NEAR(sdCappedCylinderY(P(0, 0.8f, 0), 1.0f, 0.5f), -0.2f, kTol);  // near the top cap
    EXPECT_NEAR(sdCappedCylinderY(P(0.6f, 0, 0.8f), 1.0f, 0.5f), 0.5f, kTol); // side, radial 1
    EXPECT_NEAR(sdCappedCylinderY(P(0, -3, 0), 1.0f, 0.5f), 2.0f, kTol);     // below, on the axis
    EXPECT_NEAR(sdCappedCylinderY(P(0.8f, 1.4f, 0), 1.0f, 0.5f), 0.5f, kTol); // rim: 0.3-0.4-0.5
    EXPECT_NEAR(sdCappedCylinderY(P(0, 1, 0.5f), 1.0f, 0.5f), 0.0f, kTol);   // on the rim
}

TEST(SdfVocab, CappedConeAnalytic) {
    // r1 = 1 at y = -1, r2 = 0.5 at y = +1
    const float h = 1, r1 = 1, r2 = 0.5f;
    EXPECT_NEAR(sdCappedConeY(P(0, -1.5f, 0), h, r1, r2), 0.5f, kTol);  // below the base, on the axis
    EXPECT_NEAR(sdCappedConeY(P(0, 2, 0), h, r1, r2), 1.0f, kTol);      // above the top
    EXPECT_NEAR(sdCappedConeY(P(0.3f, 1.25f, 0.4f), h, r1, r2), 0.25f, kTol);  // over the top disc
    EXPECT_NEAR(sdCappedConeY(P(1, -1, 0), h, r1, r2), 0.0f, kTol);     // base rim
    EXPECT_NEAR(sdCappedConeY(P(0, 1, -0.5f), h, r1, r2), 0.0f, kTol);  // top rim
    EXPECT_NEAR(sdCappedConeY(P(0.75f, 0, 0), h, r1, r2), 0.0f, kTol);  // side at mid height
    // side normal (2, 0.5)/|.|: 0.5 outward along it from (0.75, 0)
    const double n = std::hypot(2.0, 0.5);
    EXPECT_NEAR(sdCappedConeY(P(float(0.75 + 0.5 * 2 / n), float(0.5 * 0.5 / n), 0), h, r1, r2), 0.5f, kTol);
    EXPECT_NEAR(sdCappedConeY(P(0, -0.9f, 0), h, r1, r2), -0.1f, kTol);  // just above the base
    // a pointed cone (r2 = 0): the apex is on the surface
    EXPECT_NEAR(sdCappedConeY(P(0, 1, 0), 1.0f, 1.0f, 0.0f), 0.0f, kTol);
    EXPECT_NEAR(sdCappedConeY(P(0, 3, 0), 1.0f, 1.0f, 0.0f), 2.0f, kTol);
}

TEST(SdfVocab, OctahedronAnalytic) {
    const float s = 1.5f;
    EXPECT_NEAR(sdOctahedron(P(0, 0, 0), s), float(-1.5 / std::sqrt(3.0)), kTol);
    EXPECT_NEAR(sdOctahedron(P(2.5f, 0, 0), s), 1.0f, kTol);   // beyond a vertex, on the axis
    EXPECT_NEAR(sdOctahedron(P(0, -1.5f, 0), s), 0.0f, kTol);  // on a vertex
    EXPECT_NEAR(sdOctahedron(P(0.5f, 0.5f, 0.5f), s), 0.0f, kTol);  // face centre
    EXPECT_NEAR(sdOctahedron(P(1, 1, 1), s), float(1.5 / std::sqrt(3.0)), kTol);  // along the face normal
    EXPECT_NEAR(sdOctahedron(P(-1, 1, -1), s), float(1.5 / std::sqrt(3.0)), kTol);
    // beyond the edge between vertices (s,0,0) and (0,s,0): the edge midpoint (0.75, 0.75, 0)
    EXPECT_NEAR(sdOctahedron(P(1.25f, 1.25f, 0), s), float(0.5 * std::sqrt(2.0)), kTol);
}

TEST(SdfVocab, PlaneAnalytic) {
    const Float3 n{0.6f, 0.0f, 0.8f};
    EXPECT_NEAR(sdPlane(P(0, 5, 0), n, 0.0f), 0.0f, kTol);
    EXPECT_NEAR(sdPlane(P(3, 0, 4), n, 0.0f), 5.0f, kTol);
    EXPECT_NEAR(sdPlane(P(3, 0, 4), n, -2.0f), 3.0f, kTol);  // plane dot(p, n) = 2
    EXPECT_NEAR(sdPlane(P(-0.6f, 1, -0.8f), n, 0.5f), -0.5f, kTol);
    // the y-up plane through the origin is sdPlaneY, bit for bit
    for (const Vec3<float>& p : randomPoints(200, -5, 5, 3)) EXPECT_EQ(sdPlane(p, Float3{0, 1, 0}, 0.0f), sdPlaneY(p));
}

TEST(SdfVocab, EllipsoidAnalytic) {
    const Float3 r{2, 1, 0.5f};
    // on the axes the formula is exact
    EXPECT_NEAR(sdEllipsoid(P(3, 0, 0), r), 1.0f, kTol);
    EXPECT_NEAR(sdEllipsoid(P(0, -1.5f, 0), r), 0.5f, kTol);
    EXPECT_NEAR(sdEllipsoid(P(0, 0, 0.25f), r), -0.25f, kTol);
    EXPECT_NEAR(sdEllipsoid(P(0, 0, 0.5f), r), 0.0f, kTol);
    // the centre (0/0 in the formula): minus the smallest semi-axis
    EXPECT_EQ(sdEllipsoid(P(0, 0, 0), r), -0.5f);
    // a sphere is exact everywhere
    EXPECT_NEAR(sdEllipsoid(P(1, 2, 2), Float3{1, 1, 1}), 2.0f, kTol);
    // on the surface, off the axes: zero
    EXPECT_NEAR(sdEllipsoid(P(float(2 * 0.6), float(1 * 0.8), 0), r), 0.0f, kTol);
}

// ---------------------------------------------------------------- exact ones against references

TEST(SdfVocab, ExactPrimitivesMatchIndependentReferences) {
    const std::vector<Vec3<float>> pts = randomPoints(20000, -2.5f, 2.5f, 11);
    double worst[5] = {0, 0, 0, 0, 0};
    for (const Vec3<float>& p : pts) {
        const D3 d = toD(p);
        const double errs[5] = {
            std::fabs(sdBox(p, Float3{1.0f, 0.5f, 0.75f}) - refBox(d, {0, 0, 0}, {1.0, 0.5, 0.75})),
            std::fabs(sdCappedCylinderY(p, 0.8f, 0.5f) - refBox({std::hypot(d.x, d.z), d.y, 0}, {0, 0, 0}, {0.5, 0.8, 1e9})),
            std::fabs(sdCappedConeY(p, 0.9f, 0.7f, 0.2f) - refCone(d, 0.9, 0.7, 0.2)) +
                std::fabs(sdCappedConeY(p, 0.6f, 0.1f, 0.8f) - refCone(d, 0.6, 0.1, 0.8)),
            std::fabs(sdOctahedron(p, 1.1f) - refOctahedron(d, 1.1)),
            std::fabs(sdBoxFrame(p, Float3{1.0f, 0.8f, 0.6f}, 0.1f) - refBoxFrame(d, {1.0, 0.8, 0.6}, 0.1)),
        };
        for (int i = 0; i < 5; ++i) worst[i] = std::max(worst[i], errs[i]);
    }
    const char* names[5] = {"sdBox", "sdCappedCylinderY", "sdCappedConeY", "sdOctahedron", "sdBoxFrame"};
    for (int i = 0; i < 5; ++i) EXPECT_LT(worst[i], 4e-6) << names[i];
}

// Box distance against sampled closest points: the distance to the densest
// sample of the surface is never below the formula and exceeds it by at most
// the sampling's own error.
TEST(SdfVocab, BoxAgainstSampledSurface) {
    const Float3 b{1.0f, 0.5f, 0.75f};
    std::vector<D3> surf;
    const int N = 60;
    for (int i = 0; i <= N; ++i)
        for (int j = 0; j <= N; ++j) {
            const double u = -1 + 2.0 * i / N, v = -1 + 2.0 * j / N;
            for (int s : {-1, 1}) {
                surf.push_back({s * 1.0, u * 0.5, v * 0.75});
                surf.push_back({u * 1.0, s * 0.5, v * 0.75});
                surf.push_back({u * 1.0, v * 0.5, s * 0.75});
            }
        }
    const double h = 2.0 / N;  // largest grid step (x: 2*1/N)
    for (const Vec3<float>& p : randomPoints(300, -2.5f, 2.5f, 5)) {
        double best = 1e30;
        for (const D3& s : surf) best = std::min(best, lend(sub(toD(p), s)));
        const double f = std::fabs(sdBox(p, b));
        EXPECT_LE(f, best + 1e-6);
        EXPECT_LE(best, std::sqrt(f * f + h * h) + 1e-6);
    }
}

// ---------------------------------------------------------------- Lipschitz and bounds

TEST(SdfVocab, ExactFunctionsAreOneLipschitz) {
    struct Fn {
        const char* name;
        float (*f)(const Vec3<float>&);
    };
    static const Mat3 rot = transpose(rotationEulerXYZ(Float3{30, -45, 60}));
    const Fn fns[] = {
        {"sdSphere", [](const Vec3<float>& p) { return sdSphere(p, 1.3f); }},
        {"sdBox", [](const Vec3<float>& p) { return sdBox(p, Float3{1.0f, 0.5f, 0.75f}); }},
        {"sdRoundBox", [](const Vec3<float>& p) { return sdRoundBox(p, Float3{1.0f, 0.5f, 0.75f}, 0.2f); }},
        {"sdBoxFrame", [](const Vec3<float>& p) { return sdBoxFrame(p, Float3{1.0f, 0.8f, 0.6f}, 0.1f); }},
        {"sdTorusY", [](const Vec3<float>& p) { return sdTorusY(p, 1.2f, 0.3f); }},
        {"sdCappedCylinderY", [](const Vec3<float>& p) { return sdCappedCylinderY(p, 0.8f, 0.5f); }},
        {"sdCapsule", [](const Vec3<float>& p) { return sdCapsule(p, Float3{-0.5f, 0.2f, 0.1f}, Float3{0.7f, 1.1f, -0.4f}, 0.3f); }},
        {"sdCappedConeY", [](const Vec3<float>& p) { return sdCappedConeY(p, 0.9f, 0.7f, 0.2f); }},
        {"sdCappedConeY_widening", [](const Vec3<float>& p) { return sdCappedConeY(p, 0.6f, 0.1f, 0.8f); }},
        {"sdOctahedron", [](const Vec3<float>& p) { return sdOctahedron(p, 1.1f); }},
        {"sdPlane", [](const Vec3<float>& p) { return sdPlane(p, Float3{0.48f, 0.6f, 0.64f}, 0.3f); }},
        {"opUnion", [](const Vec3<float>& p) { return opUnion(sdSphere(p, 1.0f), sdBox(p - P(0.6f, 0.3f, 0), Float3{0.5f, 0.6f, 0.7f})); }},
        {"opIntersection", [](const Vec3<float>& p) { return opIntersection(sdSphere(p, 1.0f), sdBox(p - P(0.6f, 0.3f, 0), Float3{0.5f, 0.6f, 0.7f})); }},
        {"opSubtraction", [](const Vec3<float>& p) { return opSubtraction(sdSphere(p, 1.0f), sdBox(p - P(0.6f, 0.3f, 0), Float3{0.5f, 0.6f, 0.7f})); }},
        {"smin", [](const Vec3<float>& p) { return smin(sdSphere(p, 1.0f), sdBox(p - P(0.6f, 0.3f, 0), Float3{0.5f, 0.6f, 0.7f}), 0.4f); }},
        {"smax", [](const Vec3<float>& p) { return smax(sdSphere(p, 1.0f), sdBox(p - P(0.6f, 0.3f, 0), Float3{0.5f, 0.6f, 0.7f}), 0.4f); }},
        {"opSmoothSubtraction", [](const Vec3<float>& p) { return opSmoothSubtraction(sdSphere(p, 1.0f), sdBox(p - P(0.6f, 0.3f, 0), Float3{0.5f, 0.6f, 0.7f}), 0.4f); }},
        {"opTransform", [](const Vec3<float>& p) { return sdBox(opTransform(p, rot, Float3{0.2f, -0.1f, 0.3f}), Float3{1.0f, 0.3f, 0.5f}); }},
        {"opScale", [](const Vec3<float>& p) { return 1.7f * sdOctahedron(opScalePoint(p, 1.7f), 0.8f); }},
        {"opSymmetry", [](const Vec3<float>& p) { return sdSphere(opSymmetry(p, 7) - P(0.5f, 0.4f, 0.3f), 0.3f); }},
        {"opMirrorX", [](const Vec3<float>& p) { return sdBox(opMirrorX(p) - P(0.8f, 0, 0), Float3{0.3f, 0.5f, 0.5f}); }},
        {"opRound", [](const Vec3<float>& p) { return opRound(sdBox(p, Float3{1.0f, 0.5f, 0.75f}), 0.1f); }},
        {"opOnion", [](const Vec3<float>& p) { return opOnion(sdSphere(p, 1.0f), 0.1f); }},
        {"opRepLimited", [](const Vec3<float>& p) { return sdSphere(P(opRepLimited(p.x, 1.5f, 2.0f), p.y, p.z), 0.5f); }},
    };
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-3.0f, 3.0f), step(-1.5f, 1.5f);
    for (const Fn& fn : fns) {
        int tested = 0;
        for (int i = 0; i < 20000; ++i) {
            const Vec3<float> p = P(u(rng), u(rng), u(rng));
            const Vec3<float> q = P(p.x + step(rng), p.y + step(rng), p.z + step(rng));
            const double dist = lend(sub(toD(p), toD(q)));
            if (dist < 0.5) continue;  // float rounding of d (~1e-6) stays below 1e-5 * |p - q|
            ++tested;
            const double diff = std::fabs(double(fn.f(p)) - double(fn.f(q)));
            ASSERT_LE(diff, dist * (1 + 1e-5)) << fn.name << " p=(" << p.x << "," << p.y << "," << p.z << ") q=("
                                               << q.x << "," << q.y << "," << q.z << ")";
        }
        EXPECT_GT(tested, 5000) << fn.name;
        // short range: a gradient above 1 anywhere shows up here too
        for (int i = 0; i < 20000; ++i) {
            const Vec3<float> p = P(u(rng), u(rng), u(rng));
            const Vec3<float> q = P(p.x + step(rng) * 0.02f, p.y + step(rng) * 0.02f, p.z + step(rng) * 0.02f);
            const double dist = lend(sub(toD(p), toD(q)));
            const double diff = std::fabs(double(fn.f(p)) - double(fn.f(q)));
            ASSERT_LE(diff, dist * (1 + 1e-5) + 2e-6) << fn.name;
        }
    }
}

// The ellipsoid is not exact; see docs/sdf-vocabulary.md. What holds: the sign
// is right everywhere, the formula is exact on the axes, and outside it never
// exceeds the true distance (a ray march never oversteps the surface).
TEST(SdfVocab, EllipsoidIsABoundOutsideWithTheRightSign) {
    const Float3 radii[] = {{2, 1, 0.5f}, {1.2f, 0.5f, 0.8f}, {0.3f, 1.5f, 0.9f}, {1, 1, 1}};
    double worstOver = -1e30, worstRatio = 1e30, inMin = 1e30, inMax = 0;
    for (const Float3& r : radii)
        for (const Vec3<float>& p : randomPoints(20000, -3, 3, 13)) {
            const double f = sdEllipsoid(p, r), t = refEllipsoid(toD(p), {r.x, r.y, r.z});
            ASSERT_EQ(f > 0, t > 0) << "sign at (" << p.x << "," << p.y << "," << p.z << ")";
            if (t > 0) {
                worstOver = std::max(worstOver, f - t);
                worstRatio = std::min(worstRatio, f / t);
                ASSERT_LE(f, t + 2e-6) << "overshoot at (" << p.x << "," << p.y << "," << p.z << ")";
            } else if (t < -1e-3) {
                inMin = std::min(inMin, f / t);
                inMax = std::max(inMax, f / t);
            }
        }
    std::cout << "[ figures  ] ellipsoid outside: f - true <= " << worstOver << ", f / true >= " << worstRatio
              << "; inside: f / true in [" << inMin << ", " << inMax << "]\n";
    EXPECT_GT(worstRatio, 0.1);  // a usable bound, not a tiny step
}

TEST(SdfVocab, SmaxAndSmoothSubtractionBounds) {
    int exact = 0;
    for (float k : {0.05f, 0.3f, 1.0f, 2.5f})
        for (float a = -3.0f; a <= 3.0f; a += 0.173f)
            for (float b = -3.0f; b <= 3.0f; b += 0.131f) {
                const float ulp = 4e-7f * std::fmax(1.0f, std::fmax(std::fabs(a), std::fabs(b)));
                const float s = smax(a, b, k), m = std::fmax(a, b);
                ASSERT_GE(s, m - ulp);
                ASSERT_LE(s, m + k / 4 + ulp);
                const float t = opSmoothSubtraction(a, b, k), n = std::fmax(a, -b);
                ASSERT_GE(t, n - ulp);
                ASSERT_LE(t, n + k / 4 + ulp);
                ASSERT_EQ(t, smax(a, -b, k));
                if (std::fabs(a - b) >= k) {
                    ASSERT_NEAR(s, m, ulp);
                    ++exact;
                }
            }
    EXPECT_GT(exact, 1000);
    EXPECT_NEAR(smax(0.7f, 0.7f, 0.3f), 0.775f, kTol);  // the full bulge k/4 at a == b
    EXPECT_EQ(smax(0.2f, 0.35f, 0.3f), -smin(-0.2f, -0.35f, 0.3f));
}

TEST(SdfVocab, CombinationsAreMinMax) {
    EXPECT_EQ(opUnion(0.3f, -0.2f), -0.2f);
    EXPECT_EQ(opIntersection(0.3f, -0.2f), 0.3f);
    EXPECT_EQ(opSubtraction(0.3f, -0.2f), 0.3f);   // max(0.3, 0.2)
    EXPECT_EQ(opSubtraction(-0.5f, -0.2f), 0.2f);  // inside a and inside b: carved away
    EXPECT_EQ(opSubtraction(-0.5f, 0.7f), -0.5f);  // inside a, outside b: stays
    // a sphere minus a smaller one at its centre: a shell
    EXPECT_NEAR(opSubtraction(sdSphere(P(0.8f, 0, 0), 1.0f), sdSphere(P(0.8f, 0, 0), 0.6f)), -0.2f, kTol);  // in the shell
    EXPECT_NEAR(opSubtraction(sdSphere(P(0.2f, 0, 0), 1.0f), sdSphere(P(0.2f, 0, 0), 0.6f)), 0.4f, kTol);  // in the hole
}

// ---------------------------------------------------------------- modifiers

TEST(SdfVocab, PointModifiers) {
    Vec3<float> q = opTranslate(P(1, 2, 3), Float3{0.5f, -1, 2});
    EXPECT_EQ(q.x, 0.5f); EXPECT_EQ(q.y, 3.0f); EXPECT_EQ(q.z, 1.0f);
    // a sphere moved to (0.5, -1, 2)
    EXPECT_NEAR(sdSphere(opTranslate(P(0.5f, 2, 2), Float3{0.5f, -1, 2}), 1.0f), 2.0f, kTol);
    q = opScalePoint(P(2, -4, 1), 2.0f);
    EXPECT_EQ(q.x, 1.0f); EXPECT_EQ(q.y, -2.0f); EXPECT_EQ(q.z, 0.5f);
    // a unit sphere scaled by 3: distance 2 at |p| = 5
    EXPECT_NEAR(3.0f * sdSphere(opScalePoint(P(3, 4, 0), 3.0f), 1.0f), 2.0f, kTol);
    q = opMirrorX(P(-1, -2, -3));
    EXPECT_EQ(q.x, 1.0f); EXPECT_EQ(q.y, -2.0f); EXPECT_EQ(q.z, -3.0f);
    q = opMirrorY(P(-1, -2, -3));
    EXPECT_EQ(q.x, -1.0f); EXPECT_EQ(q.y, 2.0f); EXPECT_EQ(q.z, -3.0f);
    q = opMirrorZ(P(-1, -2, -3));
    EXPECT_EQ(q.x, -1.0f); EXPECT_EQ(q.y, -2.0f); EXPECT_EQ(q.z, 3.0f);
    for (int mask = 0; mask < 8; ++mask) {
        q = opSymmetry(P(-1, -2, -3), mask);
        EXPECT_EQ(q.x, (mask & 1) ? 1.0f : -1.0f);
        EXPECT_EQ(q.y, (mask & 2) ? 2.0f : -2.0f);
        EXPECT_EQ(q.z, (mask & 4) ? 3.0f : -3.0f);
    }
    // two spheres from one: mirrored in x, the sphere at x = 2 also appears at x = -2
    EXPECT_NEAR(sdSphere(opMirrorX(P(-2, 0, 0)) - P(2, 0, 0), 0.5f), -0.5f, kTol);
}

TEST(SdfVocab, DistanceModifiers) {
    EXPECT_NEAR(opRound(sdBox(P(1.5f, 0, 0), Float3{1, 1, 1}), 0.25f), 0.25f, kTol);
    // a rounded box by opRound equals sdRoundBox with the half size grown by r
    for (const Vec3<float>& p : randomPoints(500, -2, 2, 17))
        EXPECT_NEAR(opRound(sdBox(p, Float3{0.75f, 0.5f, 0.25f}), 0.25f), sdRoundBox(p, Float3{1.0f, 0.75f, 0.5f}, 0.25f),
                    kTol);
    // a shell of the unit sphere 0.1 thick each way
    EXPECT_NEAR(opOnion(sdSphere(P(0, 0, 0), 1.0f), 0.1f), 0.9f, kTol);
    EXPECT_NEAR(opOnion(sdSphere(P(1, 0, 0), 1.0f), 0.1f), -0.1f, kTol);
    EXPECT_NEAR(opOnion(sdSphere(P(0, 1.5f, 0), 1.0f), 0.1f), 0.4f, kTol);
    EXPECT_NEAR(opOnion(sdSphere(P(0, 0.95f, 0), 1.0f), 0.1f), -0.05f, kTol);
}

TEST(SdfVocab, LimitedRepetition) {
    // cells of 2 centred on -4, -2, 0, 2, 4 (n = 2)
    EXPECT_NEAR(opRepLimited(0.3f, 2.0f, 2.0f), 0.3f, kTol);
    EXPECT_NEAR(opRepLimited(2.3f, 2.0f, 2.0f), 0.3f, kTol);
    EXPECT_NEAR(opRepLimited(-3.7f, 2.0f, 2.0f), 0.3f, kTol);
    EXPECT_NEAR(opRepLimited(4.9f, 2.0f, 2.0f), 0.9f, kTol);
    // beyond the last cell the coordinate keeps running from its centre
    EXPECT_NEAR(opRepLimited(9.0f, 2.0f, 2.0f), 5.0f, kTol);
    EXPECT_NEAR(opRepLimited(-9.0f, 2.0f, 2.0f), -5.0f, kTol);
    // n = 0: no repetition at all
    EXPECT_EQ(opRepLimited(3.25f, 2.0f, 0.0f), 3.25f);
    // inside the repeated range it is opRep, bit for bit
    for (float x = -4.99f; x < 5.0f; x += 0.0371f) EXPECT_EQ(opRepLimited(x, 2.0f, 2.0f), opRep(x, 2.0f)) << x;
    // five spheres in a row and no sixth
    auto row = [](float x) { return sdSphere(P(opRepLimited(x, 2.0f, 2.0f), 0, 0), 0.5f); };
    EXPECT_NEAR(row(4.0f), -0.5f, kTol);
    EXPECT_NEAR(row(-4.0f), -0.5f, kTol);
    EXPECT_NEAR(row(6.0f), 1.5f, kTol);
}

// ---------------------------------------------------------------- rotations

void expectVec(const Float3& v, float x, float y, float z, float tol = 0.0f) {
    EXPECT_NEAR(v.x, x, tol);
    EXPECT_NEAR(v.y, y, tol);
    EXPECT_NEAR(v.z, z, tol);
}

TEST(SdfVocab, RotationsAreRightHanded) {
    // 90 degrees about a coordinate axis is exact
    Float3 v = rotationAxisAngle(Float3{0, 1, 0}, 90) * Float3{1, 0, 0};
    EXPECT_EQ(v.x, 0.0f); EXPECT_EQ(v.y, 0.0f); EXPECT_EQ(v.z, -1.0f);
    expectVec(rotationAxisAngle(Float3{0, 0, 1}, 90) * Float3{1, 0, 0}, 0, 1, 0);
    expectVec(rotationAxisAngle(Float3{1, 0, 0}, 90) * Float3{0, 1, 0}, 0, 0, 1);
    expectVec(rotationAxisAngle(Float3{0, 2, 0}, -90) * Float3{1, 0, 0}, 0, 0, 1);  // axis length does not matter
    expectVec(rotationAxisAngle(Float3{0, 1, 0}, 450) * Float3{1, 0, 0}, 0, 0, -1);
    expectVec(rotationAxisAngle(Float3{0, 0, 1}, 180) * Float3{1, 2, 3}, -1, -2, 3);
    // 120 degrees about (1, 1, 1) cycles the axes x -> y -> z
    expectVec(rotationAxisAngle(Float3{1, 1, 1}, 120) * Float3{1, 0, 0}, 0, 1, 0, 1e-6f);
    expectVec(rotationAxisAngle(Float3{1, 1, 1}, 120) * Float3{0, 1, 0}, 0, 0, 1, 1e-6f);
    // 45 degrees about z
    const float h = float(std::sqrt(0.5));
    expectVec(rotationAxisAngle(Float3{0, 0, 1}, 45) * Float3{1, 0, 0}, h, h, 0, 1e-7f);
    // degenerate axes give the identity
    expectVec(rotationAxisAngle(Float3{0, 0, 0}, 30) * Float3{1, 2, 3}, 1, 2, 3);
}

TEST(SdfVocab, EulerOrderIsXThenYThenZ) {
    // x first: (0,1,0) -> (0,0,1); then y: (0,0,1) -> (1,0,0). (y first would give (0,0,1).)
    Float3 v = rotationEulerXYZ(Float3{90, 90, 0}) * Float3{0, 1, 0};
    EXPECT_EQ(v.x, 1.0f); EXPECT_EQ(v.y, 0.0f); EXPECT_EQ(v.z, 0.0f);
    // y then z: (1,0,0) -y90-> (0,0,-1) -z90-> (0,0,-1); z then y would give (0,1,0)
    expectVec(rotationEulerXYZ(Float3{0, 90, 90}) * Float3{1, 0, 0}, 0, 0, -1);
    // in general Rz * Ry * Rx
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-360, 360);
    for (int i = 0; i < 200; ++i) {
        const Float3 e{u(rng), u(rng), u(rng)};
        const Mat3 want = rotationAxisAngle(Float3{0, 0, 1}, e.z) * rotationAxisAngle(Float3{0, 1, 0}, e.y) *
                          rotationAxisAngle(Float3{1, 0, 0}, e.x);
        const Mat3 got = rotationEulerXYZ(e);
        const Float3* w[3] = {&want.r0, &want.r1, &want.r2};
        const Float3* g[3] = {&got.r0, &got.r1, &got.r2};
        for (int r = 0; r < 3; ++r) expectVec(*g[r], w[r]->x, w[r]->y, w[r]->z, 3e-7f);
    }
}

TEST(SdfVocab, RotationMatricesAreOrthonormalAndComposable) {
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(-1, 1), a(-720, 720);
    for (int i = 0; i < 200; ++i) {
        const Mat3 r = rotationAxisAngle(Float3{u(rng), u(rng), u(rng)}, a(rng));
        const Mat3 i3 = r * transpose(r);
        expectVec(i3.r0, 1, 0, 0, 3e-7f);
        expectVec(i3.r1, 0, 1, 0, 3e-7f);
        expectVec(i3.r2, 0, 0, 1, 3e-7f);
        // det = +1 (a rotation, not a reflection): r0 x r1 = r2
        const D3 c = crossd({r.r0.x, r.r0.y, r.r0.z}, {r.r1.x, r.r1.y, r.r1.z});
        EXPECT_NEAR(c.x, r.r2.x, 3e-7); EXPECT_NEAR(c.y, r.r2.y, 3e-7); EXPECT_NEAR(c.z, r.r2.z, 3e-7);
        // (A * B) v = A (B v)
        const Mat3 b = rotationEulerXYZ(Float3{a(rng), a(rng), a(rng)});
        const Float3 v{u(rng), u(rng), u(rng)};
        const Float3 lhs = (r * b) * v, rhs = r * (b * v);
        expectVec(lhs, rhs.x, rhs.y, rhs.z, 1e-6f);
    }
    const Mat3 m{{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
    const Mat3 t = transpose(m);
    expectVec(t.r0, 1, 4, 7); expectVec(t.r1, 2, 5, 8); expectVec(t.r2, 3, 6, 9);
}

// A box long in x, rotated 90 degrees about y (so long in z) and moved to t.
TEST(SdfVocab, TransformPlacesARotatedObject) {
    const Mat3 r = rotationAxisAngle(Float3{0, 1, 0}, 90);
    const Float3 t{1, 2, 3};
    auto d = [&](float x, float y, float z) { return sdBox(opTransform(P(x, y, z), transpose(r), t), Float3{2, 0.5f, 0.5f}); };
    EXPECT_NEAR(d(1, 2, 3 + 1.9f), -0.1f, kTol);    // along the long axis, now z
    EXPECT_NEAR(d(1, 2, 3 - 2.5f), 0.5f, kTol);
    EXPECT_NEAR(d(1 + 1.9f, 2, 3), 1.4f, kTol);     // the old long axis is short now
    EXPECT_NEAR(d(1, 2 + 1.5f, 3), 1.0f, kTol);
    // the identity transform is a translation
    for (const Vec3<float>& p : randomPoints(100, -3, 3, 21)) {
        const Vec3<float> a = opTransform(p, Mat3{}, t), b = opTranslate(p, t);
        EXPECT_EQ(a.x, b.x); EXPECT_EQ(a.y, b.y); EXPECT_EQ(a.z, b.z);
    }
}

// ---------------------------------------------------------------- materials

TEST(SdfVocab, ParameterisedMaterialsWithBuiltinParametersAreTheFixedBits) {
    std::vector<Vec3<float>> pts = randomPoints(100000, -40, 40, 23);
    for (const Vec3<float>& p : randomPoints(50000, -1, 1, 29)) pts.push_back(p);
    for (float x = -3; x <= 3; x += 0.25f)  // cell corners and stripe zeros, exactly
        for (float z = -3; z <= 3; z += 0.25f) pts.push_back(P(x, -x, z));
    pts.push_back(P(-0.0f, 0.0f, -0.0f));
    for (const Vec3<float>& p : pts) {
        const Vec3<float> c0 = checkerAlbedo(p), c1 = checkerAlbedo(p, Float3{0.30f, 0.30f, 0.30f}, Float3{0.12f, 0.12f, 0.12f}, 1.0f);
        const Vec3<float> s0 = stripesAlbedo(p),
                          s1 = stripesAlbedo(p, Float3{0.40f, 0.12f, 0.06f}, Float3{0.42f, 0.36f, 0.22f}, 14.0f, Float3{1, 1, 0});
        const Vec3<float> p0 = paletteAlbedo(p),
                          p1 = paletteAlbedo(p, Float3{0.5f, 0.5f, 0.5f}, Float3{0.5f, 0.5f, 0.5f}, Float3{1, 1, 1},
                                             Float3{0.0f, 0.33f, 0.67f}, Float3{0.25f, 0.6f, 0.0f}, 0.35f);
        const Vec3<float>* pairs[3][2] = {{&c0, &c1}, {&s0, &s1}, {&p0, &p1}};
        for (auto& pr : pairs)
            ASSERT_TRUE(sameBits(pr[0]->x, pr[1]->x) && sameBits(pr[0]->y, pr[1]->y) && sameBits(pr[0]->z, pr[1]->z))
                << "at (" << p.x << "," << p.y << "," << p.z << ")";
    }
}

TEST(SdfVocab, ParameterisedMaterialsAnalytic) {
    const Float3 a{0.9f, 0.1f, 0.2f}, b{0.05f, 0.6f, 0.3f};
    // scale 2: cells 0.5 wide
    EXPECT_EQ(checkerAlbedo(P(0.25f, 7, 0.25f), a, b, 2.0f).x, 0.9f);
    EXPECT_EQ(checkerAlbedo(P(0.75f, 7, 0.25f), a, b, 2.0f).x, 0.05f);
    EXPECT_EQ(checkerAlbedo(P(-0.25f, 7, 0.25f), a, b, 2.0f).y, 0.6f);
    EXPECT_EQ(checkerAlbedo(P(-0.25f, 7, -0.25f), a, b, 2.0f).z, 0.2f);
    EXPECT_EQ(checkerAlbedo(P(1.25f, 0, 0.6f), a, b, 2.0f).x, 0.05f);  // floor(2.5) + floor(1.2) = 3
    // stripes across z, period 2*pi/freq = 1: a for z in (0, 0.5), b in (0.5, 1)
    const float twoPi = 6.2831853f;
    EXPECT_EQ(stripesAlbedo(P(5, 5, 0.25f), a, b, twoPi, Float3{0, 0, 1}).x, 0.9f);
    EXPECT_EQ(stripesAlbedo(P(5, 5, 0.75f), a, b, twoPi, Float3{0, 0, 1}).x, 0.05f);
    EXPECT_EQ(stripesAlbedo(P(5, 5, -0.25f), a, b, twoPi, Float3{0, 0, 1}).y, 0.6f);
    // palette: gain * (a + b cos(2 pi (c s + d))), s = dot(p, dir)
    const Float3 pa{0.4f, 0.5f, 0.6f}, pb{0.3f, 0.2f, 0.4f}, pc{1.0f, 2.0f, 0.5f}, pd{0.1f, 0.2f, 0.3f}, dir{0, 0.3f, 0.9f};
    for (const Vec3<float>& p : randomPoints(100, -2, 2, 31)) {
        const Vec3<float> got = paletteAlbedo(p, pa, pb, pc, pd, dir, 0.8f);
        const double s = 0.3 * p.y + 0.9 * p.z;
        EXPECT_NEAR(got.x, 0.8 * (0.4 + 0.3 * std::cos(2 * 3.14159265358979323846 * (1.0 * s + 0.1))), 2e-6);
        EXPECT_NEAR(got.y, 0.8 * (0.5 + 0.2 * std::cos(2 * 3.14159265358979323846 * (2.0 * s + 0.2))), 2e-6);
        EXPECT_NEAR(got.z, 0.8 * (0.6 + 0.4 * std::cos(2 * 3.14159265358979323846 * (0.5 * s + 0.3))), 2e-6);
    }
}

// ---------------------------------------------------------------- float against every ISA's packets

namespace {

struct Output {
    std::string name;
    vocab_cases::Kind kind;
};

std::vector<Output> outputList(const vocab_cases::Context& cx) {
    std::vector<Output> list;
    vocab_cases::forEachOutput(cx, P(0.1f, 0.2f, 0.3f), [&](const char* name, int c, float, vocab_cases::Kind k) {
        list.push_back({std::string(name) + (c ? "[" + std::to_string(c) + "]" : ""), k});
    });
    return list;
}

// Random points plus the special ones: the origin, points on the axes, on faces,
// edges and corners of the test primitives, on cell boundaries.
void agreementPoints(std::vector<float>& x, std::vector<float>& y, std::vector<float>& z) {
    const float special[] = {0.0f, -0.0f, 0.5f, -0.5f, 0.75f, 1.0f, -1.0f, 1.1f, 0.8f, 0.6f, 1.3f, 0.9f, -0.9f, 0.2f, 2.25f};
    for (float a : special)
        for (float b : special)
            for (float c : {0.0f, 1.0f, -0.75f, 0.9f}) {
                x.push_back(a); y.push_back(b); z.push_back(c);
                x.push_back(c); y.push_back(a); z.push_back(b);
            }
    std::mt19937 rng(41);
    std::uniform_real_distribution<float> u(-3, 3);
    while (x.size() % 16 != 0 || x.size() < 8192) {
        x.push_back(u(rng)); y.push_back(u(rng)); z.push_back(u(rng));
    }
}

using EvalFn = void (*)(const Mat3&, const float*, const float*, const float*, std::size_t, float*);

class VocabLanes : public ::testing::TestWithParam<Isa> {};

}  // namespace

TEST_P(VocabLanes, EveryFunctionAgreesWithFloat) {
    const Isa isa = GetParam();
    if (!cpuHasIsa(isa)) GTEST_SKIP() << "ISA " << isaName(isa) << " is not available here:\n" << cpuIsaReport();
    const EvalFn fn = isa == Isa::SSE4 ? vocab_lanes::evalSse4 : isa == Isa::AVX2 ? vocab_lanes::evalAvx2 : vocab_lanes::evalAvx512;
    const vocab_cases::Context cx{transpose(rotationEulerXYZ(Float3{30, -45, 60}))};
    const std::vector<Output> outs = outputList(cx);
    std::vector<float> x, y, z;
    agreementPoints(x, y, z);
    const std::size_t n = x.size(), K = outs.size();
    std::vector<float> lanes(K * n, -12345.0f);
    fn(cx.inv, x.data(), y.data(), z.data(), n, lanes.data());
    std::vector<int> mismatches(K, 0), skipped(K, 0);
    const Float3 sd = vocab_cases::stripeDir();
    for (std::size_t i = 0; i < n; ++i) {
        std::vector<float> one;
        vocab_cases::forEachOutput(cx, P(x[i], y[i], z[i]), [&](const char*, int, float v, vocab_cases::Kind) { one.push_back(v); });
        ASSERT_EQ(one.size(), K);
        for (std::size_t k = 0; k < K; ++k) {
            const float f = one[k], l = lanes[k * n + i];
            bool ok = f == l || (std::isnan(f) && std::isnan(l));
            if (!ok && outs[k].kind == vocab_cases::Trig) ok = std::fabs(f - l) <= vocab_cases::kTrigTol;
            if (!ok && outs[k].kind == vocab_cases::StripeSign) {
                // the colours may differ only where the sine is within rounding of zero
                const bool builtin = outs[k].name.rfind("stripesAlbedo_params", 0) != 0;
                const double arg = builtin ? 14.0 * (double(x[i]) + double(y[i]))
                                           : vocab_cases::kStripeFreq * (sd.x * double(x[i]) + sd.y * double(y[i]));
                ok = std::fabs(std::sin(arg)) < 1e-5;
                if (ok) ++skipped[k];
            }
            if (!ok && ++mismatches[k] <= 3)
                ADD_FAILURE() << isaName(isa) << " " << outs[k].name << " at (" << x[i] << "," << y[i] << "," << z[i]
                              << "): float " << f << ", lanes " << l;
        }
    }
    // within one ISA, the parameterised materials with the built-in parameters are the fixed bits
    for (std::size_t k = 0; k < K; ++k) {
        const std::string& nm = outs[k].name;
        const auto pos = nm.find("_builtin");
        if (pos == std::string::npos) continue;
        const std::string fixedName = nm.substr(0, pos) + nm.substr(pos + 8);
        std::size_t f = 0;
        while (f < K && outs[f].name != fixedName) ++f;
        ASSERT_LT(f, K) << fixedName;
        for (std::size_t i = 0; i < n; ++i)
            ASSERT_TRUE(sameBits(lanes[k * n + i], lanes[f * n + i])) << isaName(isa) << " " << nm << " at " << i;
    }
    std::cout << "[ figures  ] " << isaName(isa) << ": " << K << " outputs x " << n << " points\n";
}

// Packets raise to a power with their own log2 and exp2 (detail/lane_ops.hpp),
// the scalar oracle with std::pow: gamma and specular must agree to float
// rounding, and to the 8-bit level almost everywhere.
TEST_P(VocabLanes, PowPositiveAgreesWithStdPow) {
    const Isa isa = GetParam();
    if (!cpuHasIsa(isa)) GTEST_SKIP() << "ISA " << isaName(isa) << " is not available here:\n" << cpuIsaReport();
    using PowFn = void (*)(const float*, float, std::size_t, float*);
    const PowFn fn = isa == Isa::SSE4 ? vocab_lanes::powSse4 : isa == Isa::AVX2 ? vocab_lanes::powAvx2 : vocab_lanes::powAvx512;
    struct Range {
        float lo, hi, e, maxRel;
        int maxLevelChanges;
    };
    // gamma 1/2.2 on colours, specular powers on cosines
    // (measured: at most 3.6e-7, 6.2e-7, 1.9e-6, 3.1e-6, 8.3e-6, 2.3e-7 apart, and 2, 0, 0, 1, 0, 0 level changes)
    const Range ranges[] = {{1e-3f, 1.2f, 1.0f / 2.2f, 1e-6f, 8}, {1e-6f, 1e-3f, 1.0f / 2.2f, 1.5e-6f, 4},
                            {0.5f, 1.0f, 32.0f, 4e-6f, 4},         {0.0f, 1.0f, 16.0f, 6e-6f, 4},
                            {0.9f, 1.0f, 1000.0f, 2e-5f, 4},       {1.0f, 100.0f, 1.0f / 2.2f, 1e-6f, 0}};
    std::mt19937 rng(7);
    const std::size_t n = 1u << 18;
    std::vector<float> x(n), out(n);
    for (const Range& r : ranges) {
        std::uniform_real_distribution<float> u(r.lo, r.hi);
        for (float& v : x) v = u(rng);
        fn(x.data(), r.e, n, out.data());
        double worst = 0;
        int changes = 0;
        auto level = [](float c) { return int(std::min(std::max(c, 0.0f), 1.0f) * 255.0f + 0.5f); };
        for (std::size_t i = 0; i < n; ++i) {
            const double ref = std::pow(double(x[i]), double(r.e));
            if (ref > 1e-30) worst = std::max(worst, std::fabs(out[i] - ref) / ref);
            changes += level(out[i]) != level(std::pow(x[i], r.e));
        }
        EXPECT_LT(worst, r.maxRel) << isaName(isa) << " x^" << r.e << " on [" << r.lo << ", " << r.hi << "]";
        EXPECT_LE(changes, r.maxLevelChanges) << isaName(isa) << " x^" << r.e << " on [" << r.lo << ", " << r.hi << "]";
        std::cout << "[ figures  ] " << isaName(isa) << " x^" << r.e << " on [" << r.lo << ", " << r.hi
                  << "]: largest relative difference " << worst << ", 8-bit level changes " << changes << " of " << n << "\n";
    }
    // the edges: 0 and NaN give 0, below FLT_MIN and huge inputs stay finite, 1 gives 1
    alignas(64) float edge[16] = {0.0f, std::nanf(""), 1e-40f, 1.0f, 3e38f, 1e-30f, 0.25f, 4.0f,
                                  0.0f, 0.0f,          0.0f,   0.0f, 0.0f, 0.0f,  0.0f,  0.0f};
    alignas(64) float got[16];
    for (float e : {1.0f / 2.2f, 32.0f}) {
        fn(edge, e, 16, got);
        EXPECT_EQ(got[0], 0.0f);
        EXPECT_EQ(got[1], 0.0f);
        EXPECT_TRUE(std::isfinite(got[2]) && got[2] >= 0.0f && got[2] < 1e-15f) << got[2];
        EXPECT_NEAR(got[3], 1.0f, 1e-6f);
        EXPECT_TRUE(std::isfinite(got[4]) && got[4] > 1e17f) << got[4];
        EXPECT_NEAR(got[6], std::pow(0.25f, e), 1e-6f * std::pow(0.25f, e));
        EXPECT_NEAR(got[7], std::pow(4.0f, e), 1e-6f * std::pow(4.0f, e));
    }
}

INSTANTIATE_TEST_SUITE_P(Isas, VocabLanes, ::testing::Values(Isa::SSE4, Isa::AVX2, Isa::AVX512),
                         [](const ::testing::TestParamInfo<Isa>& p) { return std::string(isaName(p.param)); });
