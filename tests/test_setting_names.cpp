// Settings by name (applySetting, settingNames, enumSettings): every name the
// CLI accepts, read back by settingText, and the same messages the CLI prints.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <set>
#include <string>

#include "sdfmarch/settings.hpp"

using namespace sdfmarch;

namespace {

std::string message(const std::string& name, const std::string& value) {
    RenderSettings s;
    try {
        applySetting(s, name, value);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "(accepted)";
}

// stderr of `sdfmarch render --out x.png <args>` (nothing is rendered: every case here is bad input).
std::string cliError(const std::string& args) {
    const std::string cmd = std::string(SDFMARCH_CLI_PATH) + " render --out " + SDFMARCH_TEST_TMPDIR +
                            "/setting_names_never.png " + args + " 2>&1 >/dev/null";
    std::string out;
    FILE* p = ::popen(cmd.c_str(), "r");
    if (!p) return "(popen failed)";
    std::array<char, 512> buf{};
    while (std::fgets(buf.data(), int(buf.size()), p)) out += buf.data();
    const int status = ::pclose(p);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << args;
    return out;
}

bool sameSettings(const RenderSettings& a, const RenderSettings& b) {
    for (const SettingName& n : settingNames())
        if (settingText(a, n.name) != settingText(b, n.name)) return false;
    return true;
}

}  // namespace

TEST(SettingNames, EveryFieldAndEnumIsListedOnceWithHelp) {
    std::set<std::string> names;
    for (const SettingName& n : settingNames()) {
        EXPECT_TRUE(names.insert(n.name).second) << "listed twice: " << n.name;
        EXPECT_FALSE(n.help.empty()) << n.name;
    }
    EXPECT_EQ(names.size(), settingFields().size() + enumSettings().size());
    for (const char* n : {"width", "shadow-k", "light-dir", "sun-col", "view", "stages", "shadows", "normals", "march"})
        EXPECT_EQ(names.count(n), 1u) << n;
}

// settingText's spelling reads back to the same value, for defaults and for changed values alike.
TEST(SettingNames, TextReadsBackToTheSameSettings) {
    RenderSettings changed;
    applySetting(changed, "width", "77");
    applySetting(changed, "shadow-k", "12.5");
    applySetting(changed, "surf-eps", "0.000123");
    applySetting(changed, "light-dir", "1,-2,0.3");
    applySetting(changed, "view", "normals");
    applySetting(changed, "stages", "diffuse,shadows,fog");
    applySetting(changed, "shadows", "hard");
    applySetting(changed, "normals", "central");
    applySetting(changed, "march", "relaxed");
    for (const RenderSettings& src : {RenderSettings{}, changed}) {
        RenderSettings dst;
        dst.width = 5;
        dst.view = View::Depth;
        dst.stages = Stages::none();
        for (const SettingName& n : settingNames()) applySetting(dst, n.name, settingText(src, n.name));
        EXPECT_TRUE(sameSettings(src, dst));
    }
    EXPECT_EQ(changed.width, 77);
    EXPECT_EQ(changed.shadowK, 12.5f);
    EXPECT_EQ(changed.surfEps, 0.000123f);
    EXPECT_EQ(changed.lightDir.y, -2.0f);
    EXPECT_EQ(changed.view, View::Normals);
    EXPECT_EQ(changed.stages.shadows, ShadowMode::Hard);
    EXPECT_TRUE(changed.stages.diffuse && changed.stages.fog && !changed.stages.specular && !changed.stages.ao);
    EXPECT_EQ(changed.normals, NormalMethod::Central);
    EXPECT_EQ(changed.march, MarchMode::Relaxed);
    EXPECT_EQ(settingText(changed, "stages"), "diffuse,shadows,fog");
    EXPECT_EQ(settingText(RenderSettings{}, "stages"), "all");
    EXPECT_EQ(settingText(RenderSettings{}, "surf-eps"), "0.0005");
    EXPECT_EQ(settingText(RenderSettings{}, "light-dir"), "0.55,0.7,-0.45");
}

// stages and shadows: a listed shadows stage keeps the mode, "shadows" sets the mode of a stage that is on.
TEST(SettingNames, StagesAndShadowsCombineInEitherOrder) {
    RenderSettings a, b;
    applySetting(a, "stages", "diffuse,shadows");
    applySetting(a, "shadows", "hard");
    applySetting(b, "shadows", "hard");
    applySetting(b, "stages", "diffuse,shadows");
    EXPECT_EQ(a.stages.shadows, ShadowMode::Hard);
    EXPECT_EQ(b.stages.shadows, ShadowMode::Hard);
    RenderSettings c;
    applySetting(c, "stages", "diffuse");
    applySetting(c, "shadows", "hard");  // no effect: the stage is off
    EXPECT_EQ(c.stages.shadows, ShadowMode::Off);
    applySetting(c, "stages", "all");
    EXPECT_EQ(c.stages.shadows, ShadowMode::Soft);
    applySetting(c, "shadows", "off");
    EXPECT_EQ(c.stages.shadows, ShadowMode::Off);
    EXPECT_TRUE(c.stages.diffuse && c.stages.ao);
}

TEST(SettingNames, MessagesNameTheProblem) {
    EXPECT_EQ(message("width", "0"), "invalid setting width = 0: allowed integer [1, 16384]");
    EXPECT_EQ(message("width", "abc"), "invalid setting width = abc: allowed integer [1, 16384] (a whole decimal number)");
    EXPECT_EQ(message("width", "12.5"), "invalid setting width = 12.5: allowed integer [1, 16384] (a whole decimal number)");
    EXPECT_EQ(message("width", " 12"), "invalid setting width =  12: allowed integer [1, 16384] (a whole decimal number)");
    std::string kRange, colRange;  // validate()'s range texts
    for (const SettingField& f : settingFields()) {
        if (std::string(f.name) == "shadow-k") kRange = f.rangeText();
        if (std::string(f.name) == "sun-col") colRange = f.rangeText();
    }
    EXPECT_EQ(kRange.substr(0, 3), "(0,");
    EXPECT_EQ(message("shadow-k", "-1"), "invalid setting shadow-k = -1: allowed " + kRange);
    EXPECT_EQ(message("shadow-k", "0"), "invalid setting shadow-k = 0: allowed " + kRange);
    // Text that is not a plain decimal number also says what one looks like.
    EXPECT_EQ(message("shadow-k", "nan"),
              "invalid setting shadow-k = nan: allowed " + kRange + " (a decimal number such as 2, -0.5 or 1e-3)");
    EXPECT_EQ(message("shadow-k", "1e39"), "invalid setting shadow-k = 1e39: allowed " + kRange);
    EXPECT_EQ(message("shadow-k", "1e-3"), "(accepted)");
    EXPECT_EQ(message("sun-col", "-1,0,0"), "invalid setting sun-col = -1,0,0: allowed " + colRange + ", finite");
    EXPECT_EQ(message("light-dir", "1,2"), "light-dir: expected three comma-separated numbers x,y,z, got '1,2'");
    EXPECT_EQ(message("view", "albedo"), "unknown view 'albedo': expected beauty, normals, steps or depth");
    EXPECT_EQ(message("shadows", "fuzzy"), "unknown shadow mode 'fuzzy': expected soft, hard or off");
    EXPECT_EQ(message("normals", "sobel"), "unknown normal method 'sobel': expected tetra or central");
    EXPECT_EQ(message("march", "fast"), "unknown march 'fast': expected plain or relaxed");
    EXPECT_EQ(message("stages", "sparkle"),
              "unknown stage 'sparkle': expected all, none or a comma list of "
              "diffuse,specular,shadows,ao,fog,gamma,materials");
    const std::string unknown = message("shadowk", "3");
    EXPECT_EQ(unknown.rfind("unknown setting 'shadowk': expected one of width, height, aa, ", 0), 0u) << unknown;
    EXPECT_NE(unknown.find(", march"), std::string::npos) << unknown;
    // A rejected value leaves the settings as they were.
    RenderSettings s;
    EXPECT_THROW(applySetting(s, "stages", "diffuse,sparkle"), std::invalid_argument);
    EXPECT_TRUE(s.stages.specular);
    EXPECT_THROW(applySetting(s, "width", "0"), std::invalid_argument);
    EXPECT_EQ(s.width, 1280);
}

// The CLI spells every setting through the same rows: its messages are the library's
// (after CLI11's "--name: " for the values checked as they are parsed).
TEST(SettingNames, TheCliPrintsTheLibrarysMessages) {
    struct Case {
        const char* name;
        const char* value;
        bool parsePrefix;  // checked as parsed: "--name: message"; else at resolve: "error: message"
    };
    for (const Case& c : {Case{"view", "albedo", true}, Case{"stages", "sparkle", true}, Case{"shadows", "fuzzy", true},
                          Case{"normals", "sobel", true}, Case{"march", "fast", true}, Case{"width", "abc", false},
                          Case{"shadow-k", "-1", false}, Case{"sun-col", "-1,0,0", false}}) {
        const std::string lib = message(c.name, c.value);
        const std::string want = (c.parsePrefix ? std::string("--") + c.name + ": " : std::string("error: ")) + lib;
        const std::string err = cliError(std::string("--") + c.name + " " + c.value);
        EXPECT_NE(err.find(want), std::string::npos) << "want: " << want << "\nstderr: " << err;
    }
}
