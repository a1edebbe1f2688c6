// The gamma table (include/sdfmarch/detail/packet/gamma_bytes.hpp): where only
// bytes are stored, stream packets make a colour's byte from its linear value
// by a table of thresholds instead of the gamma stage's pow. These tests hold
// it to the pow path's bytes: every non-negative float at the default gamma on
// each ISA (the old formula run directly, packet and one-lane lookups), other
// gammas around every threshold and on a stride, gammas that keep the pow,
// and whole renders of every built-in scene against targets that keep the pow.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "gamma_lanes.hpp"
#include "render_support.hpp"
#include "sdfmarch/sdfmarch.hpp"

using namespace sdfmarch;

namespace {

using CheckFn = gamma_lanes::Check (*)(float, uint32_t, uint32_t, uint32_t, uint32_t, const float*, int, int);

struct IsaCheck {
    Isa isa;
    CheckFn fn;
};
std::vector<IsaCheck> isaChecks() {
    std::vector<IsaCheck> v;
    if (cpuHasIsa(Isa::SSE4)) v.push_back({Isa::SSE4, gamma_lanes::checkSse4});
    if (cpuHasIsa(Isa::AVX2)) v.push_back({Isa::AVX2, gamma_lanes::checkAvx2});
    if (cpuHasIsa(Isa::AVX512)) v.push_back({Isa::AVX512, gamma_lanes::checkAvx512});
    return v;
}

float fromBits(uint32_t b) {
    float f;
    std::memcpy(&f, &b, sizeof f);
    return f;
}

// Values the range walks do not reach: negatives, NaNs of both signs, -0, -inf.
std::vector<float> specials() {
    std::vector<float> v = {-0.0f, -1e-30f, -0.5f, -1.0f, -3e38f, -std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::denorm_min()};
    for (uint32_t b : {0x7fc00000u, 0x7f800001u, 0x7fffffffu, 0xffc00000u, 0xff800001u, 0xffffffffu}) v.push_back(fromBits(b));
    return v;
}

constexpr uint32_t kInf = 0x7f800000u;

}  // namespace

// Every float in [0, +inf] at the default gamma (2.2), on one ISA (a test
// each, so that ctest can run them side by side): the table's byte is the pow
// path's, for packets; the one-lane lookup on a stride and around every threshold.
static void checkEveryFloat(Isa isa, CheckFn fn) {
    if (!cpuHasIsa(isa)) GTEST_SKIP() << isaName(isa) << " not on this CPU";
    const std::vector<float> extra = specials();
    const float gamma = RenderSettings().gammaValue;
    ASSERT_EQ(gamma, 2.2f);
    const gamma_lanes::Check r = fn(gamma, 0u, kInf, 1u, 4099u, extra.data(), int(extra.size()), 1024);
    const std::string what = std::string(isaName(isa)) + " gamma 2.2";
    ASSERT_TRUE(r.ready) << what << ": no table made";
    EXPECT_EQ(r.wrong, 0u) << what << ", first at float bits 0x" << std::hex << r.firstWrong;
    EXPECT_EQ(r.wrongScalar, 0u) << what << ", first at float bits 0x" << std::hex << r.firstWrong;
    EXPECT_GE(r.checked, uint64_t(kInf) + 1u) << what;
    // The thresholds are where the bytes change: strictly increasing, t_1 above 0, t_255 below 1.
    EXPECT_GT(r.thresholds[0], 0) << what;
    for (int k = 1; k < 255; ++k) EXPECT_LT(r.thresholds[k - 1], r.thresholds[k]) << what << " k " << k;
    EXPECT_LT(fromBits(uint32_t(r.thresholds[254])), 1.0f) << what;
    std::printf("[ figures  ] %s: %llu floats, %llu wrong; t_1 = %.9g, t_128 = %.9g, t_255 = %.9g; table made in %.3f ms\n",
                what.c_str(), static_cast<unsigned long long>(r.checked), static_cast<unsigned long long>(r.wrong + r.wrongScalar),
                double(fromBits(uint32_t(r.thresholds[0]))),
                double(fromBits(uint32_t(r.thresholds[127]))), double(fromBits(uint32_t(r.thresholds[254]))),
                r.makeSeconds * 1e3);
}
TEST(GammaTable, EveryFloatAtTheDefaultGammaSse4) { checkEveryFloat(Isa::SSE4, gamma_lanes::checkSse4); }
TEST(GammaTable, EveryFloatAtTheDefaultGammaAvx2) { checkEveryFloat(Isa::AVX2, gamma_lanes::checkAvx2); }
TEST(GammaTable, EveryFloatAtTheDefaultGammaAvx512) { checkEveryFloat(Isa::AVX512, gamma_lanes::checkAvx512); }

// Other gammas: a table where one is made (these all get one), checked on a
// stride over [0, +inf] and on every float near every threshold.
TEST(GammaTable, OtherGammasAroundEveryThreshold) {
    const std::vector<IsaCheck> isas = isaChecks();
    if (isas.empty()) GTEST_SKIP() << "no packet ISA on this CPU";
    const std::vector<float> extra = specials();
    for (const IsaCheck& c : isas)
        for (float gamma : {1.0f, 1.8f, 2.0f, 2.4f, 2.6f, 3.0f, 0.7f, 4.5f}) {
            const gamma_lanes::Check r = c.fn(gamma, 0u, kInf, 509u, 61u, extra.data(), int(extra.size()), 4096);
            const std::string what = std::string(isaName(c.isa)) + " gamma " + std::to_string(gamma);
            ASSERT_TRUE(r.ready) << what << ": no table made";
            EXPECT_EQ(r.wrong, 0u) << what << ", first at float bits 0x" << std::hex << r.firstWrong;
            EXPECT_EQ(r.wrongScalar, 0u) << what << ", first at float bits 0x" << std::hex << r.firstWrong;
            std::printf("[ figures  ] %s: table made in %.3f ms; %llu floats checked, %llu wrong\n", what.c_str(),
                        r.makeSeconds * 1e3, static_cast<unsigned long long>(r.checked),
                        static_cast<unsigned long long>(r.wrong + r.wrongScalar));
        }
}

// A gamma whose bytes jump (gamma 100: the smallest positive float already
// gives byte 107, as the pow takes it as FLT_MIN) gets no table: two
// thresholds on one float cannot be told apart by one compare.
TEST(GammaTable, JumpingBytesKeepThePow) {
    for (const IsaCheck& c : isaChecks()) {
        const gamma_lanes::Check r = c.fn(100.0f, 0u, 0u, 1u, 0u, nullptr, 0, 0);
        EXPECT_FALSE(r.ready) << isaName(c.isa);
    }
}

// Whole renders: a target of bytes only (the table's path where a table is
// made) against one that keeps the float colour too (the pow path), byte for
// byte: every built-in scene at the default gamma, the hero at gammas with
// and without a table, on sizes whose blocks are cut by tile edges, 2 threads.
TEST(GammaTable, BytesOnlyRendersMatchThePowPath) {
    const std::vector<Isa> isas = rnd::packetIsas();
    if (isas.empty()) GTEST_SKIP() << "no packet ISA on this CPU";
    struct Case {
        SceneId scene;
        float gamma;
        Stages stages;
    };
    Stages noFog;
    noFog.fog = false;
    std::vector<Case> cases = {{SceneId::Hero, 2.2f, Stages()}, {SceneId::Grid, 2.2f, Stages()}, {SceneId::Rings, 2.2f, Stages()},
                               {SceneId::Hero, 1.0f, Stages()}, {SceneId::Hero, 3.0f, Stages()}, {SceneId::Hero, 100.0f, Stages()},
                               {SceneId::Hero, 0.45f, noFog}};
    for (Isa isa : isas)
        for (const Case& k : cases)
            for (PacketMode mode : {PacketMode::Stream, PacketMode::Plain}) {
                RenderSettings s;
                s.width = 97;
                s.height = 55;
                s.gammaValue = k.gamma;
                s.stages = k.stages;
                const Camera cam = defaultCamera(k.scene);
                RenderOptions o = rnd::options(isa, 2, 16);
                o.packets = mode;
                std::vector<uint8_t> bytesOnly(std::size_t(s.width) * std::size_t(s.height) * 4, 0xA5);
                RenderTarget a;
                a.rgba8 = bytesOnly.data();
                renderBuiltin(k.scene, cam, s, a, o);
                Framebuffer full(s.width, s.height, false, false, 1, true);
                renderBuiltin(k.scene, cam, s, full.target(), o);
                const std::string what = std::string(isaName(isa)) + " " + sceneName(k.scene) + " gamma " +
                                         std::to_string(k.gamma) + (mode == PacketMode::Plain ? " plain" : " stream");
                EXPECT_EQ(std::memcmp(bytesOnly.data(), full.rgba8.data(), bytesOnly.size()), 0) << what;
            }
}
