#pragma once
// Render settings: every formula constant of the reference contract
// (docs/renderer.md; section 11 lists them all) is a field here, with its default.
#include <stdexcept>
#include <string>
#include <vector>

#include "sdfmarch/types.hpp"

namespace sdfmarch {

enum class View { Beauty, Normals, Steps, Depth };
enum class ShadowMode { Off, Hard, Soft };
enum class NormalMethod { Tetra, Central };  // calcNormal (4 samples), calcNormalCentral (6)
// Primary march: the contract's sphere tracing, or over-relaxed sphere tracing
// (Keinert et al. 2014): step omega*d, and fall back to a plain step when the
// new sample's unbounding sphere does not cover the step taken.
enum class MarchMode { Plain, Relaxed };

struct Stages {
    bool diffuse = true;
    bool specular = true;
    ShadowMode shadows = ShadowMode::Soft;
    bool ao = true;
    bool fog = true;
    bool gamma = true;
    bool materials = true;
    bool lit() const { return diffuse || specular; }
    static Stages none() {
        Stages s;
        s.diffuse = s.specular = s.ao = s.fog = s.gamma = s.materials = false;
        s.shadows = ShadowMode::Off;
        return s;
    }
};

struct RenderSettings {
    // image
    int width = 1280, height = 720;
    int aa = 1;                       // aa x aa samples per pixel
    View view = View::Beauty;
    Stages stages;
    NormalMethod normals = NormalMethod::Tetra;

    // primary march (docs/renderer.md section 4)
    float tmin = 0.1f, tmax = 40.0f;
    int maxSteps = 256;
    float surfEps = 0.0005f;          // hit when d < surfEps * t
    float dither = 0.0f;              // start offset dither * ign(x, y)
    MarchMode march = MarchMode::Plain;
    float relaxOmega = 1.5f;          // relaxed march: largest step factor, in [1, 2)
    float relaxRecover = 0.05f;       // relaxed march: omega regained per accepted step

    // normals (docs/renderer.md section 5)
    float normalEps = 0.0005f;

    // shadows (docs/renderer.md section 6)
    Float3 lightDir{0.55f, 0.70f, -0.45f};  // toward the sun; normalised before use
    float shadowOffset = 0.02f;       // origin o = p + shadowOffset * n
    float shadowMint = 0.02f, shadowTmax = 20.0f;
    int shadowSteps = 64;
    float shadowK = 8.0f;             // soft shadow sharpness
    float shadowHitEps = 0.001f;      // hard shadow: blocked when h < this
    float softStop = 0.001f;          // soft shadow: stop when res < this
    float softStepMin = 0.01f, softStepMax = 0.5f;
    // Shadow early exit (stream packets only; the scalar oracle and plain
    // packets always march to the end): a shadow ray stops once bounds of the
    // field over the rest of its segment prove no later sample can change its
    // result. The shadow factor, and so the image, is bit-identical either way
    // (docs/bounds.md); only the shadow sample counts drop, and they too are
    // the same for every tile size, tile order and thread count.
    bool shadowEarlyExit = true;
    // The exit's cells (world-space boxes of shadow origins) are a power of two
    // near this many pixels wide at the hit's distance. The image is the same
    // bytes for any size; only shadow sample counts and time change. 64 suits
    // the built-in scenes; a scene of many small objects gains from smaller
    // cells (scenes/field.json sets 32: -13 to -17% a frame). Below about 32 at
    // 1280x720 the cells a thread keeps overflow its table and every frame
    // bounds them anew (docs/bounds.md).
    int shadowExitCell = 64;
    // Tile-started primary rays (stream packets only): each fixed 32x32 pixel
    // block's camera rays start where bounds of the field prove no ray of the
    // block can hit, instead of at tmin. Hits move within the surface epsilon
    // and step counts drop, so the image is not bit-identical to the plain
    // march's: off by default (docs/bounds.md, docs/renderer.md section 10).
    bool tileStart = false;
    // Pruned tapes (scene files of 24 or more primitives, packets only): a
    // packet runs the scene's tape pruned to the octree cell (or cells) that
    // hold its points, with the union, intersection and subtraction children
    // that bounds prove cannot decide the value there left out. The distances,
    // and so the image and every count, are bit-identical either way
    // (docs/bounds.md). On by default: cells are built on first use and kept
    // with the loaded scene (capped near 100 MB); even a one-frame render of
    // field.json is faster with them.
    bool pruneTapes = true;
    // Compiled tapes (scene files, packets): the scene's full tape runs as
    // x86 machine code made at its first render (SSE4, AVX2 or AVX-512, as
    // the render's ISA), not through the interpreter. The same instructions
    // in the same order, so the image and every count are bit-identical
    // either way; where code cannot be made the interpreter runs
    // (LoadedScene::tapePath says which, docs/scene-format.md).
    bool tapeJit = true;
    // Skipped parts (packets, scenes that list parts: the built-in hero and
    // rings): a part of the scene's union that a Lipschitz bound from the
    // lane's last evaluation of it proves is farther than the union's result
    // on every lane of the packet is not evaluated, in the primary march
    // (stream packets, plain march) and in the hits' normals and AO. The
    // distances, and so the image and every count, are bit-identical either
    // way (docs/bounds.md).
    bool skipParts = true;
    // Lane refill (stream packets): a lane whose ray (or shadow ray) is done
    // takes the next one at once (on), or a packet takes W new ones only when
    // all its lanes are done (off, the default). Off keeps a packet's points
    // together (one block of pixels, the hits of one block), so the skipped
    // parts, the shadow exit and the pruned tapes, all bounded over a packet's
    // points, prove more: faster on every scene measured, with fewer lanes
    // busy. The image and every count are bit-identical either way
    // (docs/renderer.md, "Feeding the packets").
    bool laneRefill = false;

    // ambient occlusion (docs/renderer.md section 7)
    int aoSamples = 5;
    float aoStart = 0.01f, aoRange = 0.12f, aoFalloff = 0.95f, aoStrength = 3.0f;

    // shading (docs/renderer.md section 8)
    Float3 sunCol{1.30f, 1.00f, 0.70f};
    Float3 skyCol{0.40f, 0.60f, 1.15f};
    Float3 fogCol{0.70f, 0.70f, 0.90f};
    Float3 bgCol{0.70f, 0.70f, 0.90f};  // miss colour, minus bgFade * max(rd.y, 0)
    float bgFade = 0.3f;
    Float3 unlitAlbedo{0.3f, 0.3f, 0.3f};  // albedo when the materials stage is off
    float sunStrength = 2.2f, skyStrength = 0.6f;
    float specStrength = 0.6f, specPower = 32.0f;
    float fogDensity = 0.0005f;       // fog = 1 - exp(-fogDensity * t^3)
    float gammaValue = 2.2f;

    // debug views (docs/renderer.md section 9)
    int stepsRampMax = 128;           // steps view: step count mapped to the top of the ramp

    // Throws std::invalid_argument naming the field and its allowed range.
    void validate() const;
};

// The table of numeric settings: one row a field, used for validation, the
// command line and the documentation alike.
struct SettingField {
    const char* name;    // CLI spelling, e.g. "shadow-k"
    const char* help;
    enum Kind { Int, Float, Vec3 } kind;
    double lo, hi;       // allowed closed range (each component for Vec3)
    bool loOpen, hiOpen; // the range excludes lo / hi
    int RenderSettings::*intField;
    float RenderSettings::*floatField;
    Float3 RenderSettings::*vecField;
    std::string rangeText() const;
};
const std::vector<SettingField>& settingFields();

const char* viewName(View v);
bool parseView(const std::string& s, View& v);
const char* shadowModeName(ShadowMode m);
bool parseShadowMode(const std::string& s, ShadowMode& m);
const char* marchModeName(MarchMode m);
bool parseMarchMode(const std::string& s, MarchMode& m);
const char* normalMethodName(NormalMethod m);
bool parseNormalMethod(const std::string& s, NormalMethod& m);
// "all", "none" or a comma list of diffuse,specular,shadows,ao,fog,gamma,materials.
// `shadowsWhenListed` is the mode used when "shadows" is listed. Throws on an unknown name.
Stages parseStages(const std::string& list, ShadowMode shadowsWhenListed = ShadowMode::Soft);
std::string stagesText(const Stages& s);

// ---------------------------------------------------------------- settings by name
// Every setting a caller can name (the CLI's options, scene files, the Python
// module): the rows of settingFields() (numbers and x,y,z vectors) and the
// enumerations below, all set through applySetting so each gives the same
// messages wherever it is spelt.

// One enumerated setting: its name, help, allowed values and parser, in one row.
struct EnumSetting {
    const char* name;    // e.g. "view"
    const char* help;    // one line, allowed values included
    const char* values;  // e.g. "beauty, normals, steps or depth"
    // Parses `value` into `s`; throws std::invalid_argument ("unknown view 'x': expected ...").
    void (*apply)(RenderSettings& s, const std::string& value);
    // The current value of `s`, spelt so that apply() reads it back to the same settings.
    std::string (*text)(const RenderSettings& s);
};
// In the order they are applied when several are given together: stages before
// shadows, so "shadows" sets the mode of the stage that "stages" turned on.
//   view     beauty | normals | steps | depth
//   stages   all | none | comma list (parseStages); a listed shadows stage keeps
//            the current shadow mode (soft when the stage was off)
//   shadows  soft | hard: the mode of the shadows stage when it is on (no effect
//            when it is off); off: turns the stage off
//   normals  tetra | central
//   march    plain | relaxed
//   shadow-early-exit  on | off (RenderSettings::shadowEarlyExit)
//   tile-start         on | off (RenderSettings::tileStart)
//   prune-tapes        on | off (RenderSettings::pruneTapes)
//   tape-jit           on | off (RenderSettings::tapeJit)
//   skip-parts         on | off (RenderSettings::skipParts)
//   lane-refill        on | off (RenderSettings::laneRefill)
const std::vector<EnumSetting>& enumSettings();

// A setting's name and help (with its allowed values), every kind alike.
struct SettingName {
    std::string name, help;
};
// Every name applySetting accepts: settingFields() first, then enumSettings().
std::vector<SettingName> settingNames();

// Sets one setting from its text, e.g. ("shadow-k", "16"), ("light-dir", "1,2,0.5"),
// ("view", "normals"). Numbers are checked against the field's range at once
// (the range of validate(), whose message this is: "invalid setting shadow-k = -1:
// allowed (0, inf)", also for text that is not a number); relations between
// fields (tmax > tmin, ...) are left to validate(). Throws std::invalid_argument:
//   unknown setting 'x': expected one of width, height, ...
//   invalid setting width = 0: allowed integer [1, 16384]
//   light-dir: expected three comma-separated numbers x,y,z, got '1,2'
//   unknown view 'x': expected beauty, normals, steps or depth
void applySetting(RenderSettings& s, const std::string& name, const std::string& value);
// The current value of a named setting as text applySetting reads back. Throws on an unknown name.
std::string settingText(const RenderSettings& s, const std::string& name);

// "x,y,z" -> Float3 (three finite-or-not floats, exactly two commas, no spaces);
// throws std::invalid_argument "<what>: expected three comma-separated numbers x,y,z, got '<text>'"
// (without "<what>: " when `what` is empty).
Float3 parseFloat3(const std::string& text, const std::string& what);

}  // namespace sdfmarch
