// The scalar oracle's loops (docs/renderer.md sections 4, 6, 7) on small scenes whose
// answers can be worked out by hand, and the per-stage field-sample counts of
// a render. Each expected figure is derived in a comment next to it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "foundation_support.hpp"
#include "sdfmarch/builtin.hpp"
#include "sdfmarch/detail/scalar/scalar_renderer.hpp"

using namespace sdfmarch;
using namespace sdfmarch::detail;  // white-box: the frame context and the kernels

namespace {
FrameContext context(const RenderSettings& s = RenderSettings()) { return makeFrameContext(Camera::heroDefault(), s); }
RenderSettings verticalLight() {
    RenderSettings s;
    s.lightDir = {0, 1, 0};
    return s;
}
}  // namespace

// ---- primary march ----

// Along the axis the first step lands exactly on the surface:
// d(0.1) = 4.9, t = 5 - 1 = 4, then d = 0 < surfEps*4: hit in 2 steps.
TEST(March, SphereOnAxisHitsInTwoSteps) {
    fdn::SphereScene sc;
    FrameContext ctx = context();
    scalar::MarchResult m = scalar::march(sc, ctx, Vec3<float>(0, 0, 5), Vec3<float>(0, 0, -1), 0.1f);
    EXPECT_TRUE(m.hit);
    EXPECT_NEAR(m.t, 4.0f, 1e-6f);
    EXPECT_EQ(m.steps, 2u);
    EXPECT_EQ(m.id, 1.0f);
}

// Off the axis at impact parameter b: t_exact = 5 - sqrt(1 - b^2). Sphere tracing
// never passes the surface, and stops once d < surfEps*t; the gap along the ray is
// d / cos(incidence), cos = sqrt(1 - b^2). Bound: 0 <= t_exact - t <= surfEps*t/cos + 1e-5.
TEST(March, SphereOffAxisWithinEpsilon) {
    fdn::SphereScene sc;
    FrameContext ctx = context();
    for (float b : {0.1f, 0.3f, 0.6f, 0.9f, 0.97f}) {
        scalar::MarchResult m = scalar::march(sc, ctx, Vec3<float>(b, 0, 5), Vec3<float>(0, 0, -1), 0.1f);
        const double c = std::sqrt(1.0 - double(b) * b), tExact = 5.0 - c;
        ASSERT_TRUE(m.hit) << "b=" << b;
        EXPECT_GE(tExact - m.t, -1e-5) << "b=" << b;
        EXPECT_LE(tExact - m.t, ctx.s.surfEps * m.t / c + 1e-5) << "b=" << b;
        EXPECT_GT(m.steps, 2u) << "b=" << b;  // off the axis it takes more than one stride
        // the stopping rule itself
        Vec3<float> p(b, 0, 5 - m.t);
        EXPECT_LT(sdSphere(p, 1.0f), ctx.s.surfEps * m.t);
    }
}

// Looking away from a unit sphere 5 away: d = t + 4, so t -> 2t + 4:
// 0.1, 4.2, 12.4, 28.8, 61.6 (> 40 after the 4th sample), ..., 520.8, 1045.6 (> 1000 after the 8th).
TEST(March, MissStepCountsFollowTheRecurrence) {
    fdn::SphereScene sc;
    FrameContext ctx = context();
    scalar::MarchResult m = scalar::march(sc, ctx, Vec3<float>(0, 0, 5), Vec3<float>(0, 0, 1), 0.1f);
    EXPECT_FALSE(m.hit);
    EXPECT_EQ(m.steps, 4u);
    RenderSettings far;
    far.tmax = 1000;
    m = scalar::march(sc, context(far), Vec3<float>(0, 0, 5), Vec3<float>(0, 0, 1), 0.1f);
    EXPECT_FALSE(m.hit);
    EXPECT_EQ(m.steps, 8u);
}

// A sphere 49 away: the first stride jumps to t = 49, past tmax = 40: a miss after one sample;
// with tmax = 60 the same ray hits at 49 on the second sample.
TEST(March, SurfaceBeyondTmaxIsAMiss) {
    fdn::SphereScene sc;
    sc.c = {0, 0, -50};
    scalar::MarchResult m = scalar::march(sc, context(), Vec3<float>(0, 0, 0), Vec3<float>(0, 0, -1), 0.1f);
    EXPECT_FALSE(m.hit);
    EXPECT_EQ(m.steps, 1u);
    RenderSettings s;
    s.tmax = 60;
    m = scalar::march(sc, context(s), Vec3<float>(0, 0, 0), Vec3<float>(0, 0, -1), 0.1f);
    EXPECT_TRUE(m.hit);
    EXPECT_NEAR(m.t, 49.0f, 1e-4f);
    EXPECT_EQ(m.steps, 2u);
}

// A ray parallel to the ground at height 0.01 advances 0.01 per step.
// maxSteps = 100 or 256 run out first (t stays below 3): a miss with every step used.
// With 5000 steps the relative epsilon fires once 0.01 < 0.0005*t, i.e. t > 20:
// the 1992nd sample at t = 20.01 (float accumulation over 2000 adds: +-0.01 in t, +-4 steps).
TEST(March, MaxStepsExhaustionIsAMiss) {
    fdn::PlaneScene sc;
    for (int maxSteps : {100, 256}) {
        RenderSettings s;
        s.maxSteps = maxSteps;
        scalar::MarchResult m = scalar::march(sc, context(s), Vec3<float>(0, 0.01f, 0), Vec3<float>(1, 0, 0), 0.1f);
        EXPECT_FALSE(m.hit) << maxSteps;
        EXPECT_EQ(m.steps, unsigned(maxSteps));
    }
    RenderSettings s;
    s.maxSteps = 5000;
    scalar::MarchResult m = scalar::march(sc, context(s), Vec3<float>(0, 0.01f, 0), Vec3<float>(1, 0, 0), 0.1f);
    EXPECT_TRUE(m.hit);
    EXPECT_NEAR(m.t, 20.01f, 0.01f);
    EXPECT_NEAR(double(m.steps), 1992.0, 4.0);
    EXPECT_EQ(m.id, 0.0f);
}

// Starting past tmin: t0 is where the first sample is taken (a start at 4.5 is
// inside the sphere behind its front face: d < 0 is a hit at once).
TEST(March, StartDistanceIsUsed) {
    fdn::SphereScene sc;
    scalar::MarchResult m = scalar::march(sc, context(), Vec3<float>(0, 0, 5), Vec3<float>(0, 0, -1), 4.5f);
    EXPECT_TRUE(m.hit);
    EXPECT_EQ(m.t, 4.5f);
    EXPECT_EQ(m.steps, 1u);
}

// ign(x, y) = fract(52.9829189 * fract(0.06711056*x + 0.00583715*y)), in double here;
// float evaluation amplifies the inner fract's rounding by 53: bound 2e-4.
TEST(March, InterleavedGradientNoise) {
    for (int y = 0; y < 40; y += 3)
        for (int x = 0; x < 70; x += 7) {
            double inner = 0.06711056 * x + 0.00583715 * y;
            inner -= std::floor(inner);
            double want = 52.9829189 * inner;
            want -= std::floor(want);
            float got = ign(float(x), float(y));
            EXPECT_GE(got, 0.0f);
            EXPECT_LT(got, 1.0f);
            double diff = std::fabs(got - want);
            EXPECT_LT(std::fmin(diff, 1 - diff), 2e-4) << x << "," << y;  // fract wraps at 1
        }
    EXPECT_EQ(ign(0.0f, 0.0f), 0.0f);
}

// The start dither offsets pixel (x, y)'s first sample to tmin + dither*ign(x, y).
// A 2x1 image straight down onto the plane from height 5: both rays are 22.5 deg off
// vertical (u = -+1, fl = 2.414), the ground 5/cos(22.5) = 5.41 away. ign(0, 0) = 0:
// pixel 0 marches normally; ign(1, 0) = 0.5557 puts pixel 1's start at 5.657, under
// the ground, where the first sample is a hit at t0 itself.
TEST(March, DitheredStart) {
    fdn::PlaneScene sc;
    RenderSettings s;
    s.width = 2;
    s.height = 1;
    s.dither = 10;
    Framebuffer fb = fdn::renderScalar(sc, Camera::lookAt({0, 5, 0}, {0, 0, 0}, {0, 0, -1}, 45), s);
    const double tGround = 5 / std::cos(22.5 * fdn::kPi / 180);
    double g = 52.9829189 * 0.06711056;
    g -= std::floor(g);
    EXPECT_NEAR(fb.t[0], tGround, 0.0005 * tGround / std::cos(22.5 * fdn::kPi / 180) + 1e-4);
    EXPECT_GT(fb.steps[0], 1u);
    EXPECT_EQ(fb.steps[1], 1u);
    EXPECT_NEAR(fb.t[1], 0.1 + 10 * g, 1e-3);  // float ign: 53x the rounding of its inner fract
    EXPECT_GT(fb.t[1], tGround);
    s.dither = 0;  // without dither both pixels see the same ground distance
    fb = fdn::renderScalar(sc, Camera::lookAt({0, 5, 0}, {0, 0, 0}, {0, 0, -1}, 45), s);
    EXPECT_NEAR(fb.t[1], tGround, 0.005);
    EXPECT_EQ(fb.steps[0], fb.steps[1]);
}

// ---- shadows (vertical light, o = p + 0.02*n) ----

// Open plane, light straight up: h = 0.02 + t.
// hard: t -> 2t + 0.02: 0.02, 0.06, 0.14, 0.30, 0.62, 1.26, 2.54, 5.10, 10.22 -> 20.46 > 20: 9 samples, 1.
// soft: k*h/t > 8, res = 1; t doubles while h < 0.5 (0.02, 0.06, 0.14, 0.30, 0.62), then
// +0.5 from 1.12 until > 20 (38 samples, last at 19.62): 43 samples, s = 1.
TEST(Shadow, OpenPlaneIsLitWithKnownSampleCounts) {
    fdn::PlaneScene sc;
    FrameContext ctx = context(verticalLight());
    Vec3<float> lig(ctx.lig);
    unsigned nh = 0, ns = 0;
    EXPECT_EQ(scalar::calcHardShadow(sc, ctx, Vec3<float>(0.3f, 0.02f, -0.7f), lig, nh), 1.0f);
    EXPECT_EQ(scalar::calcSoftShadow(sc, ctx, Vec3<float>(0.3f, 0.02f, -0.7f), lig, ns), 1.0f);
    EXPECT_EQ(nh, 9u);
    EXPECT_EQ(ns, 43u);
    // shadowSteps caps the soft loop; all steps used still means lit
    RenderSettings s = verticalLight();
    s.shadowSteps = 10;
    FrameContext c10 = context(s);
    ns = 0;
    EXPECT_EQ(scalar::calcSoftShadow(sc, c10, Vec3<float>(0, 0.02f, 0), lig, ns), 1.0f);
    EXPECT_EQ(ns, 10u);
    // with the default sun (elevation 44.7 deg) an open plane is lit too: k*h/t >= 8*lig.y > 1
    FrameContext def = context();
    ns = nh = 0;
    EXPECT_EQ(scalar::calcSoftShadow(sc, def, Vec3<float>(5, 0.02f, 5), Vec3<float>(def.lig), ns), 1.0f);
    EXPECT_EQ(scalar::calcHardShadow(sc, def, Vec3<float>(5, 0.02f, 5), Vec3<float>(def.lig), nh), 1.0f);
}

// Under a floating box (y in [0.5, 1.5]) the ray reaches the box at t = 0.48
// (samples at 0.02, 0.06, 0.14, 0.30, then h = 0.18 from the box): 5 samples, shadow 0.
TEST(Shadow, UnderABoxIsDark) {
    fdn::BoxOnPlaneScene sc;
    sc.c = {0, 1, 0};
    FrameContext ctx = context(verticalLight());
    Vec3<float> lig(ctx.lig);
    unsigned nh = 0, ns = 0;
    EXPECT_EQ(scalar::calcHardShadow(sc, ctx, Vec3<float>(0, 0.02f, 0), lig, nh), 0.0f);
    EXPECT_EQ(scalar::calcSoftShadow(sc, ctx, Vec3<float>(0, 0.02f, 0), lig, ns), 0.0f);
    EXPECT_EQ(nh, 5u);
    EXPECT_EQ(ns, 5u);
}

// Points on the ground moving from x = 0.8125 (lit) to x = 0.4125 (under the box,
// whose side face is x = 0.5, top y = 1.5): soft shadow 1 at the start, 0 at the end,
// never increasing, strictly decreasing through the penumbra. With a = x - 0.5 the
// continuous minimum of h/t along the ray is the sine of the angle to the box's top
// edge, a / sqrt(a^2 + 1.48^2): a lower bound of the sampled minimum. The loop steps by
// h = a along the side face, so one sample lies within a below the top: an upper bound
// 8a / (1.48 - a), when the 64 shadow steps reach the top (about 1/a + 6 of them are
// needed: a >= 0.02). s is smoothstep of the clamped minimum. Hard shadow: 1 for x > 0.5, 0 below.
TEST(Shadow, SoftShadowDecreasesIntoThePenumbra) {
    fdn::BoxOnPlaneScene sc;
    sc.c = {0, 1, 0};
    FrameContext ctx = context(verticalLight());
    Vec3<float> lig(ctx.lig);
    auto smooth = [](double r) {
        r = fdn::clamp01(r);
        return r * r * (3 - 2 * r);
    };
    std::vector<float> soft;
    int penumbra = 0;
    for (int i = 0; i <= 16; ++i) {
        const float x = 0.8125f - 0.025f * float(i);
        unsigned n = 0;
        const float s = scalar::calcSoftShadow(sc, ctx, Vec3<float>(x, 0.02f, 0), lig, n);
        const float h = scalar::calcHardShadow(sc, ctx, Vec3<float>(x, 0.02f, 0), lig, n);
        EXPECT_EQ(h, x > 0.5f ? 1.0f : 0.0f) << "x=" << x;
        if (x > 0.5f) {
            const double a = x - 0.5;
            EXPECT_GE(s, smooth(8 * a / std::sqrt(a * a + 1.48 * 1.48)) - 1e-5) << "x=" << x;
            if (a >= 0.02) {
                EXPECT_LE(s, smooth(8 * a / (1.48 - a)) + 1e-5) << "x=" << x;
            }
        } else {
            EXPECT_EQ(s, 0.0f) << "x=" << x;
        }
        if (!soft.empty()) {
            EXPECT_LE(s, soft.back()) << "x=" << x;
            if (soft.back() < 1.0f && soft.back() > 0.0f) {
                EXPECT_LT(s, soft.back()) << "x=" << x;
            }
        }
        if (s > 0 && s < 1) ++penumbra;
        soft.push_back(s);
    }
    EXPECT_EQ(soft.front(), 1.0f);
    EXPECT_EQ(soft.back(), 0.0f);
    EXPECT_GE(penumbra, 5);
    std::printf("soft shadow from x=0.8125 to 0.4125:");
    for (float s : soft) std::printf(" %.3f", s);
    std::printf("\n");
}

// ---- ambient occlusion ----

// Open plane: map(p + h*n) = h exactly, occ = 0, ao = 1.
TEST(AO, OpenPlaneIsOne) {
    fdn::PlaneScene sc;
    FrameContext ctx = context();
    EXPECT_EQ(calcAO(sc, ctx, Vec3<float>(3, 0, -2), Vec3<float>(0, 1, 0)), 1.0f);
    EXPECT_EQ(calcAO(sc, ctx, Vec3<float>(-7.5f, 0, 11), Vec3<float>(0, 1, 0)), 1.0f);
}

// In the corner between the ground and a box wall (the box spans x in [-0.5, 0.5],
// y in [0, 1]), at distance g from the wall: map(p + h*n) = min(h, g) and
// ao = clamp(1 - 3 * sum_i (h_i - min(h_i, g)) * 0.95^i), h_i = start + range*i/(n-1),
// computed here in double; bound 1e-5 (float sums of five terms).
TEST(AO, CornerBetweenPlaneAndBox) {
    fdn::BoxOnPlaneScene sc;
    auto want = [](double g, int n, double start, double range) {
        double occ = 0, sca = 1;
        for (int i = 0; i < n; ++i) {
            double h = start + (n > 1 ? range * i / (n - 1) : 0.0);
            occ += (h - std::fmin(h, g)) * sca;
            sca *= 0.95;
        }
        return fdn::clamp01(1 - 3 * occ);
    };
    FrameContext ctx = context();
    double previous = 1.0;
    for (double g : {0.2, 0.1, 0.05, 0.02, 0.005}) {
        const float ao = calcAO(sc, ctx, Vec3<float>(float(0.5 + g), 0, 0.1f), Vec3<float>(0, 1, 0));
        EXPECT_NEAR(ao, want(g, 5, 0.01, 0.12), 1e-5) << "g=" << g;
        EXPECT_LE(ao, previous);
        previous = ao;
    }
    // g = 0.05: occ = 0.02*0.95^2 + 0.05*0.95^3 + 0.08*0.95^4 = 0.126079, ao = 0.621762
    EXPECT_NEAR(calcAO(sc, ctx, Vec3<float>(0.55f, 0, 0.1f), Vec3<float>(0, 1, 0)), 0.621762, 1e-5);
    EXPECT_LT(calcAO(sc, ctx, Vec3<float>(0.55f, 0, 0.1f), Vec3<float>(0, 1, 0)), 1.0f);
    // the settings drive the samples: 3 samples over 0.2 (h = 0.01, 0.11, 0.21)
    RenderSettings s;
    s.aoSamples = 3;
    s.aoRange = 0.2f;
    FrameContext c3 = context(s);
    EXPECT_NEAR(calcAO(sc, c3, Vec3<float>(0.55f, 0, 0.1f), Vec3<float>(0, 1, 0)), want(0.05, 3, 0.01, 0.2), 1e-5);
    s.aoSamples = 1;  // one sample at aoStart = 0.01 < g: no occlusion
    EXPECT_EQ(calcAO(sc, context(s), Vec3<float>(0.55f, 0, 0.1f), Vec3<float>(0, 1, 0)), 1.0f);
    s.aoStart = 0.3f;  // one sample at 0.3: occ = 0.25, ao = 0.25
    EXPECT_NEAR(calcAO(sc, context(s), Vec3<float>(0.55f, 0, 0.1f), Vec3<float>(0, 1, 0)), 0.25f, 1e-5f);
}

// ---- per-stage field samples of a render ----

namespace {
// Straight down onto the plane from height 5 (z-up world so the frame exists);
// vertical light, so every hit's shadow loop has the counts derived above.
Camera downCamera() { return Camera::lookAt({0, 5, 0}, {0, 0, 0}, {0, 0, -1}, 45); }
RenderSettings downSettings() {
    RenderSettings s = verticalLight();
    s.width = 15;
    s.height = 11;
    s.aoSamples = 7;
    return s;
}
struct Totals {
    uint64_t v[StageCount] = {0, 0, 0, 0};
    uint64_t steps = 0;
};
// Checks every pixel's counts and returns their sums.
Totals checkCounts(const Framebuffer& fb, unsigned normal, unsigned shadow, unsigned ao) {
    Totals t;
    for (std::size_t i = 0; i < fb.steps.size(); ++i) {
        EXPECT_EQ(fb.id[i], 0);
        EXPECT_EQ(fb.samples[StagePrimary][i], fb.steps[i]);
        EXPECT_GE(fb.steps[i], 2u);
        EXPECT_EQ(fb.samples[StageNormal][i], normal);
        EXPECT_EQ(fb.samples[StageShadow][i], shadow);
        EXPECT_EQ(fb.samples[StageAO][i], ao);
        for (int k = 0; k < StageCount; ++k) t.v[k] += fb.samples[k][i];
        t.steps += fb.steps[i];
    }
    return t;
}
void checkStats(const RenderStats& st, const Totals& t, std::size_t pixels) {
    EXPECT_EQ(st.pixels, pixels);
    EXPECT_EQ(st.primarySteps, t.steps);
    for (int k = 0; k < StageCount; ++k) {
        EXPECT_EQ(st.stage[k].samples, t.v[k]) << stageName(k);
    }
}
}  // namespace

TEST(StageSamples, PerStageCountsOnThePlane) {
    fdn::PlaneScene sc;
    RenderStats st;
    // all stages, soft shadows, tetra normals: 4 + 43 + 7 per hit
    Framebuffer fb = fdn::renderScalar(sc, downCamera(), downSettings(), &st);
    checkStats(st, checkCounts(fb, 4, 43, 7), 15 * 11);
    // the centre pixel's ray is straight down: 2 steps (see March.SphereOnAxisHitsInTwoSteps)
    EXPECT_EQ(fb.steps[5 * 15 + 7], 2u);
    EXPECT_NEAR(fb.t[5 * 15 + 7], 5.0f, 1e-5f);

    RenderSettings s = downSettings();
    s.normals = NormalMethod::Central;
    s.stages.shadows = ShadowMode::Hard;
    fb = fdn::renderScalar(sc, downCamera(), s, &st);
    checkStats(st, checkCounts(fb, 6, 9, 7), 15 * 11);

    s = downSettings();
    s.stages.shadows = ShadowMode::Off;
    s.stages.ao = false;
    fb = fdn::renderScalar(sc, downCamera(), s, &st);
    checkStats(st, checkCounts(fb, 4, 0, 0), 15 * 11);

    s = downSettings();
    s.view = View::Normals;  // only the normal is needed
    fb = fdn::renderScalar(sc, downCamera(), s, &st);
    checkStats(st, checkCounts(fb, 4, 0, 0), 15 * 11);

    for (View v : {View::Depth, View::Steps}) {  // no shading at all
        s.view = v;
        fb = fdn::renderScalar(sc, downCamera(), s, &st);
        checkStats(st, checkCounts(fb, 0, 0, 0), 15 * 11);
    }

    s = downSettings();
    s.stages = Stages::none();  // the silhouette needs no normal
    fb = fdn::renderScalar(sc, downCamera(), s, &st);
    checkStats(st, checkCounts(fb, 0, 0, 0), 15 * 11);

    s = downSettings();
    s.stages = Stages::none();
    s.stages.ao = true;  // AO alone still needs the normal
    fb = fdn::renderScalar(sc, downCamera(), s, &st);
    checkStats(st, checkCounts(fb, 4, 0, 7), 15 * 11);
}

// types.hpp documents StageStats::laneSlots as "W * packet evaluations (== samples
// for scalar)": the scalar oracle evaluates one lane per sample.
TEST(StageSamples, ScalarLaneSlotsEqualSamples) {
    fdn::PlaneScene sc;
    RenderStats st;
    fdn::renderScalar(sc, downCamera(), downSettings(), &st);
    for (int k = 0; k < StageCount; ++k) {
        EXPECT_GT(st.stage[k].samples, 0u) << stageName(k);
        EXPECT_EQ(st.stage[k].laneSlots, st.stage[k].samples) << stageName(k);
        EXPECT_DOUBLE_EQ(st.laneUtilisation(k), 1.0);
    }
}

// With aa = 2 a pixel's counts are the sums over its four samples (records kept).
TEST(StageSamples, AntiAliasedCountsAreSums) {
    fdn::PlaneScene sc;
    RenderSettings s = downSettings();
    s.aa = 2;
    RenderStats st;
    Framebuffer fb = fdn::renderScalar(sc, downCamera(), s, &st, true);
    checkStats(st, checkCounts(fb, 16, 4 * 43, 28), 15 * 11);
    EXPECT_EQ(st.raySamples, uint64_t(15 * 11 * 4));
    for (std::size_t i = 0; i < fb.steps.size(); ++i) {
        unsigned steps = 0;
        for (int k = 0; k < 4; ++k) {
            const SampleRecord& r = fb.records[i * 4 + std::size_t(k)];
            steps += r.steps;
            EXPECT_EQ(r.samples[StagePrimary], r.steps);
            EXPECT_EQ(r.samples[StageShadow], 43u);
        }
        EXPECT_EQ(fb.steps[i], steps);
    }
}

// The hero with every default stage: misses spend only primary samples; hits
// 4 normal + 5 AO + between 1 and shadowSteps shadow samples.
TEST(StageSamples, HeroHitsAndMisses) {
    RenderSettings s;
    s.width = 64;
    s.height = 36;
    Framebuffer fb(s.width, s.height, true);
    RenderStats st = renderBuiltin(SceneId::Hero, Camera::heroDefault(), s, fb.target(), fdn::scalarOptions());
    int misses = 0, hits = 0;
    uint64_t shadowSum = 0;
    for (std::size_t i = 0; i < fb.steps.size(); ++i) {
        EXPECT_EQ(fb.samples[StagePrimary][i], fb.steps[i]);
        if (fb.id[i] < 0) {
            ++misses;
            EXPECT_EQ(fb.samples[StageNormal][i], 0u);
            EXPECT_EQ(fb.samples[StageShadow][i], 0u);
            EXPECT_EQ(fb.samples[StageAO][i], 0u);
        } else {
            ++hits;
            EXPECT_EQ(fb.samples[StageNormal][i], 4u);
            EXPECT_EQ(fb.samples[StageAO][i], 5u);
            EXPECT_GE(fb.samples[StageShadow][i], 1u);
            EXPECT_LE(fb.samples[StageShadow][i], 64u);
        }
        shadowSum += fb.samples[StageShadow][i];
    }
    EXPECT_GT(misses, 0);
    EXPECT_GT(hits, 0);
    EXPECT_EQ(st.stage[StageShadow].samples, shadowSum);
    EXPECT_EQ(st.stage[StageNormal].samples, uint64_t(4 * hits));
    EXPECT_EQ(st.stage[StageAO].samples, uint64_t(5 * hits));
}
