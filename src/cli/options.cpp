#include "options.hpp"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "../core/number_text.hpp"
#include "sdfmarch/image.hpp"

namespace sdfmarch::cli {

namespace {
constexpr double kPi = 3.14159265358979323846;

double round4(double v) {
    double r = std::round(v * 1e4) / 1e4;
    return r == 0.0 ? 0.0 : r;  // no "-0" in help texts
}

bool given(const CLI::Option* o) { return o && o->count() > 0; }

// Which option group shows an enumerated setting.
unsigned enumGroup(const EnumSetting& e) {
    const std::string n = e.name;
    if (n == "normals" || n == "march") return kNormalsOpt;
    return kLookOpt;  // view, stages, shadows
}

// A numeric setting's default as the help shows it.
std::string defaultText(const RenderSettings& s, const SettingField& f) {
    if (f.kind == SettingField::Int) return std::to_string(s.*(f.intField));
    if (f.kind == SettingField::Float) return numberText(s.*(f.floatField));
    return vec3Text(s.*(f.vecField));
}

// A validator from a function that throws std::invalid_argument on bad text.
template <class F>
CLI::Validator throwingValidator(F f) {
    return CLI::Validator(
        [f](std::string& s) -> std::string {
            try {
                f(s);
                return {};
            } catch (const std::exception& e) {
                return e.what();
            }
        },
        "");
}

// "hero 35, grid 30, rings 20" (or just "30" for a single camera).
template <class F>
std::string perScene(const std::vector<OrbitDefaults>& cams, F value) {
    if (cams.size() == 1) return value(cams[0]);
    std::string s;
    for (const OrbitDefaults& c : cams) s += (s.empty() ? "" : ", ") + c.label + " " + value(c);
    return s;
}
}  // namespace

CLI::Validator realValidator() {
    return throwingValidator([](const std::string& s) {
        float v = 0;  // the options are floats
        if (!detail::parseReal(s, v))
            throw std::invalid_argument("'" + s + "' " +
                                        (detail::number_text::isDecimalReal(s) ? "is beyond the range of a float (3.4e38)"
                                                                               : std::string("is not ") + detail::kRealRule));
    });
}

CLI::Validator integerValidator() {
    return throwingValidator([](const std::string& s) {
        int v = 0;
        if (!detail::parseInteger(s, v)) throw std::invalid_argument("'" + s + "' is not " + detail::kIntegerRule);
    });
}

std::string vec3Text(const Float3& v) { return numberText(v.x) + "," + numberText(v.y) + "," + numberText(v.z); }

Float3 parseVec3(const std::string& text, const std::string& what) { return parseFloat3(text, what); }

OrbitDefaults orbitDefaults(const std::string& label, const Camera& cam) {
    OrbitDefaults d;
    d.label = label;
    d.exact = cam;
    d.target = cam.ta;
    const double dx = double(cam.ro.x) - cam.ta.x, dy = double(cam.ro.y) - cam.ta.y, dz = double(cam.ro.z) - cam.ta.z;
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
    d.radius = float(round4(r));
    d.pitch = float(round4(std::asin(std::clamp(dy / r, -1.0, 1.0)) * 180.0 / kPi));
    d.yaw = float(round4(std::atan2(dx, dz) * 180.0 / kPi));
    d.fov = float(round4(cam.fov));
    return d;
}

OrbitDefaults builtinOrbit(SceneId id) { return orbitDefaults(sceneName(id), defaultCamera(id)); }

std::vector<OrbitDefaults> builtinOrbits() {
    std::vector<OrbitDefaults> v;
    for (const SceneInfo& s : builtinScenes()) v.push_back(builtinOrbit(s.id));
    return v;
}

CLI::Validator isaValidator() {
    return throwingValidator([](const std::string& s) {
        bool a = false;
        Isa i = Isa::Scalar;
        if (!parseIsa(s, a, i))
            throw std::invalid_argument("unknown ISA '" + s + "': expected auto, scalar, sse4, avx2 or avx512");
    });
}

CLI::Validator sceneValidator() {
    return throwingValidator([](const std::string& s) {
        SceneId id{};
        if (parseScene(s, id)) return;
        std::string names;
        for (const SceneInfo& i : builtinScenes()) names += (names.empty() ? "" : ", ") + std::string(i.name);
        throw std::invalid_argument("unknown scene '" + s + "': expected one of " + names + " (see `sdfmarch scenes`)");
    });
}

void RenderArgs::add(CLI::App* app, unsigned groups, const std::vector<OrbitDefaults>& cameras) {
    groups_ = groups;
    if (groups & kSceneOpt)
        app->add_option("--scene", scene, "built-in scene: hero, grid or rings (see `sdfmarch scenes`; default " + scene + ")")
            ->check(sceneValidator())
            ->group("Scene and look");
    if (groups & kSceneOpt)
        app->add_option("--scene-file", sceneFile,
                        "render a scene file (docs/scene-format.md) instead of a built-in scene; its camera and "
                        "settings apply unless options given here override them")
            ->excludes("--scene")
            ->group("Scene and look");
    // The enumerated settings, one option a row of enumSettings(); checked as they are parsed.
    for (const EnumSetting& e : enumSettings()) {
        if (!(groups & enumGroup(e))) continue;
        CLI::Option* o = app->add_option(std::string("--") + e.name, given_[e.name],
                                         std::string(e.help) + " (default " + e.text(settings) + ")")
                             ->type_name("TEXT")
                             ->check(throwingValidator([&e](const std::string& v) {
                                 RenderSettings scratch;
                                 e.apply(scratch, v);
                             }))
                             ->group("Scene and look");
        options_[e.name] = o;
    }

    if (groups & kCameraOpt) {
        const std::string g = "Camera (orbit around the target unless --look-from is given)";
        const auto vecCheck = throwingValidator([](const std::string& s) { parseVec3(s, ""); });
        yawOpt_ = app->add_option("--yaw", yaw_,
                                  "orbit yaw in degrees, around world-up (default: " +
                                      perScene(cameras, [](const OrbitDefaults& c) { return numberText(c.yaw); }) + ")")
                      ->check(realValidator())
                      ->group(g);
        pitchOpt_ = app->add_option("--pitch", pitch_,
                                    "orbit pitch in degrees above the target, allowed (-90, 90) (default: " +
                                        perScene(cameras, [](const OrbitDefaults& c) { return numberText(c.pitch); }) +
                                        ")")
                        ->check(realValidator())
                      ->group(g);
        radiusOpt_ = app->add_option("--radius", radius_,
                                     "orbit distance from the target, > 0 (default: " +
                                         perScene(cameras, [](const OrbitDefaults& c) { return numberText(c.radius); }) +
                                         ")")
                         ->check(realValidator())
                      ->group(g);
        fovOpt_ = app->add_option("--fov", fov_,
                                  "vertical field of view in degrees, allowed (0, 180) (default: " +
                                      perScene(cameras, [](const OrbitDefaults& c) { return numberText(c.fov); }) + ")")
                      ->check(realValidator())
                      ->group(g);
        targetOpt_ = app->add_option("--target", target_,
                                     "point the camera looks at, x,y,z (default: " +
                                         perScene(cameras, [](const OrbitDefaults& c) { return vec3Text(c.target); }) +
                                         ")")
                         ->type_name("X,Y,Z")
                         ->check(vecCheck)
                         ->group(g);
        lookFromOpt_ = app->add_option("--look-from", lookFrom_,
                                       "camera position x,y,z for a look-at camera toward --target (replaces the orbit)")
                           ->type_name("X,Y,Z")
                           ->check(vecCheck)
                           ->excludes(yawOpt_)
                           ->excludes(pitchOpt_)
                           ->excludes(radiusOpt_)
                           ->group(g);
    }

    if (groups & kIsaOpt)
        app->add_option("--isa", isa,
                        "instruction set: auto (widest this CPU has), scalar, sse4, avx2 or avx512 (default " + isa + ")")
            ->check(isaValidator())
            ->group("Running");
    if (groups & kRunOpt) {
        app->add_option("--threads", threads, "worker threads, 0 = all cores (default " + std::to_string(threads) + ")")
            ->check(integerValidator())
            ->check(CLI::Range(0, 1024))
            ->group("Running");
        app->add_option("--tile", tile, "tile size in pixels, a multiple of 4 in [4, 4096] (default " + std::to_string(tile) + ")")
            ->check(throwingValidator([](const std::string& s) {
                long v = 0;
                if (!detail::parseInteger(s, v) || v < 4 || v > 4096 || v % 4 != 0)
                    throw std::invalid_argument("tile size '" + s + "': allowed a multiple of 4 in [4, 4096]");
            }))
            ->group("Running");
        app->add_option("--packets", packets,
                        "how SIMD packets are fed: stream (finished lanes take the next ray) or plain (one block "
                        "of pixels a packet); same pixels either way (default " + packets + ")")
            ->check(throwingValidator([](const std::string& s) {
                PacketMode m;
                if (!parsePacketMode(s, m))
                    throw std::invalid_argument("unknown packet mode '" + s + "': expected stream or plain");
            }))
            ->group("Running");
    }

    // The numeric settings, one option a row of settingFields(); applied (and
    // range-checked, with applySetting's messages) when the settings are resolved.
    if (groups & kSettingsOpt) {
        const std::string g = "Render settings (contract constants; checked together before rendering)";
        for (const SettingField& f : settingFields()) {
            const std::string name = std::string("--") + f.name;
            const std::string desc =
                std::string(f.help) + " (" + f.rangeText() + "; default " + defaultText(settings, f) + ")";
            CLI::Option* o = app->add_option(name, given_[f.name], desc)->group(g);
            if (f.kind == SettingField::Int) o->type_name("INT");
            else if (f.kind == SettingField::Float) o->type_name("FLOAT");
            else o->type_name("X,Y,Z")->check(throwingValidator([](const std::string& v) { parseVec3(v, ""); }));
            options_[f.name] = o;
        }
    }
}

SceneId RenderArgs::sceneId() const {
    SceneId id = SceneId::Hero;
    if (!parseScene(scene, id)) throw std::invalid_argument("unknown scene '" + scene + "'");
    return id;
}

RenderSettings RenderArgs::resolveSettings() const { return resolveSettings(settings); }

RenderSettings RenderArgs::resolveSettings(const RenderSettings& base) const {
    RenderSettings s = base;
    // Table order (numbers, then the enumerations in enumSettings() order), whatever the command line's order.
    for (const SettingName& n : settingNames()) {
        const auto o = options_.find(n.name);
        if (o != options_.end() && given(o->second)) applySetting(s, n.name, given_.at(n.name));
    }
    s.validate();
    return s;
}

std::string RenderArgs::shadowsNote() const {
    const auto shadows = options_.find("shadows");
    if (shadows == options_.end() || !given(shadows->second) || given_.at("shadows") == "off") return {};
    RenderSettings s = settings;
    const auto stages = options_.find("stages");
    if (stages != options_.end() && given(stages->second)) applySetting(s, "stages", given_.at("stages"));
    if (s.stages.shadows != ShadowMode::Off) return {};
    return "note: --shadows " + given_.at("shadows") + " has no effect: the shadows stage is not in --stages " +
           settingText(s, "stages");
}

Camera RenderArgs::resolveCamera(const OrbitDefaults& d) const {
    Camera c;
    if (!given(yawOpt_) && !given(pitchOpt_) && !given(radiusOpt_) && !given(fovOpt_) && !given(targetOpt_) &&
        !given(lookFromOpt_)) {
        c = d.exact;
    } else {
        const Float3 ta = given(targetOpt_) ? parseVec3(target_, "--target") : d.target;
        const float fov = given(fovOpt_) ? fov_ : d.fov;
        if (given(lookFromOpt_))
            c = Camera::lookAt(parseVec3(lookFrom_, "--look-from"), ta, Float3{0, 1, 0}, fov);
        else
            c = Camera::orbit(ta, given(radiusOpt_) ? radius_ : d.radius, given(yawOpt_) ? yaw_ : d.yaw,
                              given(pitchOpt_) ? pitch_ : d.pitch, fov);
    }
    cameraBasis(c);  // throws on a degenerate camera, before anything is rendered
    return c;
}

OrbitDefaults RenderArgs::resolveOrbit(const OrbitDefaults& d) const {
    OrbitDefaults o = d;
    if (given(targetOpt_)) o.target = parseVec3(target_, "--target");
    if (given(radiusOpt_)) o.radius = radius_;
    if (given(yawOpt_)) o.yaw = yaw_;
    if (given(pitchOpt_)) o.pitch = pitch_;
    if (given(fovOpt_)) o.fov = fov_;
    return o;
}

int availableCpus() {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (::sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
    const long n = ::sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? int(n) : 1;
}

std::string RenderArgs::threadsNote() const {
    const int cpus = availableCpus();
    if (threads <= cpus) return {};
    return "note: --threads " + std::to_string(threads) + ": this process may run on " + std::to_string(cpus) +
           (cpus == 1 ? " CPU" : " CPUs") + ", so " + std::to_string(cpus) + (cpus == 1 ? " thread renders" : " threads render") +
           " (the image is the same at any thread count)";
}

RenderOptions RenderArgs::resolveOptions() const {
    RenderOptions o;
    // More threads than CPUs would not run (the task scheduler caps them and
    // warns): ask for what runs, so the figures say what ran.
    o.threads = std::min(threads, availableCpus());
    o.tileSize = tile;
    if ((groups_ & kRunOpt) && !parsePacketMode(packets, o.packets))
        throw std::invalid_argument("unknown packet mode '" + packets + "'");
    if (groups_ & kIsaOpt) {
        if (!parseIsa(isa, o.isaAuto, o.isa)) throw std::invalid_argument("unknown ISA '" + isa + "'");
        if (!o.isaAuto && !cpuHasIsa(o.isa))
            throw std::invalid_argument("--isa " + isa +
                                        ": not available on this CPU or in this build (see `sdfmarch info`)");
    }
    return o;
}

void checkOutputPath(const std::string& path, const std::string& what) {
    namespace fs = std::filesystem;
    if (path.empty()) throw std::runtime_error(what + ": empty file name");
    try {
        checkWritableFormat(path);
    } catch (const std::exception& e) {
        throw std::runtime_error(what + ": " + e.what() + " (the format follows the extension, e.g. .png or .exr)");
    }
    const fs::path p(path);
    fs::path dir = p.parent_path();
    if (dir.empty()) dir = ".";
    std::error_code ec;
    // Refused here, not by the rename after the whole render.
    const std::string name = p.filename().string();
    const long nameMax = ::pathconf(dir.c_str(), _PC_NAME_MAX);
    if (name.size() > std::size_t(nameMax > 0 ? nameMax : 255))
        throw std::runtime_error(what + ": cannot write '" + path + "': the file name is " + std::to_string(name.size()) +
                                 " bytes, more than the " + std::to_string(nameMax > 0 ? nameMax : 255) +
                                 " the file system allows");
    if (fs::is_directory(p, ec)) throw std::runtime_error(what + ": cannot write '" + path + "': it is a directory");
    if (!fs::exists(dir, ec))
        throw std::runtime_error(what + ": cannot write '" + path + "': directory '" + dir.string() + "' does not exist");
    if (!fs::is_directory(dir, ec))
        throw std::runtime_error(what + ": cannot write '" + path + "': '" + dir.string() + "' is not a directory");
    // The image is written beside its final name and renamed, so the directory must be writable.
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
        throw std::runtime_error(what + ": cannot write '" + path + "': directory '" + dir.string() + "' is not writable");
}

void checkAovPath(const std::string& path, const std::string& what) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    if (ext != ".exr")
        throw std::runtime_error(what + ": '" + path +
                                 "' is not an OpenEXR name: AOV files hold many float channels, use a .exr name");
    checkOutputPath(path, what);
}

}  // namespace sdfmarch::cli
