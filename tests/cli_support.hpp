#pragma once
// Running the sdfmarch CLI from a test: what test_cli, test_failsafe,
// test_view and the frames tests (frames_support.hpp) share.
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace cli_test {

struct RunResult {
    int code = -1;  // the exit status; -1 if killed by a signal
    std::string out, err;
};

inline std::string slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

inline bool contains(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

// Runs the shell command `cmd` with stdin from /dev/null and stdout and stderr
// captured in `base`.out and `base`.err, which are read and removed.
inline RunResult runCaptured(const std::string& cmd, const std::string& base) {
    const int status = std::system((cmd + " >'" + base + ".out' 2>'" + base + ".err' </dev/null").c_str());
    RunResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(base + ".out");
    r.err = slurp(base + ".err");
    std::filesystem::remove(base + ".out");
    std::filesystem::remove(base + ".err");
    return r;
}

// Files in `dir` (names only, sorted), other than the run captures (.run*).
inline std::vector<std::string> filesIn(const std::string& dir) {
    std::vector<std::string> v;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        const std::string n = e.path().filename().string();
        if (n.rfind(".run", 0) != 0) v.push_back(n);
    }
    std::sort(v.begin(), v.end());
    return v;
}

}  // namespace cli_test
