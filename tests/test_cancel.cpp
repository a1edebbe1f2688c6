// RenderOptions::cancel: a render stops between tiles once the flag is set
// (RenderCancelled; the tiles not started stay untouched), and a flag that
// stays false changes nothing, byte for byte, on every backend and thread count.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>
#include <vector>

#include "sdfmarch/sdfmarch.hpp"

using namespace sdfmarch;

namespace {

constexpr uint8_t kUntouched = 0xA5;

struct Outcome {
    std::vector<uint8_t> rgba;
    RenderStats stats;
    bool cancelled = false;
    int tilesDone = 0;
};

// Hero at w x h; `cancelAfter` >= 0 sets the flag from the progress callback once
// that many tiles are done (-1: never). The flag is passed unless noFlag.
Outcome renderHero(Isa isa, int threads, int w, int h, int cancelAfter, bool noFlag = false) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    RenderOptions o;
    o.isaAuto = false;
    o.isa = isa;
    o.threads = threads;
    o.tileSize = 16;
    std::atomic<bool> cancel{false};
    std::atomic<int> done{0};
    o.progress = [&](int, int) {
        if (++done == cancelAfter) cancel.store(true);
    };
    if (!noFlag) o.cancel = &cancel;
    if (cancelAfter == 0) cancel.store(true);
    Outcome r;
    r.rgba.assign(std::size_t(w) * std::size_t(h) * 4, kUntouched);
    RenderTarget t;
    t.rgba8 = r.rgba.data();
    try {
        r.stats = renderBuiltin(SceneId::Hero, defaultCamera(SceneId::Hero), s, t, o);
    } catch (const RenderCancelled& e) {
        r.cancelled = true;
        EXPECT_STREQ(e.what(), "render cancelled");
    }
    r.tilesDone = done.load();
    return r;
}

std::vector<Isa> backends() {
    std::vector<Isa> v{Isa::Scalar};
    for (Isa i : {Isa::SSE4, Isa::AVX2, Isa::AVX512})
        if (cpuHasIsa(i)) v.push_back(i);
    return v;
}

// Pixels never written (every channel still the fill byte; the renderer writes alpha 255).
std::size_t untouchedPixels(const std::vector<uint8_t>& rgba) {
    std::size_t n = 0;
    for (std::size_t i = 3; i < rgba.size(); i += 4) n += rgba[i] == kUntouched;
    return n;
}

}  // namespace

TEST(Cancel, AFlagThatStaysFalseGivesTheSameBytes) {
    for (Isa isa : backends()) {
        const Outcome plain = renderHero(isa, 1, 83, 47, -1, /*noFlag=*/true);
        ASSERT_FALSE(plain.cancelled);
        EXPECT_EQ(untouchedPixels(plain.rgba), 0u);
        for (int threads : {1, 2, 0}) {
            const Outcome flagged = renderHero(isa, threads, 83, 47, -1);
            ASSERT_FALSE(flagged.cancelled) << isaName(isa);
            EXPECT_TRUE(flagged.rgba == plain.rgba) << isaName(isa) << " threads " << threads;
            EXPECT_EQ(flagged.stats.primarySteps, plain.stats.primarySteps) << isaName(isa);
            EXPECT_EQ(flagged.tilesDone, 6 * 3);
        }
    }
}

TEST(Cancel, SetBeforeTheRenderNoTileRuns) {
    for (Isa isa : backends()) {
        for (int threads : {1, 2}) {
            const Outcome r = renderHero(isa, threads, 64, 48, 0);
            EXPECT_TRUE(r.cancelled) << isaName(isa);
            EXPECT_EQ(r.tilesDone, 0);
            EXPECT_EQ(untouchedPixels(r.rgba), std::size_t(64 * 48));
        }
    }
}

// One thread runs the tiles in order: exactly the first five are done, the
// rest of the image is untouched.
TEST(Cancel, OneThreadStopsAfterTheTileThatSetTheFlag) {
    for (Isa isa : backends()) {
        const Outcome r = renderHero(isa, 1, 160, 96, 5);  // 10 x 6 tiles of 16
        EXPECT_TRUE(r.cancelled) << isaName(isa);
        EXPECT_EQ(r.tilesDone, 5) << isaName(isa);
        EXPECT_EQ(untouchedPixels(r.rgba), std::size_t(160 * 96 - 5 * 16 * 16)) << isaName(isa);
        const Outcome whole = renderHero(isa, 1, 160, 96, -1);
        for (std::size_t i = 0; i < std::size_t(16 * 4); ++i)  // the first tile's first row is the whole render's
            ASSERT_EQ(r.rgba[i], whole.rgba[i]) << isaName(isa) << " byte " << i;
    }
}

// Many threads: the tiles in flight finish, no other starts.
TEST(Cancel, ManyThreadsStopEarly) {
    const Outcome r = renderHero(Isa::Scalar, 2, 320, 192, 3);  // 20 x 12 tiles
    EXPECT_TRUE(r.cancelled);
    EXPECT_GE(r.tilesDone, 3);
    EXPECT_LE(r.tilesDone, 3 + 2);  // at most one more per thread after the flag
    EXPECT_GT(untouchedPixels(r.rgba), std::size_t(320 * 192 / 2));
}

// Set from another thread while the render runs (the embedder's "stop" button).
TEST(Cancel, FromAnotherThread) {
    RenderSettings s;
    s.width = 1024;
    s.height = 1024;
    s.aa = 3;
    RenderOptions o;
    o.isaAuto = false;
    o.isa = Isa::Scalar;
    o.threads = 2;
    o.tileSize = 16;
    std::atomic<bool> cancel{false}, started{false};
    std::atomic<int> done{0};
    o.progress = [&](int, int) {
        ++done;
        started = true;
    };
    o.cancel = &cancel;
    std::vector<uint8_t> rgba(std::size_t(s.width) * std::size_t(s.height) * 4, kUntouched);
    RenderTarget t;
    t.rgba8 = rgba.data();
    std::thread stopper([&] {
        while (!started) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        cancel = true;
    });
    EXPECT_THROW(renderBuiltin(SceneId::Hero, defaultCamera(SceneId::Hero), s, t, o), RenderCancelled);
    stopper.join();
    EXPECT_LT(done.load(), 64 * 64 / 2);  // of 4096 tiles
}
