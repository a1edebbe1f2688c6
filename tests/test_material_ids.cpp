// Material ids a user scene may return: negative (also -1), NaN, beyond int32.
// One rule for every backend and feed (see types.hpp, SampleRecord::id):
//  - the id is carried as the scene gave it, so albedoAt sees it unchanged and
//    a hit is a hit whatever its id (the hit flag travels on its own);
//  - the records and the AOV id channel store materialIdToInt(id): the id
//    truncated toward zero, clamped to [INT32_MIN, INT32_MAX], NaN as INT32_MIN;
//    a miss stores -1 (a hit of id -1 too: t tells them apart).
// Each packet ISA this CPU has, with both feeds, is compared against the scalar
// oracle (the equivalence budget) and the two feeds against each other (byte
// for byte: they compute the same pixels).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "material_ids/odd_id_scene.hpp"
#include "sdfmarch/compare.hpp"
#include "sdfmarch/sdfmarch.hpp"

using namespace sdfmarch;

namespace {

constexpr int kW = 96, kH = 54;

Camera camera() { return Camera::orbit({0.4f, 0.8f, 0}, 6, 25, 20, 45); }

RenderSettings settings(int aa = 1) {
    RenderSettings s;
    s.width = kW;
    s.height = kH;
    s.aa = aa;
    return s;
}

Framebuffer renderWith(const odd_ids::OddIdScene& sc, Isa isa, PacketMode feed, int aa = 1) {
    RenderOptions o;
    o.isaAuto = false;
    o.isa = isa;
    o.packets = feed;
    o.threads = 1;
    Framebuffer fb(kW, kH, true, true, aa);
    render(sc, camera(), settings(aa), fb.target(), o);
    return fb;
}

std::vector<Isa> packetIsas() {
    std::vector<Isa> v;
    for (Isa i : {Isa::SSE4, Isa::AVX2, Isa::AVX512})
        if (cpuHasIsa(i)) v.push_back(i);
    return v;
}

int hitSamples(const Framebuffer& fb) {
    int n = 0;
    for (const SampleRecord& r : fb.records) n += std::isinf(r.t) ? 0 : 1;
    return n;
}

}  // namespace

TEST(MaterialIds, TheIntegerRule) {
    EXPECT_EQ(materialIdToInt(3.0f), 3);
    EXPECT_EQ(materialIdToInt(-2.0f), -2);
    EXPECT_EQ(materialIdToInt(-7.5f), -7);  // toward zero
    EXPECT_EQ(materialIdToInt(7.9f), 7);
    EXPECT_EQ(materialIdToInt(3.0e12f), std::numeric_limits<int32_t>::max());
    EXPECT_EQ(materialIdToInt(-5.0e11f), std::numeric_limits<int32_t>::min());
    EXPECT_EQ(materialIdToInt(std::numeric_limits<float>::infinity()), std::numeric_limits<int32_t>::max());
    EXPECT_EQ(materialIdToInt(-std::numeric_limits<float>::infinity()), std::numeric_limits<int32_t>::min());
    EXPECT_EQ(materialIdToInt(std::numeric_limits<float>::quiet_NaN()), std::numeric_limits<int32_t>::min());
    EXPECT_EQ(materialIdToInt(2147483520.0f), 2147483520);  // the largest float below 2^31
    EXPECT_EQ(materialIdToInt(2147483648.0f), std::numeric_limits<int32_t>::max());
}

// The scalar oracle: hits keep their ids' looks, and the id channel follows the rule.
TEST(MaterialIds, ScalarOracleCarriesTheIdsAsGiven) {
    for (bool nanIds : {false, true}) {
        SCOPED_TRACE(nanIds ? "NaN ids" : "negative ids");
        odd_ids::OddIdScene sc;
        sc.nanIds = nanIds;
        const Framebuffer fb = renderWith(sc, Isa::Scalar, PacketMode::Stream);
        std::vector<int32_t> want = {materialIdToInt(sc.groundId()), materialIdToInt(sc.bigId()),
                                     materialIdToInt(sc.smallId())};
        int seen[3] = {0, 0, 0}, misses = 0;
        for (std::size_t i = 0; i < fb.id.size(); ++i) {
            if (std::isinf(fb.t[i])) {
                EXPECT_EQ(fb.id[i], -1);
                ++misses;
                continue;
            }
            bool known = false;
            for (int k = 0; k < 3; ++k)
                if (fb.id[i] == want[std::size_t(k)]) ++seen[k], known = true;
            EXPECT_TRUE(known) << "pixel " << i << " id " << fb.id[i];
        }
        for (int k = 0; k < 3; ++k) EXPECT_GT(seen[k], 50) << "material " << k;
        EXPECT_GT(misses, 100);  // some sky
        // The centre pixel looks at the big sphere: its colour is the one its id picks.
        const std::size_t c = std::size_t(kH / 2) * kW + kW / 2;
        EXPECT_EQ(fb.id[c], want[1]);
        const float* alb = &fb.albedo[c * 3];
        if (nanIds) EXPECT_FLOAT_EQ(alb[2], 0.9f);  // > 1e9: blue
        else EXPECT_FLOAT_EQ(alb[0], 0.8f);         // -1: red
    }
}

// Every packet ISA and both feeds: within budget of the oracle, the feeds byte-equal.
TEST(MaterialIds, EveryIsaAndFeedAgreesWithTheOracle) {
    for (bool nanIds : {false, true})
        for (int aa : {1, 2}) {
            odd_ids::OddIdScene sc;
            sc.nanIds = nanIds;
            const Framebuffer ref = renderWith(sc, Isa::Scalar, PacketMode::Stream, aa);
            for (Isa isa : packetIsas()) {
                const Framebuffer plain = renderWith(sc, isa, PacketMode::Plain, aa);
                const Framebuffer stream = renderWith(sc, isa, PacketMode::Stream, aa);
                for (const Framebuffer* fb : {&plain, &stream}) {
                    SCOPED_TRACE(std::string(nanIds ? "NaN ids " : "negative ids ") + isaName(isa) +
                                 (fb == &plain ? " plain" : " stream") + " aa" + std::to_string(aa));
                    const CompareReport r = compareFramebuffers(*fb, ref);
                    EXPECT_TRUE(r.withinBudget()) << r.text();
                    EXPECT_NEAR(hitSamples(*fb), hitSamples(ref), 2);
                }
                SCOPED_TRACE(std::string(isaName(isa)) + " plain vs stream");
                EXPECT_EQ(plain.rgba8, stream.rgba8);
                EXPECT_EQ(plain.id, stream.id);
                EXPECT_EQ(plain.t, stream.t);
                ASSERT_EQ(plain.records.size(), stream.records.size());
                for (std::size_t i = 0; i < plain.records.size(); ++i) {
                    ASSERT_EQ(plain.records[i].id, stream.records[i].id) << "sample " << i;
                    ASSERT_EQ(plain.records[i].steps, stream.records[i].steps) << "sample " << i;
                }
            }
        }
}

// A colour-only target (the stream's fast path) gives the same bytes as one with records.
TEST(MaterialIds, ColourOnlyTargetsMatch) {
    for (bool nanIds : {false, true}) {
        odd_ids::OddIdScene sc;
        sc.nanIds = nanIds;
        for (Isa isa : packetIsas()) {
            SCOPED_TRACE(std::string(nanIds ? "NaN ids " : "negative ids ") + isaName(isa));
            const Framebuffer full = renderWith(sc, isa, PacketMode::Stream);
            RenderOptions o;
            o.isaAuto = false;
            o.isa = isa;
            o.threads = 1;
            // Twice into the same buffer after a render of another scene: nothing may be left over.
            std::vector<uint8_t> rgba(std::size_t(kW) * kH * 4, 0);
            RenderTarget t;
            t.rgba8 = rgba.data();
            renderBuiltin(SceneId::Hero, camera(), settings(), t, o);
            render(sc, camera(), settings(), t, o);
            EXPECT_EQ(rgba, full.rgba8);
        }
    }
}
