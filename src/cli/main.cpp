// sdfmarch: command line front end of the library (see `sdfmarch --help`).
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"

namespace {
// A command's output that did not reach stdout (a full disk, /dev/full, a
// closed descriptor) is a failed command, whatever the command returned. The
// system's reason is known only when the last flush is the one that failed.
int stdoutWritten(int code) {
    std::cout.flush();
    errno = 0;
    const bool flushed = std::fflush(stdout) == 0;
    const int e = errno;
    if (flushed && !std::ferror(stdout) && std::cout.good()) return code;
    std::cerr << "error: cannot write the output to stdout" << (e ? std::string(": ") + std::strerror(e) : std::string())
              << std::endl;
    return sdfmarch::cli::kExitError;
}
}  // namespace

int main(int argc, char** argv) {
    namespace cli = sdfmarch::cli;
    CLI::App app{"sdfmarch: render signed-distance-field scenes on the CPU (scalar oracle and SIMD packet backends)."};
    app.set_version_flag("--version", "sdfmarch 0.1.0");
    app.require_subcommand(1);
    std::vector<cli::Command> commands = cli::addCommands(app);
    // CLI11 would only say "A subcommand is required" for a misspelt command; name it instead.
    if (argc > 1 && argv[1][0] != '-') {
        std::string names;
        bool known = false;
        for (const cli::Command& c : commands) {
            known = known || c.app->get_name() == argv[1];
            names += (names.empty() ? "" : ", ") + c.app->get_name();
        }
        if (!known) {
            std::cerr << "error: unknown command '" << argv[1] << "': expected one of " << names
                      << " (see sdfmarch --help)" << std::endl;
            return cli::kExitError;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // Help and version exit 0; every usage error exits 2 like any other bad input.
        return app.exit(e) == 0 ? cli::kExitOk : cli::kExitError;
    }
    for (const cli::Command& c : commands) {
        if (!c.app->parsed()) continue;
        try {
            return stdoutWritten(c.run());
        } catch (const std::bad_alloc&) {
            std::cout.flush();
            std::cerr << "error: out of memory (a buffer could not be allocated; try a smaller image or fewer outputs)"
                      << std::endl;
            return cli::kExitError;
        } catch (const std::exception& e) {
            std::cout.flush();
            std::cerr << "error: " << e.what() << std::endl;
            return cli::kExitError;
        }
    }
    return cli::kExitError;  // unreachable: require_subcommand(1)
}
