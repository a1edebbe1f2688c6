#include "view_state.hpp"

#include "../core/number_text.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace sdfmarch::viewer {

namespace {

const char* onOff(bool on) { return on ? "on" : "off"; }

std::string shellWord(const std::string& w) {
    const bool plain = !w.empty() && std::all_of(w.begin(), w.end(), [](unsigned char c) {
        return std::isalnum(c) || std::string("_./-=,:+").find(char(c)) != std::string::npos;
    });
    if (plain) return w;
    std::string q = "'";
    for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::string vecText(const Float3& v) { return floatText(v.x) + "," + floatText(v.y) + "," + floatText(v.z); }

bool sameVec(const Float3& a, const Float3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

}  // namespace

std::string floatText(float v) {
    if (v == 0.0f) return "0";  // no "-0"
    return detail::numberText(v);
}

const std::vector<KeyBinding>& keyBindings() {
    static const std::vector<KeyBinding> keys = {
        {"1", Action::Diffuse, "diffuse stage on/off"},
        {"2", Action::Specular, "specular stage on/off"},
        {"3", Action::Shadows, "shadows stage on/off (back to the last shadow mode)"},
        {"4", Action::AO, "ambient occlusion stage on/off"},
        {"5", Action::Fog, "fog stage on/off"},
        {"6", Action::Gamma, "gamma stage on/off"},
        {"7", Action::Materials, "materials stage on/off"},
        {"V", Action::CycleView, "view: beauty, normals, steps, depth"},
        {"S", Action::CycleShadowMode, "shadow mode: soft, hard, off"},
        {"N", Action::CycleNormals, "normal method: tetra, central"},
        {"M", Action::CycleMarch, "primary march: plain, relaxed"},
        {"I", Action::CycleIsa, "ISA: the next one this CPU runs (scalar, sse4, avx2, avx512)"},
        {"P", Action::CyclePackets, "packet feed: stream, plain"},
        {"T", Action::CycleThreads, "threads: all, 1, 2, ... (cores - 1)"},
        {"E", Action::ToggleShadowExit, "shadow early exit on/off (same image; watch the shadow samples)"},
        {"B", Action::ToggleTileStart, "tile-started primary rays on/off (fewer steps, hits within the epsilon)"},
        {"K", Action::ToggleSkipParts, "skipped parts on/off (same image; watch the frame time)"},
        {"F", Action::ToggleLaneRefill, "stream lanes refilled one by one / packets refilled whole (same image)"},
        {"R", Action::ResetCamera, "reset the camera"},
        {"O", Action::ToggleOverlay, "overlay on/off"},
        {"H", Action::ToggleHelp, "this help on/off (also F1)"},
        {"F1", Action::ToggleHelp, "help"},
        {"L", Action::ToggleLowRes, "lower resolution while moving on/off"},
        {"F12", Action::Screenshot, "screenshot: PNG plus the sdfmarch render command line (also C)"},
        {"C", Action::Screenshot, "screenshot"},
        {"Escape", Action::Quit, "quit (also Q)"},
        {"Q", Action::Quit, "quit"},
    };
    return keys;
}

const KeyBinding* findKey(const std::string& name) {
    auto lower = [](std::string s) {
        for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
        return s;
    };
    const std::string n = lower(name);
    for (const KeyBinding& k : keyBindings())
        if (lower(k.key) == n) return &k;
    return nullptr;
}

std::string applyAction(ViewState& s, Action a) {
    Stages& st = s.settings.stages;
    switch (a) {
        case Action::Diffuse: st.diffuse = !st.diffuse; return std::string("diffuse ") + onOff(st.diffuse);
        case Action::Specular: st.specular = !st.specular; return std::string("specular ") + onOff(st.specular);
        case Action::Shadows:
            if (st.shadows == ShadowMode::Off) st.shadows = s.lastShadowMode;
            else s.lastShadowMode = st.shadows, st.shadows = ShadowMode::Off;
            return std::string("shadows ") + shadowModeName(st.shadows);
        case Action::AO: st.ao = !st.ao; return std::string("ao ") + onOff(st.ao);
        case Action::Fog: st.fog = !st.fog; return std::string("fog ") + onOff(st.fog);
        case Action::Gamma: st.gamma = !st.gamma; return std::string("gamma ") + onOff(st.gamma);
        case Action::Materials: st.materials = !st.materials; return std::string("materials ") + onOff(st.materials);
        case Action::CycleView: {
            View& v = s.settings.view;
            v = v == View::Beauty ? View::Normals : v == View::Normals ? View::Steps : v == View::Steps ? View::Depth : View::Beauty;
            return std::string("view ") + viewName(v);
        }
        case Action::CycleShadowMode:
            st.shadows = st.shadows == ShadowMode::Soft ? ShadowMode::Hard
                         : st.shadows == ShadowMode::Hard ? ShadowMode::Off
                                                          : ShadowMode::Soft;
            if (st.shadows != ShadowMode::Off) s.lastShadowMode = st.shadows;
            return std::string("shadows ") + shadowModeName(st.shadows);
        case Action::CycleNormals:
            s.settings.normals = s.settings.normals == NormalMethod::Tetra ? NormalMethod::Central : NormalMethod::Tetra;
            return std::string("normals ") + normalMethodName(s.settings.normals);
        case Action::CycleMarch:
            s.settings.march = s.settings.march == MarchMode::Plain ? MarchMode::Relaxed : MarchMode::Plain;
            return std::string("march ") + marchModeName(s.settings.march);
        case Action::CycleIsa: {
            Isa i = s.options.isaAuto ? bestIsa() : s.options.isa;
            do i = i == Isa::AVX512 ? Isa::Scalar : Isa(int(i) + 1);
            while (!cpuHasIsa(i));
            s.options.isaAuto = false;
            s.options.isa = i;
            return std::string("isa ") + isaName(i);
        }
        case Action::CyclePackets:
            s.options.packets = s.options.packets == PacketMode::Stream ? PacketMode::Plain : PacketMode::Stream;
            return std::string("packets ") + packetModeName(s.options.packets);
        case Action::CycleThreads: {
            const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
            int& t = s.options.threads;
            t = t == 0 ? 1 : (t + 1 >= cores ? 0 : t + 1);
            return t == 0 ? std::string("threads all") : "threads " + std::to_string(t);
        }
        case Action::ToggleShadowExit:
            s.settings.shadowEarlyExit = !s.settings.shadowEarlyExit;
            return std::string("shadow early exit ") + onOff(s.settings.shadowEarlyExit);
        case Action::ToggleTileStart:
            s.settings.tileStart = !s.settings.tileStart;
            return std::string("tile start ") + onOff(s.settings.tileStart);
        case Action::ToggleSkipParts:
            s.settings.skipParts = !s.settings.skipParts;
            return std::string("skipped parts ") + onOff(s.settings.skipParts);
        case Action::ToggleLaneRefill:
            s.settings.laneRefill = !s.settings.laneRefill;
            return std::string("lane refill ") + onOff(s.settings.laneRefill);
        case Action::ResetCamera: s.orbit = s.home; return "camera reset";
        case Action::ToggleOverlay: s.overlay = !s.overlay; return std::string("overlay ") + onOff(s.overlay);
        case Action::ToggleHelp: s.help = !s.help; return std::string("help ") + onOff(s.help);
        case Action::ToggleLowRes:
            s.lowResWhileMoving = !s.lowResWhileMoving;
            return std::string("low resolution while moving ") + onOff(s.lowResWhileMoving);
        case Action::Screenshot: return "screenshot";
        case Action::Quit: return "quit";
    }
    return "";
}

void orbitDrag(ViewState& s, int dx, int dy) {
    s.orbit.yaw -= kOrbitDegPerPixel * float(dx);
    s.orbit.pitch = std::clamp(s.orbit.pitch + kOrbitDegPerPixel * float(dy), -kPitchLimit, kPitchLimit);
}

void panDrag(ViewState& s, int dx, int dy) {
    const CameraBasis b = cameraBasis(s.orbit.camera());
    const float h = float(std::max(1, s.settings.height));
    const float perPixel = 2.0f * s.orbit.radius * std::tan(s.orbit.fov * 0.5f * 3.14159265f / 180.0f) / h;
    const float mx = -float(dx) * perPixel, my = float(dy) * perPixel;
    Float3& t = s.orbit.target;
    t.x += b.right.x * mx + b.up.x * my;
    t.y += b.right.y * mx + b.up.y * my;
    t.z += b.right.z * mx + b.up.z * my;
}

void zoomWheel(ViewState& s, int notches) {
    float r = s.orbit.radius;
    for (int k = 0; k < notches; ++k) r *= kZoomPerNotch;
    for (int k = 0; k < -notches; ++k) r /= kZoomPerNotch;
    s.orbit.radius = std::clamp(r, kMinRadius, kMaxRadius);
}

void fovWheel(ViewState& s, int notches) {
    s.orbit.fov = std::clamp(s.orbit.fov - kFovPerNotch * float(notches), kMinFov, kMaxFov);
}

std::vector<std::string> controlsText() {
    std::vector<std::string> v = {
        "left drag: orbit (yaw -0.25 deg/px horizontally, pitch +0.25 deg/px vertically, pitch within -89..89)",
        "right or middle drag: move the target in the view plane (the scene follows the cursor)",
        "wheel: zoom (radius x0.9 a notch)    Ctrl or Shift + wheel: field of view (2 deg a notch, 5..150)",
    };
    for (const KeyBinding& k : keyBindings()) {
        const std::string key = k.key;
        if (key == "F1" || key == "C" || key == "Q") continue;  // named in their twin's line
        v.push_back(key + ": " + k.help);
    }
    return v;
}

void applyChangedSettings(const RenderSettings& from, const RenderSettings& to, RenderSettings& dst) {
    for (const SettingField& f : settingFields()) {
        if (std::string(f.name) == "width" || std::string(f.name) == "height") continue;  // the window's
        if (f.kind == SettingField::Int) {
            if (from.*(f.intField) != to.*(f.intField)) dst.*(f.intField) = to.*(f.intField);
        } else if (f.kind == SettingField::Float) {
            if (from.*(f.floatField) != to.*(f.floatField)) dst.*(f.floatField) = to.*(f.floatField);
        } else if (!sameVec(from.*(f.vecField), to.*(f.vecField))) {
            dst.*(f.vecField) = to.*(f.vecField);
        }
    }
    if (from.view != to.view) dst.view = to.view;
    if (from.normals != to.normals) dst.normals = to.normals;
    if (from.march != to.march) dst.march = to.march;
    const Stages &a = from.stages, &b = to.stages;
    Stages& d = dst.stages;
    if (a.diffuse != b.diffuse) d.diffuse = b.diffuse;
    if (a.specular != b.specular) d.specular = b.specular;
    if (a.shadows != b.shadows) d.shadows = b.shadows;
    if (a.ao != b.ao) d.ao = b.ao;
    if (a.fog != b.fog) d.fog = b.fog;
    if (a.gamma != b.gamma) d.gamma = b.gamma;
    if (a.materials != b.materials) d.materials = b.materials;
}

std::string renderCommandLine(const ViewState& s, const SceneSource& scene, const std::string& out) {
    const RenderSettings& r = s.settings;
    const RenderSettings d;
    std::string c = "sdfmarch render " + scene.commandArgs();
    auto opt = [&](const std::string& name, const std::string& value) { c += " --" + name + " " + shellWord(value); };
    opt("width", std::to_string(r.width));
    opt("height", std::to_string(r.height));
    // Every choice that is not a number, spelt as the CLI reads it back (in
    // the order they apply: stages before shadows): view, stages, shadows,
    // normals, march, shadow-early-exit, tile-start.
    for (const EnumSetting& e : enumSettings()) opt(e.name, e.text(r));
    opt("yaw", floatText(s.orbit.yaw));
    opt("pitch", floatText(s.orbit.pitch));
    opt("radius", floatText(s.orbit.radius));
    opt("fov", floatText(s.orbit.fov));
    opt("target", vecText(s.orbit.target));
    opt("isa", s.options.isaAuto ? "auto" : isaName(s.options.isa));
    opt("packets", packetModeName(s.options.packets));
    opt("threads", std::to_string(s.options.threads));
    opt("tile", std::to_string(s.options.tileSize));
    // A scene file brings settings of its own: then every setting is spelt out.
    const bool all = scene.isFile();
    for (const SettingField& f : settingFields()) {
        const std::string name = f.name;
        if (name == "width" || name == "height") continue;
        if (f.kind == SettingField::Int) {
            if (all || r.*(f.intField) != d.*(f.intField)) opt(name, std::to_string(r.*(f.intField)));
        } else if (f.kind == SettingField::Float) {
            if (all || r.*(f.floatField) != d.*(f.floatField)) opt(name, floatText(r.*(f.floatField)));
        } else if (all || !sameVec(r.*(f.vecField), d.*(f.vecField))) {
            opt(name, vecText(r.*(f.vecField)));
        }
    }
    opt("out", out);
    return c;
}

}  // namespace sdfmarch::viewer
