#include "settings_by_name.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace sdfmarch::detail {
namespace {

const char* const kWords[] = {"view", "stages", "shadows", "normals", "march"};

const SettingField* field(const std::string& name) {
    for (const SettingField& f : settingFields())
        if (name == f.name) return &f;
    return nullptr;
}

bool inRange(double v, const SettingField& f) {
    if (!std::isfinite(v)) return false;
    if (f.loOpen ? !(v > f.lo) : !(v >= f.lo)) return false;
    if (f.hiOpen ? !(v < f.hi) : !(v <= f.hi)) return false;
    return true;
}

[[noreturn]] void bad(const std::string& name, const std::string& value, const std::string& allowed) {
    throw std::invalid_argument("invalid setting " + name + " = " + value + ": allowed " + allowed);
}

double parseNumber(const std::string& name, const std::string& text, const std::string& allowed) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) bad(name, text, allowed);
    return v;
}

}  // namespace

bool isSettingName(const std::string& name) {
    if (field(name)) return true;
    for (const char* w : kWords)
        if (name == w) return true;
    return false;
}

SettingKind settingKind(const std::string& name) {
    const SettingField* f = field(name);
    if (!f) return SettingKind::Word;
    return f->kind == SettingField::Vec3 ? SettingKind::Vec3 : SettingKind::Number;
}

std::string settingNames() {
    std::string s;
    for (const char* w : kWords) s += (s.empty() ? "" : ", ") + std::string(w);
    for (const SettingField& f : settingFields()) s += std::string(", ") + f.name;
    return s;
}

void applySettingText(RenderSettings& s, const std::string& name, const std::string& value) {
    if (const SettingField* f = field(name)) {
        const std::string allowed = f->rangeText();
        if (f->kind == SettingField::Int) {
            const double v = parseNumber(name, value, allowed);
            if (std::floor(v) != v || !inRange(v, *f)) bad(name, value, allowed);
            s.*(f->intField) = int(v);
        } else if (f->kind == SettingField::Float) {
            const double v = parseNumber(name, value, allowed);
            if (!inRange(v, *f) || !std::isfinite(float(v))) bad(name, value, allowed);
            s.*(f->floatField) = float(v);
        } else {
            float c[3];
            std::size_t pos = 0;
            for (int k = 0; k < 3; ++k) {
                const std::size_t end = value.find(',', pos);
                if ((k < 2) != (end != std::string::npos)) bad(name, value, "three comma-separated numbers x,y,z, " + allowed);
                const std::string part = value.substr(pos, k < 2 ? end - pos : std::string::npos);
                const double v = parseNumber(name, part, "three comma-separated numbers x,y,z, " + allowed);
                if (!inRange(v, *f) || !std::isfinite(float(v))) bad(name, value, allowed);
                c[k] = float(v);
                pos = end + 1;
            }
            s.*(f->vecField) = Float3{c[0], c[1], c[2]};
        }
        return;
    }
    if (name == "view") {
        if (!parseView(value, s.view)) bad(name, value, "beauty, normals, steps or depth");
    } else if (name == "stages") {
        const ShadowMode keep = s.stages.shadows == ShadowMode::Off ? ShadowMode::Soft : s.stages.shadows;
        s.stages = parseStages(value, keep);
    } else if (name == "shadows") {
        ShadowMode m;
        if (!parseShadowMode(value, m)) bad(name, value, "soft, hard or off");
        if (m == ShadowMode::Off) s.stages.shadows = ShadowMode::Off;
        else if (s.stages.shadows != ShadowMode::Off) s.stages.shadows = m;
    } else if (name == "normals") {
        if (!parseNormalMethod(value, s.normals)) bad(name, value, "tetra or central");
    } else if (name == "march") {
        if (!parseMarchMode(value, s.march)) bad(name, value, "plain or relaxed");
    } else {
        throw std::invalid_argument("unknown setting '" + name + "'");
    }
}

}  // namespace sdfmarch::detail
