// `sdfmarch render --frames A:B` on one process (no MPI launcher): the orbit
// sweep's frames equal single renders of the interpolated cameras byte for
// byte, the pattern is checked, resume skips complete frames and redoes the
// rest, and a frame that cannot be written stops the run with its number.
#include <regex>

#include "frames_support.hpp"
#include "sdfmarch/image.hpp"

using namespace frames_test;

namespace {

const std::string kSize = " --width 96 --height 64 --threads 1 --no-progress";
// Frames 0..3: yaw 10 -> 40, pitch 20 -> 29, radius 6 -> 9, so frame k has
// yaw 10+10k, pitch 20+3k, radius 6+k (all exact in float).
const std::string kSweep = " --frames 0:3 --yaw 10 --yaw-end 40 --pitch 20 --pitch-end 29 --radius 6 --radius-end 9";

struct Frames : Scratch {};

TEST_F(Frames, SweepFramesEqualSingleRendersOfTheirCameras) {
    const RunResult r = run("render" + kSize + kSweep + " --out f_%04d.png");
    ASSERT_EQ(r.code, 0) << r.err;
    expectOnly(dir, {"f_0000.png", "f_0001.png", "f_0002.png", "f_0003.png"});
    for (int k = 0; k < 4; ++k) {
        const std::string single = "single" + std::to_string(k) + ".png";
        const RunResult s = run("render" + kSize + " --yaw " + std::to_string(10 + 10 * k) + " --pitch " +
                                std::to_string(20 + 3 * k) + " --radius " + std::to_string(6 + k) + " --out " + single);
        ASSERT_EQ(s.code, 0) << s.err;
        char name[32];
        std::snprintf(name, sizeof name, "f_%04d.png", k);
        EXPECT_EQ(slurp(path(name)), slurp(path(single))) << "frame " << k;
        // one progress line per frame: frame, rank, time, file
        EXPECT_TRUE(std::regex_search(r.out, std::regex("\nframe " + std::to_string(k) + " rank 0 [0-9.]+ s -> " + name)))
            << r.out;
    }
    EXPECT_NE(slurp(path("f_0000.png")), slurp(path("f_0001.png")));
    EXPECT_TRUE(std::regex_search(r.out, std::regex("frames 0:3: 4 rendered, 0 skipped, on 1 rank x 1 thread, [a-z0-9]+x[0-9]+: "
                                                    "[0-9.]+ s, [0-9.]+ frames/s, speedup [0-9.]+ over one rank")))
        << r.out;
}

TEST_F(Frames, ResumeSkipsCompleteFramesAndRedoesMissingAndBrokenOnes) {
    const std::string cmd = "render" + kSize + kSweep + " --out f_%d.png --aov a_%d.exr";
    ASSERT_EQ(run(cmd).code, 0);
    const std::string f1 = slurp(path("f_1.png")), f2 = slurp(path("f_2.png"));
    const FileId id0 = fileId(path("f_0.png")), id3 = fileId(path("f_3.png")), a0 = fileId(path("a_0.exr"));
    std::filesystem::remove(path("f_2.png"));                     // missing
    std::filesystem::resize_file(path("f_1.png"), f1.size() / 2);  // truncated by something else
    std::filesystem::remove(path("a_3.exr"));                     // image there, its AOV file not
    const RunResult r = run(cmd);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fileId(path("f_0.png")) == id0);
    EXPECT_TRUE(fileId(path("a_0.exr")) == a0);
    EXPECT_FALSE(fileId(path("f_3.png")) == id3);  // redone with its AOV file
    EXPECT_EQ(slurp(path("f_1.png")), f1);
    EXPECT_EQ(slurp(path("f_2.png")), f2);
    EXPECT_NE(r.out.find("frame 0 rank 0 skipped: f_0.png is complete"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("3 rendered, 1 skipped"), std::string::npos) << r.out;
    // the truncated frame is named with the reason, not with libpng's own words on stderr
    EXPECT_NE(r.err.find("note: frame 1 is rendered again: cannot read 'f_1.png': the PNG file is truncated"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("libpng"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("Read error"), std::string::npos) << r.err;
    const sdfmarch::LoadedImage a = sdfmarch::readImage(path("a_3.exr"));
    EXPECT_EQ(a.width, 96);
    EXPECT_EQ(a.height, 64);
    EXPECT_GE(a.channelIndex("Z"), 0);
    expectOnly(dir, {"a_0.exr", "a_1.exr", "a_2.exr", "a_3.exr", "f_0.png", "f_1.png", "f_2.png", "f_3.png"});
}

TEST_F(Frames, PatternAndRangeAreChecked) {
    struct Case {
        std::string args, message;
    } cases[] = {
        {"--frames 0:2 --out f.png", "--out 'f.png': no frame number"},
        {"--frames 0:2 --out f_%d_%d.png", "--out 'f_%d_%d.png': more than one integer conversion"},
        {"--frames 0:2 --out f_%s.png", "--out 'f_%s.png': '%s' is not an integer conversion"},
        {"--frames 0:2 --out f_%04.png", "'%04.' is not an integer conversion"},
        {"--frames 0:2 --out f_%d.png --aov a.exr", "--aov 'a.exr': no frame number"},
        {"--frames 0:2 --out f_%d.png --aov f_%d.png", "--out and --aov name the same file 'f_0.png' for frame 0"},
        {"--frames 0:2 --out f_%d.png --aov a_%d.png", "is not an OpenEXR name"},
        {"--frames 2:1 --out f_%d.png", "--frames '2:1': the first frame is after the last"},
        {"--frames 1-3 --out f_%d.png", "--frames '1-3': expected A:B"},
        {"--frames -1:3 --out f_%d.png", "expected A:B"},
        {"--frames 0:2 --out f_%d.png --look-from 1,2,3", "--look-from is not an orbit"},
        {"--frames 0:2 --out f_%d.png --pitch-end 95", "pitch"},
        {"--frames 0:2 --out nodir/f_%d.png", "does not exist"},
        {"--yaw-end 50 --out f.png", "--yaw-end, --pitch-end and --radius-end need --frames A:B"},
    };
    for (const Case& c : cases) {
        const RunResult r = run("render" + kSize + " " + c.args);
        EXPECT_EQ(r.code, 2) << c.args;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
        expectOnly(dir, {});
    }
    // %% is a literal %, widths pad
    const RunResult r = run("render" + kSize + " --frames 8:10 --out 'p%%_%3d.png'");
    ASSERT_EQ(r.code, 0) << r.err;
    expectOnly(dir, {"p%_  8.png", "p%_  9.png", "p%_ 10.png"});
}

TEST_F(Frames, AFrameThatCannotBeWrittenStopsTheRunNamingIt) {
    std::filesystem::create_directory(path("f_2.png"));  // a directory where frame 2 goes
    const RunResult r = run("render" + kSize + kSweep + " --out f_%d.png");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("error: rank 0, frame 2: cannot write 'f_2.png'"), std::string::npos) << r.err;
    expectOnly(dir, {"f_0.png", "f_1.png", "f_2.png"});  // frames in order; nothing after the failure, no temp file
    EXPECT_TRUE(std::filesystem::is_directory(path("f_2.png")));
    // The test hook fails a frame's write the same way.
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const RunResult h = run("render" + kSize + kSweep + " --out f_%d.png", "SDFMARCH_TEST_FAIL=write:0:1");
    EXPECT_EQ(h.code, 2);
    EXPECT_NE(h.err.find("error: rank 0, frame 1: cannot write 'f_1.png': failure injected by SDFMARCH_TEST_FAIL"),
              std::string::npos)
        << h.err;
    expectOnly(dir, {"f_0.png"});
}

}  // namespace

namespace {

// Scene files (--scene-file, from the scenes work): an animation of
// scenes/hero.json is the built-in hero's, frame for frame. Skipped until the
// CLI has --scene-file.
TEST_F(Frames, SceneFileAnimationEqualsTheBuiltInScene) {
    const RunResult help = run("render --help");
    if (help.out.find("--scene-file") == std::string::npos) GTEST_SKIP() << "this CLI has no --scene-file yet";
    const std::string cam = " --target 0,0.8,0 --fov 45";
    const RunResult a = run("render" + kSize + kSweep + cam + " --out b_%d.png");
    ASSERT_EQ(a.code, 0) << a.err;
    const RunResult b = run("render" + kSize + kSweep + cam + " --scene-file '" + std::string(SDFMARCH_SOURCE_DIR) +
                            "/scenes/hero.json' --out s_%d.png");
    ASSERT_EQ(b.code, 0) << b.err;
    for (int k = 0; k < 4; ++k)
        EXPECT_EQ(slurp(path("s_" + std::to_string(k) + ".png")), slurp(path("b_" + std::to_string(k) + ".png"))) << k;
    const RunResult bad = run("render" + kSize + kSweep + " --scene-file nonexistent.json --out x_%d.png");
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.err.find("nonexistent.json"), std::string::npos) << bad.err;
    for (const std::string& f : filesIn(dir)) EXPECT_EQ(f.rfind("x_", 0), std::string::npos) << f;
}

}  // namespace
