// Settings the arithmetic cannot take are refused before any work, by the
// library as by the command line, with messages that name the real reason:
// directions that do not normalise in float, a focal length beyond float,
// coordinates whose squares overflow, enumerations out of range, a bad
// SDFMARCH_MAX_ISA; and numbers in messages print as what they are.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sdfmarch/builtin.hpp"
#include "sdfmarch/image.hpp"
#include "sdfmarch/render.hpp"

using namespace sdfmarch;
namespace fs = std::filesystem;

namespace {

bool contains(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

template <class F>
std::string invalidArgument(F&& f) {
    try {
        f();
    } catch (const std::invalid_argument& e) {
        return e.what();
    } catch (const std::exception& e) {
        return std::string("(wrong exception type) ") + e.what();
    }
    return "(no exception)";
}

RenderSettings tiny() {
    RenderSettings s;
    s.width = 16;
    s.height = 9;
    return s;
}

RenderOptions scalarOpt() {
    RenderOptions o;
    o.isaAuto = false;
    o.isa = Isa::Scalar;
    o.threads = 1;
    return o;
}

std::string renderError(const RenderSettings& s, const Camera& cam = Camera::heroDefault(),
                        const RenderOptions& o = scalarOpt()) {
    Framebuffer fb(s.width, s.height);
    return invalidArgument([&] { renderBuiltin(SceneId::Hero, cam, s, fb.target(), o); });
}

struct RunResult {
    int code = -1;
    std::string err;
};
RunResult cli(const std::string& args, const std::string& env = "") {
    const std::string errFile = std::string(SDFMARCH_TEST_TMPDIR) + "/validation_" + std::to_string(::getpid()) + ".err";
    const std::string cmd = env + " '" + SDFMARCH_CLI_PATH + "' " + args + " >/dev/null 2>'" + errFile + "' </dev/null";
    const int status = std::system(cmd.c_str());
    std::ifstream f(errFile);
    std::ostringstream s;
    s << f.rdbuf();
    fs::remove(errFile);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, s.str()};
}

}  // namespace

// Before: 1e-30,0,0 squared to 0 in float (NaN light on the scalar path) and
// 1e20,0,0 to infinity (a zero light: a black image), both validated.
TEST(Validation, LightDirectionsThatDoNotNormaliseInFloatAreRefused) {
    for (const Float3 l : {Float3{1e-30f, 0, 0}, Float3{1e20f, 0, 0}, Float3{0, -3e-19f, 1e-20f}, Float3{1e19f, 1e19f, 0}}) {
        RenderSettings s = tiny();
        s.lightDir = l;
        const std::string m = invalidArgument([&] { s.validate(); });
        EXPECT_TRUE(contains(m, "invalid setting light-dir = ")) << m;
        EXPECT_TRUE(contains(m, "allowed a direction of length in [1e-18, 1e+18]")) << m;
        EXPECT_EQ(renderError(s), m);
    }
    RenderSettings s = tiny();
    s.lightDir = {1e-30f, 0, 0};
    EXPECT_EQ(invalidArgument([&] { s.validate(); }),
              "invalid setting light-dir = 1e-30,0,0: allowed a direction of length in [1e-18, 1e+18] (it is "
              "normalised in float, where the squared length 1e-60 is not representable)");
    // just inside the range: renders, and every pixel is finite
    for (const Float3 l : {Float3{2e-18f, 0, 0}, Float3{5e17f, 0, 0}}) {
        s.lightDir = l;
        Framebuffer fb(s.width, s.height);
        EXPECT_NO_THROW(renderBuiltin(SceneId::Hero, Camera::heroDefault(), s, fb.target(), scalarOpt()));
        for (float c : fb.rgb) ASSERT_TRUE(std::isfinite(c)) << l.x;
        // and equals the unit direction's image
        RenderSettings u = s;
        u.lightDir = {1, 0, 0};
        Framebuffer fu(s.width, s.height);
        renderBuiltin(SceneId::Hero, Camera::heroDefault(), u, fu.target(), scalarOpt());
        EXPECT_EQ(fb.rgba8, fu.rgba8) << l.x;
    }
}

// Before: fov 1e-40 gave a focal length of infinity in float and NaN rays.
TEST(Validation, FovWhoseFocalLengthLeavesFloatIsRefused) {
    // 1e-40 is a subnormal float: 9.99995e-41 is the value the camera holds
    const std::string m = invalidArgument([] { Camera::orbit({0, 0, 0}, 5, 0, 10, 1e-40f); });
    EXPECT_EQ(m, "invalid camera: fov = 9.99995e-41 degrees is too narrow: its focal length 1/tan(fov/2) = 1.15e+42 "
                 "exceeds 1e+18, beyond which a ray direction cannot be normalised in float; allowed [1.15e-16, 180)");
    EXPECT_TRUE(contains(invalidArgument([] { Camera::lookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 1e-17f); }), "too narrow"));
    Camera c = Camera::heroDefault();
    c.fov = 1e-20f;
    EXPECT_TRUE(contains(renderError(tiny(), c), "too narrow")) << renderError(tiny(), c);
    EXPECT_NO_THROW(Camera::orbit({0, 0, 0}, 5, 0, 10, 1e-15f));
}

// Before: a radius of 1e20 said "view direction is parallel to world-up".
TEST(Validation, CoordinatesWhoseSquaresOverflowAreNamed) {
    const std::string r = invalidArgument([] { Camera::orbit({0, 0, 0}, 1e20f, 30, 20, 45); });
    EXPECT_EQ(r, "invalid camera: radius = 1e+20, allowed (0, 1e+18] (squared distances must stay finite in float)");
    const std::string p = invalidArgument([] { Camera::lookAt({1e20f, 0, 0}, {0, 0, 0}, {0, 1, 0}, 45); });
    EXPECT_EQ(p, "invalid camera: position 1e+20,0,0 is too far from the origin: every coordinate must be within "
                 "1e+18, so that squared distances stay finite in float");
    EXPECT_TRUE(contains(invalidArgument([] { Camera::lookAt({0, 0, 5}, {0, -4e18f, 0}, {0, 1, 0}, 45); }),
                         "invalid camera: target 0,-4e+18,0 is too far"));
    EXPECT_TRUE(contains(invalidArgument([] { Camera::lookAt({0, 0, 5}, {0, 0, 0}, {0, 1e30f, 0}, 45); }),
                         "world-up 0,1e+30,0 has a length outside"));
    EXPECT_NO_THROW(Camera::orbit({0, 0, 0}, 1e17f, 30, 20, 45));
}

// Enumerations are plain integers to code that casts: the library refuses
// the unnamed ones instead of rendering something arbitrary.
TEST(Validation, EnumerationsOutOfRangeAreRefusedByTheLibrary) {
    RenderSettings s = tiny();
    s.view = View(7);
    EXPECT_EQ(renderError(s), "invalid setting view = 7 (not a named value): allowed one of beauty, normals, steps, depth");
    s = tiny();
    s.stages.shadows = ShadowMode(-1);
    EXPECT_TRUE(contains(renderError(s), "invalid setting stages.shadows = -1 (not a named value)")) << renderError(s);
    s = tiny();
    s.normals = NormalMethod(2);
    EXPECT_TRUE(contains(renderError(s), "invalid setting normals = 2")) << renderError(s);
    s = tiny();
    s.march = MarchMode(9);
    EXPECT_TRUE(contains(renderError(s), "invalid setting march = 9")) << renderError(s);
    RenderOptions o = scalarOpt();
    o.isa = Isa(9);
    EXPECT_EQ(renderError(tiny(), Camera::heroDefault(), o),
              "invalid option isa = 9 (not a named value): allowed one of scalar, sse4, avx2, avx512");
    o = scalarOpt();
    o.packets = PacketMode(5);
    EXPECT_EQ(renderError(tiny(), Camera::heroDefault(), o),
              "invalid option packets = 5 (not a named value): allowed one of plain, stream");
}

// Before: 1e30 printed as "inf" in the range and the float above it as "inf" too.
TEST(Validation, NumbersInMessagesPrintAsTheyAre) {
    RenderSettings s = tiny();
    s.tmin = 2e18f;
    EXPECT_EQ(invalidArgument([&] { s.validate(); }), "invalid setting tmin = 2e+18: allowed [0, 1e+18]");
    // the bound itself as typed (the float nearest 1e18 is 9.99999984e17) is inside
    s.tmin = 1e18f;
    s.tmax = 3e18f;
    EXPECT_EQ(invalidArgument([&] { s.validate(); }), "invalid setting tmax = 3e+18: allowed (0, 1e+18]");
    s = tiny();
    s.surfEps = 1.5f;
    EXPECT_EQ(invalidArgument([&] { s.validate(); }), "invalid setting surf-eps = 1.5: allowed (0, 1]");
    s = tiny();
    s.shadowK = -0.1f;
    EXPECT_EQ(invalidArgument([&] { s.validate(); }), "invalid setting shadow-k = -0.1: allowed (0, 1e+30]");
    s = tiny();
    s.shadowK = 2e30f;
    EXPECT_EQ(invalidArgument([&] { s.validate(); }), "invalid setting shadow-k = 2e+30: allowed (0, 1e+30]");
}

// Distances along a ray large enough that a point's squared length leaves
// float made the packet backends disagree with the oracle (compare --tmin
// 1e29 --tmax 1e30: packets black, oracle sky, mean 200 levels; --dither,
// --ao-range and --shadow-offset 1e30 too). They are bounded by 1e18, the
// camera's bound, and at that bound, all at once, every backend agrees.
TEST(Validation, DistancesAlongARayStayWhereFloatArithmeticHolds) {
    for (const char* name : {"tmin", "tmax", "dither", "shadow-offset", "shadow-mint", "shadow-tmax", "soft-step-min",
                             "soft-step-max", "ao-start", "ao-range"}) {
        RenderSettings s = tiny();
        EXPECT_THROW(applySetting(s, name, "1e30"), std::invalid_argument) << name;
        EXPECT_THROW(applySetting(s, name, "2e18"), std::invalid_argument) << name;
        EXPECT_NO_THROW(applySetting(s, name, "1e18")) << name;
    }
    const std::string all = " --width 48 --height 27 --dither 1e18 --ao-start 1e18 --ao-range 1e18 --shadow-offset 1e18"
                            " --shadow-tmax 1e18 --soft-step-max 1e18 --tmax 1e18";
    for (const char* isa : {"sse4", "avx2", "avx512"}) {
        bool isAuto = false;
        Isa i = Isa::Scalar;
        ASSERT_TRUE(parseIsa(isa, isAuto, i));
        if (!cpuHasIsa(i)) continue;
        for (const char* extra : {"", " --tmin 9e17 --fog-density 0", " --radius 1e18", " --scene rings --view depth"}) {
            const RunResult r = cli(std::string("compare --isa-a ") + isa + all + extra);
            EXPECT_EQ(r.code, 0) << isa << extra << ": " << r.err;  // 0: within the equivalence budget
        }
    }
    const RunResult r = cli("compare --width 48 --height 27 --tmin 1e29 --tmax 1e30");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(contains(r.err, "error: invalid setting tmin = 1e29: allowed [0, 1e+18]")) << r.err;
}

// Before: an unknown SDFMARCH_MAX_ISA was ignored, so a typo tested the wrong backend.
TEST(Validation, BadMaxIsaEnvironmentIsAnError) {
    ::setenv("SDFMARCH_MAX_ISA", "avx3", 1);
    const std::string m = invalidArgument([] { cpuHasIsa(Isa::SSE4); });
    RenderOptions autoOpt;
    autoOpt.threads = 1;
    const std::string r = renderError(tiny(), Camera::heroDefault(), autoOpt);
    ::setenv("SDFMARCH_MAX_ISA", "auto", 1);
    EXPECT_NO_THROW(bestIsa());
    ::setenv("SDFMARCH_MAX_ISA", "", 1);
    EXPECT_NO_THROW(bestIsa());
    ::unsetenv("SDFMARCH_MAX_ISA");
    const std::string want =
        "invalid environment variable SDFMARCH_MAX_ISA = 'avx3': allowed scalar, sse4, avx2, avx512 or auto (or unset)";
    EXPECT_EQ(m, want);
    EXPECT_EQ(r, want);
}

TEST(Validation, TheCommandLineRefusesTheSameWithExitTwo) {
    const std::string out = std::string(SDFMARCH_TEST_TMPDIR) + "/validation_never.png";
    struct Case {
        std::string args, env, message;
    } cases[] = {
        {"render --light-dir 1e-30,0,0", "", "error: invalid setting light-dir = 1e-30,0,0: allowed a direction of length"},
        {"render --light-dir 1e20,0,0", "", "error: invalid setting light-dir = 1e+20,0,0: allowed a direction of length"},
        {"render --fov 1e-40", "", "error: invalid camera: fov = 9.99995e-41 degrees is too narrow"},
        {"render --radius 1e20", "", "error: invalid camera: radius = 1e+20, allowed (0, 1e+18]"},
        {"render --tmin 2e30", "", "error: invalid setting tmin = 2e30: allowed [0, 1e+18]"},
        {"render", "SDFMARCH_MAX_ISA=avx3", "error: invalid environment variable SDFMARCH_MAX_ISA = 'avx3'"},
        {"info", "SDFMARCH_MAX_ISA=avx3", "error: invalid environment variable SDFMARCH_MAX_ISA = 'avx3'"},
    };
    for (const Case& c : cases) {
        const RunResult r = cli(c.args + (c.args == "info" ? "" : " --width 16 --height 9 --out '" + out + "'"), c.env);
        EXPECT_EQ(r.code, 2) << c.args << ": " << r.err;
        EXPECT_TRUE(contains(r.err, c.message)) << c.args << ": " << r.err;
        EXPECT_FALSE(fs::exists(out)) << c.args;
    }
}
