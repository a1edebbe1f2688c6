// The lane vocabulary as a scene outside namespace sdfmarch sees it: ScalarLane
// (what the scalar renderer calls scenes with) finds sdfmarch's functions by
// argument-dependent lookup, as batches find xsimd's, and Vec3 takes a float
// on either side of + - * / for every lane type.
#include <gtest/gtest.h>

#include <cmath>
#include <xsimd/xsimd.hpp>

#include "sdfmarch/builtin.hpp"

using sdfmarch::Float3;
using sdfmarch::ScalarLane;
using sdfmarch::Vec3;

namespace elsewhere {  // a user's namespace: no using-directive, unqualified calls

template <class T>
T mirroredDistance(const T& x) {
    return abs(x) - T(0.25f);  // for T = float this would be C's int abs(int)
}
template <class T>
T vocabulary(const T& x) {
    return min(max(sqrt(abs(x)), floor(x)), T(10.0f)) + select(x < T(0.0f), T(1.0f), T(0.0f));
}

// A scene that uses them, for the scalar renderer.
struct MirroredBalls {
    template <class T>
    sdfmarch::Dist<T> map(const sdfmarch::Vec3<T>& p) const {
        const sdfmarch::Vec3<T> q(abs(p.x), p.y, p.z);
        return {sdSphere(q - sdfmarch::Vec3<T>(Float3{0.6f, 0, 0}), 0.5f), T(1.0f)};
    }
    template <class T>
    sdfmarch::Vec3<T> albedoAt(const sdfmarch::Vec3<T>&, const T&) const {
        return sdfmarch::Vec3<T>(Float3{1, 1, 1});
    }
};

}  // namespace elsewhere

TEST(Lanes, ScalarLaneFindsSdfmarchFunctionsFromAnyNamespace) {
    // abs(-0.75f) as C's int abs(int) would be 0: the mirror would be wrong by 0.75.
    EXPECT_FLOAT_EQ(elsewhere::mirroredDistance(ScalarLane(-0.75f)).v, 0.5f);
    EXPECT_FLOAT_EQ(elsewhere::mirroredDistance(ScalarLane(0.75f)).v, 0.5f);
    EXPECT_FLOAT_EQ(elsewhere::vocabulary(ScalarLane(-2.25f)).v, 1.5f + 1.0f);
    EXPECT_FLOAT_EQ(elsewhere::vocabulary(ScalarLane(6.5f)).v, 6.0f);
    EXPECT_FLOAT_EQ(elsewhere::vocabulary(ScalarLane(400.0f)).v, 10.0f);
}

TEST(Lanes, BatchesAndScalarLaneAgreeOnTheSameUnqualifiedCode) {
    using B = xsimd::batch<float, xsimd::sse2>;  // baseline x86-64: no ISA flags needed
    const float xs[] = {-2.25f, -0.75f, 0.0f, 6.5f};
    const B bx = B::load_unaligned(xs);
    alignas(16) float out[4];
    elsewhere::vocabulary(bx).store_aligned(out);
    for (int i = 0; i < 4; ++i) EXPECT_FLOAT_EQ(out[i], elsewhere::vocabulary(ScalarLane(xs[i])).v) << xs[i];
    elsewhere::mirroredDistance(bx).store_aligned(out);
    for (int i = 0; i < 4; ++i) EXPECT_FLOAT_EQ(out[i], elsewhere::mirroredDistance(ScalarLane(xs[i])).v) << xs[i];
}

TEST(Lanes, ScalarRendererCallsScenesWithScalarLane) {
    // The ray x = -0.6 (mirror image of the sphere at +0.6) must hit: with
    // int abs the mirrored sphere would be missing.
    const elsewhere::MirroredBalls scene;
    EXPECT_NEAR(sdfmarch::fieldDistance(scene, Vec3<float>(-0.6f, 0.0f, 0.0f)), -0.5f, 1e-6f);
    EXPECT_NEAR(sdfmarch::fieldDistance(scene, Vec3<float>(0.6f, 0.0f, 0.0f)), -0.5f, 1e-6f);
    EXPECT_NEAR(sdfmarch::sceneMap(scene, Vec3<float>(-1.6f, 0.0f, 0.0f)).d, 0.5f, 1e-6f);
    sdfmarch::RenderSettings s;
    s.width = 33;
    s.height = 9;
    std::vector<int32_t> ids(std::size_t(s.width) * std::size_t(s.height));
    sdfmarch::RenderTarget t;
    t.aov.id = ids.data();
    sdfmarch::RenderOptions o;
    o.isaAuto = false;
    o.isa = sdfmarch::Isa::Scalar;
    sdfmarch::render(scene, sdfmarch::Camera::lookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30), s, t, o);
    // The middle row: both balls are hit, symmetric about the centre column.
    const std::size_t row = std::size_t(4) * std::size_t(s.width);
    int hitsLeft = 0, hitsRight = 0;
    for (int x = 0; x < s.width; ++x) {
        EXPECT_EQ(ids[row + std::size_t(x)], ids[row + std::size_t(s.width - 1 - x)]) << "column " << x;
        if (ids[row + std::size_t(x)] == 1) (x < s.width / 2 ? hitsLeft : hitsRight)++;
    }
    EXPECT_GT(hitsLeft, 0);
    EXPECT_EQ(hitsLeft, hitsRight);
}

template <class T>
void expectVecScalarArithmetic(const char* what) {
    const Vec3<T> v(Float3{1.0f, 2.0f, 4.0f});
    auto x = [](const Vec3<T>& a) {
        alignas(64) float lanes[64];
        if constexpr (std::is_same<T, float>::value) return a.x;
        else if constexpr (std::is_same<T, ScalarLane>::value) return a.x.v;
        else {
            a.x.store_aligned(lanes);
            return lanes[0];
        }
    };
    // A float on either side of each operator, with no T(...) around it.
    EXPECT_FLOAT_EQ(x(v * 0.5f), 0.5f) << what;
    EXPECT_FLOAT_EQ(x(0.5f * v), 0.5f) << what;
    EXPECT_FLOAT_EQ(x(v / 4.0f), 0.25f) << what;
    EXPECT_FLOAT_EQ(x(4.0f / v), 4.0f) << what;
    EXPECT_FLOAT_EQ(x(v + 1.5f), 2.5f) << what;
    EXPECT_FLOAT_EQ(x(1.5f + v), 2.5f) << what;
    EXPECT_FLOAT_EQ(x(v - 3.0f), -2.0f) << what;
    EXPECT_FLOAT_EQ(x(3.0f - v), 2.0f) << what;
    EXPECT_FLOAT_EQ(x(vmax(v - 3.0f, 0.0f)), 0.0f) << what;
    EXPECT_FLOAT_EQ(x(vmin(v, 0.25f)), 0.25f) << what;
    // And with a lane, as before.
    EXPECT_FLOAT_EQ(x(v * T(2.0f)), 2.0f) << what;
    EXPECT_FLOAT_EQ(x(T(2.0f) * v), 2.0f) << what;
}

TEST(Lanes, Vec3TakesAFloatOnEitherSideForEveryLaneType) {
    expectVecScalarArithmetic<float>("float");
    expectVecScalarArithmetic<ScalarLane>("ScalarLane");
    expectVecScalarArithmetic<xsimd::batch<float, xsimd::sse2>>("batch<float, sse2>");
}

// The scalar renderer renders a built-in scene exactly as the float vocabulary does.
TEST(Lanes, ScalarLaneFieldEqualsFloatField) {
    const sdfmarch::HeroScene hero;
    for (float x = -3.0f; x <= 3.0f; x += 0.37f)
        for (float z = -3.0f; z <= 3.0f; z += 0.41f) {
            const Vec3<float> p(x, 0.45f, z);
            const sdfmarch::Dist<float> f = hero.map(p);
            const sdfmarch::Dist<float> l = sdfmarch::sceneMap(hero, p);
            EXPECT_EQ(f.d, l.d) << x << "," << z;
            EXPECT_EQ(f.id, l.id) << x << "," << z;
            EXPECT_EQ(hero.dist(p), sdfmarch::fieldDistance(hero, p)) << x << "," << z;
            const Vec3<float> a = hero.albedoAt(p, f.id), b = sdfmarch::sceneAlbedo(hero, p, f.id);
            EXPECT_EQ(a.x, b.x);
            EXPECT_EQ(a.y, b.y);
            EXPECT_EQ(a.z, b.z);
        }
}
