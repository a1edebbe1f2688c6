// Skipped parts (RenderSettings::skipParts; PartGate in packet_kernel.hpp):
// the primary march and the hits' normals and AO leave out a scene part that
// a Lipschitz bound proves is farther than the union's result on every lane.
// The images, every AOV and every count are byte for byte those of the march
// that evaluates every part,
// on every ISA the CPU runs, for the scenes with parts (hero, rings) and the
// one without (grid), from several cameras, with threads and tiles; the gate
// really skips (the stats count it), and only where it may: a scene with
// parts, the setting on, the primary march only in the stream feed's plain march.
#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "sdfmarch/sdfmarch.hpp"

#include "render_support.hpp"

using namespace sdfmarch;
using rnd::sameBytes;
using rnd::options;
using rnd::packetIsas;

namespace {

using Result = rnd::Rendered;

Result render(SceneId id, const Camera& cam, Isa isa, bool skip, int threads = 1, int tile = 32,
              PacketMode feed = PacketMode::Stream, MarchMode march = MarchMode::Plain, int w = 96, int h = 54) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    s.skipParts = skip;
    s.march = march;
    RenderOptions o = options(isa, threads, tile);
    o.packets = feed;
    Result r{Framebuffer(w, h, true), {}};
    r.st = renderBuiltin(id, cam, s, r.fb.target(), o);
    return r;
}

// Byte for byte the same pixels, AOVs and counts, and the same packets.
void expectSame(const Result& on, const Result& off, const std::string& what) {
    rnd::expectSameRender(on, off, what, true);
}

}  // namespace

TEST(SkipParts, IsANamedSettingOnByDefault) {
    // Bit-identical, so on (a skip that changes no bit is the default).
    rnd::expectOnOffSetting("skip-parts", &RenderSettings::skipParts, true);
}

TEST(SkipParts, BitIdenticalOnEveryIsaSceneAndCamera) {
    int compared = 0;
    for (Isa isa : packetIsas())
        for (SceneId id : {SceneId::Hero, SceneId::Rings, SceneId::Grid}) {
            const Camera base = defaultCamera(id);
            const std::vector<std::pair<std::string, Camera>> cams = {
                {"default", base},
                {"low, grazing", Camera::orbit(base.ta, 6.0f, 80.0f, 2.0f, 60.0f)},
                {"from above", Camera::orbit(base.ta, 9.0f, -120.0f, 70.0f, 35.0f)},
                {"inside the scene", Camera::lookAt({0.2f, 0.9f, 0.3f}, {2.0f, 0.5f, -1.5f}, {0, 1, 0}, 70.0f)},
            };
            for (const auto& [name, cam] : cams) {
                const std::string what = std::string(isaName(isa)) + " " + sceneName(id) + " " + name;
                const Result off = render(id, cam, isa, false), on = render(id, cam, isa, true);
                expectSame(on, off, what);
                if (id == SceneId::Grid) {
                    EXPECT_EQ(on.st.partsEvaluated + on.st.partsSkipped, 0u) << what << ": the grid lists no parts";
                } else {
                    EXPECT_GT(on.st.partsEvaluated, 0u) << what;
                }
                EXPECT_EQ(off.st.partsEvaluated + off.st.partsSkipped, 0u) << what << ": the setting is off";
                ++compared;
            }
        }
    std::cout << "[ figures  ] " << compared << " renders compared with skipped parts on and off\n";
    EXPECT_GT(compared, 0);
}

// Threads and tile sizes change which rays share a packet, and so what the
// gate skips, but no byte.
TEST(SkipParts, BitIdenticalForThreadsAndTiles) {
    for (Isa isa : packetIsas())
        for (SceneId id : {SceneId::Hero, SceneId::Rings}) {
            const Camera cam = defaultCamera(id);
            for (int threads : {1, 2})
                for (int tile : {8, 32, 96}) {
                    const Result on = render(id, cam, isa, true, threads, tile), off = render(id, cam, isa, false, threads, tile);
                    expectSame(on, off, std::string(isaName(isa)) + " " + sceneName(id) + " threads " + std::to_string(threads) +
                                            " tile " + std::to_string(tile));
                }
        }
}

// Packet field samples of a stage (lane slots over lanes).
uint64_t packetSamples(const RenderStats& st, int stage) { return st.stage[stage].laneSlots / uint64_t(st.lanes); }

// The gate's effect: on the hero about half the packet evaluations of the
// three objects are left out (the ground is never a part), and the figure is
// printed. Every packet sample of the stream's plain march, of the normals
// and of AO passes each of the 3 parts through the gate.
TEST(SkipParts, TheGateSkipsOver40PercentOfTheHerosObjectEvaluations) {
    for (Isa isa : packetIsas()) {
        const Result r = render(SceneId::Hero, defaultCamera(SceneId::Hero), isa, true, 1, 32, PacketMode::Stream,
                                MarchMode::Plain, 320, 180);
        const double all = double(r.st.partsEvaluated + r.st.partsSkipped);
        const double skipped = double(r.st.partsSkipped) / all;
        std::cout << "[ figures  ] hero " << isaName(isa) << " 320x180: " << r.st.partsSkipped << " of " << all
                  << " packet part evaluations skipped (" << 100.0 * skipped << "%)\n";
        EXPECT_EQ(r.st.partsEvaluated + r.st.partsSkipped,
                  3u * (packetSamples(r.st, StagePrimary) + packetSamples(r.st, StageNormal) + packetSamples(r.st, StageAO)))
            << isaName(isa);
        EXPECT_GT(skipped, 0.4) << isaName(isa);
        EXPECT_LT(skipped, 1.0) << isaName(isa);
    }
}

// The primary march gates parts only in the stream feed's plain march (the
// plain feed and the relaxed march gate just the hits' normals and AO), the
// oracle never; the pixels are the same bytes every way.
TEST(SkipParts, NotInThePlainFeedsOrRelaxedMarchOrTheOracle) {
    const Camera cam = defaultCamera(SceneId::Hero);
    for (Isa isa : packetIsas()) {
        const Result plainFeed = render(SceneId::Hero, cam, isa, true, 1, 32, PacketMode::Plain);
        EXPECT_EQ(plainFeed.st.partsEvaluated + plainFeed.st.partsSkipped,
                  3u * (packetSamples(plainFeed.st, StageNormal) + packetSamples(plainFeed.st, StageAO)))
            << isaName(isa);
        const Result plainOff = render(SceneId::Hero, cam, isa, false, 1, 32, PacketMode::Plain);
        expectSame(plainFeed, plainOff, std::string(isaName(isa)) + " plain feed");
        const Result stream = render(SceneId::Hero, cam, isa, true);
        EXPECT_TRUE(sameBytes(plainFeed.fb.rgba8, stream.fb.rgba8)) << isaName(isa) << ": plain against stream feed";
        const Result relaxedOn = render(SceneId::Hero, cam, isa, true, 1, 32, PacketMode::Stream, MarchMode::Relaxed);
        const Result relaxedOff = render(SceneId::Hero, cam, isa, false, 1, 32, PacketMode::Stream, MarchMode::Relaxed);
        EXPECT_EQ(relaxedOn.st.partsEvaluated + relaxedOn.st.partsSkipped,
                  3u * (packetSamples(relaxedOn.st, StageNormal) + packetSamples(relaxedOn.st, StageAO)))
            << isaName(isa);
        expectSame(relaxedOn, relaxedOff, std::string(isaName(isa)) + " relaxed");
    }
    const Result oracle = render(SceneId::Hero, cam, Isa::Scalar, true);
    EXPECT_EQ(oracle.st.partsEvaluated + oracle.st.partsSkipped, 0u);
}

// Central differences take 6 normal samples at other offsets: the same bytes too.
TEST(SkipParts, BitIdenticalWithCentralNormals) {
    for (Isa isa : packetIsas())
        for (SceneId id : {SceneId::Hero, SceneId::Rings}) {
            RenderSettings s;
            s.width = 96;
            s.height = 54;
            s.normals = NormalMethod::Central;
            const RenderOptions o = options(isa);
            Result on{Framebuffer(s.width, s.height, true), {}}, off{Framebuffer(s.width, s.height, true), {}};
            on.st = renderBuiltin(id, defaultCamera(id), s, on.fb.target(), o);
            s.skipParts = false;
            off.st = renderBuiltin(id, defaultCamera(id), s, off.fb.target(), o);
            expectSame(on, off, std::string(isaName(isa)) + " " + sceneName(id) + " central normals");
            EXPECT_GT(on.st.partsSkipped, 0u);
        }
}
