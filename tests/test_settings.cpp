// Render settings: the contract's defaults, validation errors that name the
// field (one per invalid value, and every row of settingFields() pushed past
// each end of its range), and the stage/view/mode parsers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "foundation_support.hpp"
#include "sdfmarch/builtin.hpp"
#include "sdfmarch/settings.hpp"

using namespace sdfmarch;

namespace {
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

// validate() must throw std::invalid_argument whose message names `field`.
void expectRejected(const RenderSettings& s, const std::string& field, const std::string& what) {
    try {
        s.validate();
        ADD_FAILURE() << what << ": accepted";
    } catch (const std::invalid_argument& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(field), std::string::npos) << what << ": message '" << msg << "' does not name " << field;
    } catch (const std::exception& e) {
        ADD_FAILURE() << what << ": wrong exception type: " << e.what();
    }
}
}  // namespace

TEST(Settings, DefaultsAreTheContractConstants) {
    RenderSettings s;
    EXPECT_NO_THROW(s.validate());
    EXPECT_EQ(s.tmin, 0.1f);
    EXPECT_EQ(s.tmax, 40.0f);
    EXPECT_EQ(s.maxSteps, 256);
    EXPECT_EQ(s.surfEps, 0.0005f);
    EXPECT_EQ(s.dither, 0.0f);
    EXPECT_EQ(s.normalEps, 0.0005f);
    EXPECT_EQ(s.normals, NormalMethod::Tetra);
    EXPECT_EQ(s.shadowOffset, 0.02f);
    EXPECT_EQ(s.shadowMint, 0.02f);
    EXPECT_EQ(s.shadowTmax, 20.0f);
    EXPECT_EQ(s.shadowSteps, 64);
    EXPECT_EQ(s.shadowK, 8.0f);
    EXPECT_EQ(s.shadowHitEps, 0.001f);
    EXPECT_EQ(s.softStop, 0.001f);
    EXPECT_EQ(s.softStepMin, 0.01f);
    EXPECT_EQ(s.softStepMax, 0.5f);
    EXPECT_EQ(s.aoSamples, 5);
    EXPECT_EQ(s.aoStart, 0.01f);
    EXPECT_EQ(s.aoRange, 0.12f);
    EXPECT_EQ(s.aoFalloff, 0.95f);
    EXPECT_EQ(s.aoStrength, 3.0f);
    EXPECT_EQ(s.lightDir.x, 0.55f); EXPECT_EQ(s.lightDir.y, 0.70f); EXPECT_EQ(s.lightDir.z, -0.45f);
    EXPECT_EQ(s.sunCol.x, 1.30f); EXPECT_EQ(s.sunCol.y, 1.00f); EXPECT_EQ(s.sunCol.z, 0.70f);
    EXPECT_EQ(s.skyCol.x, 0.40f); EXPECT_EQ(s.skyCol.y, 0.60f); EXPECT_EQ(s.skyCol.z, 1.15f);
    EXPECT_EQ(s.fogCol.x, 0.70f); EXPECT_EQ(s.fogCol.y, 0.70f); EXPECT_EQ(s.fogCol.z, 0.90f);
    EXPECT_EQ(s.bgCol.x, 0.70f); EXPECT_EQ(s.bgCol.z, 0.90f);
    EXPECT_EQ(s.bgFade, 0.3f);
    EXPECT_EQ(s.unlitAlbedo.x, 0.3f);
    EXPECT_EQ(s.sunStrength, 2.2f);
    EXPECT_EQ(s.skyStrength, 0.6f);
    EXPECT_EQ(s.specStrength, 0.6f);
    EXPECT_EQ(s.specPower, 32.0f);
    EXPECT_EQ(s.fogDensity, 0.0005f);
    EXPECT_EQ(s.gammaValue, 2.2f);
    EXPECT_EQ(s.view, View::Beauty);
    const Stages st;
    EXPECT_TRUE(st.diffuse && st.specular && st.ao && st.fog && st.gamma && st.materials);
    EXPECT_EQ(st.shadows, ShadowMode::Soft);
    EXPECT_TRUE(st.lit());
    const Stages none = Stages::none();
    EXPECT_FALSE(none.diffuse || none.specular || none.ao || none.fog || none.gamma || none.materials || none.lit());
    EXPECT_EQ(none.shadows, ShadowMode::Off);
}

TEST(Settings, NamedInvalidValues) {
    auto with = [](auto edit) {
        RenderSettings s;
        edit(s);
        return s;
    };
    expectRejected(with([](RenderSettings& s) { s.width = 0; }), "width", "width 0");
    expectRejected(with([](RenderSettings& s) { s.width = 16385; }), "width", "width 16385");
    expectRejected(with([](RenderSettings& s) { s.width = -5; }), "width", "width -5");
    expectRejected(with([](RenderSettings& s) { s.height = 0; }), "height", "height 0");
    expectRejected(with([](RenderSettings& s) { s.height = 16385; }), "height", "height 16385");
    expectRejected(with([](RenderSettings& s) { s.aa = 0; }), "aa", "aa 0");
    expectRejected(with([](RenderSettings& s) { s.aa = 17; }), "aa", "aa 17");
    expectRejected(with([](RenderSettings& s) { s.maxSteps = 0; }), "max-steps", "maxSteps 0");
    expectRejected(with([](RenderSettings& s) { s.tmax = 0.1f; }), "tmax", "tmax == tmin");
    expectRejected(with([](RenderSettings& s) { s.tmax = 0.05f; }), "tmax", "tmax < tmin");
    expectRejected(with([](RenderSettings& s) { s.tmin = -0.01f; }), "tmin", "tmin < 0");
    expectRejected(with([](RenderSettings& s) { s.surfEps = 0; }), "surf-eps", "surfEps 0");
    expectRejected(with([](RenderSettings& s) { s.surfEps = -1e-4f; }), "surf-eps", "surfEps < 0");
    expectRejected(with([](RenderSettings& s) { s.tmax = kNaN; }), "tmax", "tmax NaN");
    expectRejected(with([](RenderSettings& s) { s.tmax = kInf; }), "tmax", "tmax inf");
    expectRejected(with([](RenderSettings& s) { s.normalEps = kNaN; }), "normal-eps", "normalEps NaN");
    expectRejected(with([](RenderSettings& s) { s.fogDensity = kInf; }), "fog-density", "fogDensity inf");
    expectRejected(with([](RenderSettings& s) { s.shadowK = -kInf; }), "shadow-k", "shadowK -inf");
    expectRejected(with([](RenderSettings& s) { s.lightDir = {0, 0, 0}; }), "light-dir", "zero light");
    expectRejected(with([](RenderSettings& s) { s.lightDir = {0, kNaN, 1}; }), "light-dir", "NaN light");
    expectRejected(with([](RenderSettings& s) { s.sunCol = {1, -0.1f, 1}; }), "sun-col", "negative sun");
    expectRejected(with([](RenderSettings& s) { s.shadowTmax = 0.02f; }), "shadow-tmax", "shadowTmax == mint");
    expectRejected(with([](RenderSettings& s) { s.softStepMax = 0.005f; }), "soft-step-max", "stepMax < stepMin");
    // more samples than 2^31 in one image
    expectRejected(with([](RenderSettings& s) { s.width = s.height = 16384; s.aa = 16; }), "aa", "2^31 samples");
    // boundary values that are allowed
    EXPECT_NO_THROW(with([](RenderSettings& s) { s.width = 16384; s.height = 1; s.aa = 16; }).validate());
    EXPECT_NO_THROW(with([](RenderSettings& s) { s.width = 1; s.height = 1; s.aa = 1; s.maxSteps = 1; }).validate());
    EXPECT_NO_THROW(with([](RenderSettings& s) { s.tmin = 0; s.tmax = 1e-6f; }).validate());
}

// A render with an invalid setting fails before touching the buffers.
TEST(Settings, RenderRejectsInvalidSettings) {
    RenderSettings s;
    s.width = 8;
    s.height = 4;
    s.maxSteps = 0;
    Framebuffer fb(8, 4);
    EXPECT_THROW(renderBuiltin(SceneId::Hero, Camera::heroDefault(), s, fb.target(), fdn::scalarOptions()),
                 std::invalid_argument);
    for (uint8_t b : fb.rgba8) ASSERT_EQ(b, 0);
}

// Every row of the table: just outside each finite end (and NaN, +-inf for
// floats) is rejected with the row's name and range in the message; each closed
// finite end itself is accepted.
TEST(Settings, EveryTableFieldOutsideItsRange) {
    const auto& fields = settingFields();
    ASSERT_GE(fields.size(), 30u);
    std::set<std::string> names;
    int rejections = 0;
    for (const SettingField& f : fields) {
        ASSERT_TRUE(names.insert(f.name).second) << "duplicate field " << f.name;
        EXPECT_NE(std::string(f.help), "") << f.name;
        const bool loFinite = f.lo > -1e29, hiFinite = f.hi < 1e29;
        auto reject = [&](double v, const char* what) {
            RenderSettings s;
            if (f.kind == SettingField::Int) {
                s.*f.intField = int(v);
            } else if (f.kind == SettingField::Float) {
                s.*f.floatField = float(v);
            } else {
                Float3& c = s.*f.vecField;
                c.y = float(v);  // one component out is enough
            }
            expectRejected(s, f.name, std::string(f.name) + " " + what + " (" + std::to_string(v) + ")");
            try {
                s.validate();
            } catch (const std::invalid_argument& e) {
                EXPECT_NE(std::string(e.what()).find(f.rangeText()), std::string::npos)
                    << f.name << ": message '" << e.what() << "' lacks the range " << f.rangeText();
            }
            ++rejections;
        };
        auto accept = [&](double v, const char* what) {
            RenderSettings s;
            if (f.kind == SettingField::Int) s.*f.intField = int(v);
            else if (f.kind == SettingField::Float) s.*f.floatField = float(v);
            else (s.*f.vecField).y = float(v);
            // cross-field rules (tmax > tmin etc.) may still refuse; they must then name another field
            try {
                s.validate();
            } catch (const std::invalid_argument& e) {
                const std::string m = e.what();
                EXPECT_EQ(m.find("invalid setting " + std::string(f.name) + " ="), std::string::npos)
                    << f.name << " " << what << " = " << v << " rejected by its own range: " << m;
            }
        };
        if (f.kind == SettingField::Int) {
            if (loFinite) { reject(f.lo - 1, "below lo"); accept(f.lo, "lo"); }
            if (hiFinite) { reject(f.hi + 1, "above hi"); accept(f.hi, "hi"); }
            continue;
        }
        // floats and vector components
        if (loFinite) {
            if (f.loOpen) reject(f.lo, "at open lo");
            else accept(f.lo, "closed lo");
            reject(std::nextafter(float(f.lo), -1e30f), "just below lo");
            reject(f.lo - 1, "below lo");
        }
        if (hiFinite) {
            if (f.hiOpen) reject(f.hi, "at open hi");
            else accept(f.hi, "closed hi");
            reject(std::nextafter(float(f.hi), 1e30f), "just above hi");
        }
        reject(double(kNaN), "NaN");
        reject(double(kInf), "+inf");
        reject(-double(kInf), "-inf");
    }
    std::printf("%zu fields, %d out-of-range values rejected\n", fields.size(), rejections);
    // the table covers the settings the contract names
    for (const char* n : {"width", "height", "aa", "tmin", "tmax", "max-steps", "surf-eps", "normal-eps", "shadow-k",
                          "shadow-steps", "shadow-tmax", "ao-samples", "fog-density", "gamma-value", "light-dir"})
        EXPECT_TRUE(names.count(n)) << n;
}

TEST(Settings, RangeText) {
    int seen = 0;
    for (const SettingField& f : settingFields()) {
        const std::string n = f.name;
        if (n == "width") { EXPECT_EQ(f.rangeText(), "integer [1, 16384]"); ++seen; }
        if (n == "surf-eps") { EXPECT_EQ(f.rangeText(), "(0, 1]"); ++seen; }
        if (n == "tmin") { EXPECT_EQ(f.rangeText(), "[0, 1e+18]"); ++seen; }
    }
    EXPECT_EQ(seen, 3);
}

TEST(Settings, ParseStages) {
    Stages s = parseStages("all");
    EXPECT_TRUE(s.diffuse && s.specular && s.ao && s.fog && s.gamma && s.materials);
    EXPECT_EQ(s.shadows, ShadowMode::Soft);
    EXPECT_EQ(parseStages("all", ShadowMode::Hard).shadows, ShadowMode::Hard);
    s = parseStages("none");
    EXPECT_FALSE(s.lit() || s.ao || s.fog || s.gamma || s.materials);
    EXPECT_EQ(s.shadows, ShadowMode::Off);
    s = parseStages("diffuse,ao,shadows", ShadowMode::Hard);
    EXPECT_TRUE(s.diffuse && s.ao);
    EXPECT_FALSE(s.specular || s.fog || s.gamma || s.materials);
    EXPECT_EQ(s.shadows, ShadowMode::Hard);
    s = parseStages("specular");
    EXPECT_TRUE(s.lit());
    EXPECT_EQ(stagesText(parseStages("gamma,materials")), "gamma,materials");
    EXPECT_EQ(stagesText(Stages::none()), "none");
    EXPECT_EQ(stagesText(Stages()), "diffuse,specular,shadows(soft),ao,fog,gamma,materials");
    try {
        parseStages("diffuse,sparkle");
        ADD_FAILURE() << "unknown stage accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("sparkle"), std::string::npos) << e.what();
    }
    EXPECT_THROW(parseStages(""), std::invalid_argument);
}

TEST(Settings, ParseNames) {
    View v = View::Beauty;
    for (View c : {View::Beauty, View::Normals, View::Steps, View::Depth}) {
        ASSERT_TRUE(parseView(viewName(c), v));
        EXPECT_EQ(v, c);
    }
    EXPECT_FALSE(parseView("albedo", v));
    ShadowMode m = ShadowMode::Off;
    for (ShadowMode c : {ShadowMode::Off, ShadowMode::Hard, ShadowMode::Soft}) {
        ASSERT_TRUE(parseShadowMode(shadowModeName(c), m));
        EXPECT_EQ(m, c);
    }
    EXPECT_FALSE(parseShadowMode("fuzzy", m));
    NormalMethod n = NormalMethod::Tetra;
    ASSERT_TRUE(parseNormalMethod("central", n));
    EXPECT_EQ(n, NormalMethod::Central);
    ASSERT_TRUE(parseNormalMethod("tetra", n));
    EXPECT_EQ(n, NormalMethod::Tetra);
    EXPECT_FALSE(parseNormalMethod("sobel", n));
}

// One rule for numbers in every setting (and every CLI option, which calls
// the same parser): the whole text, plain decimal. Before, float settings and
// vectors took hex ("0x1p-3") and integers did not.
TEST(Settings, NumbersFollowOneRule) {
    RenderSettings s;
    for (const char* bad : {"0x1p-3", "0x10", "inf", "nan", " 0.1", "0.1 ", "", ".", "1e", "1e+", "--1", "1,5", "1e40"}) {
        EXPECT_THROW(applySetting(s, "tmin", bad), std::invalid_argument) << "'" << bad << "'";
        EXPECT_THROW(applySetting(s, "aa", bad), std::invalid_argument) << "'" << bad << "'";
        EXPECT_THROW(parseFloat3(std::string(bad) + ",1,1", "v"), std::invalid_argument) << "'" << bad << "'";
    }
    for (const char* bad : {"2.0", "2e0", "+", "0x2", "99999999999999999999"})
        EXPECT_THROW(applySetting(s, "aa", bad), std::invalid_argument) << "'" << bad << "'";
    applySetting(s, "tmin", "+.5");
    EXPECT_EQ(s.tmin, 0.5f);
    applySetting(s, "tmin", "2.");
    EXPECT_EQ(s.tmin, 2.0f);
    applySetting(s, "tmin", "25e-2");
    EXPECT_EQ(s.tmin, 0.25f);
    applySetting(s, "aa", "+3");
    EXPECT_EQ(s.aa, 3);
    EXPECT_EQ(parseFloat3("1e0,-.5,+2", "v").y, -0.5f);
    // a real that underflows reads as what it rounds to; one that overflows is refused
    applySetting(s, "tmin", "1e-60");
    EXPECT_EQ(s.tmin, 0.0f);
    // the message says what the rule is when the text breaks it, and only then
    try {
        applySetting(s, "tmin", "0x1p-3");
        ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("(a decimal number such as 2, -0.5 or 1e-3)"), std::string::npos) << e.what();
    }
    try {
        applySetting(s, "tmin", "-1");
        ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()).find("a decimal number"), std::string::npos) << e.what();
    }
}

// One number-to-text for messages, help and settingText: the shortest text
// that reads back as the same float, both by strtof and by strtod then float.
TEST(Settings, NumberTextReadsBack) {
    RenderSettings s;
    for (float v : {0.1f, 1e30f, std::nextafter(1e30f, 2e30f), 3.4028235e38f, 1e-45f, 0.0005f, 35.2644f, 1.0f / 3.0f}) {
        s.tmax = v;
        const std::string t = settingText(s, "tmax");
        EXPECT_EQ(std::strtof(t.c_str(), nullptr), v) << t;
        EXPECT_EQ(float(std::strtod(t.c_str(), nullptr)), v) << t;
    }
    s.tmax = 0.1f;
    EXPECT_EQ(settingText(s, "tmax"), "0.1");
    s.tmax = std::nextafter(1e30f, 2e30f);
    EXPECT_NE(settingText(s, "tmax"), "1e+30");
}
