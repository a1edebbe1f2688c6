#pragma once
// The interactive viewer's state and what each control does to it, free of
// any window library: the window code (src/cli/view.cpp), the scripted tests
// and the frame-loop benchmark all go through these functions.
#include <string>
#include <vector>

#include "sdfmarch/camera.hpp"
#include "sdfmarch/settings.hpp"
#include "sdfmarch/types.hpp"
#include "scene_source.hpp"

namespace sdfmarch::viewer {

// Documented control constants (docs/viewer.md "Controls", `sdfmarch view --help`).
constexpr float kOrbitDegPerPixel = 0.25f;  // left drag: yaw -= 0.25 * dx, pitch += 0.25 * dy (degrees)
constexpr float kPitchLimit = 89.0f;        // pitch is clamped to [-89, 89]
constexpr float kZoomPerNotch = 0.9f;       // wheel: radius *= 0.9 per notch toward the scene, / 0.9 away
constexpr float kMinRadius = 0.05f, kMaxRadius = 1000.0f;
constexpr float kFovPerNotch = 2.0f;        // Ctrl/Shift + wheel: fov -= 2 degrees per notch toward the scene
constexpr float kMinFov = 5.0f, kMaxFov = 150.0f;

// The orbit camera the viewer drives (Camera::orbit's parameters).
struct Orbit {
    Float3 target{0, 0, 0};
    float radius = 1, yaw = 0, pitch = 0, fov = 45;
    Camera camera() const { return Camera::orbit(target, radius, yaw, pitch, fov); }
};

struct ViewState {
    Orbit orbit, home;        // home: where the reset key goes back to
    RenderSettings settings;  // width/height: the window's size in pixels
    RenderOptions options;    // ISA, threads, tile, packet feed (no progress callback)
    ShadowMode lastShadowMode = ShadowMode::Soft;  // restored by the shadows stage key
    bool overlay = true, help = false;
    bool lowResWhileMoving = true;
};

// Every action a key can trigger.
enum class Action {
    Diffuse, Specular, Shadows, AO, Fog, Gamma, Materials,  // the shading stages, on/off
    CycleView, CycleShadowMode, CycleNormals, CycleMarch, CycleIsa, CyclePackets, CycleThreads,
    ToggleShadowExit, ToggleTileStart, ToggleSkipParts,  // the skips that bounds prove (docs/bounds.md)
    ToggleLaneRefill,  // how stream packets are refilled (RenderSettings::laneRefill)
    ResetCamera, ToggleOverlay, ToggleHelp, ToggleLowRes, Screenshot, Quit,
};

struct KeyBinding {
    const char* key;   // SDL key name (SDL_GetKeyFromName), also the script's spelling
    Action action;
    const char* help;
};
const std::vector<KeyBinding>& keyBindings();
// The binding of a key name (case-insensitive), or nullptr.
const KeyBinding* findKey(const std::string& name);

// Applies a key's action to the state and returns a short description of
// the new state ("diffuse off", "isa avx2"). Screenshot and Quit change
// nothing here (the window code acts on them).
std::string applyAction(ViewState& s, Action a);

// Mouse controls. dx, dy in window pixels (y down); notches > 0 toward the scene.
void orbitDrag(ViewState& s, int dx, int dy);
void panDrag(ViewState& s, int dx, int dy);  // the target moves so the scene follows the cursor at the target's depth
void zoomWheel(ViewState& s, int notches);
void fovWheel(ViewState& s, int notches);

// The controls, one per line (for --help and the help overlay).
std::vector<std::string> controlsText();

// The exact `sdfmarch render` command line that renders this state's full
// frame into `out` (byte-identical to what the viewer shows).
std::string renderCommandLine(const ViewState& s, const SceneSource& scene, const std::string& out);

// Copies from `to` into `dst` every setting where `from` and `to` differ (each
// row of settingFields(), view, stages, normals, march): a reloaded scene
// file's edits take effect, the keys pressed since stay for the rest.
void applyChangedSettings(const RenderSettings& from, const RenderSettings& to, RenderSettings& dst);

// Shortest decimal text that reads back as exactly `v` (through strtof and
// through CLI11's strtold-then-cast).
std::string floatText(float v);

}  // namespace sdfmarch::viewer
