#pragma once
// The sdfmarch subcommands: each registers its options on the root app and
// hands back what to run once the command line has been parsed.
#include <functional>
#include <vector>

#include <CLI/CLI.hpp>

namespace sdfmarch::cli {

// Exit codes of every command.
enum ExitCode : int {
    kExitOk = 0,
    kExitOverBudget = 1,  // compare: the backends differ by more than the budget; info: the asked-for ISA cannot run
    kExitError = 2,       // bad arguments, invalid settings, unwritable output, any library error
};

struct Command {
    CLI::App* app = nullptr;
    std::function<int()> run;  // may throw std::exception; main prints "error: <what>" and exits 2
};

std::vector<Command> addCommands(CLI::App& root);

}  // namespace sdfmarch::cli
