#include "settings_by_name.hpp"

namespace sdfmarch::detail {
namespace {
const SettingField* field(const std::string& name) {
    for (const SettingField& f : settingFields())
        if (name == f.name) return &f;
    return nullptr;
}
}  // namespace

bool isSettingName(const std::string& name) {
    for (const SettingName& n : sdfmarch::settingNames())
        if (n.name == name) return true;
    return false;
}

SettingKind settingKind(const std::string& name) {
    const SettingField* f = field(name);
    if (!f) return SettingKind::Word;
    return f->kind == SettingField::Vec3 ? SettingKind::Vec3 : SettingKind::Number;
}

std::string settingNames() {
    std::string s;
    for (const SettingName& n : sdfmarch::settingNames()) s += (s.empty() ? "" : ", ") + n.name;
    return s;
}

void applySettingText(RenderSettings& s, const std::string& name, const std::string& value) {
    applySetting(s, name, value);  // the command line's own parser and messages (settings.hpp)
}

}  // namespace sdfmarch::detail
