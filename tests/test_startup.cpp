// The CLI opens the image library (and OpenImageIO's some 260 shared
// libraries) only when a file is written: --help, info, scenes and compare
// never load it, render does. Checked with the dynamic loader's own log
// (LD_DEBUG=libs), not with time.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

struct Loaded {
    int code = -1;
    std::string log;
};
Loaded loaderLog(const std::string& args) {
    const std::string logFile = std::string(SDFMARCH_TEST_TMPDIR) + "/startup_" + std::to_string(::getpid()) + ".log";
    const std::string cmd = "LD_DEBUG=libs '" + std::string(SDFMARCH_CLI_PATH) + "' " + args + " >/dev/null 2>'" +
                            logFile + "' </dev/null";
    const int status = std::system(cmd.c_str());
    std::ifstream f(logFile);
    std::ostringstream s;
    s << f.rdbuf();
    fs::remove(logFile);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, s.str()};
}
bool loads(const std::string& log, const std::string& lib) { return log.find("calling init: ") != std::string::npos &&
                                                                      log.find(lib) != std::string::npos; }

}  // namespace

TEST(Startup, CommandsWithoutFilesDoNotLoadOpenImageIO) {
    for (const char* args : {"--help", "render --help", "info", "scenes", "compare --width 16 --height 9 --threads 1"}) {
        const Loaded r = loaderLog(args);
        EXPECT_EQ(r.code, 0) << args;
        ASSERT_TRUE(loads(r.log, "libsdfmarch.so")) << args << ": no loader log? " << r.log.substr(0, 400);
        EXPECT_FALSE(loads(r.log, "libOpenImageIO")) << args << " loaded OpenImageIO";
        EXPECT_FALSE(loads(r.log, "libsdfmarch_image")) << args << " loaded the image library";
    }
}

TEST(Startup, WritingAFileLoadsTheImageLibrary) {
    const std::string out = std::string(SDFMARCH_TEST_TMPDIR) + "/startup_" + std::to_string(::getpid()) + ".png";
    const Loaded r = loaderLog("render --width 16 --height 9 --threads 1 --out '" + out + "'");
    EXPECT_EQ(r.code, 0);
    EXPECT_TRUE(loads(r.log, SDFMARCH_IMAGE_SONAME));
    EXPECT_TRUE(loads(r.log, "libOpenImageIO"));
    EXPECT_TRUE(fs::exists(out));
    fs::remove(out);
}
