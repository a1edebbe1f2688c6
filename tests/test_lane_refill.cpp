// How stream packets are refilled (RenderSettings::laneRefill, PacketStream::
// runStream): a lane at a time as each ray finishes, or a packet at a time
// once all its lanes are done (the default). Which rays share a packet is all
// that changes, and every lane's march depends on its own ray only, so the
// images, every AOV and every per-pixel count are byte for byte the same
// either way, on every ISA, for the compiled scenes and for scene files on
// pruned tapes, with every skip that bounds prove, threads and tile sizes.
// The lane counts show the two really differ: refilling lanes one by one
// keeps more lanes busy, a packet refilled whole keeps its rays together.
#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "sdfmarch/scene_file.hpp"
#include "sdfmarch/sdfmarch.hpp"

#include "render_support.hpp"

using namespace sdfmarch;
using rnd::options;
using rnd::packetIsas;
using rnd::sameBytes;
using Result = rnd::Rendered;

namespace {

Result renderCompiled(SceneId id, const Camera& cam, RenderSettings s, Isa isa, bool laneRefill, int threads = 1,
                      int tile = 32) {
    s.laneRefill = laneRefill;
    Result r{Framebuffer(s.width, s.height, true), {}};
    r.st = renderBuiltin(id, cam, s, r.fb.target(), options(isa, threads, tile));
    return r;
}

RenderSettings sized(int w, int h) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    return s;
}

}  // namespace

TEST(LaneRefill, IsANamedSettingOffByDefault) {
    // Off: packets refilled whole, measured faster on every scene (packet_stream.hpp).
    rnd::expectOnOffSetting("lane-refill", &RenderSettings::laneRefill, false);
}

TEST(LaneRefill, BitIdenticalOnEveryIsaSceneAndCamera) {
    int compared = 0;
    for (Isa isa : packetIsas())
        for (SceneId id : {SceneId::Hero, SceneId::Rings, SceneId::Grid}) {
            const Camera base = defaultCamera(id);
            const std::vector<std::pair<std::string, Camera>> cams = {
                {"default", base},
                {"low, grazing", Camera::orbit(base.ta, 6.0f, 80.0f, 2.0f, 60.0f)},
                {"inside the scene", Camera::lookAt({0.2f, 0.9f, 0.3f}, {2.0f, 0.5f, -1.5f}, {0, 1, 0}, 70.0f)},
            };
            for (const auto& [name, cam] : cams) {
                const std::string what = std::string(isaName(isa)) + " " + sceneName(id) + " " + name;
                const RenderSettings s = sized(97, 55);  // blocks cut by the edges: packets of fewer lanes
                const Result byPacket = renderCompiled(id, cam, s, isa, false);
                const Result byLane = renderCompiled(id, cam, s, isa, true);
                rnd::expectSameRender(byPacket, byLane, what, false);
                // Refilling lane by lane keeps more of the primary march's lanes
                // busy: never fewer, and strictly more where ray lengths vary
                // (inside the scene every ray stops at its first step).
                EXPECT_LE(byLane.st.stage[StagePrimary].laneSlots, byPacket.st.stage[StagePrimary].laneSlots) << what;
                if (name == "default") {
                    EXPECT_LT(byLane.st.stage[StagePrimary].laneSlots, byPacket.st.stage[StagePrimary].laneSlots) << what;
                }
                ++compared;
            }
        }
    std::cout << "[ figures  ] " << compared << " renders compared with lane refill on and off\n";
    EXPECT_GT(compared, 0);
}

// The other settings that change how a packet's rays go: the relaxed march,
// hard shadows, aa with dither, the skips off, tile-started rays, central
// normals, and the step-cost view; and threads with tile sizes.
TEST(LaneRefill, BitIdenticalWithTheOtherSettingsThreadsAndTiles) {
    struct Variant {
        std::string name;
        RenderSettings s;
    };
    std::vector<Variant> variants;
    auto add = [&](const std::string& name, auto edit) {
        RenderSettings s = sized(64, 40);
        edit(s);
        variants.push_back({name, s});
    };
    add("relaxed", [](RenderSettings& s) { s.march = MarchMode::Relaxed; });
    add("hard shadows", [](RenderSettings& s) { s.stages.shadows = ShadowMode::Hard; });
    add("aa 2, dither", [](RenderSettings& s) { s.aa = 2; s.dither = 0.5f; });
    add("no exit, no skipped parts", [](RenderSettings& s) { s.shadowEarlyExit = false; s.skipParts = false; });
    add("tile start", [](RenderSettings& s) { s.tileStart = true; });
    add("central normals", [](RenderSettings& s) { s.normals = NormalMethod::Central; });
    add("steps view", [](RenderSettings& s) { s.view = View::Steps; });
    for (Isa isa : packetIsas())
        for (const Variant& v : variants) {
            const std::string what = std::string(isaName(isa)) + " hero " + v.name;
            rnd::expectSameRender(renderCompiled(SceneId::Hero, Camera::heroDefault(), v.s, isa, false),
                       renderCompiled(SceneId::Hero, Camera::heroDefault(), v.s, isa, true), what, false);
        }
    for (Isa isa : packetIsas())
        for (int threads : {1, 2})
            for (int tile : {8, 36, 96}) {
                const std::string what = std::string(isaName(isa)) + " rings threads " + std::to_string(threads) +
                                         " tile " + std::to_string(tile);
                const RenderSettings s = sized(80, 45);
                const Camera cam = defaultCamera(SceneId::Rings);
                rnd::expectSameRender(renderCompiled(SceneId::Rings, cam, s, isa, false, threads, tile),
                           renderCompiled(SceneId::Rings, cam, s, isa, true, 1, 32), what, false);
            }
}

// Scene files: the tape, and the pruned tapes whose cells a packet's points pick.
TEST(LaneRefill, BitIdenticalOnSceneFilesWithAndWithoutPrunedTapes) {
    const LoadedScene field = LoadedScene::fromFile(std::string(SDFMARCH_SOURCE_DIR) + "/scenes/field.json");
    const LoadedScene snowman = LoadedScene::fromFile(std::string(SDFMARCH_SOURCE_DIR) + "/scenes/snowman.json");
    for (const LoadedScene* sc : {&field, &snowman})
        for (Isa isa : packetIsas())
            for (bool prune : {true, false}) {
                RenderSettings s;
                sc->applySettings(s);
                s.width = 72;
                s.height = 40;
                s.pruneTapes = prune;
                const std::string what = sc->name() + " " + isaName(isa) + (prune ? " pruned" : " full tape");
                Result a{Framebuffer(s.width, s.height, true), {}}, b{Framebuffer(s.width, s.height, true), {}};
                s.laneRefill = false;
                a.st = render(*sc, sc->camera(), s, a.fb.target(), options(isa, 2, 16));
                s.laneRefill = true;
                b.st = render(*sc, sc->camera(), s, b.fb.target(), options(isa, 1, 32));
                rnd::expectSameRender(a, b, what, false);
                EXPECT_GT(a.st.stage[StageShadow].samples, 0u) << what << ": shadows were marched";
            }
}
