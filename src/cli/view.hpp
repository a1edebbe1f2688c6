#pragma once
// `sdfmarch view`, the interactive viewer (src/cli/view.cpp, src/viewer/).
#include "commands.hpp"

namespace sdfmarch::cli {

Command addView(CLI::App& root);

}  // namespace sdfmarch::cli
