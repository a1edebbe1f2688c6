// `sdfmarch view`, run headless (SDL's offscreen and dummy video drivers) and
// driven by --script: the controls change the camera by the documented
// amounts, the frame on screen (read back from the window's renderer) is
// byte-identical to `sdfmarch render` run with the command line the
// screenshot printed, each stage key changes exactly that stage, and the
// window's exits are the documented ones.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.hpp"
#include "../src/viewer/frame_loop.hpp"
#include "../src/viewer/scene_source.hpp"
#include "../src/viewer/view_state.hpp"
#include "sdfmarch/image.hpp"

namespace fs = std::filesystem;
using namespace sdfmarch;

namespace {

using cli_test::RunResult;
using cli_test::slurp;

std::vector<std::string> words(const std::string& line) {
    std::istringstream in(line);
    std::vector<std::string> v;
    for (std::string w; in >> w;) v.push_back(w);
    return v;
}

// The options of a command line "sdfmarch render --a x --b y ..." as a map.
std::map<std::string, std::string> optionsOf(const std::string& line) {
    std::map<std::string, std::string> m;
    const std::vector<std::string> w = words(line);
    for (std::size_t i = 2; i + 1 < w.size(); i += 2) m[w[i]] = w[i + 1];
    return m;
}

// Lines of `text` that start with `prefix`, prefix removed.
std::vector<std::string> linesWith(const std::string& text, const std::string& prefix) {
    std::istringstream in(text);
    std::vector<std::string> v;
    for (std::string l; std::getline(in, l);)
        if (l.rfind(prefix, 0) == 0) v.push_back(l.substr(prefix.size()));
    return v;
}

struct Viewer : ::testing::Test {
    std::string dir;
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir = (fs::path(SDFMARCH_TEST_TMPDIR) / (std::string("view_") + info->name())).string();
        fs::remove_all(dir);
        fs::create_directories(dir);
        if (!SDFMARCH_HAVE_VIEWER) {
            const RunResult r = run("view --script /dev/null");
            EXPECT_EQ(r.code, 2);
            EXPECT_NE(r.err.find("error: view: this sdfmarch was built without a viewer"), std::string::npos) << r.err;
            GTEST_SKIP() << "built without SDL2: only the message is checked";
        }
    }
    std::string path(const std::string& name) const { return dir + "/" + name; }

    RunResult shell(const std::string& cmd) {
        static int counter = 0;
        const std::string base = dir + "/.run" + std::to_string(++counter);
        return cli_test::runCaptured(cmd, base);
    }
    RunResult run(const std::string& args, const std::string& env = "SDL_VIDEODRIVER=offscreen") {
        return shell(env + " '" + std::string(SDFMARCH_CLI_PATH) + "' " + args);
    }
    // Runs a script (the lines given) in a window of w x h.
    RunResult script(const std::string& text, int w = 96, int h = 54, const std::string& extra = "",
                     const std::string& env = "SDL_VIDEODRIVER=offscreen") {
        const std::string file = path("script.txt");
        std::ofstream(file) << text;
        return run("view --width " + std::to_string(w) + " --height " + std::to_string(h) + " --script '" + file + "' " + extra,
                   env);
    }
    // Runs a printed `sdfmarch render ... --out X` command line with the output sent to `out`.
    RunResult renderLine(const std::string& line, const std::string& out) {
        std::vector<std::string> w = words(line);
        EXPECT_GE(w.size(), 4u);
        EXPECT_EQ(w[0], "sdfmarch");
        EXPECT_EQ(w[w.size() - 2], "--out");
        std::string cmd = "'" + std::string(SDFMARCH_CLI_PATH) + "'";
        for (std::size_t i = 1; i + 1 < w.size(); ++i) cmd += " " + w[i];
        return shell(cmd + " '" + out + "'");
    }
};

void expectSamePixels(const std::string& a, const std::string& b) {
    const LoadedImage x = readImage(a), y = readImage(b);
    ASSERT_EQ(x.width, y.width) << a << " vs " << b;
    ASSERT_EQ(x.height, y.height) << a << " vs " << b;
    ASSERT_EQ(x.channels, y.channels);
    std::size_t diff = 0;
    for (std::size_t i = 0; i < x.pixels.size(); ++i) diff += x.pixels[i] != y.pixels[i];
    EXPECT_EQ(diff, 0u) << a << " vs " << b << ": channel values that differ";
}

float num(const std::map<std::string, std::string>& o, const std::string& k) {
    auto it = o.find(k);
    EXPECT_NE(it, o.end()) << k;
    return it == o.end() ? 0.0f : std::strtof(it->second.c_str(), nullptr);
}

}  // namespace

TEST_F(Viewer, NoDisplayAndNoHeadlessDriverSaysSoAndExits2) {
    RunResult r = run("view --width 32 --height 18", "SDL_VIDEODRIVER=nonexistent");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("error: view: cannot open a window: no display and no usable video driver"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("SDL_VIDEODRIVER=offscreen"), std::string::npos) << r.err;
    r = run("view --width 32 --height 18", "env -u DISPLAY -u WAYLAND_DISPLAY SDL_VIDEODRIVER=x11");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("cannot open a window"), std::string::npos) << r.err;
}

TEST_F(Viewer, ClosingTheWindowExits0) {
    for (const char* env : {"SDL_VIDEODRIVER=offscreen", "SDL_VIDEODRIVER=dummy"}) {
        RunResult r = script("0 quit\n", 32, 18, "", env);
        EXPECT_EQ(r.code, 0) << env << ": " << r.err;
        r = script("0 key Escape\n5 state\n", 32, 18, "", env);  // the quit key: nothing after it runs
        EXPECT_EQ(r.code, 0) << r.err;
        EXPECT_TRUE(linesWith(r.out, "state: ").empty()) << r.out;
    }
}

TEST_F(Viewer, BadScriptIsAnErrorNamingTheLine) {
    RunResult r = script("0 state\n10 jump 3\n");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("line 2: unknown event 'jump'"), std::string::npos) << r.err;
    r = script("10 state\n5 state\n");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("line 2: time 5 is before the previous event's"), std::string::npos) << r.err;
    r = script("0 key Z\n");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("line 1: unknown key 'Z'"), std::string::npos) << r.err;
    r = run("view --script '" + path("missing.txt") + "'");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--script: cannot read"), std::string::npos) << r.err;
}

TEST_F(Viewer, DragWheelAndResetChangeTheCameraByTheDocumentedAmounts) {
    const RunResult r = script(
        "0 state\n"
        "10 drag left 20 20 60 8 4\n"      // dx +40, dy -12 in 4 motions
        "20 state\n"
        "30 drag left 0 0 0 2000 10\n"     // far down: pitch clamps
        "40 state\n"
        "50 key R\n"
        "60 wheel 2\n"
        "70 state\n"
        "80 wheel -1 ctrl\n"
        "90 state\n"
        "100 key R\n"
        "110 drag right 50 30 60 30 2\n"   // pan: the target moves, yaw and pitch stay
        "120 state\n"
        "130 key R\n"
        "140 state\n");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::vector<std::string> st = linesWith(r.out, "state: ");
    ASSERT_EQ(st.size(), 7u) << r.out;
    const auto s0 = optionsOf(st[0]), s1 = optionsOf(st[1]), s2 = optionsOf(st[2]), s3 = optionsOf(st[3]),
               s4 = optionsOf(st[4]), s5 = optionsOf(st[5]), s6 = optionsOf(st[6]);
    const float yaw0 = num(s0, "--yaw"), pitch0 = num(s0, "--pitch");
    EXPECT_EQ(yaw0, 35.0f);  // hero's default camera
    EXPECT_EQ(pitch0, 18.0f);
    EXPECT_EQ(viewer::kOrbitDegPerPixel, 0.25f);
    EXPECT_EQ(num(s1, "--yaw"), yaw0 - 0.25f * 40);     // 25
    EXPECT_EQ(num(s1, "--pitch"), pitch0 + 0.25f * -12);  // 15
    EXPECT_EQ(num(s2, "--pitch"), 89.0f);
    EXPECT_EQ(num(s2, "--yaw"), num(s1, "--yaw"));
    float radius = num(s0, "--radius");
    radius *= 0.9f;
    radius *= 0.9f;
    EXPECT_EQ(num(s3, "--radius"), radius);
    EXPECT_EQ(num(s3, "--yaw"), yaw0);  // reset before the wheel
    EXPECT_EQ(num(s4, "--fov"), num(s0, "--fov") + 2.0f);
    EXPECT_EQ(num(s4, "--radius"), radius);
    EXPECT_EQ(num(s5, "--yaw"), yaw0);
    EXPECT_EQ(num(s5, "--pitch"), pitch0);
    EXPECT_NE(s5.at("--target"), s0.at("--target"));
    EXPECT_EQ(st[6], st[0]);  // reset: all of the camera back
}

TEST_F(Viewer, PanMovesTheTargetAlongTheCameraRightByTheViewPlaneWidthOfAPixel) {
    const RunResult r = script("0 state\n10 drag middle 10 10 30 10 1\n20 state\n", 96, 54);
    ASSERT_EQ(r.code, 0) << r.err;
    const std::vector<std::string> st = linesWith(r.out, "state: ");
    ASSERT_EQ(st.size(), 2u);
    viewer::ViewState s;
    s.settings.height = 54;
    s.orbit = {{0, 0.8f, 0}, 7, 35, 18, 45};
    viewer::panDrag(s, 20, 0);
    EXPECT_EQ(optionsOf(st[1]).at("--target"),
              viewer::floatText(s.orbit.target.x) + "," + viewer::floatText(s.orbit.target.y) + "," +
                  viewer::floatText(s.orbit.target.z));
    // 20 pixels of a 54-pixel-high view at distance 7, fov 45: 20 * 2 * 7 * tan(22.5 deg) / 54 to the left.
    const CameraBasis b = cameraBasis(Camera::orbit({0, 0.8f, 0}, 7, 35, 18, 45));
    const double d = 20 * 2 * 7 * std::tan(22.5 * 3.14159265358979 / 180) / 54;
    EXPECT_NEAR(s.orbit.target.x, -d * b.right.x, 1e-5);
    EXPECT_NEAR(s.orbit.target.y, 0.8 - d * b.right.y, 1e-5);
    EXPECT_NEAR(s.orbit.target.z, -d * b.right.z, 1e-5);
}

TEST_F(Viewer, ScreenOnScreenIsByteIdenticalToTheScreenshotsRenderCommandLine) {
    const RunResult r = script("0 drag left 40 20 21 31 3\n"
                               "200 wheel 1\n"
                               "400 key O\n"  // the overlay off: only the frame on screen
                               "400 screenshot " + path("shot.png") + "\n"
                               "400 readback " + path("screen.png") + "\n"
                               "410 quit\n",
                               120, 68);
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string txt = slurp(path("shot.txt"));
    ASSERT_FALSE(txt.empty());
    const std::vector<std::string> printed = linesWith(r.out, "sdfmarch render ");
    ASSERT_EQ(printed.size(), 1u) << r.out;
    EXPECT_EQ(txt, "sdfmarch render " + printed[0] + "\n");  // printed and saved alike
    const auto o = optionsOf(txt);
    EXPECT_EQ(o.at("--width"), "120");
    EXPECT_EQ(o.at("--height"), "68");
    EXPECT_EQ(o.at("--yaw"), "39.75");
    EXPECT_EQ(o.at("--out"), path("shot.png"));
    const RunResult re = renderLine(txt, path("render.png"));
    ASSERT_EQ(re.code, 0) << re.err;
    expectSamePixels(path("render.png"), path("shot.png"));
    expectSamePixels(path("render.png"), path("screen.png"));
}

// The same under a virtual X server (the x11 driver and whatever renderer SDL picks there), where xvfb-run exists.
TEST_F(Viewer, UnderXvfbTheScreenIsTheRenderToo) {
    if (shell("command -v xvfb-run").code != 0) GTEST_SKIP() << "no xvfb-run";
    const RunResult r = script("0 drag left 40 20 21 31 3\n300 key O\n300 screenshot " + path("shot.png") + "\n300 readback " +
                                   path("screen.png") + "\n",
                               120, 68, "", "xvfb-run -a env -u SDL_VIDEODRIVER");
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_EQ(renderLine(slurp(path("shot.txt")), path("render.png")).code, 0);
    expectSamePixels(path("render.png"), path("screen.png"));
}

TEST_F(Viewer, MovingRendersAtLowerResolutionAndRefinesWhenStill) {
    const std::string s = "0 key O\n"
                          "0 drag left 10 10 30 10 2\n"
                          "0 readback " + path("moving.png") + "\n"  // same script time: no refinement yet
                          "500 readback " + path("still.png") + "\n"  // still for 500 ms: refined
                          "500 screenshot " + path("shot.png") + "\n";
    RunResult r = script(s, 64, 36);
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_EQ(renderLine(slurp(path("shot.txt")), path("full.png")).code, 0);
    expectSamePixels(path("full.png"), path("still.png"));
    const LoadedImage m = readImage(path("moving.png"));
    ASSERT_EQ(m.width, 64);
    // Half resolution stretched by nearest: every 2x2 block is one colour.
    int blocksOff = 0;
    for (int y = 0; y < 36; y += 2)
        for (int x = 0; x < 64; x += 2)
            for (int c = 0; c < m.channels; ++c) {
                const auto at = [&](int xx, int yy) { return m.pixels[(std::size_t(yy) * 64 + std::size_t(xx)) * std::size_t(m.channels) + std::size_t(c)]; };
                blocksOff += at(x, y) != at(x + 1, y) || at(x, y) != at(x, y + 1) || at(x, y) != at(x + 1, y + 1);
            }
    EXPECT_EQ(blocksOff, 0);
    // --no-lowres: the frame right after the drag is already the full one.
    r = script(s, 64, 36, "--no-lowres");
    ASSERT_EQ(r.code, 0) << r.err;
    expectSamePixels(path("full.png"), path("moving.png"));
}

TEST_F(Viewer, EachStageKeyChangesExactlyThatStage) {
    const char* names[] = {"diffuse", "specular", "shadows", "ao", "fog", "gamma", "materials"};
    std::string s = "0 key O\n0 screenshot " + path("base.png") + "\n";
    for (int k = 1; k <= 7; ++k) {
        const std::string t = std::to_string(k * 10);
        s += t + " key " + std::to_string(k) + "\n" + t + " screenshot " + path("stage" + std::to_string(k) + ".png") +
             "\n" + t + " key " + std::to_string(k) + "\n";
    }
    s += "100 state\n";
    const RunResult r = script(s, 64, 36);
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string base = slurp(path("base.txt"));
    const auto b = optionsOf(base);
    EXPECT_EQ(b.at("--stages"), "all");
    EXPECT_EQ(b.at("--shadows"), "soft");
    const std::vector<std::string> st = linesWith(r.out, "state: ");
    ASSERT_EQ(st.size(), 1u);
    EXPECT_EQ(optionsOf(st[0]).at("--stages"), "all");  // each key twice: back to all
    for (int k = 1; k <= 7; ++k) {
        const std::string png = path("stage" + std::to_string(k) + ".png");
        const std::string txt = slurp(path("stage" + std::to_string(k) + ".txt"));
        auto o = optionsOf(txt);
        std::string expect;
        for (int j = 0; j < 7; ++j)
            if (j != k - 1) expect += (expect.empty() ? "" : ",") + std::string(names[j]);
        EXPECT_EQ(o.at("--stages"), expect) << "key " << k;
        EXPECT_EQ(o.at("--shadows"), k == 3 ? "off" : "soft") << "key " << k;
        // Nothing else differs from the base command line.
        o.erase("--stages");
        o.erase("--shadows");
        o.erase("--out");
        auto bo = b;
        bo.erase("--stages");
        bo.erase("--shadows");
        bo.erase("--out");
        EXPECT_EQ(o, bo) << "key " << k;
        ASSERT_EQ(renderLine(txt, png + ".render.png").code, 0);
        expectSamePixels(png + ".render.png", png);
        // And the stage shows: the frame is not the base frame.
        const LoadedImage x = readImage(png), y = readImage(path("base.png"));
        std::size_t diff = 0;
        for (std::size_t i = 0; i < x.pixels.size(); ++i) diff += x.pixels[i] != y.pixels[i];
        EXPECT_GT(diff, 0u) << "key " << k << " changed nothing on screen";
    }
}

TEST_F(Viewer, ModeKeysCycleViewShadowsNormalsIsaPacketsThreads) {
    const RunResult r = script("0 state\n1 key V\n2 key S\n3 key N\n4 key P\n5 key T\n6 key M\n6 key E\n6 key B\n6 key K\n6 key F\n7 state\n"
                               "8 key V\n9 key V\n10 key S\n11 state\n12 key V\n13 key S\n14 key I\n15 state\n");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::vector<std::string> st = linesWith(r.out, "state: ");
    ASSERT_EQ(st.size(), 4u);
    auto a = optionsOf(st[0]), b = optionsOf(st[1]), c = optionsOf(st[2]), d = optionsOf(st[3]);
    EXPECT_EQ(a.at("--view"), "beauty");
    EXPECT_EQ(b.at("--view"), "normals");
    EXPECT_EQ(c.at("--view"), "depth");
    EXPECT_EQ(d.at("--view"), "beauty");
    EXPECT_EQ(b.at("--shadows"), "hard");
    EXPECT_EQ(c.at("--shadows"), "off");
    EXPECT_EQ(c.at("--stages"), "diffuse,specular,ao,fog,gamma,materials");
    EXPECT_EQ(d.at("--shadows"), "soft");
    EXPECT_EQ(d.at("--stages"), "all");
    EXPECT_EQ(a.at("--normals"), "tetra");
    EXPECT_EQ(b.at("--normals"), "central");
    EXPECT_EQ(a.at("--packets"), "stream");
    EXPECT_EQ(b.at("--packets"), "plain");
    EXPECT_EQ(a.at("--threads"), "0");
    EXPECT_EQ(b.at("--threads"), "1");
    EXPECT_EQ(a.at("--march"), "plain");
    EXPECT_EQ(b.at("--march"), "relaxed");
    EXPECT_EQ(a.at("--shadow-early-exit"), "on");
    EXPECT_EQ(b.at("--shadow-early-exit"), "off");
    EXPECT_EQ(a.at("--tile-start"), "off");
    EXPECT_EQ(b.at("--tile-start"), "on");
    EXPECT_EQ(a.at("--skip-parts"), "on");
    EXPECT_EQ(b.at("--skip-parts"), "off");
    EXPECT_EQ(a.at("--lane-refill"), "off");
    EXPECT_EQ(b.at("--lane-refill"), "on");
    EXPECT_EQ(a.at("--isa"), isaName(bestIsa()));
    // I: the next ISA this CPU runs, wrapping to scalar after the widest.
    Isa next = bestIsa();
    do next = next == Isa::AVX512 ? Isa::Scalar : Isa(int(next) + 1);
    while (!cpuHasIsa(next));
    EXPECT_EQ(d.at("--isa"), isaName(next));
}

TEST_F(Viewer, ResizeRendersAtTheNewSize) {
    const RunResult r = script("0 resize 100 40\n"
                               "10 key O\n"
                               "10 readback " + path("screen.png") + "\n"
                               "10 screenshot " + path("shot.png") + "\n",
                               64, 36);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto o = optionsOf(slurp(path("shot.txt")));
    EXPECT_EQ(o.at("--width"), "100");
    EXPECT_EQ(o.at("--height"), "40");
    ASSERT_EQ(renderLine(slurp(path("shot.txt")), path("render.png")).code, 0);
    expectSamePixels(path("render.png"), path("screen.png"));
}

TEST_F(Viewer, RenderOptionsApplyAndTheCommandLineCarriesThem) {
    const RunResult r = script("0 key O\n0 screenshot " + path("shot.png") + "\n", 48, 32,
                               "--scene rings --view steps --shadow-k 4.5 --light-dir 0.3,0.8,-0.2 --aa 2 --yaw 12.3 --tile 8 "
                               "--tile-start on --shadow-early-exit off");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string txt = slurp(path("shot.txt"));
    const auto o = optionsOf(txt);
    EXPECT_EQ(o.at("--scene"), "rings");
    EXPECT_EQ(o.at("--view"), "steps");
    EXPECT_EQ(o.at("--shadow-k"), "4.5");
    EXPECT_EQ(o.at("--light-dir"), "0.3,0.8,-0.2");
    EXPECT_EQ(o.at("--aa"), "2");
    EXPECT_EQ(o.at("--yaw"), "12.3");
    EXPECT_EQ(o.at("--tile"), "8");
    EXPECT_EQ(o.at("--tile-start"), "on");  // changes the steps view: the render below must have it too
    EXPECT_EQ(o.at("--shadow-early-exit"), "off");
    ASSERT_EQ(renderLine(txt, path("render.png")).code, 0);
    expectSamePixels(path("render.png"), path("shot.png"));
}

TEST(ViewerState, FloatTextReadsBackExactly) {
    for (float v : {0.1f, 35.0f, -89.0f, 1e-7f, 3.14159274f, 12345.678f, 0.3f * 0.9f * 0.9f})
        EXPECT_EQ(std::strtof(viewer::floatText(v).c_str(), nullptr), v) << viewer::floatText(v);
    EXPECT_EQ(viewer::floatText(-0.0f), "0");
}

TEST_F(Viewer, BenchPrintsTheFrameRateAndTheWindowCost) {
    const RunResult r = run("view --bench 3 --width 64 --height 36", "SDL_VIDEODRIVER=dummy");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("view bench hero 64x36 "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(" fps "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("texture upload "), std::string::npos) << r.out;
}

TEST_F(Viewer, HelpListsTheControls) {
    const RunResult r = run("view --help");
    EXPECT_EQ(r.code, 0);
    for (const std::string& l : viewer::controlsText()) EXPECT_NE(r.out.find(l), std::string::npos) << l;
    EXPECT_NE(r.out.find("--script"), std::string::npos);
    EXPECT_NE(r.out.find("--shadow-k"), std::string::npos);  // the render settings apply
}

// Scene files: the viewer shows one, its screenshot's command line
// renders it, and an edit on disk is picked up while a broken edit keeps the
// last good frame and reports the error.
namespace {
std::string ballScene(float radius) {
    return "{\"sdfmarch\": 1, \"name\": \"ball\",\n"
           " \"camera\": {\"target\": [0, 0.8, 0], \"radius\": 5, \"yaw\": 20, \"pitch\": 15, \"fov\": 45},\n"
           " \"settings\": {\"max-steps\": 200},\n"
           " \"materials\": {\"ground\": {\"type\": \"checker\"}, \"red\": {\"type\": \"solid\", \"color\": [0.7, 0.1, 0.1]}},\n"
           " \"scene\": {\"type\": \"union\", \"children\": [\n"
           "   {\"type\": \"plane\", \"material\": \"ground\"},\n"
           "   {\"type\": \"translate\", \"offset\": [0, 1, 0], \"material\": \"red\", \"child\": {\"type\": \"sphere\", \"radius\": " +
           viewer::floatText(radius) + "}}]}}\n";
}
}  // namespace

TEST_F(Viewer, SceneFileReloadsOnChangeAndKeepsTheLastGoodSceneOnError) {
    std::ofstream(path("one.json")) << ballScene(1.0f);
    std::ofstream(path("two.json")) << ballScene(0.6f);
    std::ofstream(path("broken.json")) << ballScene(0.6f).substr(0, 80);
    std::filesystem::copy_file(path("one.json"), path("scene.json"));
    const RunResult r = script("0 key O\n"
                               "0 screenshot " + path("a.png") + "\n"
                               "10 copy " + path("two.json") + " " + path("scene.json") + "\n"
                               "20 screenshot " + path("b.png") + "\n"
                               "30 copy " + path("broken.json") + " " + path("scene.json") + "\n"
                               "40 readback " + path("c.png") + "\n",
                               64, 36, "--scene-file '" + path("scene.json") + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("reloaded: " + path("scene.json")), std::string::npos) << r.out;
    EXPECT_NE(r.err.find("error: reload: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("the last good scene stays on screen"), std::string::npos) << r.err;
    const auto a = optionsOf(slurp(path("a.txt"))), b = optionsOf(slurp(path("b.txt")));
    EXPECT_EQ(a.at("--scene-file"), path("scene.json"));
    EXPECT_EQ(a.at("--max-steps"), "200");  // the file's setting
    EXPECT_EQ(a.at("--yaw"), "20");         // the file's camera
    // Each screenshot is its file's render (the command line with the file that was on disk then).
    auto renderWith = [&](const std::string& txt, const std::string& file, const std::string& out) {
        std::string line = slurp(txt);
        line.replace(line.find(path("scene.json")), path("scene.json").size(), file);
        return renderLine(line, out);
    };
    ASSERT_EQ(renderWith(path("a.txt"), path("one.json"), path("ra.png")).code, 0);
    ASSERT_EQ(renderWith(path("b.txt"), path("two.json"), path("rb.png")).code, 0);
    expectSamePixels(path("ra.png"), path("a.png"));
    expectSamePixels(path("rb.png"), path("b.png"));
    expectSamePixels(path("b.png"), path("c.png"));  // the broken file left the last good frame on screen
    const LoadedImage x = readImage(path("a.png")), y = readImage(path("b.png"));
    std::size_t diff = 0;
    for (std::size_t i = 0; i < x.pixels.size(); ++i) diff += x.pixels[i] != y.pixels[i];
    EXPECT_GT(diff, 0u) << "the edit did not show";
}

// The viewer guide's Controls section names every key of the controls.
TEST(ViewerState, ReadmeListsEveryKey) {
    const std::string readme = slurp(std::string(SDFMARCH_SOURCE_DIR) + "/docs/viewer.md");
    const std::size_t at = readme.find("## Controls");
    ASSERT_NE(at, std::string::npos);
    const std::string section = readme.substr(at, readme.find("\n## ", at + 1) - at);
    for (const viewer::KeyBinding& k : viewer::keyBindings()) {
        const std::string key = k.key;
        if (key.size() == 1 && key[0] >= '1' && key[0] <= '7') continue;  // "`1` .. `7`"
        EXPECT_NE(section.find("`" + key + "`"), std::string::npos) << key;
    }
    EXPECT_NE(section.find("`1` .. `7`"), std::string::npos);
    EXPECT_NE(section.find("0.25 deg per pixel"), std::string::npos);
}

// ---------------------------------------------------------------- the file watch
//
// It polls the scene file four times a second on the event thread: one stat()
// each, a read only after a change, and never of a FIFO, a device or a file
// over the loader's limit. Each case runs in a child process with a time and
// memory limit, so a watch that blocks or reads without end fails the test
// instead of hanging it.

namespace {

using Change = viewer::FileWatch::Change;

std::string watchDir(const std::string& name) {
    const std::string d = (fs::path(SDFMARCH_TEST_TMPDIR) / ("watch_" + name)).string();
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// Fails the child: the exit code says which check.
#define WATCH_CHECK(cond, code) \
    if (!(cond)) std::exit(code)

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;  // their shadow memory is far more address space than any limit here
#else
constexpr bool kSanitized = false;
#endif

void limitChild() {
    alarm(20);
    if (kSanitized) return;
    rlimit r{};
    r.rlim_cur = r.rlim_max = rlim_t(4) << 30;  // address space: 4 GB
    setrlimit(RLIMIT_AS, &r);
}

}  // namespace

TEST(ViewerWatch, AnUnchangedFileIsNotReadAgainAndAnEditIsSeen) {
    const std::string p = watchDir("edit") + "/scene.json";
    std::ofstream(p) << ballScene(1.0f);
    viewer::FileWatch w(p);
    EXPECT_EQ(w.poll(), Change::None);  // the first poll records the file
    EXPECT_EQ(w.reads(), 1);
    for (int k = 0; k < 20; ++k) EXPECT_EQ(w.poll(), Change::None);
    EXPECT_EQ(w.reads(), 1) << "an unchanged file was read again";
    // Written back as it was (a new modification time): read, but no change.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::ofstream(p) << ballScene(1.0f);
    EXPECT_EQ(w.poll(), Change::None);
    EXPECT_EQ(w.reads(), 2);
    std::ofstream(p) << ballScene(0.5f);
    EXPECT_EQ(w.poll(), Change::Contents);
    EXPECT_EQ(w.text(), ballScene(0.5f));
    EXPECT_EQ(w.poll(), Change::None);
    fs::remove(p);
    EXPECT_EQ(w.poll(), Change::Problem);
    EXPECT_NE(w.problem().find(p + ": the scene file is missing"), std::string::npos) << w.problem();
    EXPECT_EQ(w.poll(), Change::None);  // reported once
    std::ofstream(p) << ballScene(0.5f);
    EXPECT_EQ(w.poll(), Change::Contents);  // back, with the contents it had: loaded again
}

TEST(ViewerWatch, ALinkToDevZeroIsReportedNotRead) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    const std::string p = watchDir("zero") + "/scene.json";
    std::ofstream(p) << ballScene(1.0f);
    EXPECT_EXIT(
        {
            limitChild();
            viewer::FileWatch w(p);
            WATCH_CHECK(w.poll() == Change::None, 3);
            fs::remove(p);
            fs::create_symlink("/dev/zero", p);
            WATCH_CHECK(w.poll() == Change::Problem, 4);
            WATCH_CHECK(w.problem() == p + ": not a regular file (it is not read)", 5);
            WATCH_CHECK(w.poll() == Change::None, 6);
            WATCH_CHECK(w.reads() == 1, 7);
            std::exit(0);
        },
        ::testing::ExitedWithCode(0), "");
}

TEST(ViewerWatch, AFifoIsReportedWithoutBlocking) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    const std::string p = watchDir("fifo") + "/scene.json";
    std::ofstream(p) << ballScene(1.0f);
    EXPECT_EXIT(
        {
            limitChild();
            viewer::FileWatch w(p);
            WATCH_CHECK(w.poll() == Change::None, 3);
            fs::remove(p);
            WATCH_CHECK(mkfifo(p.c_str(), 0600) == 0, 4);
            WATCH_CHECK(w.poll() == Change::Problem, 5);  // without a writer, open() would wait for one
            WATCH_CHECK(w.problem() == p + ": not a regular file (it is not read)", 6);
            std::exit(0);
        },
        ::testing::ExitedWithCode(0), "");
}

TEST(ViewerWatch, AFileOverTheLoadersLimitIsReportedNotRead) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    const std::string p = watchDir("big") + "/scene.json";
    std::ofstream(p) << ballScene(1.0f);
    EXPECT_EXIT(
        {
            limitChild();
            viewer::FileWatch w(p);
            WATCH_CHECK(w.poll() == Change::None, 3);
            WATCH_CHECK(truncate(p.c_str(), off_t(viewer::kMaxSceneFileBytes) + 1) == 0, 4);  // sparse: no disk used
            WATCH_CHECK(w.poll() == Change::Problem, 5);
            WATCH_CHECK(w.problem() == p + ": the file is larger than 64 MB", 6);
            WATCH_CHECK(w.reads() == 1, 7);
            WATCH_CHECK(truncate(p.c_str(), off_t(viewer::kMaxSceneFileBytes)) == 0, 8);  // exactly the limit: read
            WATCH_CHECK(w.poll() == Change::Contents, 9);
            WATCH_CHECK(w.text().size() == viewer::kMaxSceneFileBytes, 10);
            std::exit(0);
        },
        ::testing::ExitedWithCode(0), "");
}

// The running viewer: the scene file becomes a link to /dev/zero, or a FIFO;
// the viewer says so, keeps the last good scene, and Ctrl-C still quits it.
TEST_F(Viewer, AWatchedFileThatBecomesADeviceOrAFifoDoesNotHangTheViewer) {
    for (const std::string kind : {"zero", "fifo"}) {
        const std::string scene = path(kind + ".json");
        std::ofstream(scene) << ballScene(1.0f);
        const std::string replace =
            kind == "zero" ? "ln -sf /dev/zero '" + scene + "'" : "rm '" + scene + "' && mkfifo '" + scene + "'";
        const std::string sh = path(kind + ".sh");
        // set -m: a background job of a shell without job control would ignore SIGINT.
        std::ofstream(sh) << "set -m\n" << (kSanitized ? "" : "ulimit -v 4000000\n")
                          << "SDL_VIDEODRIVER=offscreen '" << SDFMARCH_CLI_PATH
                          << "' view --width 32 --height 18 --scene-file '" << scene << "' &\n"
                             "pid=$!\n"
                             "sleep 1.5\n" << replace << "\n"
                             "sleep 1.5\n"
                             "kill -INT $pid\n"
                             "for i in $(seq 100); do kill -0 $pid 2>/dev/null || break; sleep 0.1; done\n"
                             "if kill -0 $pid 2>/dev/null; then echo STUCK; kill -KILL $pid; fi\n"
                             "wait $pid\n"
                             "echo rc=$?\n";
        const RunResult r = shell("bash '" + sh + "'");
        EXPECT_EQ(r.out.find("STUCK"), std::string::npos) << kind << ": SIGINT did not quit the viewer\n" << r.err;
        EXPECT_NE(r.out.find("rc=0"), std::string::npos) << kind << ": " << r.out << r.err;
        EXPECT_NE(r.err.find("error: reload: " + scene + ": not a regular file (it is not read) (the last good scene "
                             "stays on screen)"),
                  std::string::npos)
            << kind << ": " << r.err;
    }
}

// ---------------------------------------------------------------- no display

TEST_F(Viewer, NoDisplayIsAnErrorNotAnInvisibleWindow) {
    const std::string env = "env -u DISPLAY -u WAYLAND_DISPLAY -u SDL_VIDEODRIVER -u XDG_RUNTIME_DIR timeout -s KILL 20";
    RunResult r = run("view --width 32 --height 18", env);
    EXPECT_EQ(r.code, 2) << "(137: still running after 20 s) " << r.err;
    EXPECT_NE(r.err.find("error: view: cannot open a window: no display"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--script or --bench"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("XDG_RUNTIME_DIR"), std::string::npos) << "libwayland's warning is not ours: " << r.err;
    // A run that ends on its own may use the fallback; so may a driver asked for by name.
    r = script("0 quit\n", 32, 18, "", env);
    EXPECT_EQ(r.code, 0) << r.err;
    r = run("view --bench 1 --width 32 --height 18", env);
    EXPECT_EQ(r.code, 0) << r.err;
}

TEST_F(Viewer, AScriptWhoseScreenshotFailsExits2) {
    const RunResult r = script("0 screenshot " + path("missing-dir/shot.png") + "\n10 state\n", 32, 18);
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("missing-dir"), std::string::npos) << r.err;
    EXPECT_TRUE(linesWith(r.out, "state: ").empty()) << "the script went on: " << r.out;
    EXPECT_FALSE(fs::exists(path("missing-dir/shot.txt")));
}

TEST_F(Viewer, HelpSaysItTakesSceneFiles) {
    const RunResult r = run("view --help");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("on a built-in scene or a scene file"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--scene-file"), std::string::npos) << r.out;
}

// ---------------------------------------------------------------- frames dropped in flight

namespace {
viewer::FrameRequest request(uint64_t serial, int w, int h, int aa, int scale) {
    viewer::FrameRequest r;
    r.serial = serial;
    r.scene = viewer::SceneSource::builtin(SceneId::Hero);
    r.state.settings.width = w;
    r.state.settings.height = h;
    r.state.settings.aa = aa;
    r.state.options.isaAuto = false;
    r.state.options.isa = Isa::Scalar;
    r.state.options.threads = 1;
    r.state.orbit.target = {0, 0.8f, 0};
    r.state.orbit.radius = 7;
    r.state.orbit.yaw = 35;
    r.state.orbit.pitch = 18;
    r.scale = scale;
    return r;
}
void waitBusy(viewer::FrameWorker& w) {
    while (!w.busy()) std::this_thread::sleep_for(std::chrono::microseconds(200));
}
}  // namespace

TEST(ViewerFrames, ACoarserRequestDropsTheFullFrameInFlight) {
    viewer::FrameWorker w;
    w.post(request(1, 640, 360, 3, 1));  // a full-resolution frame of seconds (scalar, one thread, aa 3)
    waitBusy(w);
    const auto t0 = std::chrono::steady_clock::now();
    w.post(request(2, 640, 360, 3, 8));  // the camera moves: a frame at 1/8 of the size
    viewer::Frame f;
    w.waitTake(f);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(f.serial, 2u) << "the frame in flight was shown first (" << ms << " ms)";
    EXPECT_EQ(f.scale, 8);
    EXPECT_EQ(f.width, 80);
    EXPECT_TRUE(f.error.empty()) << f.error;
    EXPECT_FALSE(f.cancelled);
    EXPECT_EQ(w.dropped(), 1);
    // The moving frame is the one an undisturbed worker renders.
    viewer::Frame ref;
    viewer::renderFrame(request(2, 640, 360, 3, 8), ref);
    EXPECT_TRUE(ref.rgba == f.rgba);
    w.waitIdle();
    EXPECT_FALSE(w.take(f)) << "the dropped frame was handed over";
}

TEST(ViewerFrames, ARequestAtTheSameScaleLetsTheFrameInFlightFinish) {
    viewer::FrameWorker w;
    w.post(request(1, 320, 180, 2, 1));
    waitBusy(w);
    w.post(request(2, 320, 180, 2, 1));
    viewer::Frame f;
    w.waitTake(f);
    EXPECT_EQ(f.serial, 1u);
    EXPECT_TRUE(f.full());
    w.waitIdle();
    EXPECT_TRUE(w.take(f));
    EXPECT_EQ(f.serial, 2u);
    EXPECT_EQ(w.dropped(), 0);
}
