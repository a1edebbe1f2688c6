#pragma once
// Shared by test_frames.cpp (one process) and mpi/test_mpi.cpp (mpirun):
// running the CLI, a scratch directory per test, file identity for resume.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace frames_test {

namespace fs = std::filesystem;

struct RunResult {
    int code = -1;
    std::string out, err;
};

inline std::string slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

// Files in `dir` (names only, sorted), other than the run captures.
inline std::vector<std::string> filesIn(const std::string& dir) {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string n = e.path().filename().string();
        if (n.rfind(".run", 0) != 0) v.push_back(n);
    }
    std::sort(v.begin(), v.end());
    return v;
}

// Inode and modification time: a skipped frame keeps both.
struct FileId {
    ino_t inode = 0;
    long long mtimeNs = 0;
    bool operator==(const FileId& o) const { return inode == o.inode && mtimeNs == o.mtimeNs; }
};
inline FileId fileId(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return {};
    return {st.st_ino, (long long)st.st_mtim.tv_sec * 1000000000LL + st.st_mtim.tv_nsec};
}

struct Scratch : ::testing::Test {
    std::string dir;
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir = (fs::path(SDFMARCH_TEST_TMPDIR) / (std::string("frames_") + info->test_suite_name() + "_" + info->name()))
                  .string();
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    std::string path(const std::string& name) const { return dir + "/" + name; }

    // Runs `prefix 'cli' args` in the test directory (`prefix` may be an env
    // assignment or an mpirun command line).
    RunResult run(const std::string& args, const std::string& prefix = "") {
        static int counter = 0;
        const std::string base = dir + "/.run" + std::to_string(++counter);
        const std::string cmd = "cd '" + dir + "' && " + prefix + (prefix.empty() ? "" : " ") + "'" + SDFMARCH_CLI_PATH +
                                "' " + args + " >'" + base + ".out' 2>'" + base + ".err' </dev/null";
        const int status = std::system(cmd.c_str());
        RunResult r;
        r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        r.out = slurp(base + ".out");
        r.err = slurp(base + ".err");
        fs::remove(base + ".out");
        fs::remove(base + ".err");
        return r;
    }
};

// No temp or partial file: every name is one of `expected`.
inline void expectOnly(const std::string& dir, const std::vector<std::string>& expected) {
    EXPECT_EQ(filesIn(dir), expected);
}

}  // namespace frames_test
