// Shadow early exit (shadow_exit.hpp, RenderSettings::shadowEarlyExit): with
// the exit on and off, the 8-bit and float images and the shadow AOV are byte
// for byte the same on every ISA the CPU runs and both packet feeds, for the
// built-in scenes, hard and soft shadows and several light directions; only the
// shadow sample counts drop (a real drop on the hero); the setting is a named
// setting the CLI takes.
#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "sdfmarch/sdfmarch.hpp"
#include "sdfmarch/scene_file.hpp"

#include "render_support.hpp"

using namespace sdfmarch;
using rnd::sameBytes;

namespace {

struct Result {
    Framebuffer fb;
    RenderStats st;
};
Result render(SceneId id, Isa isa, PacketMode feed, ShadowMode mode, Float3 light, bool exit, int w = 96, int h = 56) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    s.stages.shadows = mode;
    s.lightDir = light;
    s.shadowEarlyExit = exit;
    RenderOptions o;
    o.isaAuto = false;
    o.isa = isa;
    o.threads = 1;
    o.packets = feed;
    Result r{Framebuffer(w, h, true), {}};
    r.st = renderBuiltin(id, defaultCamera(id), s, r.fb.target(), o);
    return r;
}

}  // namespace

TEST(ShadowEarlyExit, BitIdenticalOnEveryIsaFeedSceneModeAndLight) {
    const Float3 lights[] = {RenderSettings().lightDir, {0.3f, 0.9f, -0.2f}, {-0.8f, 0.35f, 0.5f}, {0.1f, 0.2f, 0.97f}};
    int compared = 0;
    for (Isa isa : {Isa::SSE4, Isa::AVX2, Isa::AVX512}) {
        if (!cpuHasIsa(isa)) continue;
        for (SceneId id : {SceneId::Hero, SceneId::Grid, SceneId::Rings})
            for (ShadowMode mode : {ShadowMode::Soft, ShadowMode::Hard})
                for (const Float3& light : lights)
                    for (PacketMode feed : {PacketMode::Stream, PacketMode::Plain}) {
                        const Result off = render(id, isa, feed, mode, light, false), on = render(id, isa, feed, mode, light, true);
                        const std::string what = std::string(isaName(isa)) + " " + sceneName(id) + " " + shadowModeName(mode) +
                                                 " light " + std::to_string(light.x) + "," + std::to_string(light.y) + "," +
                                                 std::to_string(light.z) + (feed == PacketMode::Stream ? " stream" : " plain");
                        ASSERT_TRUE(sameBytes(on.fb.rgba8, off.fb.rgba8)) << what << ": rgba8";
                        ASSERT_TRUE(sameBytes(on.fb.rgb, off.fb.rgb)) << what << ": rgb";
                        ASSERT_TRUE(sameBytes(on.fb.shadow, off.fb.shadow)) << what << ": shadow";
                        ASSERT_LE(on.st.stage[StageShadow].samples, off.st.stage[StageShadow].samples) << what;
                        ASSERT_EQ(on.st.stage[StagePrimary].samples, off.st.stage[StagePrimary].samples) << what;
                        ++compared;
                    }
    }
    std::cout << "[ figures  ] " << compared << " renders compared with the exit on and off\n";
    EXPECT_GT(compared, 0);
}

TEST(ShadowEarlyExit, HeroShadowSamplesDrop) {
    for (Isa isa : {Isa::SSE4, Isa::AVX2, Isa::AVX512}) {
        if (!cpuHasIsa(isa)) continue;
        for (ShadowMode mode : {ShadowMode::Soft, ShadowMode::Hard}) {
            const Float3 light = RenderSettings().lightDir;
            const Result off = render(SceneId::Hero, isa, PacketMode::Stream, mode, light, false, 160, 90);
            const Result on = render(SceneId::Hero, isa, PacketMode::Stream, mode, light, true, 160, 90);
            const double a = off.st.samplesPerPixel(StageShadow), b = on.st.samplesPerPixel(StageShadow);
            std::cout << "[ figures  ] hero " << isaName(isa) << " " << shadowModeName(mode) << ": shadow samples/px " << a
                      << " -> " << b << "\n";
            EXPECT_LT(b, 0.75 * a) << isaName(isa) << " " << shadowModeName(mode);
            // the per-pixel sample counts drop too, never rise
            for (std::size_t i = 0; i < on.fb.samples[StageShadow].size(); ++i)
                ASSERT_LE(on.fb.samples[StageShadow][i], off.fb.samples[StageShadow][i]);
        }
    }
}

TEST(ShadowEarlyExit, IsANamedSetting) {
    // On by default: the image is bit-identical.
    rnd::expectOnOffSetting("shadow-early-exit", &RenderSettings::shadowEarlyExit, true);
}

// Scene files (the tape on packets): the same bytes with the exit on and off,
// fewer shadow samples, on every ISA the CPU runs.
TEST(ShadowEarlyExit, SceneFilesBitIdentical) {
    const std::string dir = std::string(SDFMARCH_SOURCE_DIR) + "/scenes/";
    for (const char* file : {"hero.json", "snowman.json", "field.json"}) {
        const LoadedScene scene = LoadedScene::fromFile(dir + file);
        for (Isa isa : {Isa::SSE4, Isa::AVX2, Isa::AVX512}) {
            if (!cpuHasIsa(isa)) continue;
            RenderOptions o;
            o.isaAuto = false;
            o.isa = isa;
            o.threads = 1;
            RenderStats st[2];
            Framebuffer fb[2] = {Framebuffer(80, 48, true), Framebuffer(80, 48, true)};
            for (int on = 0; on < 2; ++on) {
                RenderSettings s;
                scene.applySettings(s);
                s.width = 80;
                s.height = 48;
                s.shadowEarlyExit = on != 0;
                st[on] = render(scene, scene.camera(), s, fb[on].target(), o);
            }
            const std::string what = std::string(file) + " " + isaName(isa);
            ASSERT_TRUE(sameBytes(fb[0].rgba8, fb[1].rgba8)) << what;
            ASSERT_TRUE(sameBytes(fb[0].rgb, fb[1].rgb)) << what;
            ASSERT_TRUE(sameBytes(fb[0].shadow, fb[1].shadow)) << what;
            // field.json's thousands of small primitives leave the bounds of a
            // cell (16-32 pixels wide, its setting) too loose to prove much at this size.
            if (std::string(file) == "field.json")
                EXPECT_LE(st[1].stage[StageShadow].samples, st[0].stage[StageShadow].samples) << what;
            else
                EXPECT_LT(st[1].stage[StageShadow].samples, 0.5 * double(st[0].stage[StageShadow].samples)) << what;
            std::cout << "[ figures  ] " << what << ": shadow samples/px " << st[0].samplesPerPixel(StageShadow) << " -> "
                      << st[1].samplesPerPixel(StageShadow) << "\n";
        }
    }
}

// The exit's cells outlive a frame (shadow_exit.hpp, FrameCells::Key): a
// thread keeps its rows while the scene object promises the same field and
// the light and shadow settings are the same. A sequence of frames of one
// loaded scene (moving camera, the light changing back and forth, hard and
// soft) must give, frame by frame, the bytes and the per-pixel shadow sample
// counts of the same frame rendered on a scene loaded anew (another field key,
// so every row is worked out afresh).
TEST(ShadowEarlyExit, RowsKeptAcrossFramesChangeNothing) {
    const std::string dir = std::string(SDFMARCH_SOURCE_DIR) + "/scenes/";
    struct Frame {
        float dx;  // the camera moved sideways
        Float3 light;
        ShadowMode mode;
    };
    const Float3 l0 = RenderSettings().lightDir, l1{0.3f, 0.9f, -0.2f};
    const Frame frames[] = {{0.0f, l0, ShadowMode::Soft},  {0.2f, l0, ShadowMode::Soft}, {0.4f, l1, ShadowMode::Soft},
                            {0.4f, l0, ShadowMode::Soft},  {0.6f, l0, ShadowMode::Hard}, {0.6f, l0, ShadowMode::Soft},
                            {-0.3f, l0, ShadowMode::Soft}};
    for (const char* file : {"hero.json", "snowman.json"}) {
        for (Isa isa : rnd::packetIsas()) {
            const RenderOptions o = rnd::options(isa, 2);
            auto renderFrame = [&](const LoadedScene& scene, const Frame& f, Framebuffer& fb) {
                RenderSettings s;
                scene.applySettings(s);
                s.width = 96;
                s.height = 64;
                s.lightDir = f.light;
                s.stages.shadows = f.mode;
                Camera cam = scene.camera();
                cam.ro.x += f.dx;
                return render(scene, cam, s, fb.target(), o);
            };
            const LoadedScene kept = LoadedScene::fromFile(dir + file);
            std::vector<Framebuffer> seq;
            std::vector<RenderStats> seqStats;
            for (const Frame& f : frames) {
                seq.emplace_back(96, 64, true);
                seqStats.push_back(renderFrame(kept, f, seq.back()));
            }
            for (std::size_t i = 0; i < seq.size(); ++i) {
                const LoadedScene fresh = LoadedScene::fromFile(dir + file);
                Framebuffer fb(96, 64, true);
                const RenderStats st = renderFrame(fresh, frames[i], fb);
                const std::string what = std::string(file) + " " + isaName(isa) + " frame " + std::to_string(i);
                ASSERT_TRUE(sameBytes(seq[i].rgba8, fb.rgba8)) << what;
                ASSERT_TRUE(sameBytes(seq[i].shadow, fb.shadow)) << what;
                ASSERT_TRUE(seq[i].samples[StageShadow] == fb.samples[StageShadow]) << what << ": per-pixel shadow samples";
                ASSERT_EQ(seqStats[i].stage[StageShadow].samples, st.stage[StageShadow].samples) << what;
            }
        }
    }
}

// Which scene objects promise the same field (sdf.hpp's fieldKeyOf): only
// those that say so with a fieldKey() (the built-in scenes, scene files); a
// type without one, even with no data members (it may read a clock), gets 0:
// its bounds are worked out anew every frame.
namespace {
struct NoState {
    template <class T>
    Dist<T> map(const Vec3<T>& p) const {
        return {sdSphere(p, 1.0f), T(0.0f)};
    }
};
struct WithState {
    float radius = 1;
    template <class T>
    Dist<T> map(const Vec3<T>& p) const {
        return {sdSphere(p, radius), T(0.0f)};
    }
};
struct WithKey : WithState {
    uint64_t fieldKey() const { return radius == 1.0f ? 11 : 12; }
};
}  // namespace

TEST(ShadowEarlyExit, ScenesSayWhichFieldTheyAre) {
    EXPECT_EQ(fieldKeyOf(NoState{}), 0u);  // rows worked out anew every frame
    EXPECT_EQ(fieldKeyOf(WithState{}), 0u);
    EXPECT_EQ(fieldKeyOf(HeroScene{}), 1u);
    EXPECT_EQ(fieldKeyOf(RingsScene{}), 1u);
    EXPECT_EQ(fieldKeyOf(SphereGridScene{}), 1u);
    WithKey k;
    EXPECT_EQ(fieldKeyOf(k), 11u);
    k.radius = 2;
    EXPECT_EQ(fieldKeyOf(k), 12u);
    // Scene files: one key per load, never 0, a new one for the same file loaded again.
    const std::string dir = std::string(SDFMARCH_SOURCE_DIR) + "/scenes/";
    const LoadedScene a = LoadedScene::fromFile(dir + "hero.json"), b = LoadedScene::fromFile(dir + "hero.json");
    EXPECT_NE(a.fieldKey(), 0u);
    EXPECT_NE(a.fieldKey(), b.fieldKey());
    const LoadedScene copy = a;
    EXPECT_EQ(copy.fieldKey(), a.fieldKey());
}

// The exit's cell width (RenderSettings::shadowExitCell): a named numeric
// setting, checked against its range; any width gives the same bytes as the
// exit off, and smaller cells (boxes nested in the larger ones, so bounds at
// least as tight) prove more rays final, on the hero and on scenes/field.json,
// which asks for 32-pixel cells in its settings.
TEST(ShadowEarlyExit, CellWidthIsANamedSettingThatChangesNoByte) {
    RenderSettings d;
    EXPECT_EQ(d.shadowExitCell, 64);
    EXPECT_EQ(settingText(d, "shadow-exit-cell"), "64");
    for (const char* bad : {"8", "2000", "32.5", "many"}) {
        RenderSettings s;
        EXPECT_THROW(applySetting(s, "shadow-exit-cell", bad), std::invalid_argument) << bad;
    }
    const LoadedScene field = LoadedScene::fromFile(std::string(SDFMARCH_SOURCE_DIR) + "/scenes/field.json");
    {
        RenderSettings s;
        field.applySettings(s);
        EXPECT_EQ(s.shadowExitCell, 32);
    }
    for (Isa isa : rnd::packetIsas()) {
        const RenderOptions o = rnd::options(isa, 1, 32);
        for (int which = 0; which < 2; ++which) {
            const bool hero = which == 0;
            RenderSettings s;
            if (!hero) field.applySettings(s);
            s.width = 160;
            s.height = 90;
            auto run = [&](bool exit, int cell, Framebuffer& fb) {
                RenderSettings t = s;
                t.shadowEarlyExit = exit;
                t.shadowExitCell = cell;
                return hero ? renderBuiltin(SceneId::Hero, Camera::heroDefault(), t, fb.target(), o)
                            : render(field, field.camera(), t, fb.target(), o);
            };
            Framebuffer off(s.width, s.height, true);
            const RenderStats so = run(false, 64, off);
            uint64_t previous = 0;
            for (int cell : {256, 64, 16}) {
                Framebuffer fb(s.width, s.height, true);
                const RenderStats st = run(true, cell, fb);
                const std::string what = std::string(hero ? "hero " : "field ") + isaName(isa) + " cell " + std::to_string(cell);
                ASSERT_TRUE(sameBytes(fb.rgba8, off.rgba8)) << what;
                ASSERT_TRUE(sameBytes(fb.rgb, off.rgb)) << what;
                ASSERT_TRUE(sameBytes(fb.shadow, off.shadow)) << what;
                ASSERT_TRUE(sameBytes(fb.samples[StagePrimary], off.samples[StagePrimary])) << what;
                const uint64_t n = st.stage[StageShadow].samples;
                EXPECT_LT(n, so.stage[StageShadow].samples) << what;
                if (previous) {
                    EXPECT_LT(n, previous) << what << ": smaller cells prove more";
                }
                previous = n;
                std::cout << "[ figures  ] " << what << ": shadow samples/px " << st.samplesPerPixel(StageShadow) << "\n";
            }
        }
    }
}
