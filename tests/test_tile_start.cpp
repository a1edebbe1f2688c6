// Tile-started primary rays (tile_start.hpp, RenderSettings::tileStart): off by
// default; on, the stream packets take fewer primary steps on every built-in
// scene, the hits agree with the scalar oracle's plain march (hit/miss and
// material within the equivalence budget, colour close), the pixels whose rays
// nothing could be proven for keep the exact march, and the images and sample
// counts are the same for every tile size and thread count.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "sdfmarch/sdfmarch.hpp"

#include "render_support.hpp"

using namespace sdfmarch;
using rnd::packetIsas;
using rnd::options;

namespace {

RenderSettings settings(int w, int h, bool tileStart) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    s.tileStart = tileStart;
    return s;
}

}  // namespace

TEST(TileStart, OffByDefaultAndANamedSetting) {
    EXPECT_FALSE(RenderSettings().tileStart);
    RenderSettings s;
    applySetting(s, "tile-start", "on");
    EXPECT_TRUE(s.tileStart);
    EXPECT_EQ(settingText(s, "tile-start"), "on");
    applySetting(s, "tile-start", "off");
    EXPECT_FALSE(s.tileStart);
    EXPECT_THROW(applySetting(s, "tile-start", "yes"), std::invalid_argument);
}

// The scalar oracle keeps the plain march; the tile-started packets find the
// same surfaces: hit/miss and id within budget rule 1, colour close on the
// pixels that agree, fewer primary steps.
TEST(TileStart, AgreesWithTheOracleAndSavesSteps) {
    const std::vector<Isa> isas = packetIsas();
    if (isas.empty()) GTEST_SKIP() << "no packet ISA on this CPU";
    for (Isa isa : isas)
        for (SceneId id : {SceneId::Hero, SceneId::Grid, SceneId::Rings}) {
            const RenderSettings on = settings(320, 180, true), off = settings(320, 180, false);
            const Camera cam = defaultCamera(id);
            const CompareReport r = compareBuiltin(id, cam, on, options(isa), options(Isa::Scalar));
            const std::string what = std::string(isaName(isa)) + " " + sceneName(id);
            std::cout << "[ figures  ] tile start " << what << ": " << r.text() << "\n";
            EXPECT_LE(r.hitIdMismatch, r.allowedHitIdMismatch()) << what;
            EXPECT_LT(r.meanDiff, 0.25) << what;
            // Step counts differ by design: most rays start later.
            EXPECT_GT(r.stepMismatch, r.samples / 4) << what;

            Framebuffer a(320, 180, false), b(320, 180, false), oracle(320, 180, false);
            const RenderStats sOn = renderBuiltin(id, cam, on, a.target(), options(isa));
            const RenderStats sOff = renderBuiltin(id, cam, off, b.target(), options(isa));
            renderBuiltin(id, cam, off, oracle.target(), options(Isa::Scalar));
            // Pixels more than 2 levels from the oracle (the budget's colour rule).
            auto far = [&](const Framebuffer& f) {
                int n = 0;
                for (std::size_t p = 0; p < f.rgba8.size(); p += 4)
                    for (int c = 0; c < 3; ++c)
                        if (std::abs(int(f.rgba8[p + c]) - int(oracle.rgba8[p + c])) > 2) {
                            ++n;
                            break;
                        }
                return n;
            };
            const int farOn = far(a), farOff = far(b), pixels = 320 * 180;
            std::cout << "[ figures  ] tile start " << what << ": pixels over 2 levels from the oracle " << farOff << " -> "
                      << farOn << " of " << pixels << "\n";
            EXPECT_EQ(farOff, 0) << what;
            EXPECT_LT(farOn, pixels / 100) << what;
            const double stepsOn = sOn.samplesPerPixel(StagePrimary), stepsOff = sOff.samplesPerPixel(StagePrimary);
            std::cout << "[ figures  ] tile start " << what << ": primary samples/px " << stepsOff << " -> " << stepsOn << "\n";
            EXPECT_LT(stepsOn, stepsOff * 0.9) << what;
        }
}

// Where nothing can be proven (the camera inside an object: the field is
// negative at tmin) the rays keep tmin, and the image is the exact march's.
TEST(TileStart, NothingProvenKeepsTheExactMarch) {
    const std::vector<Isa> isas = packetIsas();
    if (isas.empty()) GTEST_SKIP() << "no packet ISA on this CPU";
    const Camera cam = Camera::lookAt({0, 1, 0}, {1, 1, 1}, {0, 1, 0}, 60);  // inside the blob
    for (Isa isa : isas) {
        Framebuffer a(64, 36, true), b(64, 36, true);
        renderBuiltin(SceneId::Hero, cam, settings(64, 36, true), a.target(), options(isa));
        renderBuiltin(SceneId::Hero, cam, settings(64, 36, false), b.target(), options(isa));
        EXPECT_EQ(a.rgba8, b.rgba8) << isaName(isa);
        EXPECT_EQ(a.steps, b.steps) << isaName(isa);
    }
}

// Determinism: the start is a function of a ray's fixed 32x32 pixel block, so
// tiles of 8, 32 and 96 pixels, tiles that cut across blocks, and 1, 2 or 7
// threads give the same bytes and the same counts.
TEST(TileStart, SameBytesForEveryTileSizeAndThreadCount) {
    const std::vector<Isa> isas = packetIsas();
    if (isas.empty()) GTEST_SKIP() << "no packet ISA on this CPU";
    const Isa isa = isas.back();
    const RenderSettings s = settings(203, 117, true);
    const Camera cam = defaultCamera(SceneId::Hero);
    Framebuffer ref(s.width, s.height, true);
    const RenderStats st = renderBuiltin(SceneId::Hero, cam, s, ref.target(), options(isa, 1, 32));
    for (int threads : {1, 2, 7})
        for (int tile : {8, 12, 32, 96}) {
            Framebuffer fb(s.width, s.height, true);
            const RenderStats o = renderBuiltin(SceneId::Hero, cam, s, fb.target(), options(isa, threads, tile));
            const std::string what = "threads " + std::to_string(threads) + " tile " + std::to_string(tile);
            EXPECT_EQ(fb.rgba8, ref.rgba8) << what;
            EXPECT_EQ(fb.t, ref.t) << what;
            EXPECT_EQ(fb.steps, ref.steps) << what;
            for (int k = 0; k < StageCount; ++k) EXPECT_EQ(o.stage[k].samples, st.stage[k].samples) << what << " stage " << k;
        }
}
