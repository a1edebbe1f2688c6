// `sdfmarch render` under mpirun with 1, 2 and 4 ranks on this one machine:
// animation frames and one frame's bands shared among the ranks give the
// bytes of the one-process render; resume skips complete frames; a rank that
// cannot write, cannot load the scene or dies stops the job with a message
// naming the rank and the frame, a non-zero exit and no partial file.
#include <unistd.h>

#include <cstring>
#include <regex>

#include "frames_support.hpp"
#include "sdfmarch/image.hpp"

using namespace frames_test;

namespace {

std::string mpirun(int ranks) {
    return std::string("'") + SDFMARCH_MPIEXEC + "' --oversubscribe" + (::geteuid() == 0 ? " --allow-run-as-root" : "") +
           " -np " + std::to_string(ranks);
}

const std::string kAnim = "render --width 96 --height 64 --threads 1 --frames 0:7 --yaw 0 --yaw-end 140 --pitch-end 30";
// 12 bands of 16 rows, tiles of 16: several tiles a band, several bands a rank.
const std::string kLarge = "render --width 256 --height 192 --threads 1 --tile 16 --band-rows 16 --no-progress";

std::vector<std::string> frameNames(const std::string& stem, int n) {
    std::vector<std::string> v;
    for (int k = 0; k < n; ++k) v.push_back(stem + std::to_string(k) + ".png");
    return v;
}

// Every pixel of every channel, bit for bit (EXR headers hold a date, so not the file bytes).
void expectSamePixels(const std::string& a, const std::string& b) {
    const sdfmarch::LoadedImage x = sdfmarch::readImage(a), y = sdfmarch::readImage(b);
    ASSERT_EQ(x.channelNames, y.channelNames);
    ASSERT_EQ(x.width, y.width);
    ASSERT_EQ(x.height, y.height);
    ASSERT_EQ(x.pixels.size(), y.pixels.size());
    EXPECT_EQ(std::memcmp(x.pixels.data(), y.pixels.data(), x.pixels.size() * sizeof(float)), 0) << a << " vs " << b;
}

struct Mpi : Scratch {};

TEST_F(Mpi, AnimationFramesAreTheOneProcessBytesWith1And2And4Ranks) {
    const RunResult one = run(kAnim + " --out one_%d.png");
    ASSERT_EQ(one.code, 0) << one.err;
    for (int ranks : {1, 2, 4}) {
        const std::string stem = "np" + std::to_string(ranks) + "_";
        const RunResult r = run(kAnim + " --out " + stem + "%d.png", mpirun(ranks));
        ASSERT_EQ(r.code, 0) << r.out << r.err;
        for (int k = 0; k < 8; ++k)
            EXPECT_EQ(slurp(path(stem + std::to_string(k) + ".png")), slurp(path("one_" + std::to_string(k) + ".png")))
                << ranks << " ranks, frame " << k;
        // rank 0 prints one line per frame (frame, rank, time) and the summary with the ISA rank 0 picked
        for (int k = 0; k < 8; ++k)
            EXPECT_TRUE(std::regex_search(r.out, std::regex("\nframe " + std::to_string(k) + " rank [0-" +
                                                             std::to_string(ranks - 1) + "] [0-9.]+ s -> " + stem)))
                << r.out;
        const std::string n = std::to_string(ranks) + (ranks == 1 ? " rank" : " ranks");
        EXPECT_TRUE(std::regex_search(r.out, std::regex("frames 0:7: 8 rendered, 0 skipped, on " + n + " x 1 thread, [a-z0-9]+x[0-9]+" +
                                                        (ranks > 1 ? " on every rank \\(rank 0's\\)" : "") +
                                                        ": [0-9.]+ s, [0-9.]+ frames/s, speedup [0-9.]+ over one rank")))
            << r.out;
    }
}

TEST_F(Mpi, OneLargeFrameAssembledOnRank0IsTheOneProcessImageWith1And2And4Ranks) {
    const RunResult one = run(kLarge + " --out one.png --aov one.exr");
    ASSERT_EQ(one.code, 0) << one.err;
    for (int ranks : {1, 2, 4}) {
        const std::string n = std::to_string(ranks);
        const RunResult r = run(kLarge + " --out np" + n + ".png --aov np" + n + ".exr", mpirun(ranks));
        ASSERT_EQ(r.code, 0) << r.out << r.err;
        EXPECT_EQ(slurp(path("np" + n + ".png")), slurp(path("one.png"))) << ranks << " ranks";
        expectSamePixels(path("np" + n + ".exr"), path("one.exr"));
        EXPECT_NE(r.out.find("in 12 bands of 16 rows on " + n + (ranks == 1 ? " rank" : " ranks")), std::string::npos) << r.out;
        EXPECT_TRUE(std::regex_search(r.out, std::regex("gather [0-9.]+ s \\([0-9.]+ MB received in [0-9.]+ s, assembly")))
            << r.out;
    }
}

TEST_F(Mpi, ResumeUnder2RanksSkipsCompleteFramesAndRendersTheRest) {
    ASSERT_EQ(run(kAnim + " --out f_%d.png", mpirun(2)).code, 0);
    const std::string f1 = slurp(path("f_1.png")), f6 = slurp(path("f_6.png"));
    std::vector<FileId> ids;
    for (int k = 0; k < 8; ++k) ids.push_back(fileId(path("f_" + std::to_string(k) + ".png")));
    std::filesystem::remove(path("f_1.png"));
    std::filesystem::remove(path("f_6.png"));
    const RunResult r = run(kAnim + " --out f_%d.png", mpirun(2));
    ASSERT_EQ(r.code, 0) << r.err;
    for (int k : {0, 2, 3, 4, 5, 7}) {
        EXPECT_TRUE(fileId(path("f_" + std::to_string(k) + ".png")) == ids[std::size_t(k)]) << "frame " << k << " was rewritten";
        EXPECT_TRUE(std::regex_search(r.out, std::regex("frame " + std::to_string(k) + " rank [01] skipped"))) << r.out;
    }
    EXPECT_EQ(slurp(path("f_1.png")), f1);
    EXPECT_EQ(slurp(path("f_6.png")), f6);
    EXPECT_NE(r.out.find("2 rendered, 6 skipped"), std::string::npos) << r.out;
    expectOnly(dir, frameNames("f_", 8));
}

TEST_F(Mpi, ARankThatCannotWriteItsFrameStopsTheJobNamingRankAndFrame) {
    const RunResult r = run(kAnim + " --out f_%d.png", "SDFMARCH_TEST_FAIL='write:*:3' " + mpirun(2));
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(std::regex_search(
        r.err, std::regex("error: rank [01], frame 3: cannot write 'f_3.png': failure injected by SDFMARCH_TEST_FAIL")))
        << r.err;
    for (const std::string& f : filesIn(dir)) {
        EXPECT_TRUE(std::regex_match(f, std::regex("f_[0-7]\\.png"))) << "partial or temp file " << f;
        EXPECT_NE(f, "f_3.png");
    }
    // A real write failure: a directory where frame 4 goes.
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(path("f_4.png"));
    const RunResult d = run(kAnim + " --out f_%d.png", mpirun(2));
    EXPECT_NE(d.code, 0);
    EXPECT_TRUE(std::regex_search(d.err, std::regex("error: rank [01], frame 4: cannot write 'f_4.png'"))) << d.err;
    for (const std::string& f : filesIn(dir)) EXPECT_TRUE(std::regex_match(f, std::regex("f_[0-7]\\.png"))) << f;
    EXPECT_TRUE(std::filesystem::is_directory(path("f_4.png")));
}

TEST_F(Mpi, ARankThatCannotLoadTheSceneStopsTheJobBeforeAnyFrame) {
    const RunResult r = run(kAnim + " --out f_%d.png", "SDFMARCH_TEST_FAIL=load:2 " + mpirun(4));
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.err.find("error: rank 2: cannot load the scene: failure injected by SDFMARCH_TEST_FAIL"), std::string::npos)
        << r.err;
    expectOnly(dir, {});
}

TEST_F(Mpi, ARankThatDiesStopsTheJobNamingItsFrame) {
    const RunResult r = run(kAnim + " --out f_%d.png", "SDFMARCH_TEST_FAIL=die:1 " + mpirun(2));
    EXPECT_NE(r.code, 0);
    // rank 0's report of what was in flight, and mpirun's own line about rank 1
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.err, m, std::regex("unfinished, not written: rank 1 frame ([0-7])"))) << r.err;
    EXPECT_FALSE(std::filesystem::exists(path("f_" + m[1].str() + ".png")));
    EXPECT_NE(r.err.find("rank 1"), std::string::npos);
    for (const std::string& f : filesIn(dir)) EXPECT_TRUE(std::regex_match(f, std::regex("f_[0-7]\\.png"))) << f;
}

TEST_F(Mpi, ALargeFrameBandThatFailsOnARankWritesNoFile) {
    const RunResult r = run(kLarge + " --out big.png --aov big.exr", "SDFMARCH_TEST_FAIL='write:1:*' " + mpirun(2));
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(std::regex_search(r.err, std::regex("error: rank 1, band [0-9]+ \\(rows [0-9]+-[0-9]+\\): cannot send band")))
        << r.err;
    expectOnly(dir, {});
}

}  // namespace
