#pragma once
// The command-line options shared by render, compare, stages and materials:
// every numeric render setting (generated from settingFields()), the look
// (view, stages, shadows, normals), the camera and how to run. Built in one
// place so every command spells and checks them alike.
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "../core/number_text.hpp"
#include "sdfmarch/builtin.hpp"
#include "sdfmarch/camera.hpp"
#include "sdfmarch/settings.hpp"
#include "sdfmarch/types.hpp"

namespace sdfmarch::cli {

// Option groups a command can ask for.
enum OptionGroup : unsigned {
    kSceneOpt = 1u << 0,     // --scene
    kLookOpt = 1u << 1,      // --view, --stages, --shadows
    kNormalsOpt = 1u << 2,   // --normals, --march
    kCameraOpt = 1u << 3,    // --yaw --pitch --radius --fov --target --look-from
    kIsaOpt = 1u << 4,       // --isa
    kRunOpt = 1u << 5,       // --threads, --tile, --packets
    kSettingsOpt = 1u << 6,  // every row of settingFields()
};

// A default orbit camera: the numbers shown in --help, and the exact camera
// used when no camera option is given (so a default render is bit-identical to
// the library's defaultCamera()).
struct OrbitDefaults {
    std::string label;  // scene name, for the help text
    Float3 target{0, 0, 0};
    float radius = 1, yaw = 0, pitch = 0, fov = 45;
    Camera exact;
};
// Recovers the orbit numbers of an orbit camera (rounded to 1e-4: the library's
// cameras are made from short decimals, and rounding removes float noise).
OrbitDefaults orbitDefaults(const std::string& label, const Camera& cam);
OrbitDefaults builtinOrbit(SceneId id);
std::vector<OrbitDefaults> builtinOrbits();

// "x,y,z" -> Float3; throws std::invalid_argument naming `what` on bad text.
Float3 parseVec3(const std::string& text, const std::string& what);
std::string vec3Text(const Float3& v);
// Numbers in help and messages: the shortest text that reads back.
using detail::numberText;

class RenderArgs {
public:
    // Set before add(): the values shown as defaults and used when an option is absent.
    RenderSettings settings;
    std::string scene = "hero", isa = "auto";
    std::string packets = packetModeName(RenderOptions{}.packets);
    int threads = 0, tile = 32;

    // Adds the options of `groups` to `app`. `cameras` are the default orbits
    // shown in the help (one per scene the command may render). The object
    // must stay where it is until parsing is done (options point into it).
    void add(CLI::App* app, unsigned groups, const std::vector<OrbitDefaults>& cameras);

    SceneId sceneId() const;
    std::string sceneFile;  // --scene-file (kSceneOpt): a scene file instead of a built-in scene
    // The parsed settings with view, stages, shadow mode and normals applied; validated.
    RenderSettings resolveSettings() const;
    // The same over `base` (a scene file's settings over the command's defaults): the given options win.
    RenderSettings resolveSettings(const RenderSettings& base) const;
    // The camera: orbit (or look-at with --look-from) around the default
    // target, each absent number taken from `d`; validated.
    Camera resolveCamera(const OrbitDefaults& d) const;
    // The orbit numbers (target, radius, yaw, pitch, fov) as given, each absent one
    // taken from `d` (not validated); true from hasLookFrom() when --look-from was given.
    OrbitDefaults resolveOrbit(const OrbitDefaults& d) const;
    bool hasLookFrom() const { return lookFromOpt_ && lookFromOpt_->count() > 0; }
    // Threads, tile size, packet feeding and ISA; throws when the ISA cannot run on this CPU.
    RenderOptions resolveOptions() const;
    // A note for stderr when --shadows was given but the shadows stage is off ("" otherwise).
    std::string shadowsNote() const;
    // A note for stderr when --threads asks for more threads than this process has CPUs ("" otherwise):
    // resolveOptions() asks for as many as there are CPUs, as the scheduler would run.
    std::string threadsNote() const;

private:
    unsigned groups_ = 0;
    float yaw_ = 0, pitch_ = 0, radius_ = 1, fov_ = 45;
    std::string target_, lookFrom_;
    CLI::Option *yawOpt_ = nullptr, *pitchOpt_ = nullptr, *radiusOpt_ = nullptr, *fovOpt_ = nullptr,
                *targetOpt_ = nullptr, *lookFromOpt_ = nullptr;
    // The settings' texts as given, by setting name (applied through applySetting), and their options.
    std::map<std::string, std::string> given_;
    std::map<std::string, CLI::Option*> options_;
};

// Fails (std::runtime_error) unless `path` can be written as an image: a
// format OpenImageIO writes for its extension, in an existing writable
// directory, and not a directory itself. `what` names the option.
// The CPUs this process may run on (its affinity mask).
int availableCpus();

void checkOutputPath(const std::string& path, const std::string& what);
// As checkOutputPath, and the name must end in .exr (AOV files are OpenEXR).
void checkAovPath(const std::string& path, const std::string& what);

// CLI11 validators that explain the allowed values.
// Numbers by the one rule of every option and setting (src/core/number_text.hpp):
// plain decimal, the whole text; no spaces, hex, inf or nan.
CLI::Validator realValidator();
CLI::Validator integerValidator();
CLI::Validator isaValidator();
CLI::Validator sceneValidator();

}  // namespace sdfmarch::cli
