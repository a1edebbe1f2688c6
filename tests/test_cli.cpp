// The sdfmarch command line, run as a real program: exit codes, messages, and
// images checked against the library rendering the same frame.
//
// Bounds: the CLI calls the same library with the same backend (both pick the
// ISA the same way in the same environment) and the contract makes a backend
// bit-identical for any thread count and tile order, so images are compared
// byte for byte (8-bit PNG is lossless) and statistics digit for digit.
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "../src/cli/font.hpp"
#include "../src/cli/sheet.hpp"
#include "sdfmarch/sdfmarch.hpp"

namespace fs = std::filesystem;
using namespace sdfmarch;

namespace {

using cli_test::contains;
using cli_test::filesIn;
using cli_test::RunResult;
using cli_test::slurp;

// A scratch directory of its own for each test (ctest may run tests in parallel).
std::string testDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const fs::path d = fs::path(SDFMARCH_TEST_TMPDIR) / (std::string("cli_") + info->test_suite_name() + "_" + info->name());
    return d.string();
}

struct Cli : ::testing::Test {
    std::string dir;
    void SetUp() override {
        dir = testDir();
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    std::string path(const std::string& name) const { return dir + "/" + name; }

    // Runs the CLI with `args` (shell words), `env` assignments in front.
    RunResult run(const std::string& args, const std::string& env = "") {
        static int counter = 0;
        const std::string base = dir + "/.run" + std::to_string(++counter);
        return cli_test::runCaptured(env + (env.empty() ? "" : " ") + "'" + SDFMARCH_CLI_PATH + "' " + args, base);
    }
};


// 8-bit values of a loaded 8-bit image (readImage gives v/255).
uint8_t byteAt(const LoadedImage& img, int x, int y, int c) {
    return uint8_t(std::lround(img.pixels[(std::size_t(y) * std::size_t(img.width) + std::size_t(x)) * std::size_t(img.channels) + std::size_t(c)] * 255.0f));
}

// Counts bytes of the w x h region of `img` at (x0, y0) that differ from the
// render's 8-bit colour; reports the first one.
int regionMismatches(const LoadedImage& img, int x0, int y0, const Framebuffer& fb) {
    int bad = 0;
    for (int y = 0; y < fb.height; ++y)
        for (int x = 0; x < fb.width; ++x)
            for (int c = 0; c < 3; ++c) {
                const int want = fb.rgba8[(std::size_t(y) * std::size_t(fb.width) + std::size_t(x)) * 4 + std::size_t(c)];
                const int got = byteAt(img, x0 + x, y0 + y, c);
                if (want != got && bad++ == 0)
                    ADD_FAILURE() << "first mismatch at render pixel (" << x << "," << y << ") channel " << c << ": file "
                                  << got << ", library " << want;
            }
    return bad;
}

RenderSettings small(int w, int h) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    return s;
}

struct LibRender {
    Framebuffer fb;
    RenderStats st;
};
LibRender libRender(const RenderSettings& s, const Camera& cam, SceneId id = SceneId::Hero,
                    const RenderOptions& opt = {}) {
    LibRender r{Framebuffer(s.width, s.height, true, false, s.aa), {}};
    r.st = renderBuiltin(id, cam, s, r.fb.target(), opt);
    return r;
}

std::string f2(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.2f", v);
    return b;
}


}  // namespace

// ------------------------------------------------------------------ bad input

TEST_F(Cli, BadArgumentsExitTwoWithAClearMessageAndWriteNothing) {
    struct Case {
        std::string args;
        std::vector<std::string> needles;  // each must appear in stderr
    };
    const std::string out = "--out '" + path("bad.png") + "' ";
    const std::vector<Case> cases = {
        {out + "--bogus", {"--bogus"}},
        {out + "--scene moon", {"unknown scene 'moon'", "hero"}},
        {out + "--width 0", {"error: invalid setting width = 0", "[1, 16384]"}},
        {out + "--width 20000", {"error: invalid setting width = 20000"}},
        {out + "--aa 17", {"error: invalid setting aa = 17", "[1, 16]"}},
        {out + "--max-steps 0", {"error: invalid setting max-steps = 0"}},
        {out + "--tmin 5 --tmax 2", {"error: invalid setting tmax = 2", "greater than tmin"}},
        {out + "--surf-eps -1", {"error: invalid setting surf-eps = -1"}},
        {out + "--fov 180", {"error: invalid camera: fov", "(0, 180)"}},
        {out + "--pitch 90", {"error: invalid camera: pitch", "(-90, 90)"}},
        {out + "--radius 0", {"error: invalid camera: radius"}},
        {out + "--look-from 1,2,3 --yaw 10", {"excludes"}},
        {out + "--stages bogus", {"unknown stage 'bogus'"}},
        {out + "--march fast", {"unknown march 'fast'"}},
        {out + "--isa bogus", {"unknown ISA 'bogus'"}},
        {out + "--light-dir 1,2", {"--light-dir", "x,y,z", "'1,2'"}},
        {out + "--tile 30", {"--tile", "multiple of 4"}},
        {"--out '" + path("x.xyz") + "'", {"error: --out", "x.xyz", "unknown or unsupported image format"}},
        {"--out /nonexistent/dir/x.png", {"error: --out", "/nonexistent/dir", "does not exist"}},
        {out + "--aov '" + path("aov.png") + "'", {"error: --aov", "OpenEXR", ".exr"}},
        {"--width 64", {"--out", "required"}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE("render " + c.args);
        const RunResult r = run("render " + c.args);
        EXPECT_EQ(r.code, 2);
        for (const std::string& n : c.needles) EXPECT_TRUE(contains(r.err, n)) << "stderr: " << r.err;
        // Checked before rendering: no summary line, nothing written (not even a temporary file).
        EXPECT_EQ(r.out, "");
        EXPECT_TRUE(filesIn(dir).empty()) << "left behind: " << filesIn(dir).front();
    }
}

// Every numeric option and setting reads numbers by one rule (plain decimal,
// the whole text): before, hex passed float settings and --threads but not
// --aa, a leading space passed the camera options, and --yaw '' rendered as 0.
TEST_F(Cli, NumbersFollowOneRuleInEveryOption) {
    const std::string out = "--width 8 --height 8 --out '" + path("n.png") + "' ";
    const std::vector<std::pair<std::string, std::string>> refused = {
        {"--yaw ''", "--yaw: '' is not a decimal number"},
        {"--pitch ''", "--pitch: '' is not a decimal number"},
        {"--yaw ' 5'", "--yaw: ' 5' is not a decimal number"},
        {"--radius '4 '", "--radius: '4 ' is not a decimal number"},
        {"--fov 0x10", "--fov: '0x10' is not a decimal number"},
        {"--yaw inf", "--yaw: 'inf' is not a decimal number"},
        {"--yaw nan", "--yaw: 'nan' is not a decimal number"},
        {"--yaw 1e40", "--yaw: '1e40' is beyond the range of a float"},
        {"--threads 0x2", "--threads: '0x2' is not a whole decimal number"},
        {"--threads ' 2'", "--threads: ' 2' is not a whole decimal number"},
        {"--threads 2.0", "--threads: '2.0' is not a whole decimal number"},
        {"--tile ' 8'", "--tile: tile size ' 8'"},
        {"--tile 0x10", "--tile: tile size '0x10'"},
        {"--aa 0x2", "invalid setting aa = 0x2: allowed integer [1, 16] (a whole decimal number)"},
        {"--tmin 0x1p-3", "invalid setting tmin = 0x1p-3: allowed [0, "},
        {"--dither ' 0.5'", "invalid setting dither =  0.5: allowed [0, "},
        {"--surf-eps 1e-3x", "invalid setting surf-eps = 1e-3x"},
        {"--light-dir 0x1,1,1", "--light-dir: expected three comma-separated numbers x,y,z, got '0x1,1,1'"},
        {"--light-dir '1, 1,1'", "got '1, 1,1'"},
        {"--frames 0:1 --yaw-end 0x3", "--yaw-end: '0x3' is not a decimal number"},
        {"--frames 0:1 --radius-end ''", "--radius-end: '' is not a decimal number"},
        {"--frames 0:0x1", "--frames '0:0x1': expected A:B"},
        {"--band-rows 0x10", "--band-rows: '0x10' is not a whole decimal number"},
    };
    for (const auto& c : refused) {
        SCOPED_TRACE(c.first);
        const RunResult r = run("render " + out + c.first);
        EXPECT_EQ(r.code, 2) << r.err;
        EXPECT_TRUE(contains(r.err, c.second)) << r.err;
        EXPECT_TRUE(filesIn(dir).empty());
    }
    // and what the rule accepts, everywhere alike
    for (const char* ok : {"--yaw 5e0 --pitch -1.5 --radius +4 --fov 45.", "--threads +1 --aa 1 --tmin .1",
                                  "--light-dir 1e0,-.5,+2 --tile 16"}) {
        SCOPED_TRACE(ok);
        const RunResult r = run("render " + out + std::string(ok));
        EXPECT_EQ(r.code, 0) << r.err;
    }
}

// More threads than the process has CPUs: the task scheduler runs as many as
// there are CPUs; the summary says what ran (before: "1024 threads" after
// TBB's warning).
TEST_F(Cli, ThreadsAboveTheCpusReportWhatRan) {
    cpu_set_t set;
    CPU_ZERO(&set);
    ASSERT_EQ(::sched_getaffinity(0, sizeof set, &set), 0);
    const int cpus = CPU_COUNT(&set);
    if (cpus >= 1024) GTEST_SKIP() << "1024 CPUs or more";
    const RunResult r = run("render --width 64 --height 64 --threads 1024 --out '" + path("t.png") + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string ran = " " + std::to_string(cpus) + (cpus == 1 ? " thread:" : " threads:");
    EXPECT_TRUE(contains(r.out, ran)) << r.out;
    EXPECT_FALSE(contains(r.out, "1024 threads")) << r.out;
    EXPECT_FALSE(contains(r.err, "TBB Warning")) << r.err;
    EXPECT_TRUE(contains(r.err, "note: --threads 1024: this process may run on " + std::to_string(cpus))) << r.err;
    // the same bytes as a one-thread render
    ASSERT_EQ(run("render --width 64 --height 64 --threads 1 --out '" + path("one.png") + "'").code, 0);
    EXPECT_TRUE(slurp(path("t.png")) == slurp(path("one.png")));
}

// Output the user asked for that cannot reach stdout is a failure (before: exit 0).
TEST_F(Cli, StdoutThatCannotBeWrittenIsAnError) {
    for (const std::string& cmd : {std::string("info"), std::string("scenes"),
                                   "render --width 8 --height 8 --out '" + path("d.png") + "'",
                                   std::string("scene check '") + SDFMARCH_SOURCE_DIR + "/scenes/hero.json'"}) {
        SCOPED_TRACE(cmd);
        static int counter = 0;
        const std::string base = dir + "/.full" + std::to_string(++counter);
        const int status = std::system(("'" + std::string(SDFMARCH_CLI_PATH) + "' " + cmd + " >/dev/full 2>'" + base + ".err'").c_str());
        const std::string err = slurp(base + ".err");
        fs::remove(base + ".err");
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << status << ": " << err;
        EXPECT_TRUE(contains(err, "error: cannot write the output to stdout")) << err;
    }
}

TEST_F(Cli, OtherCommandsRejectBadInputToo) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"", "subcommand"},
        {"frobnicate", "unknown command 'frobnicate'"},
        {"stages --out /nonexistent/dir/s.png", "does not exist"},
        {"stages --out '" + path("s.png") + "' --width 6000", "more than 16384"},
        {"materials --out '" + path("m.xyz") + "'", "unknown or unsupported image format"},
        {"compare --isa-a bogus", "unknown ISA 'bogus'"},
        {"compare --width 64 --height 36 --max-steps 0", "max-steps = 0"},
    };
    for (const auto& [args, needle] : cases) {
        SCOPED_TRACE(args);
        const RunResult r = run(args);
        EXPECT_EQ(r.code, 2);
        EXPECT_TRUE(contains(r.err, needle)) << "stderr: " << r.err;
        EXPECT_TRUE(filesIn(dir).empty());
    }
}

// An ISA the machine (here: a capped one) cannot run is refused, never crashes.
TEST_F(Cli, UnavailableIsaIsRefused) {
    const std::string cap = "SDFMARCH_MAX_ISA=sse4";
    RunResult r = run("render --width 32 --height 16 --isa avx2 --out '" + path("r.png") + "'", cap);
    EXPECT_EQ(r.code, 2);
    EXPECT_TRUE(contains(r.err, "error: --isa avx2: not available")) << r.err;
    EXPECT_FALSE(fs::exists(path("r.png")));

    r = run("compare --width 32 --height 16 --isa-b avx512", cap);
    EXPECT_EQ(r.code, 2);
    EXPECT_TRUE(contains(r.err, "--isa-b avx512: not available")) << r.err;

    r = run("info --isa avx2", cap);
    EXPECT_EQ(r.code, 1);  // info exits 1 when the asked-for ISA cannot run
    EXPECT_TRUE(contains(r.out, "chosen: sse4")) << r.out;
    EXPECT_TRUE(contains(r.out, "requested: avx2 (8 lanes) NOT available")) << r.out;
}

// ------------------------------------------------------------------ render

TEST_F(Cli, RenderWritesTheLibrarysImageAndSummary) {
    const RunResult r = run("render --scene hero --width 96 --height 54 --out '" + path("hero.png") + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");  // no progress bar: stderr is not a terminal

    const LoadedImage img = readImage(path("hero.png"));
    ASSERT_EQ(img.width, 96);
    ASSERT_EQ(img.height, 54);
    ASSERT_EQ(img.channels, 3);
    // Sky, lit and shadowed ground, four objects: far more than 100 distinct colours
    // (a uniform or mostly empty image would have a handful).
    std::set<uint32_t> colours;
    for (int y = 0; y < 54; ++y)
        for (int x = 0; x < 96; ++x)
            colours.insert(uint32_t(byteAt(img, x, y, 0)) << 16 | uint32_t(byteAt(img, x, y, 1)) << 8 | byteAt(img, x, y, 2));
    EXPECT_GT(colours.size(), 100u);

    const LibRender lib = libRender(small(96, 54), defaultCamera(SceneId::Hero));
    EXPECT_EQ(regionMismatches(img, 0, 0, lib.fb), 0);

    // hero 96x54 aa1 avx512x16 2 threads: 0.006 s, 0.80 Mpx/s, steps/px 19.99, samples/px primary ... ao 3.95
    const std::regex line(
        R"(^hero 96x54 aa1 (\w+)x(\d+) (\d+) threads?: [0-9.]+ s, [0-9.]+ Mpx/s, steps/px ([0-9.]+), samples/px )"
        R"(primary ([0-9.]+) normal ([0-9.]+) shadow ([0-9.]+) ao ([0-9.]+)\n$)");
    std::smatch m;
    ASSERT_TRUE(std::regex_match(r.out, m, line)) << "stdout: " << r.out;
    EXPECT_EQ(m[1].str(), isaName(lib.st.isa));
    EXPECT_EQ(m[2].str(), std::to_string(lib.st.lanes));
    EXPECT_EQ(m[4].str(), f2(lib.st.stepsPerPixel()));
    for (int k = 0; k < StageCount; ++k) EXPECT_EQ(m[5 + k].str(), f2(lib.st.samplesPerPixel(k))) << stageName(k);
    // The hero's primary march takes about 20 steps a pixel; 0 or the 256 limit would mean a broken march.
    EXPECT_GT(lib.st.stepsPerPixel(), 5.0);
    EXPECT_LT(lib.st.stepsPerPixel(), 60.0);
}

// Each camera and settings option reaches the renderer as the field it names:
// the file equals the library's render of the same frame, byte for byte.
TEST_F(Cli, OptionsMapToTheSettingsAndCameraTheyName) {
    struct Case {
        std::string args;
        std::function<void(RenderSettings&)> edit;
        Camera cam;
        SceneId scene = SceneId::Hero;
        PacketMode packets = RenderOptions{}.packets;
    };
    const Camera hero = defaultCamera(SceneId::Hero);
    const std::vector<Case> cases = {
        // The default orbit spelled out gives the default camera exactly.
        {"--yaw 35 --pitch 18 --radius 7 --fov 45 --target 0,0.8,0", [](RenderSettings&) {}, hero},
        // Distinct values, so swapping any two camera options would show.
        {"--yaw 100 --pitch 30 --radius 6 --fov 50 --target 0.5,1,0 --shadows off",
         [](RenderSettings& s) { s.stages.shadows = ShadowMode::Off; }, Camera::orbit({0.5f, 1, 0}, 6, 100, 30, 50)},
        {"--look-from 4,3,5 --target 0,1,0 --fov 40", [](RenderSettings&) {},
         Camera::lookAt({4, 3, 5}, {0, 1, 0}, {0, 1, 0}, 40)},
        {"--scene rings", [](RenderSettings&) {}, defaultCamera(SceneId::Rings), SceneId::Rings},
        // An absent orbit number comes from the scene's own default orbit.
        {"--scene grid --pitch 12 --max-steps 24 --surf-eps 0.002 --light-dir 1,1,0 --sun-col 1,0.5,0.25 "
         "--shadow-k 3 --aa 2",
         [](RenderSettings& s) {
             s.maxSteps = 24;
             s.surfEps = 0.002f;
             s.lightDir = {1, 1, 0};
             s.sunCol = {1, 0.5f, 0.25f};
             s.shadowK = 3;
             s.aa = 2;
         },
         Camera::orbit({0, 0.6f, 0}, 5, 30, 12, 60), SceneId::Grid},
        {"--stages diffuse,specular,shadows,fog,gamma --shadows hard --normals central --fog-density 0.01 "
         "--fog-col 1,0,0 --gamma-value 1.8 --yaw -60",
         [](RenderSettings& s) {
             s.stages = Stages::none();
             s.stages.diffuse = s.stages.specular = s.stages.fog = s.stages.gamma = true;
             s.stages.shadows = ShadowMode::Hard;
             s.normals = NormalMethod::Central;
             s.fogDensity = 0.01f;
             s.fogCol = {1, 0, 0};
             s.gammaValue = 1.8f;
         },
         Camera::orbit({0, 0.8f, 0}, 7, -60, 18, 45)},
        {"--view steps --steps-ramp-max 40", [](RenderSettings& s) { s.view = View::Steps; s.stepsRampMax = 40; }, hero},
        {"--view depth --tmax 15", [](RenderSettings& s) { s.view = View::Depth; s.tmax = 15; }, hero},
        {"--view normals --normal-eps 0.01", [](RenderSettings& s) { s.view = View::Normals; s.normalEps = 0.01f; }, hero},
        {"--march relaxed --relax-omega 1.3 --packets plain",
         [](RenderSettings& s) { s.march = MarchMode::Relaxed; s.relaxOmega = 1.3f; }, hero, SceneId::Hero,
         PacketMode::Plain},
    };
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const Case& c = cases[i];
        SCOPED_TRACE(c.args);
        const std::string file = path("case" + std::to_string(i) + ".png");
        const RunResult r = run("render --width 64 --height 36 --threads 1 --out '" + file + "' " + c.args);
        ASSERT_EQ(r.code, 0) << r.err;
        RenderSettings s = small(64, 36);
        c.edit(s);
        RenderOptions opt;
        opt.packets = c.packets;
        const LibRender lib = libRender(s, c.cam, c.scene, opt);
        const LoadedImage img = readImage(file);
        ASSERT_EQ(img.width, 64);
        ASSERT_EQ(img.height, 36);
        EXPECT_EQ(regionMismatches(img, 0, 0, lib.fb), 0);
        EXPECT_TRUE(contains(r.out, "steps/px " + f2(lib.st.stepsPerPixel()) + ",")) << r.out;
    }
}

TEST_F(Cli, ShadowsModeWithoutTheShadowsStageSaysSo) {
    const RunResult r = run("render --width 32 --height 18 --stages diffuse --shadows hard --out '" + path("n.png") + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(contains(r.err, "note: --shadows hard has no effect")) << r.err;
    // and it rendered without shadows: no shadow samples were spent
    EXPECT_TRUE(contains(r.out, "shadow 0.00 ")) << r.out;
}

TEST_F(Cli, AovFileHasEveryNamedChannelWithTheLibrarysValues) {
    const RunResult r =
        run("render --width 64 --height 36 --out '" + path("c.png") + "' --aov '" + path("c.exr") + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    const LoadedImage exr = readImage(path("c.exr"));
    ASSERT_EQ(exr.width, 64);
    ASSERT_EQ(exr.height, 36);
    const std::vector<std::string> names = {"R", "G", "B", "Z", "N.x", "N.y", "N.z", "albedo.R", "albedo.G",
                                            "albedo.B", "ao", "shadow", "steps", "id", "samples.primary",
                                            "samples.normal", "samples.shadow", "samples.ao"};
    for (const std::string& n : names) EXPECT_GE(exr.channelIndex(n), 0) << "missing channel " << n;

    const LibRender lib = libRender(small(64, 36), defaultCamera(SceneId::Hero));
    const int cR = exr.channelIndex("R"), cSteps = exr.channelIndex("steps"), cId = exr.channelIndex("id");
    ASSERT_GE(cR, 0);
    ASSERT_GE(cSteps, 0);
    ASSERT_GE(cId, 0);
    double steps = 0;
    int redOff = 0, idOff = 0;
    for (std::size_t i = 0; i < std::size_t(64 * 36); ++i) {
        const float* p = &exr.pixels[i * std::size_t(exr.channels)];
        steps += p[cSteps];
        if (p[cR] != lib.fb.rgb[i * 3]) ++redOff;           // float32 EXR: exact
        if (int(p[cId]) != lib.fb.id[i]) ++idOff;
    }
    // Per-pixel step counts are small integers: their float sum is exact.
    EXPECT_EQ(steps, double(lib.st.primarySteps));
    EXPECT_EQ(redOff, 0);
    EXPECT_EQ(idOff, 0);
}

// ------------------------------------------------------------------ sheets

namespace {
// Checks the label strip of one sheet cell pixel by pixel against the 5x7
// glyphs drawn at 2x: ink exactly where a glyph has '#', strip colour elsewhere.
int labelMismatches(const LoadedImage& img, int x0, int y0, int cellW, const std::string& label) {
    int bad = 0;
    for (int y = 0; y < 20; ++y)
        for (int x = 0; x < cellW; ++x) {
            bool ink = false;
            const int tx = x - 6, ty = y - 3;  // text origin inside the strip
            if (tx >= 0 && ty >= 0 && ty < 14) {
                const int k = tx / 12, col = (tx % 12) / 2, row = ty / 2;
                if (k < int(label.size()) && col < 5) ink = cli::glyphFor(label[std::size_t(k)]).rows[row][col] == '#';
            }
            for (int c = 0; c < 3; ++c) {
                const int want = ink ? cli::kInkColour[c] : cli::kStripColour[c];
                if (byteAt(img, x0 + x, y0 + y, c) != want) ++bad;
            }
        }
    return bad;
}
}  // namespace

TEST(CliFont, EveryGlyphIsFiveBySevenAndTheSetIsComplete) {
    std::size_t n = 0;
    const cli::Glyph* t = cli::glyphTable(n);
    std::set<char> seen;
    std::set<std::string> shapes;
    for (std::size_t i = 0; i < n; ++i) {
        EXPECT_TRUE(seen.insert(t[i].c).second) << "duplicate glyph '" << t[i].c << "'";
        std::string shape;
        for (const char* row : t[i].rows) {
            ASSERT_EQ(std::string(row).size(), 5u) << "glyph '" << t[i].c << "'";
            for (const char* p = row; *p; ++p) EXPECT_TRUE(*p == '#' || *p == ' ') << "glyph '" << t[i].c << "'";
            shape += row;
        }
        // Two characters drawn alike would make labels ambiguous.
        EXPECT_TRUE(shapes.insert(shape).second) << "glyph '" << t[i].c << "' looks like another one";
        if (t[i].c != ' ') {
            EXPECT_NE(shape.find('#'), std::string::npos) << "glyph '" << t[i].c << "' is empty";
        }
    }
    const std::string needed = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+ -().";
    for (char c : needed) EXPECT_TRUE(seen.count(c)) << "missing glyph '" << c << "'";
}

TEST_F(Cli, StagesSheetShowsTheProgressionCellByCell) {
    // 200x60 cells: wide enough that the longest label ("+ hard shadows", 166 px) is not clipped.
    const RunResult r = run("stages --width 200 --height 60 --threads 1 --out '" + path("sheet.png") + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(contains(r.out, "stages hero 9 cells 200x60")) << r.out;
    const LoadedImage img = readImage(path("sheet.png"));
    // Documented layout: 3W+16 by 3(H+20)+16 (4-pixel gutters, 20-pixel label strips).
    ASSERT_EQ(img.width, 3 * 200 + 16);
    ASSERT_EQ(img.height, 3 * (60 + 20) + 16);

    const Camera cam = defaultCamera(SceneId::Hero);
    Stages s = Stages::none();
    std::vector<std::pair<std::string, RenderSettings>> cells;
    auto add = [&](const char* label, View v) {
        RenderSettings rs = small(200, 60);
        rs.view = v;
        rs.stages = s;
        cells.push_back({label, rs});
    };
    add("silhouette", View::Beauty);
    add("normals", View::Normals);
    s.materials = s.diffuse = true;
    add("+ diffuse", View::Beauty);
    s.specular = true;
    add("+ specular", View::Beauty);
    s.shadows = ShadowMode::Hard;
    add("+ hard shadows", View::Beauty);
    s.shadows = ShadowMode::Soft;
    add("+ soft shadows", View::Beauty);
    s.ao = true;
    add("+ AO", View::Beauty);
    s.fog = true;
    add("+ fog", View::Beauty);
    s.gamma = true;
    add("+ gamma", View::Beauty);

    for (int i = 0; i < 9; ++i) {
        SCOPED_TRACE(cells[std::size_t(i)].first);
        const int x0 = 4 + (i % 3) * (200 + 4), y0 = 4 + (i / 3) * (60 + 20 + 4);
        EXPECT_EQ(labelMismatches(img, x0, y0, 200, cells[std::size_t(i)].first), 0);
        const LibRender lib = libRender(cells[std::size_t(i)].second, cam);
        EXPECT_EQ(regionMismatches(img, x0, y0 + 20, lib.fb), 0);
    }
    // The last cell is the full default image: every stage on.
    const Stages all;
    EXPECT_EQ(stagesText(cells.back().second.stages), stagesText(all));
    // The silhouette is pure white on black: every stage off.
    for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 200; ++x) {
            const int v = byteAt(img, 4 + x, 24 + y, 0);
            ASSERT_TRUE(v == 0 || v == 255) << "silhouette pixel (" << x << "," << y << ") = " << v;
        }
}

namespace {
// The scene the materials command documents: a unit sphere on the plane, one material for both.
struct BallScene {
    int kind = 0;  // 0 checker, 1 stripes, 2 palette
    template <class T>
    Dist<T> map(const Vec3<T>& p) const {
        Dist<T> r{sdPlaneY(p), T(0.0f)};
        return opU(r, Dist<T>{sdSphere(p - Vec3<T>(Float3{0, 1, 0}), 1.0f), T(1.0f)});
    }
    template <class T>
    Vec3<T> albedoAt(const Vec3<T>& p, const T&) const {
        return kind == 0 ? checkerAlbedo(p) : kind == 1 ? stripesAlbedo(p) : paletteAlbedo(p);
    }
};
}  // namespace

TEST_F(Cli, MaterialsSheetShowsTheThreeMaterials) {
    const RunResult r = run("materials --width 96 --height 72 --out '" + path("m.png") + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    const LoadedImage img = readImage(path("m.png"));
    ASSERT_EQ(img.width, 3 * 96 + 16);
    ASSERT_EQ(img.height, 72 + 20 + 8);
    const char* labels[] = {"checker", "stripes", "palette"};
    const Camera cam = Camera::orbit({0, 0.75f, 0}, 4.6f, 30, 20, 45);  // the command's documented default
    for (int i = 0; i < 3; ++i) {
        SCOPED_TRACE(labels[i]);
        const int x0 = 4 + i * (96 + 4);
        EXPECT_EQ(labelMismatches(img, x0, 4, 96, labels[i]), 0);
        BallScene scene;
        scene.kind = i;
        Framebuffer fb(96, 72);
        render(scene, cam, small(96, 72), fb.target());
        EXPECT_EQ(regionMismatches(img, x0, 24, fb), 0);
    }
    // The panels really differ: mean absolute difference between panels above
    // 5 levels (different albedo on every surface pixel; measured about 20+).
    for (int a = 0; a < 3; ++a)
        for (int b = a + 1; b < 3; ++b) {
            double sum = 0;
            for (int y = 0; y < 72; ++y)
                for (int x = 0; x < 96; ++x)
                    for (int c = 0; c < 3; ++c)
                        sum += std::abs(int(byteAt(img, 4 + a * 100 + x, 24 + y, c)) - int(byteAt(img, 4 + b * 100 + x, 24 + y, c)));
            EXPECT_GT(sum / (96.0 * 72 * 3), 5.0) << labels[a] << " vs " << labels[b];
        }
}

// The one sheet routine both sheet commands use: rows from the cell count,
// float colour in the sheet and its cells only when the format holds floats.
TEST_F(Cli, SheetCellsHoldFloatColourOnlyForFloatFormats) {
    const Camera cam = defaultCamera(SceneId::Hero);
    for (const std::string ext : {".png", ".exr"}) {
        SCOPED_TRACE(ext);
        const bool floatFormat = ext == ".exr";
        sdfmarch::cli::SheetLayout L;
        std::vector<bool> cellFloats;
        std::vector<std::vector<float>> cellRgb;
        auto cell = [&](int i, Framebuffer& fb) {
            cellFloats.push_back(!fb.rgb.empty());
            RenderSettings s = small(16, 8);
            s.view = i == 1 ? View::Normals : View::Beauty;
            const RenderStats st = renderBuiltin(SceneId::Hero, cam, s, fb.target());
            cellRgb.push_back(fb.rgb);
            return st;
        };
        const sdfmarch::cli::SheetFigures fig =
            sdfmarch::cli::renderSheet(path("sheet" + ext), L, 2, 16, 8, 1, {"a", "b", "c"}, cell);
        EXPECT_EQ(L.cols, 2);
        EXPECT_EQ(L.rows, 2);
        EXPECT_EQ(cellFloats, std::vector<bool>(3, floatFormat));
        EXPECT_EQ(fig.total.pixels, 3u * 16u * 8u);
        const LoadedImage img = readImage(path("sheet" + ext));
        ASSERT_EQ(img.width, L.width());
        ASSERT_EQ(img.height, L.height());
        if (!floatFormat) continue;
        // The float sheet holds each cell's linear float colour.
        for (int i = 0; i < 3; ++i)
            for (int y = 0; y < 8; ++y)
                for (int x = 0; x < 16; ++x)
                    for (int c = 0; c < 3; ++c) {
                        const float want = cellRgb[std::size_t(i)][(std::size_t(y) * 16 + std::size_t(x)) * 3 + std::size_t(c)];
                        const float got = img.pixels[(std::size_t(L.imageY(i) + y) * std::size_t(img.width) +
                                                      std::size_t(L.cellX(i) + x)) * std::size_t(img.channels) + std::size_t(c)];
                        ASSERT_NEAR(got, want, 1e-3f * (1.0f + want)) << "cell " << i << " (" << x << "," << y << ")";
                    }
    }
}

// ------------------------------------------------------------------ info, compare, scenes, help

TEST_F(Cli, InfoPrintsTheChosenIsaAndItsLanes) {
    const RunResult r = run("info");
    ASSERT_EQ(r.code, 0) << r.err;
    const Isa best = bestIsa();
    EXPECT_TRUE(contains(r.out, std::string("chosen: ") + isaName(best))) << r.out;
    EXPECT_TRUE(contains(r.out, "lanes: " + std::to_string(isaLanes(best)))) << r.out;
    EXPECT_TRUE(contains(r.out, "compiled:")) << r.out;
    const RunResult s = run("info --isa scalar");
    EXPECT_EQ(s.code, 0);
    EXPECT_TRUE(contains(s.out, "requested: scalar (1 lane) available")) << s.out;
}

TEST_F(Cli, CompareHeroIsWithinBudget) {
    const RunResult r = run("compare --scene hero --width 64 --height 36");
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_TRUE(contains(r.out, std::string(isaName(bestIsa())) + " (")) << r.out;
    EXPECT_TRUE(contains(r.out, "vs scalar (1 lane)")) << r.out;
    EXPECT_TRUE(contains(r.out, "samples 2304 ")) << r.out;  // 64 * 36 * aa^2
    EXPECT_TRUE(contains(r.out, "| PASS")) << r.out;

    // One backend against itself: nothing may differ at all.
    const RunResult same = run("compare --width 48 --height 24 --aa 2 --isa-a scalar --isa-b scalar");
    EXPECT_EQ(same.code, 0) << same.err;
    EXPECT_TRUE(contains(same.out, "samples 4608 | hit+id agree 100.0000% (0 off")) << same.out;
    EXPECT_TRUE(contains(same.out, "steps agree 100.0000% (0 off")) << same.out;
    EXPECT_TRUE(contains(same.out, "colour max 0 levels")) << same.out;
}

TEST_F(Cli, ScenesListsEveryBuiltinScene) {
    const RunResult r = run("scenes");
    ASSERT_EQ(r.code, 0);
    for (const SceneInfo& s : builtinScenes()) {
        EXPECT_TRUE(contains(r.out, s.name)) << s.name;
        EXPECT_TRUE(contains(r.out, s.description)) << s.name;
    }
    EXPECT_TRUE(contains(r.out, "yaw 35, pitch 18, radius 7, fov 45, target 0,0.8,0")) << r.out;  // the hero's orbit
}

TEST_F(Cli, HelpExitsZeroForEveryCommand) {
    std::map<std::string, std::string> help;
    for (const std::string cmd : {"", "render", "stages", "materials", "info", "compare", "scenes"}) {
        SCOPED_TRACE(cmd);
        const RunResult r = run(cmd + " --help");
        EXPECT_EQ(r.code, 0);
        EXPECT_TRUE(contains(r.out, "Usage")) << r.out;
        EXPECT_EQ(r.err, "");
        help[cmd] = r.out;
    }
    // The settings options come from the settings table: every row, with its help, for each rendering command.
    for (const std::string cmd : {"render", "stages", "materials", "compare"}) {
        SCOPED_TRACE(cmd);
        const std::string& out = help[cmd];
        for (const SettingField& f : settingFields()) {
            EXPECT_TRUE(contains(out, std::string("--") + f.name + " ")) << f.name;
            EXPECT_TRUE(contains(out, f.help)) << f.name;
            EXPECT_TRUE(contains(out, f.rangeText())) << f.name;
        }
        EXPECT_TRUE(contains(out, "--yaw")) << out;
        EXPECT_TRUE(contains(out, "--look-from")) << out;
    }
    EXPECT_TRUE(contains(help["render"], "--aov")) << help["render"];
    EXPECT_TRUE(contains(help["render"], "(default: hero 35, grid 30, rings 20)")) << help["render"];  // --yaw
    EXPECT_TRUE(contains(help["stages"], "materials are on from '+ diffuse' onwards")) << help["stages"];
    EXPECT_TRUE(contains(help["stages"], "(integer [1, 16384]; default 320)")) << help["stages"];  // per-cell width
    EXPECT_TRUE(contains(help[""], "render")) << help[""];
    EXPECT_TRUE(contains(run("--version").out, "sdfmarch"));
}
