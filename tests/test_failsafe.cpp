// Output that is whole or not at all, tried as a hostile user would: a full
// file system, a file-size limit, a planted symlink at a guessable temp name,
// a signal during the write, an AOV file that fails after a good --out; and
// the error texts of those failures (the system's reason, not an empty one).
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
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
#include "../src/image/image_api.hpp"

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

// Starts `sdfmarch <args>` with SIGTERM, SIGINT and SIGHUP at their defaults
// (SIGHUP ignored when `ignoreHup`, as nohup leaves it) and `env` set, waits
// until a file beside the ones `dir` held at the start appears (the temp file),
// sends `sig` and returns the wait status; -1 when no temp file was seen.
int signalDuringTheWrite(const std::string& dir, const std::vector<std::string>& args, int sig, bool ignoreHup = false,
                         const std::vector<std::string>& env = {}) {
    std::vector<std::string> before;
    for (const auto& e : fs::directory_iterator(dir)) before.push_back(e.path().filename().string());
    const pid_t pid = ::fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        const int devnull = ::open("/dev/null", O_WRONLY);
        ::dup2(devnull, 1);
        ::dup2(devnull, 2);
        // Each signal's disposition as the run needs it, not as inherited: under
        // nohup (or a CI job started so) SIGHUP arrives ignored, and the CLI
        // rightly keeps it so.
        for (int s : {SIGTERM, SIGINT, SIGHUP}) ::signal(s, SIG_DFL);
        if (ignoreHup) ::signal(SIGHUP, SIG_IGN);
        for (const std::string& e : env) ::putenv(const_cast<char*>(e.c_str()));
        std::vector<char*> argv{const_cast<char*>("sdfmarch")};
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execv(SDFMARCH_CLI_PATH, argv.data());
        ::_exit(127);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    int status = 0;
    while (std::chrono::steady_clock::now() < deadline) {
        if (::waitpid(pid, &status, WNOHANG) == pid) return -1;
        for (const auto& e : fs::directory_iterator(dir)) {
            const std::string n = e.path().filename().string();
            if (std::find(before.begin(), before.end(), n) != before.end()) continue;
            ::kill(pid, sig);
            ::waitpid(pid, &status, 0);
            return status;
        }
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    return -1;
}

// cheap pixels, a large file: most of the time goes to encoding
const std::vector<std::string> kLargeCheap = {"render", "--width", "4096", "--height", "4096", "--view", "depth"};

std::vector<std::string> with(std::vector<std::string> v, const std::vector<std::string>& more) {
    v.insert(v.end(), more.begin(), more.end());
    return v;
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
        const int status = signalDuringTheWrite(dir, with(kLargeCheap, {"--out", out}), sig, ignored);
        ASSERT_NE(status, -1) << "the render ended before its temp file was seen";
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

// --frames and a single frame of an MPI job install a stop report on those
// signals (a one-shot handler): the temp file goes all the same. Before, the
// writer stepped aside for any handler and the temp file stayed.
TEST_F(Failsafe, SignalDuringAFramesOrMpiWriteRemovesTheTempFile) {
    for (int run = 0; run < 4; ++run) {
        const int sig = run == 1 ? SIGINT : run == 2 ? SIGHUP : SIGTERM;
        const bool frames = run % 2 == 0;
        const std::string out = path(frames ? "f_%d.png" : "one.png");
        const std::vector<std::string> args =
            frames ? with(kLargeCheap, {"--frames", "0:0", "--out", out}) : with(kLargeCheap, {"--out", out});
        const int status = signalDuringTheWrite(dir, args, sig, false,
                                                frames ? std::vector<std::string>{} : std::vector<std::string>{"SDFMARCH_MPI=1"});
        ASSERT_NE(status, -1) << "run " << run << ": the render ended before its temp file was seen";
        EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "status " << status;
        EXPECT_EQ(files(), std::vector<std::string>{}) << "run " << run << ", signal " << sig << ": a temp file is left";
    }
}

// A resume removes the temp files a killed run left for the frames it does,
// and nothing else: not another name's, not a name that only looks alike.
TEST_F(Failsafe, ResumeRemovesStaleTempFilesOfItsFrames) {
    for (const char* n : {"f_0.png.sdfmarch-tmp-aB3xYz", "f_1.png.sdfmarch-tmp-000000", "f_0.png.sdfmarch-tmp-abc",
                          "g_0.png.sdfmarch-tmp-aB3xYz", "f_0.png.sdfmarch-tmp-aB3xY!"})
        spit(path(n), "stale");
    const RunResult r = run("render --width 32 --height 24 --threads 1 --frames 0:1 --out '" + path("f_%d.png") + "'");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(files(), (std::vector<std::string>{"f_0.png", "f_0.png.sdfmarch-tmp-aB3xY!", "f_0.png.sdfmarch-tmp-abc",
                                                 "f_1.png", "g_0.png.sdfmarch-tmp-aB3xYz"}));
    // a resume that skips every frame cleans up too; not a frame outside the range
    spit(path("f_1.png.sdfmarch-tmp-QQQQQQ"), "stale");
    spit(path("f_2.png.sdfmarch-tmp-QQQQQQ"), "stale");
    const RunResult again = run("render --width 32 --height 24 --threads 1 --frames 0:1 --out '" + path("f_%d.png") + "'");
    EXPECT_EQ(again.code, 0) << again.err;
    EXPECT_TRUE(contains(again.out, "0 rendered, 2 skipped")) << again.out;
    EXPECT_FALSE(fs::exists(path("f_1.png.sdfmarch-tmp-QQQQQQ")));
    EXPECT_TRUE(fs::exists(path("f_2.png.sdfmarch-tmp-QQQQQQ")));
    // names too long to keep whole in a temp name (their temp names hold a hash), in a directory,
    // with --aov, zero-padded
    fs::create_directories(path("sub"));
    const std::string stem(236, 'x');
    const std::string longTemp = path("sub/" + sdfmarch::detail::tempPrefix(stem + "_0003.png") + "r4Nd0m");
    const std::string aovTemp = path("sub/a_0003.exr.sdfmarch-tmp-r4Nd0m");
    spit(longTemp, "stale");
    spit(aovTemp, "stale");
    const RunResult longRun = run("render --width 16 --height 12 --threads 1 --frames 3:3 --out '" + path("sub/" + stem) +
                                  "_%04d.png' --aov '" + path("sub/a_%04d.exr") + "'");
    EXPECT_EQ(longRun.code, 0) << longRun.err;
    EXPECT_EQ(files(path("sub")), (std::vector<std::string>{"a_0003.exr", stem + "_0003.png"}));
}

// A file-size limit with SIGXFSZ at its default: the signal would kill the
// process (rc 153) and leave the temp file. Before: exactly that.
TEST_F(Failsafe, FileSizeLimitWithTheDefaultSignalIsAnError) {
    for (const char* ext : {"png", "exr"}) {
        const std::string out = path(std::string("limited.") + ext);
        spit(out, kOld);
        const RunResult r = run("render --width 320 --height 180 --threads 1 --out '" + out + "'",
                                "trap - XFSZ; ulimit -f 8");
        EXPECT_EQ(r.code, 2) << ext << ": " << r.err;
        EXPECT_TRUE(contains(r.err, "error: cannot write '" + out + "': write failed: File too large")) << ext << ": " << r.err;
        EXPECT_TRUE(slurp(out) == kOld) << ext;
        EXPECT_EQ(files(), std::vector<std::string>{std::string("limited.") + ext}) << ext << ": a temp file is left";
        fs::remove(out);
    }
    // and the library leaves SIGXFSZ as it found it
    struct sigaction now;
    ::sigaction(SIGXFSZ, nullptr, &now);
    Framebuffer fb(4, 3);
    writeImage(path("x.png"), fb);
    struct sigaction after;
    ::sigaction(SIGXFSZ, nullptr, &after);
    EXPECT_EQ(now.sa_handler, after.sa_handler);
}

// A symlink in place of --out is replaced by a regular file with the mode a
// new file gets: the target's setuid or execute bits (a link to a setuid
// program) and /dev/full's 0666 are not copied. A replaced regular file keeps
// its read and write bits, never its execute bits. Before: -rwsr-xr-x.
TEST_F(Failsafe, ModeIsNeverCopiedFromALinkTargetNorExecutable) {
    Framebuffer fb(4, 3);
    const mode_t old = ::umask(022);
    const std::string prog = path("prog");
    spit(prog, "#!/bin/sh\n");
    ASSERT_EQ(::chmod(prog.c_str(), 04755), 0);
    for (const std::string& target : {prog, std::string("/dev/full")}) {
        const std::string out = path("x.png");
        fs::remove(out);
        fs::create_symlink(target, out);
        writeImage(out, fb);
        EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(out))) << target;
        struct stat st;
        ASSERT_EQ(::stat(out.c_str(), &st), 0);
        EXPECT_EQ(st.st_mode & 07777, 0644u) << target << ": mode " << std::oct << (st.st_mode & 07777);
        EXPECT_EQ(readImage(out).width, 4);
    }
    struct stat progSt;
    ASSERT_EQ(::stat(prog.c_str(), &progSt), 0);
    EXPECT_EQ(progSt.st_mode & 07777, 04755u) << "the link's target changed";
    const std::string exec = path("exec.png");
    spit(exec, kOld);
    ASSERT_EQ(::chmod(exec.c_str(), 06775), 0);
    writeImage(exec, fb);
    struct stat st;
    ASSERT_EQ(::stat(exec.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 07777, 0664u) << std::oct << (st.st_mode & 07777);
    ::umask(old);
}

// A file name of 236 to 255 bytes is legal: the temp name is shortened to fit.
// One longer than 255 is refused before anything is rendered. Before: the
// first failed after the render (the temp name was 20 bytes longer), the
// second too.
TEST_F(Failsafe, LongFileNamesWriteOrAreRefusedUpFront) {
    Framebuffer fb(4, 3);
    for (std::size_t len : {235, 236, 250, 255}) {
        const std::string name = std::string(len - 4, 'n') + ".png";
        ASSERT_EQ(name.size(), len);
        writeImage(path(name), fb);
        EXPECT_EQ(readImage(path(name)).width, 4) << len;
        EXPECT_EQ(files(), std::vector<std::string>{name}) << len;
        fs::remove(path(name));
    }
    const std::string ok = path(std::string(246, 'c') + ".png");
    const RunResult r = run("render --width 16 --height 12 --threads 1 --out '" + ok + "'");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(readImage(ok).width, 16);
    fs::remove(ok);
    const std::string tooLong = path(std::string(252, 'l') + ".png");
    // a render that would take minutes: refused at once, naming the limit
    const auto t0 = std::chrono::steady_clock::now();
    const RunResult bad = run("render --width 8192 --height 8192 --aa 4 --threads 1 --out '" + tooLong + "'");
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
    EXPECT_EQ(bad.code, 2) << bad.err;
    EXPECT_TRUE(contains(bad.err, "the file name is 256 bytes, more than the 255 the file system allows")) << bad.err;
    EXPECT_EQ(files(), std::vector<std::string>{});
    // two long names alike in their first bytes get temp names of their own
    const std::string a = std::string(240, 's') + "_a.png", b = std::string(240, 's') + "_b.png";
    EXPECT_NE(sdfmarch::detail::tempPrefix(a), sdfmarch::detail::tempPrefix(b));
    EXPECT_LE(sdfmarch::detail::tempPrefix(a).size() + 6, 255u);
    EXPECT_TRUE(sdfmarch::detail::isTempOf(sdfmarch::detail::tempPrefix(a) + "Xy09Zq", a));
    EXPECT_FALSE(sdfmarch::detail::isTempOf(sdfmarch::detail::tempPrefix(a) + "Xy09Zq", b));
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
