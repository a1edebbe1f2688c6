#pragma once
// Settings by name for the Python module. The library's applySetting /
// enumSettings (settings.hpp) when this build has them; until then the same
// rules from settingFields() and the parse* functions, with validate()'s words.
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <stdexcept>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "sdfmarch/settings.hpp"

namespace sdfpy {
using namespace sdfmarch;

#ifdef SDFMARCH_PY_HAVE_APPLY_SETTING
inline std::vector<std::string> enumNames() {
    std::vector<std::string> v;
    for (const EnumSetting& e : enumSettings()) v.push_back(e.name);
    return v;
}
inline void setSetting(RenderSettings& s, const std::string& name, const std::string& value) {
    applySetting(s, name, value);
}
inline std::string enumText(const RenderSettings& s, const std::string& name) { return settingText(s, name); }
inline Float3 parseFloat3Text(const std::string& text, const std::string& what) { return parseFloat3(text, what); }
#else
inline Float3 parseFloat3Text(const std::string& text, const std::string& what) {
    auto bad = [&] {
        return std::invalid_argument((what.empty() ? "" : what + ": ") +
                                     "expected three comma-separated numbers x,y,z, got '" + text + "'");
    };
    float c[3];
    std::size_t pos = 0;
    for (int k = 0; k < 3; ++k) {
        std::size_t e = text.find(',', pos);
        if ((k < 2) != (e != std::string::npos)) throw bad();
        std::string part = text.substr(pos, k < 2 ? e - pos : std::string::npos);
        char* end = nullptr;
        errno = 0;
        if (part.empty() || std::isspace((unsigned char)part[0])) throw bad();
        c[k] = std::strtof(part.c_str(), &end);
        if (*end || errno == ERANGE) throw bad();
        pos = e + 1;
    }
    return {c[0], c[1], c[2]};
}
inline std::vector<std::string> enumNames() { return {"view", "stages", "shadows", "normals", "march"}; }

[[noreturn]] inline void badValue(const SettingField& f, const std::string& value, const std::string& extra = "") {
    throw std::invalid_argument("invalid setting " + std::string(f.name) + " = " + value + ": allowed " + f.rangeText() +
                                extra);
}
inline bool inRange(double v, const SettingField& f) {
    if (!std::isfinite(v)) return false;
    if (f.loOpen ? !(v > f.lo) : !(v >= f.lo)) return false;
    return f.hiOpen ? v < f.hi : v <= f.hi;
}
[[noreturn]] inline void unknownEnum(const std::string& what, const std::string& v, const char* values) {
    throw std::invalid_argument("unknown " + what + " '" + v + "': expected " + values);
}

inline void setSetting(RenderSettings& s, const std::string& name, const std::string& value) {
    RenderSettings t = s;
    if (name == "view") {
        if (!parseView(value, t.view)) unknownEnum("view", value, "beauty, normals, steps or depth");
    } else if (name == "stages") {
        t.stages = parseStages(value, s.stages.shadows != ShadowMode::Off ? s.stages.shadows : ShadowMode::Soft);
    } else if (name == "shadows") {
        ShadowMode m = ShadowMode::Off;
        if (!parseShadowMode(value, m)) unknownEnum("shadow mode", value, "soft, hard or off");
        if (m == ShadowMode::Off || t.stages.shadows != ShadowMode::Off) t.stages.shadows = m;
    } else if (name == "normals") {
        if (!parseNormalMethod(value, t.normals)) unknownEnum("normal method", value, "tetra or central");
    } else if (name == "march") {
        if (!parseMarchMode(value, t.march)) unknownEnum("march", value, "plain or relaxed");
    } else {
        const SettingField* f = nullptr;
        for (const SettingField& r : settingFields())
            if (name == r.name) f = &r;
        if (!f) {
            std::string names;
            for (const SettingField& r : settingFields()) names += (names.empty() ? "" : ", ") + std::string(r.name);
            for (const std::string& e : enumNames()) names += ", " + e;
            throw std::invalid_argument("unknown setting '" + name + "': expected one of " + names);
        }
        char* end = nullptr;
        errno = 0;
        if (f->kind == SettingField::Int) {
            long v = std::strtol(value.c_str(), &end, 10);
            if (value.empty() || *end || errno == ERANGE || !inRange(double(v), *f)) badValue(*f, value);
            t.*(f->intField) = int(v);
        } else if (f->kind == SettingField::Float) {
            float v = std::strtof(value.c_str(), &end);
            if (value.empty() || *end || errno == ERANGE || !inRange(double(v), *f)) badValue(*f, value);
            t.*(f->floatField) = v;
        } else {
            const Float3 v = parseFloat3Text(value, f->name);
            for (float x : {v.x, v.y, v.z})
                if (!inRange(x, *f)) badValue(*f, value, ", finite");
            t.*(f->vecField) = v;
        }
    }
    s = t;
}

inline std::string enumText(const RenderSettings& s, const std::string& name) {
    if (name == "view") return viewName(s.view);
    if (name == "stages") {
        const Stages& st = s.stages;
        std::string out;
        auto add = [&](bool on, const char* n) {
            if (on) out += (out.empty() ? "" : ",") + std::string(n);
        };
        add(st.diffuse, "diffuse");
        add(st.specular, "specular");
        add(st.shadows != ShadowMode::Off, "shadows");
        add(st.ao, "ao");
        add(st.fog, "fog");
        add(st.gamma, "gamma");
        add(st.materials, "materials");
        if (out == "diffuse,specular,shadows,ao,fog,gamma,materials") return "all";
        return out.empty() ? "none" : out;
    }
    if (name == "shadows") return shadowModeName(s.stages.shadows);
    if (name == "normals") return normalMethodName(s.normals);
    return marchModeName(s.march);
}
#endif

}  // namespace sdfpy
