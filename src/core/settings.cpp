#include "sdfmarch/settings.hpp"

#include "number_text.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace sdfmarch {

namespace {
constexpr double kInf = 1e30;  // "unbounded" settings stop here, far from float overflow
// Distances along a ray (march limits, start offsets, step sizes, the AO and
// shadow offsets) stop at 1e18, the bound of the camera's coordinates: a point
// camera + the sum of such distances then stays far below 1.8e19, where its
// squared length leaves float and the packet backends' fields turn into
// inf - inf = NaN while the oracle's do not (a start at 3e19 gave packets
// black, the oracle sky; 1e19 still agreed).
constexpr double kFar = 1e18;
using RS = RenderSettings;

SettingField intField(const char* name, const char* help, int RS::*f, double lo, double hi) {
    return {name, help, SettingField::Int, lo, hi, false, false, f, nullptr, nullptr};
}
SettingField floatField(const char* name, const char* help, float RS::*f, double lo, double hi, bool loOpen = false,
                        bool hiOpen = false) {
    return {name, help, SettingField::Float, lo, hi, loOpen, hiOpen, nullptr, f, nullptr};
}
SettingField vecField(const char* name, const char* help, Float3 RS::*f, double lo, double hi) {
    return {name, help, SettingField::Vec3, lo, hi, false, false, nullptr, nullptr, f};
}

std::string num(double v) { return detail::numberText(v); }

// Float fields are compared with the bounds as floats: 1e30 typed for a
// field bounded by 1e30 is the same float and is accepted.
bool inRange(double v, const SettingField& f) {
    if (!std::isfinite(v)) return false;
    const double lo = f.kind == SettingField::Int ? f.lo : double(float(f.lo));
    const double hi = f.kind == SettingField::Int ? f.hi : double(float(f.hi));
    if (f.loOpen ? !(v > lo) : !(v >= lo)) return false;
    if (f.hiOpen ? !(v < hi) : !(v <= hi)) return false;
    return true;
}

[[noreturn]] void fail(const std::string& field, const std::string& value, const std::string& range) {
    throw std::invalid_argument("invalid setting " + field + " = " + value + ": allowed " + range);
}
}  // namespace

std::string SettingField::rangeText() const {
    std::string s = kind == Int ? "integer " : (kind == Vec3 ? "each component " : "");
    s += (loOpen ? "(" : "[") + num(lo) + ", " + num(hi) + (hiOpen ? ")" : "]");
    return s;
}

const std::vector<SettingField>& settingFields() {
    static const std::vector<SettingField> fields = {
        intField("width", "image width in pixels", &RS::width, 1, 16384),
        intField("height", "image height in pixels", &RS::height, 1, 16384),
        intField("aa", "anti-aliasing: aa x aa samples per pixel", &RS::aa, 1, 16),
        floatField("tmin", "primary march start distance", &RS::tmin, 0, kFar),
        floatField("tmax", "primary march far limit (must exceed tmin)", &RS::tmax, 0, kFar, true),
        intField("max-steps", "primary march step limit", &RS::maxSteps, 1, 100000),
        floatField("surf-eps", "hit when d < surf-eps * t", &RS::surfEps, 0, 1, true),
        floatField("dither", "start offset dither * ign(x, y)", &RS::dither, 0, kFar),
        floatField("relax-omega", "relaxed march: largest step factor omega", &RS::relaxOmega, 1, 2, false, true),
        floatField("relax-recover", "relaxed march: omega regained per accepted step (0: never)", &RS::relaxRecover, 0, 1),
        floatField("normal-eps", "normal sampling offset", &RS::normalEps, 0, 1, true),
        vecField("light-dir", "direction toward the sun (normalised; not zero)", &RS::lightDir, -kInf, kInf),
        floatField("shadow-offset", "shadow origin offset along the normal", &RS::shadowOffset, 0, kFar),
        floatField("shadow-mint", "shadow march start distance", &RS::shadowMint, 0, kFar, true),
        floatField("shadow-tmax", "shadow march far limit (must exceed shadow-mint)", &RS::shadowTmax, 0, kFar, true),
        intField("shadow-steps", "shadow march step limit", &RS::shadowSteps, 1, 100000),
        floatField("shadow-k", "soft shadow sharpness k in min(k*h/t)", &RS::shadowK, 0, kInf, true),
        floatField("shadow-hit-eps", "hard shadow: blocked when h < this", &RS::shadowHitEps, 0, kInf, true),
        floatField("soft-stop", "soft shadow: stop when res < this", &RS::softStop, 0, 1),
        floatField("soft-step-min", "soft shadow: smallest step", &RS::softStepMin, 0, kFar, true),
        floatField("soft-step-max", "soft shadow: largest step (>= soft-step-min)", &RS::softStepMax, 0, kFar, true),
        intField("shadow-exit-cell", "shadow early exit: cell width in pixels at the hit's distance (smaller cells prove more shadow rays final, and bound more cells)", &RS::shadowExitCell, 16, 1024),
        intField("ao-samples", "ambient occlusion samples along the normal", &RS::aoSamples, 1, 64),
        floatField("ao-start", "first AO sample distance", &RS::aoStart, 0, kFar),
        floatField("ao-range", "distance from the first to the last AO sample", &RS::aoRange, 0, kFar),
        floatField("ao-falloff", "weight factor from one AO sample to the next", &RS::aoFalloff, 0, 1),
        floatField("ao-strength", "ao = clamp(1 - strength * occ, 0, 1)", &RS::aoStrength, 0, kInf),
        vecField("sun-col", "sun colour", &RS::sunCol, 0, kInf),
        vecField("sky-col", "sky fill colour", &RS::skyCol, 0, kInf),
        vecField("fog-col", "fog colour", &RS::fogCol, 0, kInf),
        vecField("bg-col", "background colour at the horizon", &RS::bgCol, 0, kInf),
        floatField("bg-fade", "background darkening toward the zenith", &RS::bgFade, 0, kInf),
        vecField("unlit-albedo", "albedo when the materials stage is off", &RS::unlitAlbedo, 0, kInf),
        floatField("sun-strength", "diffuse sun factor", &RS::sunStrength, 0, kInf),
        floatField("sky-strength", "sky fill factor", &RS::skyStrength, 0, kInf),
        floatField("spec-strength", "specular factor", &RS::specStrength, 0, kInf),
        floatField("spec-power", "specular exponent", &RS::specPower, 0, 4096, true),
        floatField("fog-density", "fog = 1 - exp(-density * t^3)", &RS::fogDensity, 0, kInf),
        floatField("gamma-value", "display gamma", &RS::gammaValue, 0, 100, true),
        intField("steps-ramp-max", "steps view: step count at the top of the ramp", &RS::stepsRampMax, 1, 100000),
    };
    return fields;
}

void RenderSettings::validate() const {
    for (const SettingField& f : settingFields()) {
        if (f.kind == SettingField::Int) {
            int v = this->*f.intField;
            if (!inRange(double(v), f)) fail(f.name, std::to_string(v), f.rangeText());
        } else if (f.kind == SettingField::Float) {
            float v = this->*f.floatField;
            if (!inRange(double(v), f)) fail(f.name, num(v), f.rangeText());
        } else {
            Float3 v = this->*f.vecField;
            for (float c : {v.x, v.y, v.z})
                if (!inRange(double(c), f))
                    fail(f.name, num(v.x) + "," + num(v.y) + "," + num(v.z), f.rangeText() + ", finite");
        }
    }
    if (!(tmax > tmin)) fail("tmax", num(tmax), "greater than tmin (" + num(tmin) + ")");
    if (!(shadowTmax > shadowMint)) fail("shadow-tmax", num(shadowTmax), "greater than shadow-mint (" + num(shadowMint) + ")");
    if (!(softStepMax >= softStepMin))
        fail("soft-step-max", num(softStepMax), "at least soft-step-min (" + num(softStepMin) + ")");
    if (lightDir.x == 0 && lightDir.y == 0 && lightDir.z == 0) fail("light-dir", "0,0,0", "any non-zero vector");
    // It is normalised in float (makeFrameContext): the squared length must be
    // a finite normal float, or the direction turns into NaN or zero.
    const float l2 = lightDir.x * lightDir.x + lightDir.y * lightDir.y + lightDir.z * lightDir.z;
    if (!(l2 >= 1e-36f && l2 <= 1e36f)) {
        char sq[32];
        std::snprintf(sq, sizeof sq, "%.3g",
                      double(lightDir.x) * lightDir.x + double(lightDir.y) * lightDir.y + double(lightDir.z) * lightDir.z);
        fail("light-dir", num(lightDir.x) + "," + num(lightDir.y) + "," + num(lightDir.z),
             std::string("a direction of length in [1e-18, 1e+18] (it is normalised in float, where the squared "
                         "length ") + sq + " is not representable)");
    }
    // Enumerations set from code may hold any integer.
    auto checkEnum = [](const char* name, int v, int count, const std::string& names) {
        if (v < 0 || v >= count)
            fail(name, std::to_string(v) + " (not a named value)", "one of " + names);
    };
    checkEnum("view", int(view), 4, "beauty, normals, steps, depth");
    checkEnum("stages.shadows", int(stages.shadows), 3, "off, hard, soft");
    checkEnum("normals", int(normals), 2, "tetra, central");
    checkEnum("march", int(march), 2, "plain, relaxed");
    if (uint64_t(width) * uint64_t(height) * uint64_t(aa) * uint64_t(aa) > (uint64_t(1) << 31))
        fail("aa", std::to_string(aa), "at most 2^31 samples per image (width * height * aa * aa)");
}

const char* viewName(View v) {
    switch (v) {
        case View::Beauty: return "beauty";
        case View::Normals: return "normals";
        case View::Steps: return "steps";
        case View::Depth: return "depth";
    }
    return "?";
}
bool parseView(const std::string& s, View& v) {
    for (View c : {View::Beauty, View::Normals, View::Steps, View::Depth})
        if (s == viewName(c)) { v = c; return true; }
    return false;
}
const char* shadowModeName(ShadowMode m) {
    switch (m) {
        case ShadowMode::Off: return "off";
        case ShadowMode::Hard: return "hard";
        case ShadowMode::Soft: return "soft";
    }
    return "?";
}
bool parseShadowMode(const std::string& s, ShadowMode& m) {
    for (ShadowMode c : {ShadowMode::Off, ShadowMode::Hard, ShadowMode::Soft})
        if (s == shadowModeName(c)) { m = c; return true; }
    return false;
}
const char* marchModeName(MarchMode m) { return m == MarchMode::Relaxed ? "relaxed" : "plain"; }
bool parseMarchMode(const std::string& s, MarchMode& m) {
    if (s == "plain") { m = MarchMode::Plain; return true; }
    if (s == "relaxed") { m = MarchMode::Relaxed; return true; }
    return false;
}
const char* normalMethodName(NormalMethod m) { return m == NormalMethod::Central ? "central" : "tetra"; }
bool parseNormalMethod(const std::string& s, NormalMethod& m) {
    if (s == "tetra") { m = NormalMethod::Tetra; return true; }
    if (s == "central") { m = NormalMethod::Central; return true; }
    return false;
}

Stages parseStages(const std::string& list, ShadowMode shadowsWhenListed) {
    Stages st;
    if (list == "all") {
        st.shadows = shadowsWhenListed;
        return st;
    }
    st = Stages::none();
    if (list == "none") return st;
    std::stringstream ss(list);
    std::string item;
    bool any = false;
    while (std::getline(ss, item, ',')) {
        any = true;
        if (item == "diffuse") st.diffuse = true;
        else if (item == "specular") st.specular = true;
        else if (item == "shadows") st.shadows = shadowsWhenListed;
        else if (item == "ao") st.ao = true;
        else if (item == "fog") st.fog = true;
        else if (item == "gamma") st.gamma = true;
        else if (item == "materials") st.materials = true;
        else
            throw std::invalid_argument("unknown stage '" + item +
                                        "': expected all, none or a comma list of diffuse,specular,shadows,ao,fog,gamma,materials");
    }
    if (!any) throw std::invalid_argument("empty stage list: expected all, none or a comma list of stages");
    return st;
}

std::string stagesText(const Stages& s) {
    std::string out;
    auto add = [&](bool on, const char* n) {
        if (!on) return;
        if (!out.empty()) out += ",";
        out += n;
    };
    add(s.diffuse, "diffuse");
    add(s.specular, "specular");
    add(s.shadows != ShadowMode::Off, s.shadows == ShadowMode::Hard ? "shadows(hard)" : "shadows(soft)");
    add(s.ao, "ao");
    add(s.fog, "fog");
    add(s.gamma, "gamma");
    add(s.materials, "materials");
    return out.empty() ? "none" : out;
}

// ---------------------------------------------------------------- settings by name

namespace {
// The numbers' text, both ways: number_text.hpp, the rules of every option.
std::string floatText(float v) { return num(v); }
bool readInt(const std::string& t, long& out) { return detail::parseInteger(t, out); }
bool readFloat(const std::string& t, float& out) { return detail::parseReal(t, out); }

[[noreturn]] void unknownEnum(const char* what, const std::string& value, const char* values) {
    throw std::invalid_argument(std::string("unknown ") + what + " '" + value + "': expected " + values);
}

constexpr const char* kViewValues = "beauty, normals, steps or depth";
constexpr const char* kShadowValues = "soft, hard or off";
constexpr const char* kNormalValues = "tetra or central";
constexpr const char* kMarchValues = "plain or relaxed";

std::string stagesValue(const Stages& st) {
    const bool all = st.diffuse && st.specular && st.shadows != ShadowMode::Off && st.ao && st.fog && st.gamma && st.materials;
    const bool none = !st.diffuse && !st.specular && st.shadows == ShadowMode::Off && !st.ao && !st.fog && !st.gamma &&
                      !st.materials;
    if (all) return "all";
    if (none) return "none";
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
    return out;
}

const SettingField* findField(const std::string& name) {
    for (const SettingField& f : settingFields())
        if (name == f.name) return &f;
    return nullptr;
}
const EnumSetting* findEnum(const std::string& name) {
    for (const EnumSetting& e : enumSettings())
        if (name == e.name) return &e;
    return nullptr;
}

[[noreturn]] void unknownSetting(const std::string& name) {
    std::string names;
    for (const SettingName& n : settingNames()) names += (names.empty() ? "" : ", ") + n.name;
    throw std::invalid_argument("unknown setting '" + name + "': expected one of " + names);
}
}  // namespace

Float3 parseFloat3(const std::string& text, const std::string& what) {
    const std::string prefix = what.empty() ? std::string() : what + ": ";
    auto bad = [&]() -> std::invalid_argument {
        return std::invalid_argument(prefix + "expected three comma-separated numbers x,y,z, got '" + text + "'");
    };
    float c[3];
    std::size_t pos = 0;
    for (int k = 0; k < 3; ++k) {
        std::size_t end = text.find(',', pos);
        if ((k < 2) != (end != std::string::npos)) throw bad();  // exactly two commas
        if (!detail::parseReal(text.substr(pos, k < 2 ? end - pos : std::string::npos), c[k])) throw bad();
        pos = end + 1;
    }
    return {c[0], c[1], c[2]};
}

namespace {
// The switches spelt on / off.
bool parseOnOff(const char* name, const std::string& v) {
    if (v == "on") return true;
    if (v != "off") unknownEnum(name, v, "on or off");
    return false;
}
std::string onOffText(bool on) { return on ? "on" : "off"; }
}  // namespace

const std::vector<EnumSetting>& enumSettings() {
    static const std::vector<EnumSetting> rows = {
        {"view", "what to show: beauty, normals, steps or depth", kViewValues,
         [](RS& s, const std::string& v) {
             if (!parseView(v, s.view)) unknownEnum("view", v, kViewValues);
         },
         [](const RS& s) { return std::string(viewName(s.view)); }},
        {"stages",
         "shading stages that are on: all, none or a comma list of diffuse,specular,shadows,ao,fog,gamma,materials",
         "all, none or a comma list of diffuse,specular,shadows,ao,fog,gamma,materials",
         [](RS& s, const std::string& v) {
             const ShadowMode mode = s.stages.shadows != ShadowMode::Off ? s.stages.shadows : ShadowMode::Soft;
             s.stages = parseStages(v, mode);
         },
         [](const RS& s) { return stagesValue(s.stages); }},
        {"shadows",
         "shadow mode: soft, hard or off; the mode of the shadows stage when the stages have it on, off turns it off",
         kShadowValues,
         [](RS& s, const std::string& v) {
             ShadowMode m = ShadowMode::Off;
             if (!parseShadowMode(v, m)) unknownEnum("shadow mode", v, kShadowValues);
             if (m == ShadowMode::Off || s.stages.shadows != ShadowMode::Off) s.stages.shadows = m;
         },
         [](const RS& s) { return std::string(shadowModeName(s.stages.shadows)); }},
        {"normals", "normal estimate: tetra (4 field samples) or central (6 samples)", kNormalValues,
         [](RS& s, const std::string& v) {
             if (!parseNormalMethod(v, s.normals)) unknownEnum("normal method", v, kNormalValues);
         },
         [](const RS& s) { return std::string(normalMethodName(s.normals)); }},
        {"march",
         "primary march: plain (the contract's sphere tracing) or relaxed (over-relaxed sphere tracing, see "
         "relax-omega)",
         kMarchValues,
         [](RS& s, const std::string& v) {
             if (!parseMarchMode(v, s.march)) unknownEnum("march", v, kMarchValues);
         },
         [](const RS& s) { return std::string(marchModeName(s.march)); }},
        {"shadow-early-exit",
         "stop a shadow ray once bounds of the field prove the rest of its segment cannot change it (stream "
         "packets; the image is bit-identical, only shadow sample counts drop): on or off",
         "on or off",
         [](RS& s, const std::string& v) { s.shadowEarlyExit = parseOnOff("shadow-early-exit", v); },
         [](const RS& s) { return onOffText(s.shadowEarlyExit); }},
        {"tile-start",
         "start the camera rays of each 32x32 pixel block where bounds of the field prove none of them can hit "
         "(stream packets; fewer primary steps, hits move within the surface epsilon, so the image is close to "
         "but not bit-identical with the plain march's): on or off",
         "on or off",
         [](RS& s, const std::string& v) { s.tileStart = parseOnOff("tile-start", v); },
         [](const RS& s) { return onOffText(s.tileStart); }},
        {"prune-tapes",
         "run scene files on tapes pruned to the region each packet's points occupy (scene files of 24 or more "
         "primitives; the image is bit-identical, only the time changes): on or off",
         "on or off",
         [](RS& s, const std::string& v) { s.pruneTapes = parseOnOff("prune-tapes", v); },
         [](const RS& s) { return onOffText(s.pruneTapes); }},
        {"tape-jit",
         "run a scene file's tape as machine code compiled for the render's ISA instead of through the "
         "interpreter (packets; the image is bit-identical, only the time changes): on or off",
         "on or off",
         [](RS& s, const std::string& v) { s.tapeJit = parseOnOff("tape-jit", v); },
         [](const RS& s) { return onOffText(s.tapeJit); }},
        {"skip-parts",
         "in the primary march, normals and AO, skip a part of the scene (hero, rings, or a scene of your own "
         "that lists parts) that a bound proves is farther than the nearest surface on every lane of a packet "
         "(packets; the image is bit-identical, only the time changes): on or off",
         "on or off",
         [](RS& s, const std::string& v) { s.skipParts = parseOnOff("skip-parts", v); },
         [](const RS& s) { return onOffText(s.skipParts); }},
        {"lane-refill",
         "stream packets: refill each lane as soon as its ray is done (on), or a packet only once all its lanes "
         "are done (off: a packet's rays stay neighbours, so the bounds over its points prove more; faster, with "
         "fewer lanes busy; the image is bit-identical): on or off",
         "on or off",
         [](RS& s, const std::string& v) { s.laneRefill = parseOnOff("lane-refill", v); },
         [](const RS& s) { return onOffText(s.laneRefill); }},
    };
    return rows;
}

std::vector<SettingName> settingNames() {
    std::vector<SettingName> out;
    for (const SettingField& f : settingFields()) out.push_back({f.name, std::string(f.help) + " (" + f.rangeText() + ")"});
    for (const EnumSetting& e : enumSettings()) out.push_back({e.name, e.help});
    return out;
}

void applySetting(RenderSettings& s, const std::string& name, const std::string& value) {
    if (const EnumSetting* e = findEnum(name)) {
        RenderSettings t = s;  // whole or not at all
        e->apply(t, value);
        s = t;
        return;
    }
    const SettingField* f = findField(name);
    if (!f) unknownSetting(name);
    if (f->kind == SettingField::Int) {
        long v = 0;
        if (!readInt(value, v)) fail(f->name, value, f->rangeText() + " (" + detail::kIntegerRule + ")");
        if (!inRange(double(v), *f)) fail(f->name, value, f->rangeText());
        s.*(f->intField) = int(v);
    } else if (f->kind == SettingField::Float) {
        float v = 0;
        if (!readFloat(value, v))
            fail(f->name, value,
                 f->rangeText() + (detail::number_text::isDecimalReal(value) ? "" : std::string(" (") + detail::kRealRule + ")"));
        if (!inRange(double(v), *f)) fail(f->name, value, f->rangeText());
        s.*(f->floatField) = v;
    } else {
        const Float3 v = parseFloat3(value, f->name);
        for (float c : {v.x, v.y, v.z})
            if (!inRange(double(c), *f)) fail(f->name, value, f->rangeText() + ", finite");
        s.*(f->vecField) = v;
    }
}

std::string settingText(const RenderSettings& s, const std::string& name) {
    if (const EnumSetting* e = findEnum(name)) return e->text(s);
    const SettingField* f = findField(name);
    if (!f) unknownSetting(name);
    if (f->kind == SettingField::Int) return std::to_string(s.*(f->intField));
    if (f->kind == SettingField::Float) return floatText(s.*(f->floatField));
    const Float3 v = s.*(f->vecField);
    return floatText(v.x) + "," + floatText(v.y) + "," + floatText(v.z);
}

}  // namespace sdfmarch
