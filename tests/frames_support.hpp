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

#include "cli_support.hpp"

namespace frames_test {

namespace fs = std::filesystem;

using cli_test::RunResult;
using cli_test::slurp;
using cli_test::filesIn;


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
        return cli_test::runCaptured("cd '" + dir + "' && " + prefix + (prefix.empty() ? "" : " ") + "'" +
                                         SDFMARCH_CLI_PATH + "' " + args,
                                     base);
    }
};

// No temp or partial file: every name is one of `expected`.
inline void expectOnly(const std::string& dir, const std::vector<std::string>& expected) {
    EXPECT_EQ(filesIn(dir), expected);
}

}  // namespace frames_test
