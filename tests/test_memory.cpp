// A render too large for the machine is refused before any work, with what
// it needs and what there is; an 8-bit output allocates no float colour.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sdfmarch/image.hpp"
#include "sdfmarch/memory.hpp"

using namespace sdfmarch;
namespace fs = std::filesystem;

namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;  // their shadow memory cannot live under ulimit -v
#else
constexpr bool kSanitized = false;
#endif

bool contains(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

struct RunResult {
    int code = -1;
    std::string err;
    double seconds = 0;
};
RunResult cli(const std::string& args, const std::string& prefix = "true") {
    const std::string errFile = std::string(SDFMARCH_TEST_TMPDIR) + "/memory_" + std::to_string(::getpid()) + ".err";
    const std::string cmd = "bash -c \"" + prefix + "; exec '" + SDFMARCH_CLI_PATH + "' " + args + "\" >/dev/null 2>'" +
                            errFile + "' </dev/null";
    const auto t0 = std::chrono::steady_clock::now();
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::ifstream f(errFile);
    std::ostringstream s;
    s << f.rdbuf();
    fs::remove(errFile);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = s.str();
    return r;
}

}  // namespace

TEST(Memory, EstimatesCountEveryBuffer) {
    const uint64_t n = 16384ull * 16384ull;
    EXPECT_EQ(framebufferBytes(16384, 16384, false, false, 1, false), 4 * n);  // 8-bit only: no float colour
    EXPECT_EQ(framebufferBytes(16384, 16384, false, false, 1, true), 16 * n);
    EXPECT_EQ(framebufferBytes(16384, 16384, true, false, 1, false), 76 * n);  // AOVs include float colour
    EXPECT_EQ(framebufferBytes(4, 2, false, true, 3, false), 4 * 8 + 8 * 9 * sizeof(SampleRecord));
    EXPECT_EQ(imageStagingBytes(16384, 16384, false, true), 75 * n);  // PNG RGB copy + 18 AOV floats
    EXPECT_EQ(imageStagingBytes(16384, 16384, true, false), 0u);
    // the figure the issue quotes: about 37 GiB for 16384x16384 with --aov
    EXPECT_NEAR(double(framebufferBytes(16384, 16384, true, false, 1, true) + imageStagingBytes(16384, 16384, false, true)) /
                    double(1ull << 30),
                37.75, 0.01);
    EXPECT_EQ(bytesText(40532000000ull), "40.5 GB");
    EXPECT_EQ(bytesText(812000000ull), "812 MB");
    EXPECT_GT(availableMemoryBytes(), 0u);
}

TEST(Memory, FramebufferWithoutFloatColourHasNone) {
    Framebuffer fb(64, 32, false, false, 1, false);
    EXPECT_TRUE(fb.rgb.empty());
    EXPECT_EQ(fb.rgba8.size(), 64u * 32u * 4u);
    EXPECT_EQ(fb.target().rgb, nullptr);
    EXPECT_EQ(Framebuffer(64, 32).rgb.size(), 64u * 32u * 3u);
    EXPECT_EQ(Framebuffer(64, 32, true, false, 1, false).rgb.size(), 64u * 32u * 3u);  // the AOV file carries colour
}

// Before: 16384x16384 --aov rendered for minutes, then died of a bare std::bad_alloc.
TEST(Memory, HugeAovRenderIsRefusedBeforeRendering) {
    const uint64_t need = framebufferBytes(16384, 16384, true, false, 1, true) + imageStagingBytes(16384, 16384, false, true);
    if (availableMemoryBytes() >= need) GTEST_SKIP() << "this machine has " << bytesText(availableMemoryBytes());
    const std::string out = std::string(SDFMARCH_TEST_TMPDIR) + "/memory_huge.png";
    const RunResult r = cli("render --width 16384 --height 16384 --aov '" + out + ".exr' --out '" + out + "'");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(contains(r.err, "error: not enough memory: a 16384x16384 render with --aov needs about 40.5 GB "
                                "(framebuffer 20.4 GB, file encoding 20.1 GB), but "))
        << r.err;
    EXPECT_FALSE(fs::exists(out));
    std::printf("refused in %.2f s (a render would take minutes)\n", r.seconds);
}

// The same refusal under an address-space limit, whatever the machine has;
// and the 8-bit render's estimate counts no float colour (4 bytes a pixel).
TEST(Memory, AddressSpaceLimitIsRespected) {
    if (kSanitized) GTEST_SKIP() << "sanitizer shadow memory does not fit under ulimit -v";
    const std::string out = std::string(SDFMARCH_TEST_TMPDIR) + "/memory_limited.png";
    const RunResult r = cli("render --width 16384 --height 16384 --out '" + out + "'", "ulimit -v 1000000");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(contains(r.err, "error: not enough memory: a 16384x16384 render needs about 1.9 GB (framebuffer 1.1 GB, "
                                "file encoding 805 MB), but 1.0 GB are available"))
        << r.err;
    EXPECT_FALSE(fs::exists(out));
}
