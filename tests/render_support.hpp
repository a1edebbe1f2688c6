#pragma once
// Shared by the suites that compare renders byte for byte (skipped parts,
// shadow exit, pruned tapes, tile start, threads, lane refill): buffer
// equality, a render's buffers and counts compared whole, the packet ISAs this
// CPU runs, options that pin an ISA, and the checks of an on/off setting.
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "sdfmarch/sdfmarch.hpp"

namespace rnd {

// The same size and the same bytes (floats compared as bits: -0 and NaN count).
template <class T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Every packet ISA this CPU runs, narrowest first.
inline std::vector<sdfmarch::Isa> packetIsas() {
    std::vector<sdfmarch::Isa> v;
    for (sdfmarch::Isa isa : {sdfmarch::Isa::SSE4, sdfmarch::Isa::AVX2, sdfmarch::Isa::AVX512})
        if (sdfmarch::cpuHasIsa(isa)) v.push_back(isa);
    return v;
}

// Options that run exactly `isa` (no auto pick) on `threads` threads and tiles of `tileSize`.
inline sdfmarch::RenderOptions options(sdfmarch::Isa isa, int threads = 1, int tileSize = 32) {
    sdfmarch::RenderOptions o;
    o.isaAuto = false;
    o.isa = isa;
    o.threads = threads;
    o.tileSize = tileSize;
    return o;
}

// A render with every AOV, and what it counted.
struct Rendered {
    sdfmarch::Framebuffer fb;
    sdfmarch::RenderStats st;
};

// Byte for byte the same pixels, AOVs and counts; the lane slots too when
// `sameLaneSlots` (the same packets: a skip that changes no packet's lanes).
inline void expectSameRender(const Rendered& a, const Rendered& b, const std::string& what, bool sameLaneSlots) {
    ASSERT_TRUE(sameBytes(a.fb.rgba8, b.fb.rgba8)) << what << ": rgba8";
    ASSERT_TRUE(sameBytes(a.fb.rgb, b.fb.rgb)) << what << ": rgb";
    ASSERT_TRUE(sameBytes(a.fb.t, b.fb.t)) << what << ": t";
    ASSERT_TRUE(sameBytes(a.fb.normal, b.fb.normal)) << what << ": normal";
    ASSERT_TRUE(sameBytes(a.fb.ao, b.fb.ao)) << what << ": ao";
    ASSERT_TRUE(sameBytes(a.fb.shadow, b.fb.shadow)) << what << ": shadow";
    ASSERT_TRUE(sameBytes(a.fb.albedo, b.fb.albedo)) << what << ": albedo";
    ASSERT_TRUE(sameBytes(a.fb.id, b.fb.id)) << what << ": id";
    ASSERT_TRUE(sameBytes(a.fb.steps, b.fb.steps)) << what << ": steps";
    for (int s = 0; s < sdfmarch::StageCount; ++s) {
        ASSERT_TRUE(sameBytes(a.fb.samples[s], b.fb.samples[s])) << what << ": samples of stage " << s;
        ASSERT_EQ(a.st.stage[s].samples, b.st.stage[s].samples) << what;
        if (sameLaneSlots) {
            ASSERT_EQ(a.st.stage[s].laneSlots, b.st.stage[s].laneSlots) << what;
        }
    }
    ASSERT_EQ(a.st.primarySteps, b.st.primarySteps) << what;
}

// An on/off setting by name: its default, its text both ways, and a bad
// value refused with an error that names the setting and its values.
inline void expectOnOffSetting(const char* name, bool sdfmarch::RenderSettings::*field, bool byDefault) {
    using sdfmarch::RenderSettings;
    RenderSettings s;
    EXPECT_EQ(s.*field, byDefault) << name;
    EXPECT_EQ(sdfmarch::settingText(s, name), byDefault ? "on" : "off") << name;
    for (bool on : {!byDefault, byDefault}) {
        sdfmarch::applySetting(s, name, on ? "on" : "off");
        EXPECT_EQ(s.*field, on) << name;
        EXPECT_EQ(sdfmarch::settingText(s, name), on ? "on" : "off") << name;
    }
    try {
        sdfmarch::applySetting(s, name, "sometimes");
        ADD_FAILURE() << name << " accepted a bad value";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("on or off"), std::string::npos) << e.what();
    }
}

}  // namespace rnd
