// The signed distance vocabulary (docs/renderer.md section 2), the hero map (section 3)
// and the materials, instantiated with T = float. Expected distances are worked
// out by hand from the geometry (not from the formulas under test); the bound
// 2e-6 is a few float ulps of values of order 1.
#include <gtest/gtest.h>

#include <cmath>

#include "foundation_support.hpp"
#include "sdfmarch/materials.hpp"
#include "sdfmarch/scenes.hpp"
#include "sdfmarch/sdf.hpp"

using namespace sdfmarch;

namespace {
constexpr float kTol = 2e-6f;
Vec3<float> P(float x, float y, float z) { return {x, y, z}; }
}  // namespace

TEST(Sdf, SphereIsDistanceToCentreMinusRadius) {
    EXPECT_NEAR(sdSphere(P(3, 4, 0), 2.0f), 3.0f, kTol);    // 3-4-5 triangle
    EXPECT_NEAR(sdSphere(P(0, 0, 0), 2.0f), -2.0f, kTol);   // centre: -r
    EXPECT_NEAR(sdSphere(P(0, -2, 0), 2.0f), 0.0f, kTol);   // on the surface
    EXPECT_NEAR(sdSphere(P(1, 2, 2), 1.0f), 2.0f, kTol);    // |(1,2,2)| = 3
}

TEST(Sdf, PlaneYIsHeight) {
    EXPECT_EQ(sdPlaneY(P(5, -2.5f, 7)), -2.5f);
    EXPECT_EQ(sdPlaneY(P(-100, 3, 1e6f)), 3.0f);
    EXPECT_EQ(sdPlaneY(P(1, 0, 1)), 0.0f);
}

// Box of half size (1, 2, 3) with rounding 0.25: the rounded box is the inner
// box (0.75, 1.75, 2.75) grown by 0.25.
TEST(Sdf, RoundBoxInsideFaceEdgeCorner) {
    const Float3 b{1, 2, 3};
    const float rr = 0.25f;
    // inside: the nearest face is x = 1 (distance 1 from the centre)
    EXPECT_NEAR(sdRoundBox(P(0, 0, 0), b, rr), -1.0f, kTol);
    EXPECT_NEAR(sdRoundBox(P(0.9f, 0, 0), b, rr), -0.1f, kTol);
    EXPECT_NEAR(sdRoundBox(P(0, -1.5f, 0.4f), b, rr), -0.5f, kTol);
    // faces: flat part, distance along the axis
    EXPECT_NEAR(sdRoundBox(P(1.5f, 0.3f, -0.2f), b, rr), 0.5f, kTol);
    EXPECT_NEAR(sdRoundBox(P(0.1f, -2.75f, 1.0f), b, rr), 0.75f, kTol);
    EXPECT_NEAR(sdRoundBox(P(0, 0, 3), b, rr), 0.0f, kTol);
    // edge (x, y round, z inside): distance to the rounding cylinder around (0.75, 1.75)
    EXPECT_NEAR(sdRoundBox(P(1.3f, 2.3f, 0), b, rr), float(0.55 * std::sqrt(2.0) - 0.25), kTol);
    EXPECT_NEAR(sdRoundBox(P(-1.3f, 2.3f, 1), b, rr), float(0.55 * std::sqrt(2.0) - 0.25), kTol);
    // corner: distance to the rounding sphere around (0.75, 1.75, 2.75)
    EXPECT_NEAR(sdRoundBox(P(2, 3, 4), b, rr), float(1.25 * std::sqrt(3.0) - 0.25), kTol);
    EXPECT_NEAR(sdRoundBox(P(-2, 3, -4), b, rr), float(1.25 * std::sqrt(3.0) - 0.25), kTol);
    // the sharp corner of the unrounded box lies outside the rounded one
    EXPECT_NEAR(sdRoundBox(P(1, 2, 3), b, rr), float(0.25 * std::sqrt(3.0) - 0.25), kTol);
    // rr = 0 is the sharp box: its corner is on the surface
    EXPECT_NEAR(sdRoundBox(P(1, 2, 3), b, 0.0f), 0.0f, kTol);
}

// Torus around the y axis, R = 2, tube radius 0.5.
TEST(Sdf, TorusY) {
    EXPECT_NEAR(sdTorusY(P(2, 0, 0), 2.0f, 0.5f), -0.5f, kTol);          // on the centre circle
    EXPECT_NEAR(sdTorusY(P(1.2f, 0.3f, 1.6f), 2.0f, 0.5f), -0.2f, kTol);  // |xz| = 2, 0.3 above it
    EXPECT_NEAR(sdTorusY(P(3, 0, 0), 2.0f, 0.5f), 0.5f, kTol);
    EXPECT_NEAR(sdTorusY(P(0, 0.5f, 2), 2.0f, 0.5f), 0.0f, kTol);        // top of the tube
    EXPECT_NEAR(sdTorusY(P(0, 0, 0), 2.0f, 0.5f), 1.5f, kTol);           // the hole's centre
    EXPECT_NEAR(sdTorusY(P(0, 1, 0), 2.0f, 0.5f), float(std::sqrt(5.0) - 0.5), kTol);
    EXPECT_NEAR(sdTorusY(P(0, 0, -1.5f), 2.0f, 0.5f), 0.0f, kTol);       // inner rim
}

// Capsule from a to b with radius 0.5.
TEST(Sdf, CapsuleBothCapsAndMiddle) {
    const Float3 a{0, 0, 0}, b{0, 2, 0};
    EXPECT_NEAR(sdCapsule(P(1, 1, 0), a, b, 0.5f), 0.5f, kTol);           // middle: radial distance
    EXPECT_NEAR(sdCapsule(P(0, 1, 0.25f), a, b, 0.5f), -0.25f, kTol);     // inside the middle
    EXPECT_NEAR(sdCapsule(P(0, -1, 0), a, b, 0.5f), 0.5f, kTol);          // below cap a
    EXPECT_NEAR(sdCapsule(P(0.6f, -0.8f, 0), a, b, 0.5f), 0.5f, kTol);    // cap a, oblique
    EXPECT_NEAR(sdCapsule(P(0, 3.5f, 0), a, b, 0.5f), 1.0f, kTol);        // above cap b
    EXPECT_NEAR(sdCapsule(P(1, 3, 1), a, b, 0.5f), float(std::sqrt(3.0) - 0.5), kTol);  // cap b, oblique
    // a tilted capsule: (2, 1, 2) is 1 from the segment x in [1, 3], y = z = 1
    EXPECT_NEAR(sdCapsule(P(2, 1, 2), Float3{1, 1, 1}, Float3{3, 1, 1}, 0.5f), 0.5f, kTol);
    EXPECT_NEAR(sdCapsule(P(4, 1, 1), Float3{1, 1, 1}, Float3{3, 1, 1}, 0.5f), 0.5f, kTol);
    EXPECT_NEAR(sdCapsule(P(0, 1, 1), Float3{1, 1, 1}, Float3{3, 1, 1}, 0.5f), 0.5f, kTol);
}

// smin: never above min(a, b), at most k/4 below it, exactly min when |a - b| >= k
// (the bound is the polynomial's maximum dip h(1-h)k = k/4 at h = 1/2).
TEST(Sdf, SminBounds) {
    int exactCases = 0;
    for (float k : {0.05f, 0.3f, 1.0f, 2.5f})
        for (float a = -3.0f; a <= 3.0f; a += 0.173f)
            for (float b = -3.0f; b <= 3.0f; b += 0.131f) {
                const float s = smin(a, b, k), m = std::fmin(a, b);
                const float ulp = 4e-7f * std::fmax(1.0f, std::fmax(std::fabs(a), std::fabs(b)));
                ASSERT_LE(s, m + ulp) << "a=" << a << " b=" << b << " k=" << k;
                ASSERT_GE(s, m - k / 4 - ulp) << "a=" << a << " b=" << b << " k=" << k;
                if (std::fabs(a - b) >= k) {
                    ASSERT_NEAR(s, m, ulp) << "a=" << a << " b=" << b << " k=" << k;
                    ++exactCases;
                }
            }
    EXPECT_GT(exactCases, 1000);
    // the full dip at a == b
    EXPECT_NEAR(smin(0.7f, 0.7f, 0.3f), 0.7f - 0.075f, kTol);
    EXPECT_NEAR(smin(-1.0f, -1.0f, 2.0f), -1.5f, kTol);
    // symmetric in a and b
    EXPECT_NEAR(smin(0.2f, 0.35f, 0.3f), smin(0.35f, 0.2f, 0.3f), kTol);
    // inside the blend: h = 0.5 + 0.5*(0.35-0.2)/0.3 = 0.75: mix(0.35, 0.2, 0.75) - 0.3*0.75*0.25
    EXPECT_NEAR(smin(0.2f, 0.35f, 0.3f), 0.2375f - 0.05625f, kTol);
}

TEST(Sdf, UnionNearerWinsAndTieKeepsLowerId) {
    Dist<float> ground{0.5f, 0.0f}, blob{0.25f, 1.0f}, torus{0.5f, 2.0f};
    EXPECT_EQ(opU(ground, blob).id, 1.0f);
    EXPECT_EQ(opU(ground, blob).d, 0.25f);
    EXPECT_EQ(opU(blob, ground).id, 1.0f);
    // exact tie: the first argument, which by the scenes' convention is the lower id
    EXPECT_EQ(opU(ground, torus).id, 0.0f);
    EXPECT_EQ(opU(blob, Dist<float>{0.25f, 3.0f}).id, 1.0f);
    // a chain in ascending id order keeps the lowest id among equal distances
    Dist<float> r{1.0f, 0.0f};
    r = opU(r, Dist<float>{1.0f, 1.0f});
    r = opU(r, Dist<float>{1.0f, 2.0f});
    r = opU(r, Dist<float>{1.0f, 3.0f});
    EXPECT_EQ(r.id, 0.0f);
    r = opU(Dist<float>{2.0f, 0.0f}, Dist<float>{1.0f, 1.0f});
    r = opU(r, Dist<float>{1.0f, 2.0f});
    EXPECT_EQ(r.id, 1.0f);
}

// The hero map at points inside each object: the id and the analytic distance.
TEST(Sdf, HeroMapIdsAndDistances) {
    HeroScene h;
    // blob sphere centre: -1 (the box is 0.607 away, more than k = 0.3 from -1)
    Dist<float> d = h.map(P(0, 1, 0));
    EXPECT_EQ(d.id, 1.0f);
    EXPECT_NEAR(d.d, -1.0f, kTol);
    // blob box centre: -0.55 (the sphere is 0.32 away)
    d = h.map(P(1.15f, 0.65f, 0.55f));
    EXPECT_EQ(d.id, 1.0f);
    EXPECT_NEAR(d.d, -0.55f, kTol);
    // torus: on the tube's centre circle, x = -2.1 + 0.75
    d = h.map(P(-1.35f, 0.3f, 0.9f));
    EXPECT_EQ(d.id, 2.0f);
    EXPECT_NEAR(d.d, -0.3f, 1e-5f);
    d = h.map(P(-2.1f, 0.3f, 0.9f - 0.75f));
    EXPECT_EQ(d.id, 2.0f);
    EXPECT_NEAR(d.d, -0.3f, 1e-5f);
    // capsule: the segment's midpoint and both end points
    d = h.map(P(1.8f, 0.975f, -1.95f));
    EXPECT_EQ(d.id, 3.0f);
    EXPECT_NEAR(d.d, -0.35f, 1e-5f);
    d = h.map(P(2.2f, 0.35f, -1.6f));
    EXPECT_EQ(d.id, 3.0f);
    EXPECT_NEAR(d.d, -0.35f, 1e-5f);
    d = h.map(P(1.4f, 1.6f, -2.3f));
    EXPECT_EQ(d.id, 3.0f);
    EXPECT_NEAR(d.d, -0.35f, 1e-5f);
    // under the ground, far from everything
    d = h.map(P(10, -1, 10));
    EXPECT_EQ(d.id, 0.0f);
    EXPECT_NEAR(d.d, -1.0f, kTol);
    // high above the blob: nearest is the sphere (3 away), not the ground (5)
    d = h.map(P(0, 5, 0));
    EXPECT_EQ(d.id, 1.0f);
    EXPECT_NEAR(d.d, 3.0f, kTol);
    // far out over the ground at height 0.4: the ground is nearest
    d = h.map(P(-8, 0.4f, 6));
    EXPECT_EQ(d.id, 0.0f);
    EXPECT_NEAR(d.d, 0.4f, kTol);
}

// Between the welded sphere and box the blob is the smooth minimum of both:
// never above either distance, at most k/4 = 0.075 below the nearer.
TEST(Sdf, HeroBlobWeldBounds) {
    HeroScene h;
    int blended = 0;
    for (float x = 0.3f; x <= 1.2f; x += 0.05f)
        for (float y = 0.8f; y <= 1.4f; y += 0.05f) {
            Vec3<float> p(x, y, 0.3f);
            float ds = sdSphere(p - Vec3<float>(0, 1, 0), 1.0f);
            float db = sdRoundBox(p - Vec3<float>(1.15f, 0.65f, 0.55f), Float3{0.55f, 0.55f, 0.55f}, 0.1f);
            float m = std::fmin(ds, db);
            Dist<float> d = h.map(p);
            if (d.id != 1.0f) continue;  // ground nearer
            EXPECT_LE(d.d, m + kTol);
            EXPECT_GE(d.d, m - 0.075f - kTol);
            if (std::fabs(ds - db) < 0.3f) ++blended;
        }
    EXPECT_GT(blended, 5);
}

TEST(Materials, CheckerParityIncludingNegativeCoordinates) {
    struct Case {
        float x, z;
        bool even;
    } cases[] = {
        {0.5f, 0.5f, true},    {1.5f, 0.5f, false},  {-0.5f, 0.5f, false}, {-0.5f, -0.5f, true},
        {-1.5f, 0.5f, true},   {-0.25f, -3.75f, false}, {2.5f, -1.5f, true}, {-7.9f, -2.1f, false},
        {-7.9f, -1.1f, true},  {1.0f, 0.0f, false},  {0.0f, 0.0f, true},    {123.5f, -77.5f, false},
    };
    for (const Case& c : cases) {
        Vec3<float> a = checkerAlbedo(P(c.x, 0.0f, c.z));
        const float want = c.even ? 0.30f : 0.12f;
        EXPECT_EQ(a.x, want) << "x=" << c.x << " z=" << c.z;
        EXPECT_EQ(a.y, want);
        EXPECT_EQ(a.z, want);
    }
}

TEST(Materials, StripesSign) {
    // 14*(x+y): 1.4 -> sin > 0; 3.5 -> sin < 0; 0 -> not > 0; -1.4 -> < 0; -4.2 -> > 0
    struct Case {
        float x, y;
        bool red;
    } cases[] = {{0.05f, 0.05f, true}, {0.15f, 0.1f, false}, {0.0f, 0.0f, false}, {-0.05f, -0.05f, false},
                 {-0.2f, -0.1f, true}, {1.0f, -0.95f, true}};
    for (const Case& c : cases) {
        Vec3<float> a = stripesAlbedo(P(c.x, c.y, 3.0f));
        if (c.red) {
            EXPECT_EQ(a.x, 0.40f); EXPECT_EQ(a.y, 0.12f); EXPECT_EQ(a.z, 0.06f);
        } else {
            EXPECT_EQ(a.x, 0.42f); EXPECT_EQ(a.y, 0.36f); EXPECT_EQ(a.z, 0.22f);
        }
    }
}

TEST(Materials, PaletteFormula) {
    // 0.35 * (0.5 + 0.5*cos(2*pi*(s + d))), s = 0.6*y + 0.25*x; bound 1e-5 covers float cos of arguments < 10.
    auto want = [](double x, double y, double d) {
        double s = 0.6 * y + 0.25 * x;
        return 0.35 * (0.5 + 0.5 * std::cos(2 * fdn::kPi * (s + d)));
    };
    // s = 0: (0.35, 0.35*(0.5+0.5*cos(2pi*0.33)), same for 0.67 by symmetry)
    Vec3<float> a = paletteAlbedo(P(0, 0, 5));
    EXPECT_NEAR(a.x, 0.35f, 1e-6f);
    EXPECT_NEAR(a.y, want(0, 0, 0.33), 1e-5);  // 0.0907
    EXPECT_NEAR(a.z, want(0, 0, 0.67), 1e-5);  // equal to y: cos(2pi*0.67) = cos(2pi*0.33)
    EXPECT_NEAR(a.y, 0.0907, 1e-4);
    for (Vec3<float> p : {P(1, 0.5f, 0), P(-2, 1.7f, 3), P(0.4f, 2.0f, -1)}) {
        Vec3<float> c = paletteAlbedo(p);
        EXPECT_NEAR(c.x, want(p.x, p.y, 0.00), 1e-5);
        EXPECT_NEAR(c.y, want(p.x, p.y, 0.33), 1e-5);
        EXPECT_NEAR(c.z, want(p.x, p.y, 0.67), 1e-5);
    }
}

TEST(Materials, HeroAlbedoByMaterialId) {
    HeroScene h;
    Vec3<float> p = P(-0.5f, 0.6f, 0.5f);  // checker cell -1 (odd); stripes 14*(x+y) = 1.4: red
    Vec3<float> g = h.albedoAt(p, 0.0f);
    EXPECT_EQ(g.x, 0.12f);
    Vec3<float> b = h.albedoAt(p, 1.0f);
    Vec3<float> pb = paletteAlbedo(p);
    EXPECT_EQ(b.x, pb.x); EXPECT_EQ(b.y, pb.y); EXPECT_EQ(b.z, pb.z);
    Vec3<float> t = h.albedoAt(p, 2.0f);
    EXPECT_EQ(t.x, 0.40f);
    EXPECT_EQ(t.y, 0.12f);
    EXPECT_EQ(t.z, 0.06f);
    Vec3<float> c = h.albedoAt(p, 3.0f);
    EXPECT_EQ(c.x, 0.06f); EXPECT_EQ(c.y, 0.16f); EXPECT_EQ(c.z, 0.40f);
}
