// Packet renderer against the scalar oracle (docs/renderer.md section 10), for every
// packet ISA x a matrix of stages, views, sizes, anti-aliasing and cameras.
// Each case prints its figures (report.text()) whether it passes or not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <ostream>
#include <string>
#include <vector>

#include "sdfmarch/sdfmarch.hpp"

using namespace sdfmarch;

namespace sdfmarch {
// Test parameters print as their names (found by argument-dependent lookup).
void PrintTo(Isa isa, std::ostream* os) { *os << isaName(isa); }
}  // namespace sdfmarch

namespace {

struct Case {
    std::string name;
    SceneId scene = SceneId::Hero;
    Camera cam = Camera::heroDefault();
    RenderSettings s;
    PacketMode packets = PacketMode::Stream;  // how the packet side feeds its lanes
};

RenderSettings base(int w = 160, int h = 90) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    return s;
}

Stages only(const char* which) {
    Stages st = Stages::none();
    std::string w = which;
    if (w == "diffuse") st.diffuse = true;
    if (w == "specular") st.specular = true;
    if (w == "hardshadows") st.shadows = ShadowMode::Hard;
    if (w == "softshadows") st.shadows = ShadowMode::Soft;
    if (w == "ao") st.ao = true;
    if (w == "fog") st.fog = true;
    if (w == "gamma") st.gamma = true;
    if (w == "materials") st.materials = true;
    return st;
}

Stages allBut(const char* which) {
    Stages st;
    std::string w = which;
    if (w == "diffuse") st.diffuse = false;
    if (w == "specular") st.specular = false;
    if (w == "shadows") st.shadows = ShadowMode::Off;
    if (w == "ao") st.ao = false;
    if (w == "fog") st.fog = false;
    if (w == "gamma") st.gamma = false;
    if (w == "materials") st.materials = false;
    return st;
}

std::vector<Case> cases() {
    std::vector<Case> v;
    auto add = [&](std::string name, RenderSettings s, Camera cam = Camera::heroDefault(), SceneId id = SceneId::Hero,
                   PacketMode packets = PacketMode::Stream) {
        Case c;
        c.name = std::move(name);
        c.scene = id;
        c.cam = cam;
        c.s = s;
        c.packets = packets;
        v.push_back(c);
    };
    // Stages: each alone, each left out, all, none. "Alone" with shadows or
    // ao but no lighting still runs those stages (the unlit branch multiplies them in).
    for (const char* st : {"diffuse", "specular", "hardshadows", "softshadows", "ao", "fog", "gamma", "materials"}) {
        RenderSettings s = base();
        s.stages = only(st);
        add(std::string("only_") + st, s);
    }
    for (const char* st : {"diffuse", "specular", "shadows", "ao", "fog", "gamma", "materials"}) {
        RenderSettings s = base();
        s.stages = allBut(st);
        add(std::string("allbut_") + st, s);
    }
    add("all", base());
    {
        RenderSettings s = base();
        s.stages = Stages::none();
        add("none", s);
    }
    {
        RenderSettings s = base();
        s.stages.shadows = ShadowMode::Hard;
        add("all_hardshadows", s);
    }
    // Views.
    for (View view : {View::Normals, View::Steps, View::Depth}) {
        RenderSettings s = base();
        s.view = view;
        add(std::string("view_") + viewName(view), s);
    }
    // Normal methods (tetra is the default of every other case).
    for (View view : {View::Beauty, View::Normals}) {
        RenderSettings s = base();
        s.normals = NormalMethod::Central;
        s.view = view;
        add(std::string("central_") + viewName(view), s);
    }
    // Anti-aliasing, odd sizes (partial packet blocks on the right and bottom edges), dither.
    {
        RenderSettings s = base(96, 54);
        s.aa = 2;
        add("aa2", s);
    }
    {
        RenderSettings s = base(37, 23);
        s.aa = 2;
        add("aa2_37x23", s);
    }
    {
        // aa 16: a 32x32 tile holds 262,144 rays, so the stream renders it in 16x16 parts.
        RenderSettings s = base(23, 13);
        s.aa = 16;
        add("aa16_23x13", s);
    }
    add("size_37x23", base(37, 23));
    add("size_1x1", base(1, 1));
    add("size_5x3", base(5, 3));
    add("size_161x91", base(161, 91));
    {
        RenderSettings s = base();
        s.dither = 1.0f;
        add("dither", s);
    }
    {
        RenderSettings s = base(37, 23);
        s.dither = 0.5f;
        s.aa = 2;
        s.normals = NormalMethod::Central;
        add("dither_aa2_central_37x23", s);
    }
    // Cameras. Grazing views of the ground: long rays whose step counts sit near the cap.
    add("cam_grazing_pitch1_low", base(), Camera::orbit({0, 0.05f, 0}, 8, 35, 1, 45));
    add("cam_grazing_pitch2", base(), Camera::orbit({0, 0.8f, 0}, 7, 35, 2, 45));
    add("cam_grazing_pitch3_low", base(), Camera::orbit({0, 0.1f, 0}, 6, -60, 3, 60));
    {
        RenderSettings s = base();
        s.view = View::Steps;
        add("cam_grazing_pitch1_steps", s, Camera::orbit({0, 0.05f, 0}, 8, 35, 1, 45));
    }
    // Inside objects: the field is negative at t = tmin, so the march stops at its first step
    // (centre of the blob sphere), or some rays leave the tube first (near the torus tube wall).
    add("cam_inside_blob_centre", base(), Camera::lookAt({0, 1, 0}, {1, 1, 1}, {0, 1, 0}, 60));
    add("cam_inside_blob_near_wall", base(), Camera::lookAt({0, 1, 0.95f}, {0, 1, 5}, {0, 1, 0}, 60));
    add("cam_inside_torus_tube", base(), Camera::lookAt({-1.35f, 0.3f, 0.9f}, {-1.35f, 0.3f, 2.0f}, {0, 1, 0}, 60));
    add("cam_inside_torus_wall", base(), Camera::lookAt({-1.6f, 0.3f, 0.9f}, {-2.1f, 0.3f, 0.9f}, {0, 1, 0}, 90));
    add("cam_straight_down", base(), Camera::orbit({0, 0.8f, 0}, 7, 35, 89, 45));
    add("cam_straight_down_close", base(), Camera::orbit({0.5f, 0.0f, 0.3f}, 2.5f, 10, 89, 70));
    // The three built-in scenes at their default cameras, bigger.
    add("scene_hero", base(320, 180), defaultCamera(SceneId::Hero), SceneId::Hero);
    add("scene_grid", base(320, 180), defaultCamera(SceneId::Grid), SceneId::Grid);
    add("scene_rings", base(320, 180), defaultCamera(SceneId::Rings), SceneId::Rings);
    {
        RenderSettings s = base();
        s.stages.shadows = ShadowMode::Hard;
        s.aa = 2;
        add("scene_rings_hard_aa2", s, defaultCamera(SceneId::Rings), SceneId::Rings);
    }
    {
        RenderSettings s = base();
        s.view = View::Steps;
        add("scene_grid_steps", s, defaultCamera(SceneId::Grid), SceneId::Grid);
    }
    // Modes: the relaxed march (scalar oracle relaxed too) and plain packets
    // (one pixel block a packet) against the oracle, on both packet feeds.
    for (PacketMode pm : {PacketMode::Stream, PacketMode::Plain}) {
        const std::string feed = std::string("_") + packetModeName(pm);
        RenderSettings relaxed = base();
        relaxed.march = MarchMode::Relaxed;
        add("mode_relaxed" + feed, relaxed, Camera::heroDefault(), SceneId::Hero, pm);
        RenderSettings relaxedSteps = relaxed;
        relaxedSteps.view = View::Steps;
        add("mode_relaxed_steps" + feed, relaxedSteps, Camera::heroDefault(), SceneId::Hero, pm);
        RenderSettings relaxedAa = base(37, 23);
        relaxedAa.march = MarchMode::Relaxed;
        relaxedAa.aa = 2;
        relaxedAa.dither = 0.5f;
        add("mode_relaxed_aa2_dither_37x23" + feed, relaxedAa, Camera::heroDefault(), SceneId::Hero, pm);
        RenderSettings keinert = relaxed;
        keinert.relaxOmega = 1.9f;
        keinert.relaxRecover = 0.0f;  // Keinert's permanent fallback
        add("mode_relaxed_keinert" + feed, keinert, Camera::heroDefault(), SceneId::Hero, pm);
        add("mode_relaxed_grid" + feed, relaxed, defaultCamera(SceneId::Grid), SceneId::Grid, pm);
        add("mode_relaxed_rings" + feed, relaxed, defaultCamera(SceneId::Rings), SceneId::Rings, pm);
        add("mode_relaxed_grazing" + feed, relaxed, Camera::orbit({0, 0.05f, 0}, 8, 35, 1, 45), SceneId::Hero, pm);
    }
    // Stream lanes refilled one by one (RenderSettings::laneRefill; the default refills a packet whole).
    {
        RenderSettings s = base();
        s.laneRefill = true;
        add("mode_lane_refill_hero", s, Camera::heroDefault(), SceneId::Hero);
        add("mode_lane_refill_grid", s, defaultCamera(SceneId::Grid), SceneId::Grid);
        s.stages.shadows = ShadowMode::Hard;
        s.aa = 2;
        add("mode_lane_refill_rings_hard_aa2", s, defaultCamera(SceneId::Rings), SceneId::Rings);
        RenderSettings r = base();
        r.laneRefill = true;
        r.march = MarchMode::Relaxed;
        add("mode_lane_refill_relaxed", r, Camera::heroDefault(), SceneId::Hero);
    }
    add("mode_plain_all", base(), Camera::heroDefault(), SceneId::Hero, PacketMode::Plain);
    add("mode_plain_37x23_aa2", [] { RenderSettings s = base(37, 23); s.aa = 2; return s; }(), Camera::heroDefault(),
        SceneId::Hero, PacketMode::Plain);
    add("mode_plain_1x1", base(1, 1), Camera::heroDefault(), SceneId::Hero, PacketMode::Plain);
    add("mode_plain_hardshadows_rings", [] { RenderSettings s = base(); s.stages.shadows = ShadowMode::Hard; return s; }(),
        defaultCamera(SceneId::Rings), SceneId::Rings, PacketMode::Plain);
    return v;
}

RenderOptions scalarOpts() {
    RenderOptions o;
    o.isaAuto = false;
    o.isa = Isa::Scalar;
    return o;
}

RenderOptions isaOpts(Isa isa) {
    RenderOptions o;
    o.isaAuto = false;
    o.isa = isa;
    return o;
}

// Every packet ISA is listed, so the test names show all three on any CPU.
const Isa kIsas[] = {Isa::SSE4, Isa::AVX2, Isa::AVX512};

// Cases run in groups, one test per ISA x group: each test process pays the
// library's load time (~0.4 s, OpenImageIO's dependencies), which one test
// per case would multiply by ~150 under ctest.
std::string groupOf(const std::string& name) {
    if (name.rfind("view_", 0) == 0 || name.rfind("central_", 0) == 0) return "views";
    if (name.rfind("aa2", 0) == 0 || name.rfind("size_", 0) == 0 || name.rfind("dither", 0) == 0) return "sampling";
    if (name.rfind("cam_", 0) == 0) return "cameras";
    if (name.rfind("scene_", 0) == 0) return "scenes";
    if (name.rfind("mode_", 0) == 0) return "modes";
    return "stages";
}
const std::vector<std::string> kGroups = {"stages", "views", "sampling", "cameras", "scenes", "modes"};

using Param = std::tuple<Isa, std::string>;

class Equivalence : public ::testing::TestWithParam<Param> {};

TEST_P(Equivalence, WithinBudget) {
    const Isa isa = std::get<0>(GetParam());
    const std::string& group = std::get<1>(GetParam());
    if (!cpuHasIsa(isa)) GTEST_SKIP() << "ISA " << isaName(isa) << " is not available here:\n" << cpuIsaReport();
    int ran = 0;
    for (const Case& c : cases()) {
        if (groupOf(c.name) != group) continue;
        SCOPED_TRACE(std::string(isaName(isa)) + "/" + c.name);
        RenderOptions packetOpts = isaOpts(isa);
        packetOpts.packets = c.packets;
        const CompareReport r = compareBuiltin(c.scene, c.cam, c.s, scalarOpts(), packetOpts);
        const std::string text = r.text();
        std::cout << "[ figures  ] " << isaName(isa) << "/" << c.name << " " << c.s.width << "x" << c.s.height << " aa"
                  << c.s.aa << ": " << text << std::endl;
        RecordProperty(c.name, text);
        EXPECT_EQ(r.samples, uint64_t(c.s.width) * uint64_t(c.s.height) * uint64_t(c.s.aa * c.s.aa));
        // docs/renderer.md section 10: hit/id 99.99% (all but one under 10,000 samples), steps 99.95%
        // (all but two under 4,000), <= 2 levels on agreeing pixels, mean <= 0.02 levels.
        EXPECT_TRUE(r.withinBudget()) << text;
        EXPECT_LE(r.hitIdMismatch, r.allowedHitIdMismatch()) << text;
        EXPECT_LE(r.stepMismatch, r.allowedStepMismatch()) << text;
        EXPECT_LE(r.maxDiff, 2) << text;
        EXPECT_LE(r.meanDiff, 0.02) << text;
        ++ran;
    }
    EXPECT_GE(ran, 5) << "group " << group << " has too few cases";
}

std::string paramName(const ::testing::TestParamInfo<Param>& info) {
    return std::string(isaName(std::get<0>(info.param))) + "_" + std::get<1>(info.param);
}

INSTANTIATE_TEST_SUITE_P(Matrix, Equivalence, ::testing::Combine(::testing::ValuesIn(kIsas), ::testing::ValuesIn(kGroups)),
                         paramName);

// Every case belongs to a group that runs.
TEST(EquivalenceCases, EveryCaseIsInARunGroup) {
    for (const Case& c : cases())
        EXPECT_NE(std::find(kGroups.begin(), kGroups.end(), groupOf(c.name)), kGroups.end()) << c.name;
}

// The scenes must not be trivial: a case whose image is all one thing would
// agree for the wrong reason. Checked once on the oracle.
TEST(EquivalenceCases, ScenesAreNotTrivial) {
    int checked = 0;
    for (const Case& c : cases()) {
        if (c.s.width * c.s.height < 100 || c.name.rfind("cam_inside_blob_centre", 0) == 0) continue;
        Framebuffer fb(c.s.width, c.s.height, true, false, c.s.aa);
        renderBuiltin(c.scene, c.cam, c.s, fb.target(), scalarOpts());
        std::size_t hits = 0;
        for (int32_t id : fb.id) hits += id >= 0;
        // Every case sees some surface; all but the camera-inside cases also see some sky.
        EXPECT_GT(hits, 0u) << c.name;
        if (c.name.rfind("cam_inside", 0) != 0 && c.name.rfind("cam_straight_down", 0) != 0) {
            EXPECT_LT(hits, fb.id.size()) << c.name;
        }
        ++checked;
    }
    EXPECT_GT(checked, 30);
}

// The comparison itself must see real differences, or every case above
// would pass for the wrong reason: two oracle renders that differ on purpose.
TEST(EquivalenceCases, ComparatorSeesDifferences) {
    RenderSettings s = base(96, 54);
    Framebuffer fa(s.width, s.height, false, true, 1);
    renderBuiltin(SceneId::Hero, Camera::heroDefault(), s, fa.target(), scalarOpts());
    // A camera turned by one degree moves every silhouette: hit/id mismatches far over the budget.
    Framebuffer fb(s.width, s.height, false, true, 1);
    renderBuiltin(SceneId::Hero, Camera::orbit({0, 0.8f, 0}, 7, 36, 18, 45), s, fb.target(), scalarOpts());
    const CompareReport turned = compareFramebuffers(fa, fb);
    std::cout << "[ figures  ] turned camera (must fail): " << turned.text() << std::endl;
    EXPECT_GT(turned.hitIdMismatch, turned.allowedHitIdMismatch());
    EXPECT_FALSE(turned.withinBudget());
    // Same geometry, no fog: every hit agrees, but far surfaces change colour by many levels.
    RenderSettings noFog = s;
    noFog.stages.fog = false;
    Framebuffer fc(s.width, s.height, false, true, 1);
    renderBuiltin(SceneId::Hero, Camera::heroDefault(), noFog, fc.target(), scalarOpts());
    const CompareReport fogless = compareFramebuffers(fa, fc);
    std::cout << "[ figures  ] no fog (must fail): " << fogless.text() << std::endl;
    EXPECT_EQ(fogless.hitIdMismatch, 0u);
    EXPECT_EQ(fogless.stepMismatch, 0u);
    EXPECT_GT(fogless.maxDiff, 2);
    EXPECT_FALSE(fogless.withinBudget());
    // And a render compared with itself is exact.
    const CompareReport self = compareFramebuffers(fa, fa);
    EXPECT_EQ(self.maxDiff, 0);
    EXPECT_EQ(self.meanDiff, 0.0);
    EXPECT_TRUE(self.withinBudget());
}

// Per-pixel channels of one packet render against the oracle.
class AovAgreement : public ::testing::TestWithParam<Isa> {};

TEST_P(AovAgreement, ChannelsAgree) {
    const Isa isa = GetParam();
    if (!cpuHasIsa(isa)) GTEST_SKIP() << "ISA " << isaName(isa) << " is not available here:\n" << cpuIsaReport();
    for (SceneId id : {SceneId::Hero, SceneId::Rings}) {
        RenderSettings s = base(160, 90);
        const Camera cam = defaultCamera(id);
        Framebuffer fa(s.width, s.height, true, true, 1), fb(s.width, s.height, true, true, 1);
        const RenderStats sa = renderBuiltin(id, cam, s, fa.target(), scalarOpts());
        const RenderStats sb = renderBuiltin(id, cam, s, fb.target(), isaOpts(isa));
        // The oracle marches every shadow ray to its end; the packets' shadow
        // early exit (on by default) takes fewer samples. The per-stage sample
        // counts are compared with the packets' own without the exit (fc), and
        // the exit only ever lowers the shadow stage's.
        RenderSettings noExit = s;
        noExit.shadowEarlyExit = false;
        Framebuffer fc(s.width, s.height, true, true, 1);
        renderBuiltin(id, cam, noExit, fc.target(), isaOpts(isa));
        const CompareReport rep = compareFramebuffers(fa, fb);
        const std::size_t n = fa.id.size();
        std::size_t agreeing = 0, tOff = 0, normalOff = 0, albedoOff = 0, stripeFlips = 0, shadowOff = 0, aoOff = 0,
                    stepsOff = 0, samplesOff[StageCount] = {0, 0, 0, 0};
        double tMaxRel = 0, nMax = 0, shMax = 0, aoMax = 0;
        for (std::size_t i = 0; i < n; ++i) {
            if (fa.steps[i] != fb.steps[i]) ++stepsOff;
            for (int k = 0; k < StageCount; ++k) {
                if (fa.samples[k][i] != fc.samples[k][i]) ++samplesOff[k];
                if (k == StageShadow) ASSERT_LE(fb.samples[k][i], fc.samples[k][i]) << "pixel " << i;
                else ASSERT_EQ(fb.samples[k][i], fc.samples[k][i]) << stageName(k) << " pixel " << i;
            }
            if (fa.id[i] != fb.id[i] || fa.id[i] < 0) continue;
            ++agreeing;
            const double rel = std::fabs(double(fa.t[i]) - double(fb.t[i])) / std::fabs(double(fa.t[i]));
            tMaxRel = std::max(tMaxRel, rel);
            if (!(rel <= 1e-4)) ++tOff;
            double nd = 0, ad = 0;
            for (int k = 0; k < 3; ++k) {
                nd = std::max(nd, std::fabs(double(fa.normal[i * 3 + k]) - double(fb.normal[i * 3 + k])));
                ad = std::max(ad, std::fabs(double(fa.albedo[i * 3 + k]) - double(fb.albedo[i * 3 + k])));
            }
            nMax = std::max(nMax, nd);
            if (!(nd <= 1e-4)) ++normalOff;
            if (!(ad <= 1e-4)) {
                // The stripes material is sin(14(x+y)) > 0: where the sine is ~0 a
                // last-ulp difference between libm's and xsimd's sin picks the other colour.
                const bool isStripe = fa.id[i] == 2 && (fa.albedo[i * 3] == 0.40f || fa.albedo[i * 3] == 0.42f) &&
                                      (fb.albedo[i * 3] == 0.40f || fb.albedo[i * 3] == 0.42f);
                if (isStripe) ++stripeFlips;
                else ++albedoOff;
            }
            const double shd = std::fabs(double(fa.shadow[i]) - double(fb.shadow[i]));
            const double aod = std::fabs(double(fa.ao[i]) - double(fb.ao[i]));
            shMax = std::max(shMax, shd);
            aoMax = std::max(aoMax, aod);
            if (!(shd <= 1e-4)) ++shadowOff;
            if (!(aod <= 1e-4)) ++aoOff;
        }
        char buf[512];
        std::snprintf(buf, sizeof buf,
                      "%s/%s: %zu agreeing hit px; t max rel %.3g (%zu > 1e-4); normal max %.3g (%zu > 1e-4); albedo "
                      "%zu off, %zu stripe flips; shadow max %.3g (%zu); ao max %.3g (%zu); steps %zu px off; samples "
                      "off p/n/s/a %zu/%zu/%zu/%zu (budget %llu)",
                      isaName(isa), sceneName(id), agreeing, tMaxRel, tOff, nMax, normalOff, albedoOff, stripeFlips,
                      shMax, shadowOff, aoMax, aoOff, stepsOff, samplesOff[0], samplesOff[1], samplesOff[2],
                      samplesOff[3], (unsigned long long)rep.allowedStepMismatch());
        std::cout << "[ aov      ] " << buf << "\n[ figures  ] " << rep.text() << std::endl;
        RecordProperty(std::string("aov_") + sceneName(id), buf);
        EXPECT_TRUE(rep.withinBudget()) << rep.text();
        EXPECT_GT(agreeing, n / 2) << "most of the default view is surface";
        // Same IEEE operations in the same order (fp-contract off): t and the normal
        // agree to 1e-4 (relative / absolute) on every agreeing hit.
        EXPECT_EQ(tOff, 0u) << buf;
        EXPECT_EQ(normalOff, 0u) << buf;
        // Albedo: exact apart from stripe sign flips, which are at most the step budget.
        EXPECT_EQ(albedoOff, 0u) << buf;
        EXPECT_LE(stripeFlips, rep.allowedStepMismatch()) << buf;
        // Shadow and AO feed the colour; a pixel off by more than 1e-4 counts against the step budget
        // (a soft-shadow loop that exits one step apart), never more.
        EXPECT_LE(shadowOff, rep.allowedStepMismatch()) << buf;
        EXPECT_LE(aoOff, rep.allowedStepMismatch()) << buf;
        // Steps: the budget of docs/renderer.md section 10; per-stage samples: the same budget.
        EXPECT_LE(stepsOff, rep.allowedStepMismatch()) << buf;
        for (int k = 0; k < StageCount; ++k) EXPECT_LE(samplesOff[k], rep.allowedStepMismatch()) << stageName(k) << " " << buf;
        // Whole-frame counters: the normal and AO stages spend a fixed count per hit,
        // so they differ only by hit mismatches; the stats agree with the per-pixel sums.
        for (int k = 0; k < StageCount; ++k) {
            uint64_t sumA = 0, sumB = 0;
            for (std::size_t i = 0; i < n; ++i) {
                sumA += fa.samples[k][i];
                sumB += fb.samples[k][i];
            }
            EXPECT_EQ(sa.stage[k].samples, sumA) << stageName(k);
            EXPECT_EQ(sb.stage[k].samples, sumB) << stageName(k);
        }
        EXPECT_EQ(sa.primarySteps, sa.stage[StagePrimary].samples);
    }
}

INSTANTIATE_TEST_SUITE_P(Isas, AovAgreement, ::testing::ValuesIn(kIsas),
                         [](const ::testing::TestParamInfo<Isa>& p) { return std::string(isaName(p.param)); });

}  // namespace

// The relaxed march against the contract's plain march, same backend. Hits
// land anywhere within the surface epsilon, so where a material or shadow
// edge crosses that sliver a pixel can change a lot; the figures say how
// often. Plain stays the default because these images are not equal within
// the section-10 budget (their step counts differ by design, too).
TEST(RelaxedMarch, AgainstPlainMarch) {
    for (SceneId id : {SceneId::Hero, SceneId::Grid, SceneId::Rings}) {
        RenderSettings plain = base(320, 180), relaxed = plain;
        relaxed.march = MarchMode::Relaxed;
        Framebuffer fp(plain.width, plain.height, false, true), fr(plain.width, plain.height, false, true);
        const RenderStats sp = renderBuiltin(id, defaultCamera(id), plain, fp.target(), scalarOpts());
        const RenderStats sr = renderBuiltin(id, defaultCamera(id), relaxed, fr.target(), scalarOpts());
        const CompareReport r = compareFramebuffers(fp, fr);
        std::size_t within2 = 0;
        for (std::size_t i = 0; i < fp.rgba8.size(); i += 4) {
            int worst = 0;
            for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(int(fp.rgba8[i + k]) - int(fr.rgba8[i + k])));
            within2 += worst <= 2;
        }
        const double fewer = 1.0 - sr.stepsPerPixel() / sp.stepsPerPixel();
        const double share = double(within2) / double(fp.rgba8.size() / 4);
        std::cout << "[ figures  ] relaxed vs plain " << sceneName(id) << ": steps/px " << sp.stepsPerPixel() << " -> "
                  << sr.stepsPerPixel() << " (" << 100.0 * fewer << "% fewer), pixels within 2 levels "
                  << 100.0 * share << "%, " << r.text() << std::endl;
        EXPECT_LE(r.hitIdMismatch, r.allowedHitIdMismatch()) << r.text();
        EXPECT_GT(share, 0.99) << r.text();  // measured: hero 99.86%, grid 99.89%, rings 99.24%
        EXPECT_LT(r.meanDiff, 0.5) << r.text();
        EXPECT_GT(fewer, 0.10) << "the relaxed march should save steps on " << sceneName(id);
    }
}
