// Normals (docs/renderer.md section 5), both methods, against analytic gradients.
// Bound: 1e-3 rad. With normalEps = 5e-4 the differences are of order 1e-3
// while a float distance near |p| ~ 3 is exact to ~2e-7, so the estimate is
// good to ~3e-4 rad; a wrong stencil sign or axis gives errors of order 1 rad.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "foundation_support.hpp"
#include "sdfmarch/detail/shading/shading.hpp"
#include "sdfmarch/scenes.hpp"

using namespace sdfmarch;
using fdn::D3;

namespace {
constexpr double kAngle = 1e-3;
constexpr float kEps = 0.0005f;  // the contract's normalEps

D3 toD3(const Vec3<float>& v) { return {v.x, v.y, v.z}; }

// Both methods at p, each checked against the unit vector `want`.
template <class Scene>
void checkBoth(const Scene& scene, Vec3<float> p, D3 want, const std::string& what, double* worst = nullptr) {
    Vec3<float> nt = calcNormal(scene, p, kEps);
    Vec3<float> nc = calcNormalCentral(scene, p, kEps);
    const double at = fdn::angleBetween(toD3(nt), want), ac = fdn::angleBetween(toD3(nc), want);
    EXPECT_LT(at, kAngle) << what << " (tetra)";
    EXPECT_LT(ac, kAngle) << what << " (central)";
    EXPECT_NEAR(fdn::len(toD3(nt)), 1.0, 1e-6) << what;
    EXPECT_NEAR(fdn::len(toD3(nc)), 1.0, 1e-6) << what;
    if (worst) *worst = std::fmax(*worst, std::fmax(at, ac));
}

// Counts field evaluations, to hold each method to its sample count.
struct CountingSphere {
    mutable int calls = 0;
    template <class T>
    Dist<T> map(const Vec3<T>& p) const {
        ++calls;
        return {sdSphere(p, 1.0f), T(1.0f)};
    }
    template <class T>
    Vec3<T> albedoAt(const Vec3<T>&, const T&) const {
        return Vec3<T>(Float3{1, 1, 1});
    }
};
}  // namespace

TEST(Normals, SphereMatchesRadialDirection) {
    fdn::SphereScene sc;
    sc.c = {0.5f, 1.0f, -0.25f};
    sc.r = 1.5f;
    double worst = 0;
    int n = 0;
    // points on the surface over a grid of directions (including the poles)
    for (int i = 0; i <= 12; ++i)
        for (int j = 0; j < 24; ++j) {
            const double th = fdn::kPi * i / 12, ph = 2 * fdn::kPi * j / 24;
            D3 dir{std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)};
            Vec3<float> p(float(sc.c.x + sc.r * dir.x), float(sc.c.y + sc.r * dir.y), float(sc.c.z + sc.r * dir.z));
            checkBoth(sc, p, dir, "sphere dir " + std::to_string(i) + "," + std::to_string(j), &worst);
            ++n;
        }
    // slightly off the surface (a hit is within surfEps * t of it) the gradient is the same
    D3 dir = fdn::norm(D3{1, 2, -0.5});
    for (float off : {-0.002f, 0.002f, 0.01f}) {
        Vec3<float> p(float(sc.c.x + (sc.r + off) * dir.x), float(sc.c.y + (sc.r + off) * dir.y),
                      float(sc.c.z + (sc.r + off) * dir.z));
        checkBoth(sc, p, dir, "sphere offset", &worst);
    }
    RecordProperty("worst_angle_rad", std::to_string(worst));
    std::printf("sphere: %d points, worst angle %.3g rad (bound %.0e)\n", n, worst, kAngle);
}

TEST(Normals, PlaneIsUp) {
    fdn::PlaneScene sc;
    for (Vec3<float> p : {Vec3<float>(0, 0, 0), Vec3<float>(12.5f, 0.001f, -7.25f), Vec3<float>(-30, -0.0005f, 18)}) {
        Vec3<float> nt = calcNormal(sc, p, kEps), nc = calcNormalCentral(sc, p, kEps);
        // the plane is linear: both stencils give (0, 1, 0) up to rounding
        EXPECT_NEAR(nt.x, 0.0f, 1e-3f); EXPECT_NEAR(nt.y, 1.0f, 1e-6f); EXPECT_NEAR(nt.z, 0.0f, 1e-3f);
        EXPECT_NEAR(nc.x, 0.0f, 1e-3f); EXPECT_NEAR(nc.y, 1.0f, 1e-6f); EXPECT_NEAR(nc.z, 0.0f, 1e-3f);
        checkBoth(sc, p, D3{0, 1, 0}, "plane");
    }
}

TEST(Normals, BoxFacesAreAxes) {
    fdn::BoxOnPlaneScene sc;  // rounded box centred (0, 3, 0), lifted off the ground
    sc.c = {0, 3, 0};
    sc.b = {1, 1, 1};
    sc.rr = 0.3f;  // flat faces where the other coordinates are within 0.7 of the centre
    const struct {
        Vec3<float> p;
        D3 n;
    } faces[] = {
        {{1.0f, 3.2f, 0.1f}, {1, 0, 0}},    {{-1.0f, 2.5f, -0.6f}, {-1, 0, 0}}, {{0.3f, 4.0f, 0.1f}, {0, 1, 0}},
        {{-0.4f, 2.0f, 0.65f}, {0, -1, 0}}, {{0.2f, 3.1f, 1.0f}, {0, 0, 1}},    {{-0.5f, 3.3f, -1.0f}, {0, 0, -1}},
    };
    for (const auto& f : faces) checkBoth(sc, f.p, f.n, "box face");
    // On the rounded edge between +x and +y the normal is the diagonal. The tetra
    // stencil's truncation error on a cylinder of radius R is e/(2R) = 4.8e-4 rad here
    // (its off-diagonal Hessian term does not cancel), still inside the bound.
    const float cx = 1.0f - 0.3f, cy = 4.0f - 0.3f;  // rounding cylinder axis
    Vec3<float> pe(cx + 0.3f * float(std::sqrt(0.5)), cy + 0.3f * float(std::sqrt(0.5)), 0.2f);
    checkBoth(sc, pe, fdn::norm(D3{1, 1, 0}), "box edge");
}

// The hero's blob far from the weld is a plain sphere: top and side.
TEST(Normals, HeroSphere) {
    HeroScene h;
    checkBoth(h, Vec3<float>(0, 2, 0), D3{0, 1, 0}, "hero blob top");
    checkBoth(h, Vec3<float>(-1, 1, 0), D3{-1, 0, 0}, "hero blob -x side");
    D3 dir = fdn::norm(D3{-1, 1, -1});
    checkBoth(h, Vec3<float>(float(dir.x), float(1 + dir.y), float(dir.z)), dir, "hero blob diagonal");
}

// A zero-length gradient gives n = (0, 1, 0) exactly, with both methods.
TEST(Normals, ZeroSumGivesUp) {
    for (float value : {1.0f, -3.5f, 0.0f}) {
        fdn::ConstantScene sc;
        sc.value = value;
        for (Vec3<float> p : {Vec3<float>(0, 0, 0), Vec3<float>(3, -2, 1)}) {
            Vec3<float> nt = calcNormal(sc, p, kEps), nc = calcNormalCentral(sc, p, kEps);
            EXPECT_EQ(nt.x, 0.0f); EXPECT_EQ(nt.y, 1.0f); EXPECT_EQ(nt.z, 0.0f);
            EXPECT_EQ(nc.x, 0.0f); EXPECT_EQ(nc.y, 1.0f); EXPECT_EQ(nc.z, 0.0f);
            EXPECT_FALSE(std::isnan(nt.x) || std::isnan(nc.x));
        }
    }
}

TEST(Normals, SampleCounts) {
    CountingSphere sc;
    calcNormal(sc, Vec3<float>(0, 1, 0), kEps);
    EXPECT_EQ(sc.calls, 4);
    sc.calls = 0;
    calcNormalCentral(sc, Vec3<float>(0, 1, 0), kEps);
    EXPECT_EQ(sc.calls, 6);
}

// The stencil offset follows normalEps: a box face near an edge tells a wide
// stencil from a narrow one.
TEST(Normals, EpsilonIsUsed) {
    // 0.01 below a sharp box edge, a stencil of 0.05 reaches over the edge and the
    // estimate tilts toward +y by atan(0.04/0.06) = 0.59 rad; 5e-4 stays on the face.
    fdn::BoxOnPlaneScene box;
    box.c = {0, 2, 0};
    box.b = {1, 1, 1};
    Vec3<float> pf(1.0f, 2.99f, 0.0f);  // +x face, 0.01 below the +y edge
    Vec3<float> nWide = calcNormalCentral(box, pf, 0.05f), nNarrow = calcNormalCentral(box, pf, 0.0005f);
    EXPECT_LT(fdn::angleBetween(toD3(nNarrow), D3{1, 0, 0}), kAngle);
    EXPECT_NEAR(fdn::angleBetween(toD3(nWide), D3{1, 0, 0}), std::atan(0.04 / 0.06), 1e-4);
    nWide = calcNormal(box, pf, 0.05f);
    nNarrow = calcNormal(box, pf, 0.0005f);
    EXPECT_LT(fdn::angleBetween(toD3(nNarrow), D3{1, 0, 0}), kAngle);
    EXPECT_GT(fdn::angleBetween(toD3(nWide), D3{1, 0, 0}), 0.05);
}
