#pragma once
#include <string>

#include "scene_file/program.hpp"

namespace sdfmarch::detail {
// Parses and checks a scene file into g (nodes, materials, camera, settings);
// throws SceneError. The tape is compiled separately (compileTape).
void loadProgram(const std::string& text, const std::string& source, SceneProgram& g);
}  // namespace sdfmarch::detail
