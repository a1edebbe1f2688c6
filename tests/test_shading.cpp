// Shading rules (docs/renderer.md sections 8 and 9) on single pixels. A 1x1 image's
// only ray is the camera's centre ray (u = v = 0), so ro, rd, the hit point and
// the normal are known in advance; the expected colour is computed here in
// double from the contract's formulas (not by calling shadeHit).
//
// Bounds: 1e-4 on float colours after gamma (float evaluation of pow/exp and
// the hit t being short of the surface by at most surfEps*t/cos, which moves the
// fog by < 1e-5 at t = 2.8); 8-bit values within 1 level of the double result
// and exactly the contract's rounding of the renderer's own float colour.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "foundation_support.hpp"
#include "sdfmarch/builtin.hpp"
#include "sdfmarch/detail/shading/shading.hpp"

using namespace sdfmarch;
using namespace sdfmarch::detail;  // white-box: the frame context and the kernels
using fdn::D3;

namespace {
constexpr double kTol = 1e-4;

struct Pixel {
    D3 rgb;
    int byte[4];
    float t, shadow, ao;
    int id;
    D3 n, albedo;
    unsigned steps;
};

template <class Scene>
Pixel renderPixel(const Scene& sc, const Camera& cam, RenderSettings s) {
    s.width = s.height = 1;
    Framebuffer fb = fdn::renderScalar(sc, cam, s);
    Pixel p;
    p.rgb = {fb.rgb[0], fb.rgb[1], fb.rgb[2]};
    for (int k = 0; k < 4; ++k) p.byte[k] = fb.rgba8[std::size_t(k)];
    p.t = fb.t[0];
    p.shadow = fb.shadow[0];
    p.ao = fb.ao[0];
    p.id = fb.id[0];
    p.n = {fb.normal[0], fb.normal[1], fb.normal[2]};
    p.albedo = {fb.albedo[0], fb.albedo[1], fb.albedo[2]};
    p.steps = fb.steps[0];
    return p;
}

void expectColour(const Pixel& p, D3 want, const std::string& what, double tol = kTol) {
    EXPECT_NEAR(p.rgb.x, want.x, tol) << what;
    EXPECT_NEAR(p.rgb.y, want.y, tol) << what;
    EXPECT_NEAR(p.rgb.z, want.z, tol) << what;
    const double w[3] = {want.x, want.y, want.z}, g[3] = {p.rgb.x, p.rgb.y, p.rgb.z};
    for (int k = 0; k < 3; ++k) {
        EXPECT_LE(std::abs(p.byte[k] - fdn::byteOf(w[k])), 1) << what << " channel " << k;
        EXPECT_EQ(p.byte[k], fdn::byteOf(g[k])) << what << " channel " << k << ": 8-bit rule";
    }
    EXPECT_EQ(p.byte[3], 255) << what << ": alpha";
}

// The hit colour of docs/renderer.md section 8.2, in double.
D3 contractHit(const RenderSettings& s, D3 matAlbedo, D3 n, D3 rd, double t, double sha, double ao) {
    const Stages& st = s.stages;
    const D3 lig = fdn::norm(fdn::d3(s.lightDir)), sun = fdn::d3(s.sunCol), sky = fdn::d3(s.skyCol);
    const bool lit = st.diffuse || st.specular;
    D3 col;
    if (lit) {
        const double dif = fdn::clamp01(fdn::dot(n, lig));
        const D3 alb = st.materials ? matAlbedo : D3{0.3, 0.3, 0.3};
        D3 lin{0, 0, 0};
        if (st.diffuse) lin = sun * (2.2 * dif * sha) + sky * (0.6 * (0.5 + 0.5 * n.y) * ao);
        col = fdn::mul(alb, lin);
        if (st.specular) {
            const D3 hal = fdn::norm(lig - rd);
            col = col + sun * (0.6 * std::pow(fdn::clamp01(fdn::dot(n, hal)), 32) * dif * sha);
        }
    } else {
        col = (st.materials ? matAlbedo : D3{1, 1, 1}) * (sha * ao);
    }
    if (st.fog) col = fdn::mixv(col, fdn::d3(s.fogCol), 1 - std::exp(-0.0005 * t * t * t));
    if (st.gamma) col = fdn::gammaV(col, 2.2);
    return col;
}

D3 contractMiss(const RenderSettings& s, D3 rd) {
    D3 col{0, 0, 0};
    if (s.stages.diffuse || s.stages.specular) col = D3{0.7, 0.7, 0.9} - D3{1, 1, 1} * (0.3 * std::fmax(rd.y, 0.0));
    if (s.stages.gamma) col = fdn::gammaV(col, 2.2);
    return col;
}

// Looking down at 45 degrees onto the ground point ta = (1.5, 0, 0.5) (checker
// cell floor(1.5) + floor(0.5) = 1: odd, albedo 0.12) from distance d.
const D3 kTa{1.5, 0, 0.5};
Camera groundCamera(double d, D3 dir = D3{0, 1, 1}) {
    dir = fdn::norm(dir);
    D3 ro = kTa + dir * d;
    return Camera::lookAt({float(ro.x), float(ro.y), float(ro.z)}, {float(kTa.x), float(kTa.y), float(kTa.z)}, {0, 1, 0},
                          45);
}
D3 groundRay(const Camera& c) { return fdn::norm(fdn::d3(c.ta) - fdn::d3(c.ro)); }

// Every stage combination that changes the formula's shape, on the open ground.
Stages stagesOf(bool diffuse, bool specular, bool materials, bool fog, bool gamma) {
    Stages st;
    st.diffuse = diffuse;
    st.specular = specular;
    st.materials = materials;
    st.fog = fog;
    st.gamma = gamma;
    return st;
}
}  // namespace

// The hit itself: ground id, t = d within the epsilon (cos of incidence 0.707),
// n = (0, 1, 0), checker albedo 0.12, open sky: shadow 1 and ao 1.
TEST(Shading, OpenGroundHitFacts) {
    fdn::PlaneScene sc;
    const double d = 2 * std::sqrt(2.0);
    Pixel p = renderPixel(sc, groundCamera(d), RenderSettings());
    EXPECT_EQ(p.id, 0);
    EXPECT_LE(p.t, d + 1e-5);
    EXPECT_GE(p.t, d - 0.0005 * d / std::sqrt(0.5) - 1e-5);
    EXPECT_NEAR(p.n.x, 0, 1e-3); EXPECT_NEAR(p.n.y, 1, 1e-6); EXPECT_NEAR(p.n.z, 0, 1e-3);
    EXPECT_FLOAT_EQ(float(p.albedo.x), 0.12f);
    EXPECT_EQ(p.shadow, 1.0f);
    EXPECT_EQ(p.ao, 1.0f);
}

TEST(Shading, LitAndUnlitRulesOnOpenGround) {
    fdn::PlaneScene sc;
    const Camera cam = groundCamera(2 * std::sqrt(2.0));
    const D3 rd = groundRay(cam);
    int combos = 0;
    for (int mask = 0; mask < 32; ++mask) {
        RenderSettings s;
        s.stages = stagesOf(mask & 1, mask & 2, mask & 4, mask & 8, mask & 16);
        Pixel p = renderPixel(sc, cam, s);
        D3 want = contractHit(s, D3{0.12, 0.12, 0.12}, D3{0, 1, 0}, rd, p.t, 1, 1);
        expectColour(p, want, "stages " + stagesText(s.stages));
        ++combos;
    }
    EXPECT_EQ(combos, 32);
}

// Figures worked by hand for a few of them.
TEST(Shading, HandWorkedPixels) {
    fdn::PlaneScene sc;
    const Camera cam = groundCamera(2 * std::sqrt(2.0));
    RenderSettings s;
    s.stages = Stages::none();
    s.stages.materials = true;  // unlit: albedo * sha * ao = 0.12; 255*0.12 = 30.6 -> 31
    Pixel p = renderPixel(sc, cam, s);
    EXPECT_FLOAT_EQ(float(p.rgb.x), 0.12f);
    EXPECT_EQ(p.byte[0], 31);
    s.stages.gamma = true;  // 0.12^(1/2.2) = exp(ln(0.12)/2.2) = 0.381457 -> 97
    p = renderPixel(sc, cam, s);
    EXPECT_NEAR(p.rgb.x, 0.381457, 1e-5);
    EXPECT_EQ(p.byte[0], 97);
    s.stages = Stages::none();  // unlit without materials: white
    p = renderPixel(sc, cam, s);
    EXPECT_EQ(p.rgb.x, 1.0);
    EXPECT_EQ(p.byte[0], 255);
    s.stages = Stages::none();
    s.stages.diffuse = true;  // unlit albedo 0.3 (materials off), diffuse only, no gamma:
    // 0.3 * (2.2 * lig.y * sun + 0.6 * sky); lig.y = 0.70/sqrt(0.995) = 0.701757
    p = renderPixel(sc, cam, s);
    const double ly = 0.70 / std::sqrt(0.995);
    EXPECT_NEAR(p.rgb.x, 0.3 * (2.2 * ly * 1.30 + 0.6 * 0.40), 1e-5);
    EXPECT_NEAR(p.rgb.y, 0.3 * (2.2 * ly * 1.00 + 0.6 * 0.60), 1e-5);
    EXPECT_NEAR(p.rgb.z, 0.3 * (2.2 * ly * 0.70 + 0.6 * 1.15), 1e-5);
}

// Materials off: the lit albedo is unlitAlbedo (0.3) instead of the checker's 0.12.
TEST(Shading, MaterialsOffUsesUnlitAlbedo) {
    fdn::PlaneScene sc;
    const Camera cam = groundCamera(2 * std::sqrt(2.0));
    RenderSettings s;
    s.stages.materials = false;
    Pixel p = renderPixel(sc, cam, s);
    EXPECT_NEAR(p.albedo.x, 0.3, 1e-7);
    expectColour(p, contractHit(s, D3{0.12, 0.12, 0.12}, D3{0, 1, 0}, groundRay(cam), p.t, 1, 1), "materials off");
    s.stages.materials = true;
    Pixel q = renderPixel(sc, cam, s);
    EXPECT_GT(p.rgb.x, q.rgb.x + 0.05);  // 0.3 against 0.12 shows through
    s.unlitAlbedo = {0.5f, 0.25f, 0.125f};  // the setting is used
    s.stages.materials = false;
    p = renderPixel(sc, cam, s);
    EXPECT_NEAR(p.albedo.y, 0.25, 1e-7);
}

// Fog at a known distance: t = 10 gives 1 - exp(-0.0005 * 1000) = 0.393469.
TEST(Shading, FogAmountAtKnownDistance) {
    fdn::PlaneScene sc;
    const Camera cam = groundCamera(10);
    RenderSettings s;
    s.stages = Stages::none();
    s.stages.materials = true;
    s.stages.fog = true;
    Pixel p = renderPixel(sc, cam, s);
    const double f = 1 - std::exp(-0.5);
    // against the exact distance: the hit is short by <= 0.0005*10/0.707, fog moves by < 7e-4
    EXPECT_NEAR(p.rgb.x, 0.12 + (0.70 - 0.12) * f, 1e-3);
    EXPECT_NEAR(p.rgb.z, 0.12 + (0.90 - 0.12) * f, 1e-3);
    // against the hit's own t, tightly
    expectColour(p, contractHit(s, D3{0.12, 0.12, 0.12}, D3{0, 1, 0}, groundRay(cam), p.t, 1, 1), "fog t=10");
    // the density is a setting
    s.fogDensity = 0.002f;
    p = renderPixel(sc, cam, s);
    const double f2 = 1 - std::exp(-0.002 * double(p.t) * p.t * p.t);
    EXPECT_NEAR(p.rgb.x, 0.12 + (0.70 - 0.12) * f2, kTol);
}

// Under a floating box with the light straight down onto the ground, the hit is in
// full shadow (sha = 0) but open to the sky above (ao = 1: the box is 0.5 away).
// The camera looks in low (direction (0, 0.3, 1)) so it passes under the box.
TEST(Shading, ShadowedGround) {
    fdn::BoxOnPlaneScene sc;
    sc.c = {1.5f, 1.0f, 0.5f};
    const Camera cam = groundCamera(3, D3{0, 0.3, 1});
    const D3 rd = groundRay(cam);
    for (ShadowMode mode : {ShadowMode::Hard, ShadowMode::Soft}) {
        RenderSettings s;
        s.lightDir = {0, 1, 0};
        s.stages.shadows = mode;
        Pixel p = renderPixel(sc, cam, s);
        EXPECT_EQ(p.id, 0);
        EXPECT_EQ(p.shadow, 0.0f);
        EXPECT_EQ(p.ao, 1.0f);
        // lit: only the sky term survives, the sun and specular are shadowed
        expectColour(p, contractHit(s, D3{0.12, 0.12, 0.12}, D3{0, 1, 0}, rd, p.t, 0, 1), "shadowed lit");
        s.stages = Stages::none();
        s.stages.shadows = mode;
        s.stages.materials = true;  // unlit: 0.12 * 0 * 1
        p = renderPixel(sc, cam, s);
        EXPECT_EQ(p.rgb.x, 0.0);
        EXPECT_EQ(p.byte[0], 0);
        s.stages.shadows = ShadowMode::Off;  // off: sha = 1
        p = renderPixel(sc, cam, s);
        EXPECT_EQ(p.shadow, 1.0f);
        EXPECT_FLOAT_EQ(float(p.rgb.x), 0.12f);
    }
}

// Ambient occlusion scales the sky term (lit) and the albedo (unlit): a hit 0.05
// from a box wall has ao < 1 (0.62 at the surface, see test_march_shadow_ao).
TEST(Shading, OccludedGround) {
    fdn::BoxOnPlaneScene sc;
    sc.c = {1.5f - 0.55f, 0.5f, 0.5f};  // wall x = 1.45, 0.05 from ta
    const Camera cam = groundCamera(3, D3{0.3, 1, 1});
    const D3 rd = groundRay(cam);
    RenderSettings s;
    s.stages.shadows = ShadowMode::Off;
    Pixel p = renderPixel(sc, cam, s);
    EXPECT_EQ(p.id, 0);
    EXPECT_LT(p.ao, 0.7f);
    EXPECT_GT(p.ao, 0.55f);
    expectColour(p, contractHit(s, D3{0.12, 0.12, 0.12}, D3{0, 1, 0}, rd, p.t, 1, p.ao), "ao lit");
    s.stages = Stages::none();
    s.stages.ao = true;  // unlit: 1 * ao
    p = renderPixel(sc, cam, s);
    EXPECT_NEAR(p.rgb.x, p.ao, 1e-7);
    EXPECT_LT(p.rgb.x, 0.7);
}

// Misses: lit stages give the sky gradient (no fog), unlit black. rd.y = 0.7071.
TEST(Shading, MissColour) {
    fdn::PlaneScene sc;
    const Camera cam = Camera::lookAt({0, 1, 0}, {0, 2, 1}, {0, 1, 0}, 45);
    const D3 rd = fdn::norm(D3{0, 1, 1});
    for (int mask = 0; mask < 32; ++mask) {
        RenderSettings s;
        s.stages = stagesOf(mask & 1, mask & 2, mask & 4, mask & 8, mask & 16);
        Pixel p = renderPixel(sc, cam, s);
        EXPECT_EQ(p.id, -1);
        EXPECT_EQ(p.t, std::numeric_limits<float>::infinity());
        expectColour(p, contractMiss(s, rd), "miss " + stagesText(s.stages));
    }
    RenderSettings s;
    s.stages.gamma = false;  // lit, linear: 0.7 - 0.3*0.7071 = 0.487868, 0.9 - 0.2121 = 0.687868
    Pixel p = renderPixel(sc, cam, s);
    EXPECT_NEAR(p.rgb.x, 0.487868, 1e-5);
    EXPECT_NEAR(p.rgb.z, 0.687868, 1e-5);
    s.stages = Stages::none();
    p = renderPixel(sc, cam, s);
    EXPECT_EQ(p.byte[0], 0);
    EXPECT_EQ(p.byte[3], 255);
}

// With every stage off the hero is a white silhouette on black.
TEST(Shading, WhiteSilhouette) {
    RenderSettings s;
    s.width = 64;
    s.height = 36;
    s.stages = Stages::none();
    Framebuffer fb(s.width, s.height, true);
    renderBuiltin(SceneId::Hero, Camera::heroDefault(), s, fb.target(), fdn::scalarOptions());
    int on = 0, off = 0;
    for (std::size_t i = 0; i < fb.id.size(); ++i) {
        const int want = fb.id[i] >= 0 ? 255 : 0;
        for (int k = 0; k < 3; ++k) {
            ASSERT_EQ(int(fb.rgba8[i * 4 + std::size_t(k)]), want) << "pixel " << i;
            ASSERT_EQ(fb.rgb[i * 3 + std::size_t(k)], want ? 1.0f : 0.0f) << "pixel " << i;
        }
        (want ? on : off) += 1;
    }
    EXPECT_GT(on, 64 * 36 / 2);  // the ground and objects fill most of the frame
    EXPECT_GT(off, 64);          // a band of sky at the top
}

TEST(Shading, EightBitRounding) {
    EXPECT_EQ(toByte(0.0f), 0);
    EXPECT_EQ(toByte(1.0f), 255);
    EXPECT_EQ(toByte(-0.5f), 0);
    EXPECT_EQ(toByte(7.0f), 255);
    EXPECT_EQ(toByte(std::numeric_limits<float>::quiet_NaN()), 0);
    EXPECT_EQ(toByte(std::numeric_limits<float>::infinity()), 255);
    EXPECT_EQ(toByte(0.2f), 51);           // 51.0
    EXPECT_EQ(toByte(0.12f), 31);          // 30.6 rounds up (truncation would give 30)
    EXPECT_EQ(toByte(100.4f / 255), 100);
    EXPECT_EQ(toByte(100.6f / 255), 101);
    EXPECT_EQ(toByte(0.5f), 128);          // 127.5: halves round away from zero
    EXPECT_EQ(toByte(0.4f / 255), 0);
    EXPECT_EQ(toByte(0.6f / 255), 1);
    EXPECT_EQ(toByte(254.4f / 255), 254);
    EXPECT_EQ(toByte(254.6f / 255), 255);
}

// Views: normals 0.5 + 0.5n (no lighting, fog or gamma), depth t/tmax, black misses.
TEST(Shading, NormalsAndDepthViews) {
    fdn::PlaneScene plane;
    const Camera cam = groundCamera(2 * std::sqrt(2.0));
    RenderSettings s;
    s.view = View::Normals;
    Pixel p = renderPixel(plane, cam, s);
    EXPECT_NEAR(p.rgb.x, 0.5, 1e-4); EXPECT_NEAR(p.rgb.y, 1.0, 1e-6); EXPECT_NEAR(p.rgb.z, 0.5, 1e-4);
    EXPECT_EQ(p.byte[0], 128); EXPECT_EQ(p.byte[1], 255); EXPECT_EQ(p.byte[2], 128);
    // a sphere seen along -z from +z: n = (0, 0, 1) -> (0.5, 0.5, 1)
    fdn::SphereScene sphere;
    const Camera onAxis = Camera::lookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 45);
    p = renderPixel(sphere, onAxis, s);
    EXPECT_NEAR(p.rgb.x, 0.5, 1e-4); EXPECT_NEAR(p.rgb.y, 0.5, 1e-4); EXPECT_NEAR(p.rgb.z, 1.0, 1e-6);
    // every stage switch is ignored by the normals view
    s.stages = Stages::none();
    Pixel q = renderPixel(sphere, onAxis, s);
    EXPECT_EQ(q.rgb.z, p.rgb.z);
    const Camera away = Camera::lookAt({0, 0, 5}, {0, 0, 6}, {0, 1, 0}, 45);
    s.stages = Stages();
    p = renderPixel(sphere, away, s);
    EXPECT_EQ(p.id, -1);
    EXPECT_EQ(p.rgb.x, 0.0); EXPECT_EQ(p.rgb.y, 0.0); EXPECT_EQ(p.rgb.z, 0.0);

    s.view = View::Depth;  // the on-axis hit is at t = 4 (two steps): 4/40 = 0.1, 4/10 = 0.4
    p = renderPixel(sphere, onAxis, s);
    EXPECT_NEAR(p.rgb.x, 0.1, 1e-6); EXPECT_NEAR(p.rgb.y, 0.1, 1e-6); EXPECT_NEAR(p.rgb.z, 0.1, 1e-6);
    s.tmax = 10;
    p = renderPixel(sphere, onAxis, s);
    EXPECT_NEAR(p.rgb.x, 0.4, 1e-6);
    EXPECT_EQ(p.byte[0], 102);
    p = renderPixel(sphere, away, s);
    EXPECT_EQ(p.rgb.x, 0.0);
    EXPECT_EQ(p.byte[1], 0);
}

// The steps view's ramp: stops black, (0.1, 0.1, 0.6), (0.8, 0.1, 0.5), (1, 0.6, 0),
// white at steps/stepsRampMax = 0, 1/4, 1/2, 3/4, 1, linear in between, clamped.
TEST(Shading, StepsViewRamp) {
    const D3 stops[5] = {{0, 0, 0}, {0.1, 0.1, 0.6}, {0.8, 0.1, 0.5}, {1, 0.6, 0}, {1, 1, 1}};
    auto ramp = [&](double steps, double top) {
        double x = fdn::clamp01(steps / top) * 4;
        int i = std::min(int(x), 3);
        return fdn::mixv(stops[i], stops[i + 1], x - i);
    };
    RenderSettings s;
    s.view = View::Steps;
    FrameContext ctx = makeFrameContext(Camera::heroDefault(), s);
    for (double steps : {0.0, 10.0, 32.0, 50.0, 64.0, 96.0, 127.0, 128.0, 500.0}) {
        Vec3<float> c = stepsRamp(ctx, float(steps));
        D3 w = ramp(steps, 128);
        EXPECT_NEAR(c.x, w.x, 1e-6) << steps;
        EXPECT_NEAR(c.y, w.y, 1e-6) << steps;
        EXPECT_NEAR(c.z, w.z, 1e-6) << steps;
    }
    // rendered: the on-axis sphere hit takes 2 steps; the ray away from it misses after 4
    fdn::SphereScene sphere;
    const Camera onAxis = Camera::lookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 45);
    const Camera away = Camera::lookAt({0, 0, 5}, {0, 0, 6}, {0, 1, 0}, 45);
    s.stepsRampMax = 8;  // 2/8 = 1/4: exactly the second stop
    Pixel p = renderPixel(sphere, onAxis, s);
    EXPECT_EQ(p.steps, 2u);
    EXPECT_NEAR(p.rgb.x, 0.1, 1e-6); EXPECT_NEAR(p.rgb.y, 0.1, 1e-6); EXPECT_NEAR(p.rgb.z, 0.6, 1e-6);
    s.stepsRampMax = 1;  // any step count at or past the top: white
    p = renderPixel(sphere, onAxis, s);
    EXPECT_EQ(p.byte[0], 255); EXPECT_EQ(p.byte[1], 255); EXPECT_EQ(p.byte[2], 255);
    s.stepsRampMax = 8;  // the miss is coloured by its 4 steps: 1/2, the third stop
    p = renderPixel(sphere, away, s);
    EXPECT_EQ(p.steps, 4u);
    EXPECT_EQ(p.id, -1);
    EXPECT_NEAR(p.rgb.x, 0.8, 1e-6); EXPECT_NEAR(p.rgb.y, 0.1, 1e-6); EXPECT_NEAR(p.rgb.z, 0.5, 1e-6);
}

// Anti-aliasing: aa = n averages the final colours of n*n samples at offsets
// ((i + 0.5)/n, (j + 0.5)/n), sample j*n + i. Each sample's t is checked against
// the plane's analytic hit for its own offset ray (ray from the formulas here).
TEST(Shading, AntiAliasingAveragesSamplesAtTheirOffsets) {
    fdn::PlaneScene sc;
    RenderSettings s;
    s.width = 6;
    s.height = 4;
    s.aa = 3;
    const Camera cam = Camera::orbit({0, 0, 0}, 4, 20, 35, 60);
    Framebuffer fb = fdn::renderScalar(sc, cam, s, nullptr, true);
    const fdn::RefBasis b = fdn::refBasis(fdn::d3(cam.ro), fdn::d3(cam.ta), {0, 1, 0}, cam.fov);
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            const std::size_t px = std::size_t(y * s.width + x);
            float sum[3] = {0, 0, 0};
            for (int j = 0; j < 3; ++j)
                for (int i = 0; i < 3; ++i) {
                    const SampleRecord& r = fb.records[px * 9 + std::size_t(j * 3 + i)];
                    for (int k = 0; k < 3; ++k) sum[k] += r.color[k];
                    const D3 rd = fdn::refRay(b, x, y, (i + 0.5) / 3, (j + 0.5) / 3, s.width, s.height);
                    ASSERT_LT(rd.y, 0);
                    const double tp = -b.ro.y / rd.y;
                    EXPECT_LE(r.t, tp + 1e-4) << x << "," << y << " sample " << j * 3 + i;
                    EXPECT_GE(r.t, tp - 0.0005 * tp / -rd.y - 1e-4) << x << "," << y << " sample " << j * 3 + i;
                }
            for (int k = 0; k < 3; ++k) {
                EXPECT_FLOAT_EQ(fb.rgb[px * 3 + std::size_t(k)], sum[k] / 9) << x << "," << y;
                EXPECT_EQ(int(fb.rgba8[px * 4 + std::size_t(k)]), fdn::byteOf(fb.rgb[px * 3 + std::size_t(k)]));
            }
            // per-pixel t and id are the first sample's
            EXPECT_EQ(fb.t[px], fb.records[px * 9].t);
            EXPECT_EQ(fb.id[px], fb.records[px * 9].id);
        }
}
