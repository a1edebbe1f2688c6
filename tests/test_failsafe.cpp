// Output that is whole or not at all, tried as a hostile user would: a full
// file system, a file-size limit, a planted symlink at a guessable temp name,
// a signal during the write, an AOV file that fails after a good --out; and
// the error texts of those failures (the system's reason, not an empty one).
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.hpp"
#include "sdfmarch/image.hpp"

namespace fs = std::filesystem;
using namespace sdfmarch;

namespace {

using cli_test::contains;
using cli_test::RunResult;
using cli_test::slurp;
void spit(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

struct Failsafe : ::testing::Test {
    std::string dir;
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir = (fs::path(SDFMARCH_TEST_TMPDIR) / (std::string("failsafe_") + info->name())).string();
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    std::string path(const std::string& name) const { return dir + "/" + name; }

    // Runs `bash -c '<prefix>; exec sdfmarch <args>'`, capturing outside `dir`'s listing.
    RunResult run(const std::string& args, const std::string& prefix = "true", const std::string& where = "") {
        const std::string base = (where.empty() ? dir : where) + "/../.failsafe_run_" + std::to_string(::getpid());
        const std::string script = prefix + "; exec '" + SDFMARCH_CLI_PATH + "' " + args;
        std::string quoted;
        for (char c : script) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
        return cli_test::runCaptured("bash -c '" + quoted + "'", base);
    }

    std::vector<std::string> files(const std::string& d = "") const {
        std::vector<std::string> v;
        for (const auto& e : fs::directory_iterator(d.empty() ? dir : d)) v.push_back(e.path().filename().string());
        std::sort(v.begin(), v.end());
        return v;
    }
};

const std::string kOld = "the old image, which a failed write must leave as it was\n";

// RLIMIT_FSIZE makes write(2) fail with EFBIG part way (SIGXFSZ ignored, as
// bash's trap leaves it across exec): the same short write a full disk gives.
// Before: PNG/BMP/TGA were truncated, exit 0, the old file replaced.
TEST_F(Failsafe, FileSizeLimitFailsTheWriteAndKeepsTheOldFile) {
    for (const char* ext : {"png", "bmp", "tga", "exr", "tif"}) {
        const std::string out = path(std::string("limited.") + ext);
        spit(out, kOld);
        const RunResult r =
            run("render --width 320 --height 180 --threads 1 --out '" + out + "'", "trap '' XFSZ; ulimit -f 8");
        EXPECT_EQ(r.code, 2) << ext << ": " << r.err;
        EXPECT_TRUE(contains(r.err, "error: cannot write '" + out + "': write failed: File too large")) << ext << ": " << r.err;
        EXPECT_TRUE(slurp(out) == kOld) << ext << ": the old file was replaced";
        EXPECT_EQ(files(), std::vector<std::string>{std::string("limited.") + ext}) << ext << ": a temp file is left";
        fs::remove(out);
    }
}

// A real full file system where the test may mount one (root with
// CAP_SYS_ADMIN); skipped elsewhere (the size limit above covers the path).
TEST_F(Failsafe, FullFileSystemFailsTheWriteAndKeepsTheOldFile) {
    const std::string mnt = path("tiny");
    fs::create_directories(mnt);
    if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=16k") != 0)
        GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno) << ")";
    struct Unmount {
        std::string p;
        ~Unmount() { ::umount(p.c_str()); }
    } unmount{mnt};
    for (const char* ext : {"png", "bmp", "tga"}) {
        const std::string out = mnt + "/full." + ext;
        spit(out, kOld);
        const RunResult r = run("render --width 320 --height 180 --threads 1 --out '" + out + "'", "true", mnt);
        EXPECT_EQ(r.code, 2) << ext << ": " << r.err;
        EXPECT_TRUE(contains(r.err, "No space left on device")) << ext << ": " << r.err;
        EXPECT_TRUE(slurp(out) == kOld) << ext << ": the old file was replaced";
        EXPECT_EQ(files(mnt), std::vector<std::string>{std::string("full.") + ext}) << ext << ": a temp file is left";
        fs::remove(out);
    }
}

// --aov: the AOV file (250 KB) fails under a limit the PNG (10 KB) fits in;
// neither old file may change. Before: --out was already renamed.
TEST_F(Failsafe, FailingAovLeavesBothOldFiles) {
    const std::string out = path("pair.png"), aov = path("pair.exr");
    spit(out, kOld);
    spit(aov, kOld + "aov");
    const RunResult r = run("render --width 160 --height 90 --threads 1 --out '" + out + "' --aov '" + aov + "'",
                            "trap '' XFSZ; ulimit -f 64");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(contains(r.err, "error: cannot write '" + aov + "': write failed: File too large")) << r.err;
    EXPECT_TRUE(slurp(out) == kOld) << "--out was replaced though --aov failed";
    EXPECT_TRUE(slurp(aov) == kOld + "aov");
    EXPECT_EQ(files(), (std::vector<std::string>{"pair.exr", "pair.png"}));
    // and with room for both, both are replaced
    const RunResult ok = run("render --width 160 --height 90 --threads 1 --out '" + out + "' --aov '" + aov + "'");
    EXPECT_EQ(ok.code, 0) << ok.err;
    EXPECT_EQ(readImage(out).width, 160);
    EXPECT_EQ(readImage(aov).channels, 18);
    EXPECT_EQ(files(), (std::vector<std::string>{"pair.exr", "pair.png"}));
}

// The old temp name was `<out>.tmp-<pid>`, opened through symlinks: a link
// planted there made the write land in the link's target.
TEST_F(Failsafe, PlantedSymlinkAtTheOldTempNameIsNotFollowed) {
    const std::string out = path("linked.png"), victim = path("victim.txt");
    spit(victim, kOld);
    fs::create_symlink(victim, out + ".tmp-" + std::to_string(::getpid()));
    Framebuffer fb(8, 6);
    for (std::size_t i = 0; i < fb.rgba8.size(); ++i) fb.rgba8[i] = uint8_t(i * 3);
    writeImage(out, fb);
    EXPECT_TRUE(slurp(victim) == kOld) << "the write went through the planted link";
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(out)));
    EXPECT_EQ(readImage(out).width, 8);
}

// SIGTERM while the image is being written: the temp file goes, the old file stays.
TEST_F(Failsafe, SignalDuringTheWriteRemovesTheTempFile) {
    // the last run ignores SIGHUP (as nohup does): it stays ignored and the write completes
    for (int run = 0; run < 4; ++run) {
        const int sig = run == 0 ? SIGTERM : run == 1 ? SIGINT : SIGHUP;
        const bool ignored = run == 3;
        const std::string out = path("signalled.png");
        spit(out, kOld);
        ASSERT_EQ(files(), std::vector<std::string>{"signalled.png"}) << "left over from the run before";
        const pid_t pid = ::fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            const int devnull = ::open("/dev/null", O_WRONLY);
            ::dup2(devnull, 1);
            ::dup2(devnull, 2);
            // Each signal's disposition as the run needs it, not as inherited: under
            // nohup (or a CI job started so) SIGHUP arrives ignored, and the CLI
            // rightly keeps it so.
            for (int s : {SIGTERM, SIGINT, SIGHUP}) ::signal(s, SIG_DFL);
            if (ignored) ::signal(SIGHUP, SIG_IGN);
            // cheap pixels, a large file: most of the time goes to encoding
            ::execl(SDFMARCH_CLI_PATH, "sdfmarch", "render", "--width", "4096", "--height", "4096", "--view", "depth",
                    "--out", out.c_str(), static_cast<char*>(nullptr));
            ::_exit(127);
        }
        bool sawTemp = false;
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
        int status = 0;
        while (std::chrono::steady_clock::now() < deadline) {
            if (::waitpid(pid, &status, WNOHANG) == pid) break;
            if (files().size() > 1) {
                sawTemp = true;
                ::kill(pid, sig);
                ::waitpid(pid, &status, 0);
                break;
            }
            std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
        ASSERT_TRUE(sawTemp) << "the render ended before its temp file was seen";
        if (ignored) {
            EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
            EXPECT_EQ(files(), std::vector<std::string>{"signalled.png"});
            EXPECT_EQ(readImage(out).width, 4096);
            continue;
        }
        EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "status " << status;
        EXPECT_EQ(files(), std::vector<std::string>{"signalled.png"}) << "signal " << sig << ": a temp file is left";
        EXPECT_TRUE(slurp(out) == kOld) << "signal " << sig << ": the old file was replaced";
    }
}

template <class F>
std::string messageOf(F&& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "(no exception)";
}

// The reason of a failure is the system's, not empty.
TEST_F(Failsafe, FailuresSayTheSystemsReason) {
    Framebuffer fb(4, 3);
    const std::string missing = path("no_such_dir/x.png");
    EXPECT_TRUE(contains(messageOf([&] { writeImage(missing, fb); }), "No such file or directory"))
        << messageOf([&] { writeImage(missing, fb); });
    const std::string isDir = path("a_dir.png");
    fs::create_directories(isDir + "/inside");
    const std::string m = messageOf([&] { writeImage(isDir, fb); });
    EXPECT_TRUE(contains(m, "cannot write '" + isDir + "': rename of the finished temp file")) << m;
    EXPECT_TRUE(contains(m, "Is a directory") || contains(m, "Directory not empty")) << m;
    EXPECT_EQ(files(), (std::vector<std::string>{"a_dir.png"}));
    const std::string r = messageOf([&] { readImage(path("absent.png")); });
    EXPECT_TRUE(contains(r, "cannot read '" + path("absent.png") + "': ")) << r;
    EXPECT_FALSE(r.size() <= std::string("cannot read '" + path("absent.png") + "': ").size()) << r;
    // a float format from a framebuffer without float colour
    Framebuffer bytesOnly(4, 3, false, false, 1, false);
    EXPECT_TRUE(bytesOnly.rgb.empty());
    EXPECT_TRUE(contains(messageOf([&] { writeImage(path("f.exr"), bytesOnly); }), "holds float colour, but the framebuffer has none"));
    writeImage(path("f.png"), bytesOnly);
    EXPECT_EQ(readImage(path("f.png")).width, 4);
}

// New files get the usual permissions (mkstemp makes 0600); a replaced file keeps its own.
TEST_F(Failsafe, PermissionsAreThoseOfANewOrTheReplacedFile) {
    Framebuffer fb(4, 3);
    const mode_t old = ::umask(022);
    writeImage(path("new.png"), fb);
    ::umask(old);
    EXPECT_EQ(fs::status(path("new.png")).permissions() & fs::perms::all,
              fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read);
    spit(path("kept.png"), kOld);
    fs::permissions(path("kept.png"), fs::perms::owner_read | fs::perms::owner_write);
    writeImage(path("kept.png"), fb);
    EXPECT_EQ(fs::status(path("kept.png")).permissions() & fs::perms::all,
              fs::perms::owner_read | fs::perms::owner_write);
}

}  // namespace
