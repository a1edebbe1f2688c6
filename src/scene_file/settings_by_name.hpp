#pragma once
// Render settings by their command-line names and texts ("max-steps" "128",
// "light-dir" "1,2,3", "stages" "all"): the scene loader's view of
// applySetting (settings.hpp), which gives the command line's checks and messages.
#include <string>

#include "sdfmarch/settings.hpp"

namespace sdfmarch::detail {

enum class SettingKind { Number, Vec3, Word };
bool isSettingName(const std::string& name);
SettingKind settingKind(const std::string& name);
std::string settingNames();  // every accepted name, comma separated
// Throws std::invalid_argument naming the setting and the allowed values.
void applySettingText(RenderSettings& s, const std::string& name, const std::string& value);

}  // namespace sdfmarch::detail
