// Determinism and the tile interface (docs/renderer.md section 10, rule 4): one
// backend gives the same bytes (sample counts too, with the shadow early exit
// on, as by default) for every thread count, tile size and tile order; a tile render writes only its own rectangle; bad tiles and options
// are errors; the statistics say which ISA, lanes and threads ran.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "sdfmarch/sdfmarch.hpp"

#include "render_support.hpp"

using namespace sdfmarch;
using rnd::sameBytes;

namespace {

RenderOptions opts(Isa isa, int threads = 1, int tileSize = 32) {
    RenderOptions o;
    o.isaAuto = false;
    o.isa = isa;
    o.threads = threads;
    o.tileSize = tileSize;
    return o;
}

// Odd size (partial packet blocks and partial tiles on both edges), aa 2 (sample records
// differ from pixels), every stage on with soft shadows: the most code per pixel.
RenderSettings frame(int w = 97, int h = 61, int aa = 2) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    s.aa = aa;
    return s;
}

// Names the first buffer that differs, or returns "" when all are byte-identical.
std::string firstDifference(const Framebuffer& a, const Framebuffer& b) {
    if (!sameBytes(a.rgba8, b.rgba8)) return "rgba8";
    if (!sameBytes(a.rgb, b.rgb)) return "rgb";
    if (!sameBytes(a.t, b.t)) return "t";
    if (!sameBytes(a.normal, b.normal)) return "normal";
    if (!sameBytes(a.albedo, b.albedo)) return "albedo";
    if (!sameBytes(a.shadow, b.shadow)) return "shadow";
    if (!sameBytes(a.ao, b.ao)) return "ao";
    if (!sameBytes(a.id, b.id)) return "id";
    if (!sameBytes(a.steps, b.steps)) return "steps";
    for (int k = 0; k < StageCount; ++k)
        if (!sameBytes(a.samples[k], b.samples[k])) return std::string("samples.") + stageName(k);
    // SampleRecord is 18 four-byte fields, no padding: memcmp compares every field.
    static_assert(sizeof(SampleRecord) == 18 * 4, "SampleRecord has padding; compare field by field");
    if (!sameBytes(a.records, b.records)) return "sample records";
    return "";
}

std::vector<Isa> isasUnderTest() {
    std::vector<Isa> v{Isa::Scalar};
    if (bestIsa() != Isa::Scalar) v.push_back(bestIsa());
    return v;
}

TEST(Determinism, SameBytesForEveryThreadCountAndTileSize) {
    const RenderSettings s = frame();
    const Camera cam = defaultCamera(SceneId::Hero);
    for (Isa isa : isasUnderTest()) {
        Framebuffer ref(s.width, s.height, true, true, s.aa);
        const RenderStats rs = renderBuiltin(SceneId::Hero, cam, s, ref.target(), opts(isa, 1, 32));
        ASSERT_EQ(rs.isa, isa);
        std::size_t hits = 0;
        for (int32_t id : ref.id) hits += id >= 0;
        ASSERT_GT(hits, ref.id.size() / 4) << "the frame must hold surfaces, not only sky";
        for (int threads : {1, 2, 7, 0})
            for (int tile : {8, 32, 96}) {
                Framebuffer fb(s.width, s.height, true, true, s.aa);
                const RenderStats st = renderBuiltin(SceneId::Hero, cam, s, fb.target(), opts(isa, threads, tile));
                EXPECT_EQ(firstDifference(ref, fb), "")
                    << isaName(isa) << " threads " << threads << " tile " << tile << " differs from threads 1 tile 32";
                // The counters are sums of per-pixel integers: the same for every schedule.
                EXPECT_EQ(st.primarySteps, rs.primarySteps);
                // (Lane slots are not compared: they depend on how rays group into packets.)
                for (int k = 0; k < StageCount; ++k) EXPECT_EQ(st.stage[k].samples, rs.stage[k].samples) << stageName(k);
            }
    }
}

// The caller's own tiling: odd-sized tiles at odd origins (packet blocks start at
// each tile's corner, so lanes group differently than in a whole-frame render),
// rendered in a shuffled order, one call each.
TEST(Determinism, ShuffledTileByTileRenderGivesTheSameBytes) {
    const RenderSettings s = frame();
    const Camera cam = defaultCamera(SceneId::Hero);
    std::vector<Tile> tiles;
    for (int y = 0; y < s.height; y += 7)
        for (int x = 0; x < s.width; x += 13) tiles.push_back({x, y, std::min(x + 13, s.width), std::min(y + 7, s.height)});
    std::mt19937 rng(12345);
    std::shuffle(tiles.begin(), tiles.end(), rng);
    for (Isa isa : isasUnderTest()) {
        Framebuffer whole(s.width, s.height, true, true, s.aa);
        const RenderStats ws = renderBuiltin(SceneId::Hero, cam, s, whole.target(), opts(isa, 2, 32));
        Framebuffer pieces(s.width, s.height, true, true, s.aa);
        RenderStats sum;
        for (const Tile& t : tiles) {
            const RenderStats ts = renderBuiltinTile(SceneId::Hero, cam, s, t, pieces.target(), opts(isa, 1, 8));
            EXPECT_EQ(ts.pixels, uint64_t(t.width()) * uint64_t(t.height()));
            sum.add(ts);
        }
        EXPECT_EQ(firstDifference(whole, pieces), "") << isaName(isa) << ": " << tiles.size() << " shuffled 13x7 tiles";
        EXPECT_EQ(sum.pixels, ws.pixels);
        EXPECT_EQ(sum.raySamples, ws.raySamples);
        for (int k = 0; k < StageCount; ++k) EXPECT_EQ(sum.stage[k].samples, ws.stage[k].samples) << stageName(k);
    }
}

// Buffers of a caller, pre-filled with sentinels, with a padded 8-bit row stride.
struct SentinelTarget {
    static constexpr uint8_t kByte = 0xA5;
    static constexpr float kFloat = -12345.5f;
    static constexpr int32_t kId = -77;
    static constexpr uint32_t kU32 = 0xDEADBEEFu;
    int w, h, aa;
    std::size_t stride;
    std::vector<uint8_t> rgba8;
    std::vector<float> rgb, t, normal, albedo, shadow, ao;
    std::vector<int32_t> id;
    std::vector<uint32_t> steps, samples[StageCount];
    std::vector<SampleRecord> records;
    SentinelTarget(int w_, int h_, int aa_) : w(w_), h(h_), aa(aa_), stride(std::size_t(w_) * 4 + 12) {
        const std::size_t n = std::size_t(w) * std::size_t(h);
        rgba8.assign(stride * std::size_t(h), kByte);
        rgb.assign(n * 3, kFloat);
        t.assign(n, kFloat);
        normal.assign(n * 3, kFloat);
        albedo.assign(n * 3, kFloat);
        shadow.assign(n, kFloat);
        ao.assign(n, kFloat);
        id.assign(n, kId);
        steps.assign(n, kU32);
        for (auto& v : samples) v.assign(n, kU32);
        SampleRecord r;
        r.t = kFloat;
        r.steps = kU32;
        records.assign(n * std::size_t(aa * aa), r);
    }
    RenderTarget target() {
        RenderTarget tg;
        tg.rgba8 = rgba8.data();
        tg.rgba8Stride = stride;
        tg.rgb = rgb.data();
        tg.aov.t = t.data();
        tg.aov.normal = normal.data();
        tg.aov.albedo = albedo.data();
        tg.aov.shadow = shadow.data();
        tg.aov.ao = ao.data();
        tg.aov.id = id.data();
        tg.aov.steps = steps.data();
        for (int k = 0; k < StageCount; ++k) tg.aov.samples[k] = samples[k].data();
        tg.samples = records.data();
        return tg;
    }
    // True when every channel of pixel (x, y) still holds its sentinel.
    bool untouched(int x, int y) const {
        const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
        for (int k = 0; k < 4; ++k)
            if (rgba8[std::size_t(y) * stride + std::size_t(x) * 4 + std::size_t(k)] != kByte) return false;
        for (int k = 0; k < 3; ++k)
            if (rgb[i * 3 + k] != kFloat || normal[i * 3 + k] != kFloat || albedo[i * 3 + k] != kFloat) return false;
        if (t[i] != kFloat || shadow[i] != kFloat || ao[i] != kFloat || id[i] != kId || steps[i] != kU32) return false;
        for (const auto& v : samples)
            if (v[i] != kU32) return false;
        for (int s = 0; s < aa * aa; ++s) {
            const SampleRecord& r = records[i * std::size_t(aa * aa) + std::size_t(s)];
            if (r.t != kFloat || r.steps != kU32) return false;
        }
        return true;
    }
    // True when every channel of pixel (x, y) was written (a render always sets alpha 255,
    // steps >= 1 and t either finite positive or +inf).
    bool written(int x, int y) const {
        const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
        if (rgba8[std::size_t(y) * stride + std::size_t(x) * 4 + 3] != 255) return false;
        if (t[i] == kFloat || id[i] == kId || steps[i] == kU32 || steps[i] == 0 || rgb[i * 3] == kFloat) return false;
        if (normal[i * 3] == kFloat || albedo[i * 3] == kFloat || shadow[i] == kFloat || ao[i] == kFloat) return false;
        for (const auto& v : samples)
            if (v[i] == kU32) return false;
        for (int s = 0; s < aa * aa; ++s) {
            const SampleRecord& r = records[i * std::size_t(aa * aa) + std::size_t(s)];
            if (r.t == kFloat || r.steps == kU32 || r.steps == 0) return false;
        }
        return true;
    }
    bool paddingUntouched() const {
        for (int y = 0; y < h; ++y)
            for (std::size_t b = std::size_t(w) * 4; b < stride; ++b)
                if (rgba8[std::size_t(y) * stride + b] != kByte) return false;
        return true;
    }
};

TEST(TileRender, WritesOnlyInsideItsTile) {
    const RenderSettings s = frame(61, 37, 2);
    const Camera cam = defaultCamera(SceneId::Hero);
    // Odd corners and sizes, one touching the right and bottom edges, one a single pixel.
    const Tile tiles[] = {{13, 9, 50, 31}, {40, 20, 61, 37}, {0, 0, 1, 1}, {60, 5, 61, 6}};
    for (Isa isa : isasUnderTest())
        for (const Tile& tile : tiles) {
            SentinelTarget st(s.width, s.height, s.aa);
            renderBuiltinTile(SceneId::Hero, cam, s, tile, st.target(), opts(isa, 2, 8));
            int outsideTouched = 0, insideUnwritten = 0;
            for (int y = 0; y < s.height; ++y)
                for (int x = 0; x < s.width; ++x) {
                    const bool inside = x >= tile.x0 && x < tile.x1 && y >= tile.y0 && y < tile.y1;
                    if (inside && !st.written(x, y)) ++insideUnwritten;
                    if (!inside && !st.untouched(x, y)) ++outsideTouched;
                }
            EXPECT_EQ(outsideTouched, 0) << isaName(isa) << " tile [" << tile.x0 << "," << tile.x1 << ")x[" << tile.y0
                                         << "," << tile.y1 << ")";
            EXPECT_EQ(insideUnwritten, 0) << isaName(isa) << " tile [" << tile.x0 << "," << tile.x1 << ")x["
                                          << tile.y0 << "," << tile.y1 << ")";
            EXPECT_TRUE(st.paddingUntouched()) << "bytes past width*4 in a padded row were written";
        }
}

// A strided target gives the same pixels as a packed one.
TEST(TileRender, StridedTargetMatchesPackedTarget) {
    const RenderSettings s = frame(61, 37, 1);
    const Camera cam = defaultCamera(SceneId::Hero);
    for (Isa isa : isasUnderTest()) {
        Framebuffer packed(s.width, s.height, true, true, s.aa);
        renderBuiltin(SceneId::Hero, cam, s, packed.target(), opts(isa, 2, 8));
        SentinelTarget st(s.width, s.height, s.aa);
        renderBuiltin(SceneId::Hero, cam, s, st.target(), opts(isa, 2, 8));
        int differ = 0;
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width * 4; ++x)
                differ += packed.rgba8[std::size_t(y * s.width * 4 + x)] != st.rgba8[std::size_t(y) * st.stride + std::size_t(x)];
        EXPECT_EQ(differ, 0) << isaName(isa);
        EXPECT_TRUE(sameBytes(packed.rgb, st.rgb));
        EXPECT_TRUE(sameBytes(packed.records, st.records));
        EXPECT_TRUE(st.paddingUntouched());
    }
}

// A target with colour only (no channels, no records) takes its own, packet-wide
// output path: it must give the bytes and floats of a full target, in strided
// and packed rows, for whole and edge-cut packet blocks, at aa 1 and 2, on every
// ISA, and touch nothing outside the tile; its statistics must match too.
TEST(TileRender, ColourOnlyTargetMatchesFullTarget) {
    const Camera cam = defaultCamera(SceneId::Hero);
    const Tile tiles[] = {{0, 0, 61, 37}, {13, 9, 50, 31}, {3, 2, 4, 3}};
    for (int aa : {1, 2})
        for (Isa isa : {Isa::Scalar, Isa::SSE4, Isa::AVX2, Isa::AVX512}) {
            if (!cpuHasIsa(isa)) continue;
            const RenderSettings s = frame(61, 37, aa);
            Framebuffer full(s.width, s.height, true, true, s.aa);
            for (const Tile& tile : tiles) {
                const RenderStats fs = renderBuiltinTile(SceneId::Hero, cam, s, tile, full.target(), opts(isa, 2, 8));
                SentinelTarget st(s.width, s.height, s.aa);
                RenderTarget bytesOnly, floatsOnly;
                bytesOnly.rgba8 = st.rgba8.data();
                bytesOnly.rgba8Stride = st.stride;
                floatsOnly.rgb = st.rgb.data();
                const RenderStats bs = renderBuiltinTile(SceneId::Hero, cam, s, tile, bytesOnly, opts(isa, 2, 8));
                renderBuiltinTile(SceneId::Hero, cam, s, tile, floatsOnly, opts(isa, 1, 16));
                int wrongInside = 0, touchedOutside = 0;
                for (int y = 0; y < s.height; ++y)
                    for (int x = 0; x < s.width; ++x) {
                        const bool inside = x >= tile.x0 && x < tile.x1 && y >= tile.y0 && y < tile.y1;
                        const std::size_t i = std::size_t(y) * std::size_t(s.width) + std::size_t(x);
                        for (int k = 0; k < 4; ++k) {
                            const uint8_t got = st.rgba8[std::size_t(y) * st.stride + std::size_t(x) * 4 + std::size_t(k)];
                            if (inside) wrongInside += got != full.rgba8[i * 4 + std::size_t(k)];
                            else touchedOutside += got != SentinelTarget::kByte;
                        }
                        for (int k = 0; k < 3; ++k) {
                            const float got = st.rgb[i * 3 + std::size_t(k)];
                            if (inside) wrongInside += std::memcmp(&got, &full.rgb[i * 3 + std::size_t(k)], sizeof got) != 0;
                            else touchedOutside += got != SentinelTarget::kFloat;
                        }
                    }
                const std::string what = std::string(isaName(isa)) + " aa " + std::to_string(aa) + " tile [" +
                                         std::to_string(tile.x0) + "," + std::to_string(tile.x1) + ")x[" +
                                         std::to_string(tile.y0) + "," + std::to_string(tile.y1) + ")";
                EXPECT_EQ(wrongInside, 0) << what;
                EXPECT_EQ(touchedOutside, 0) << what;
                EXPECT_TRUE(st.paddingUntouched()) << what;
                EXPECT_EQ(bs.pixels, fs.pixels) << what;
                EXPECT_EQ(bs.raySamples, fs.raySamples) << what;
                EXPECT_EQ(bs.primarySteps, fs.primarySteps) << what;
                for (int k = 0; k < StageCount; ++k) EXPECT_EQ(bs.stage[k].samples, fs.stage[k].samples) << what << " " << stageName(k);
            }
        }
}

template <class F>
void expectInvalid(F&& f, const std::string& mustMention, const std::string& what) {
    try {
        f();
        ADD_FAILURE() << what << ": no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(mustMention), std::string::npos)
            << what << ": message does not mention '" << mustMention << "': " << e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << what << ": wrong exception type: " << e.what();
    }
}

TEST(TileRender, InvalidTilesAndOptionsThrow) {
    const RenderSettings s = frame(40, 30, 1);
    const Camera cam = defaultCamera(SceneId::Hero);
    Framebuffer fb(s.width, s.height);
    for (Isa isa : isasUnderTest()) {
        const Tile bad[] = {{0, 0, 0, 10},  {5, 5, 5, 6},   {10, 0, 5, 10}, {0, 10, 10, 5},
                            {-1, 0, 10, 10}, {0, -3, 10, 10}, {0, 0, 41, 30}, {0, 0, 40, 31},
                            {40, 0, 41, 1}, {0, 30, 1, 31}};
        for (const Tile& t : bad)
            expectInvalid([&] { renderBuiltinTile(SceneId::Hero, cam, s, t, fb.target(), opts(isa)); }, "tile",
                          "tile [" + std::to_string(t.x0) + "," + std::to_string(t.x1) + ")x[" + std::to_string(t.y0) +
                              "," + std::to_string(t.y1) + ")");
        for (int ts : {0, 2, 6, 30, -4, 8192})
            expectInvalid([&] { renderBuiltin(SceneId::Hero, cam, s, fb.target(), opts(isa, 1, ts)); }, "tileSize",
                          "tileSize " + std::to_string(ts));
        for (int th : {-1, -8, 5000})
            expectInvalid([&] { renderBuiltin(SceneId::Hero, cam, s, fb.target(), opts(isa, th, 32)); }, "threads",
                          "threads " + std::to_string(th));
        // The tile entry point checks the options too.
        expectInvalid([&] { renderBuiltinTile(SceneId::Hero, cam, s, {0, 0, 8, 8}, fb.target(), opts(isa, 1, 5)); },
                      "tileSize", "tile render, tileSize 5");
        RenderTarget narrow = fb.target();
        narrow.rgba8Stride = std::size_t(s.width) * 4 - 1;
        expectInvalid([&] { renderBuiltin(SceneId::Hero, cam, s, narrow, opts(isa)); }, "rgba8Stride", "short stride");
    }
    // A valid tile still works after all that.
    EXPECT_NO_THROW(renderBuiltinTile(SceneId::Hero, cam, s, {39, 29, 40, 30}, fb.target(), opts(Isa::Scalar)));
}

// Sets an environment variable for one scope, then puts the old value back.
struct EnvGuard {
    std::string name, old;
    bool had;
    EnvGuard(const char* n, const char* value) : name(n) {
        const char* o = std::getenv(n);
        had = o != nullptr;
        if (had) old = o;
        setenv(n, value, 1);
    }
    ~EnvGuard() {
        if (had) setenv(name.c_str(), old.c_str(), 1);
        else unsetenv(name.c_str());
    }
};

TEST(IsaCap, CappedIsaIsRefusedWithAClearMessage) {
    if (!cpuHasIsa(Isa::SSE4)) GTEST_SKIP() << "no SSE4.2 here, nothing to cap:\n" << cpuIsaReport();
    const RenderSettings s = frame(24, 16, 1);
    const Camera cam = defaultCamera(SceneId::Hero);
    Framebuffer fb(s.width, s.height);
    {
        EnvGuard cap("SDFMARCH_MAX_ISA", "sse4");
        EXPECT_TRUE(cpuHasIsa(Isa::SSE4));
        EXPECT_FALSE(cpuHasIsa(Isa::AVX2));
        EXPECT_FALSE(cpuHasIsa(Isa::AVX512));
        EXPECT_EQ(bestIsa(), Isa::SSE4);
        EXPECT_NE(cpuIsaReport().find("SDFMARCH_MAX_ISA=sse4"), std::string::npos) << cpuIsaReport();
        for (Isa isa : {Isa::AVX2, Isa::AVX512}) {
            try {
                renderBuiltin(SceneId::Hero, cam, s, fb.target(), opts(isa));
                ADD_FAILURE() << "asking for " << isaName(isa) << " under SDFMARCH_MAX_ISA=sse4 did not throw";
            } catch (const std::invalid_argument& e) {
                const std::string m = e.what();
                std::cout << "[ message  ] " << m << std::endl;
                EXPECT_NE(m.find(std::string("'") + isaName(isa) + "'"), std::string::npos) << m;
                EXPECT_NE(m.find("not available"), std::string::npos) << m;
            }
        }
        // Auto picks the capped best, and says so in its statistics.
        RenderOptions autoOpt;
        autoOpt.threads = 1;
        const RenderStats st = renderBuiltin(SceneId::Hero, cam, s, fb.target(), autoOpt);
        EXPECT_EQ(st.isa, Isa::SSE4);
        EXPECT_EQ(st.lanes, 4);
        // An unknown cap name is an error naming the allowed ones (a typo would test the wrong backend).
        EnvGuard junk("SDFMARCH_MAX_ISA", "avx9000");
        EXPECT_THROW(bestIsa(), std::invalid_argument);
    }
    // The cap is gone with the variable.
    if (cpuHasIsa(Isa::AVX2)) {
        EXPECT_NO_THROW(renderBuiltin(SceneId::Hero, cam, s, fb.target(), opts(Isa::AVX2)));
    }
}

TEST(RenderStatsReport, ReportIsaLanesAndThreads) {
    const RenderSettings s = frame(64, 40, 1);
    const Camera cam = defaultCamera(SceneId::Hero);
    Framebuffer fb(s.width, s.height);
    const int lanes[] = {1, 4, 8, 16};
    int checked = 0;
    for (Isa isa : {Isa::Scalar, Isa::SSE4, Isa::AVX2, Isa::AVX512}) {
        if (!cpuHasIsa(isa)) {
            std::cout << "[ skipped  ] " << isaName(isa) << ": not on this CPU" << std::endl;
            continue;
        }
        for (int threads : {1, 2, 3}) {
            // 64x40 in 16-pixel tiles: 12 tiles, so every thread count is really used.
            const RenderStats st = renderBuiltin(SceneId::Hero, cam, s, fb.target(), opts(isa, threads, 16));
            EXPECT_EQ(st.isa, isa);
            EXPECT_EQ(st.lanes, lanes[int(isa)]);
            EXPECT_EQ(st.lanes, isaLanes(isa));
            EXPECT_EQ(st.threads, threads) << isaName(isa);
            EXPECT_EQ(st.pixels, uint64_t(s.width * s.height));
            EXPECT_EQ(st.raySamples, uint64_t(s.width * s.height));
            EXPECT_GT(st.seconds, 0.0);
            ++checked;
        }
    }
    EXPECT_GE(checked, 3);
    RenderOptions autoOpt;
    const RenderStats st = renderBuiltin(SceneId::Hero, cam, s, fb.target(), autoOpt);
    EXPECT_EQ(st.isa, bestIsa());
    EXPECT_GE(st.threads, 1);
}

TEST(RenderStatsReport, LaneUtilisationAndPerStageSamples) {
    RenderSettings s = frame(160, 90, 1);
    for (SceneId id : {SceneId::Hero, SceneId::Rings}) {
        const Camera cam = defaultCamera(id);
        Framebuffer fs(s.width, s.height, false, true, 1);
        const RenderStats ss = renderBuiltin(id, cam, s, fs.target(), opts(Isa::Scalar, 2, 32));
        for (int k = 0; k < StageCount; ++k) {
            EXPECT_EQ(ss.laneUtilisation(k), 1.0) << "scalar " << stageName(k);
            EXPECT_GT(ss.stage[k].samples, 0u) << "every stage runs on the default settings";
        }
        for (Isa isa : {Isa::SSE4, Isa::AVX2, Isa::AVX512}) {
            if (!cpuHasIsa(isa)) {
                std::cout << "[ skipped  ] " << isaName(isa) << ": not on this CPU" << std::endl;
                continue;
            }
            Framebuffer fp(s.width, s.height, false, true, 1);
            const RenderStats sp = renderBuiltin(id, cam, s, fp.target(), opts(isa, 2, 32));
            const CompareReport rep = compareFramebuffers(fs, fp);
            std::cout << "[ figures  ] " << sceneName(id) << " " << isaName(isa) << ": lane utilisation";
            for (int k = 0; k < StageCount; ++k) {
                const double u = sp.laneUtilisation(k);
                std::cout << " " << stageName(k) << " " << u;
                EXPECT_GT(u, 0.0) << stageName(k);
                EXPECT_LE(u, 1.0) << stageName(k);
                // Every packet evaluation is W lane slots.
                EXPECT_EQ(sp.stage[k].laneSlots % uint64_t(sp.lanes), 0u) << stageName(k);
                EXPECT_LE(sp.stage[k].samples, sp.stage[k].laneSlots) << stageName(k);
            }
            std::cout << " | samples scalar/packet";
            for (int k = 0; k < StageCount; ++k)
                std::cout << " " << stageName(k) << " " << ss.stage[k].samples << "/" << sp.stage[k].samples;
            std::cout << std::endl;
            // Neighbouring rays in a packet never all take the same number of steps over a whole
            // frame with silhouettes and sky: utilisation below 1 shows lane slots are counted apart
            // from live samples.
            EXPECT_LT(sp.laneUtilisation(StagePrimary), 1.0);
            // Per-stage samples: per-sample records that differ stay within the step budget, and
            // the frame counters are the sums of those records. The shadow early exit (on by
            // default; the scalar oracle marches every shadow ray to its end) only ever takes
            // fewer shadow samples: its records are compared with the packets' own without it.
            RenderSettings noExit = s;
            noExit.shadowEarlyExit = false;
            Framebuffer fq(s.width, s.height, false, true, 1);
            renderBuiltin(id, cam, noExit, fq.target(), opts(isa, 2, 32));
            for (int k = 0; k < StageCount; ++k) {
                uint64_t off = 0, sumS = 0, sumP = 0;
                for (std::size_t i = 0; i < fs.records.size(); ++i) {
                    off += fs.records[i].samples[k] != fq.records[i].samples[k];
                    sumS += fs.records[i].samples[k];
                    sumP += fp.records[i].samples[k];
                    if (k == StageShadow)
                        ASSERT_LE(fp.records[i].samples[k], fq.records[i].samples[k]) << "record " << i;
                    else
                        ASSERT_EQ(fp.records[i].samples[k], fq.records[i].samples[k]) << stageName(k) << " record " << i;
                }
                EXPECT_LE(off, rep.allowedStepMismatch()) << stageName(k);
                EXPECT_EQ(ss.stage[k].samples, sumS) << stageName(k);
                EXPECT_EQ(sp.stage[k].samples, sumP) << stageName(k);
            }
            EXPECT_EQ(sp.primarySteps, sp.stage[StagePrimary].samples);
        }
    }
}

}  // namespace
