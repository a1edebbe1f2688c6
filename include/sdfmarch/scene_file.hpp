#pragma once
// Scenes from files at run time (docs/scene-format.md): a JSON scene file is
// loaded into a tree of SDF nodes, checked, and compiled once into a flat
// tape (a register program) that the packet renderer evaluates on whole
// packets for every ISA, with no per-scene compilation. The scalar oracle
// walks the tree itself (plain recursion), never the tape.
//
//   sdfmarch::LoadedScene scene = sdfmarch::LoadedScene::fromFile("scenes/hero.json");
//   sdfmarch::RenderSettings s;
//   scene.applySettings(s);              // the file's settings; yours override them after
//   sdfmarch::render(scene, scene.camera(), s, target);
//
// Programs that generate scenes build the same graph with SceneBuilder.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sdfmarch/camera.hpp"
#include "sdfmarch/render.hpp"
#include "sdfmarch/settings.hpp"
#include "sdfmarch/transform.hpp"

namespace sdfmarch {

// Every problem with a scene file or a built graph: what() names the source,
// line and column (file:line:column: ...), the JSON path of the value and what
// was expected there.
struct SceneError : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

// An axis-aligned box that contains every surface of the scene (conservative).
// Components are +-infinity along unbounded directions (planes, repetition).
struct SceneBounds {
    Float3 lo, hi;
    bool finite() const;
};

namespace detail {
struct SceneProgram;  // the tree, materials and tapes (src/scene_file/program.hpp)
}

// A loaded scene: immutable, cheap to copy (the program is shared).
class LoadedScene {
public:
    // Throws SceneError (file:line:column or JSON path, and what was expected).
    static LoadedScene fromFile(const std::string& path);
    static LoadedScene fromString(const std::string& json, const std::string& sourceName = "<string>");

    const std::string& name() const;        // the file's "name" (else the file name without .json)
    const std::string& source() const;      // the file name given to fromFile / fromString
    bool hasCamera() const;                 // the file has a "camera"
    Camera camera() const;                  // the file's camera, or a default orbit (Camera::heroDefault()); std::logic_error on a moved-from scene
    // The file's settings ("settings" and "light"), applied over `s` in a fixed
    // order (stages before shadows). Values were checked when the file loaded.
    void applySettings(RenderSettings& s) const;
    std::size_t nodeCount() const;          // nodes in the tree
    std::size_t primitiveCount() const;     // primitive (leaf) nodes
    std::size_t tapeLength() const;         // instructions of the map tape
    std::size_t materialCount() const;
    SceneBounds bounds() const;
    std::string tapeListing() const;        // the tape, one instruction a line (for `sdfmarch scene check --tape`)
    // Which field this is, for bounds kept from frame to frame (sdf.hpp's
    // fieldKeyOf; the shadow exit's cells): unique to this load (copies share
    // it, loading the file again gives a new one), never 0.
    uint64_t fieldKey() const;
    // The tape pruned to the box [lo, hi] (docs/bounds.md, "Pruned tapes"):
    // at every point of the box it gives the same bits as the full tape.
    std::size_t prunedTapeLength(const Float3& lo, const Float3& hi) const;
    std::string prunedTapeListing(const Float3& lo, const Float3& hi) const;
    // The cache of pruned tapes the renderer has built so far for this scene
    // (shared by every copy of it). available: the scene has one (scene files
    // of fewer than 24 primitives, or with no finite part, run the full tape).
    struct PrunedTapeStats {
        bool available = false;
        std::size_t cells = 0;         // octree cells with a tape
        std::size_t distinct = 0;      // distinct tapes among them (equal ones are shared)
        std::size_t instructions = 0;  // over the distinct tapes
        std::size_t fullLength = 0;    // the full tape's
        std::size_t outerCells = 0;    // of the cells, those of the coarse octree around the first (points far out)
        std::size_t bytes = 0;         // memory the cells and their tapes hold
        int maxLevel = 0;              // the deepest level the octree may split to (64 cells an axis at 6)
        int deepest = 0;               // the deepest level built so far
    };
    PrunedTapeStats prunedTapeStats() const;
    // How packets of this ISA run the full tape: "compiled (avx512)" (machine
    // code, RenderSettings::tapeJit; "...; pruned cells: interpreter" for a
    // scene with pruned tapes), "interpreter (<why>)" where code cannot
    // be made or jit is false, "tree walk (scalar oracle)" for Isa::Scalar.
    // Compiles the code when it is not there yet.
    std::string tapePath(Isa isa, bool jit = true) const;

    const detail::SceneProgram& program() const { return *p_; }

private:
    explicit LoadedScene(std::shared_ptr<const detail::SceneProgram> p) : p_(std::move(p)) {}
    std::shared_ptr<const detail::SceneProgram> p_;
    friend class SceneBuilder;
};

// Which packet ISAs run scene files' tapes as compiled code here, e.g.
// "compiled for sse4, avx2, avx512 (x86 code made at load, xbyak)", with the
// reason for each that falls back to the interpreter (`sdfmarch info`).
std::string tapeJitReport();

// Renders a loaded scene on any backend (RenderOptions::isa), like render() of
// a compiled scene: the packet backends run the tape, the scalar one the tree.
RenderStats render(const LoadedScene& scene, const Camera& camera, const RenderSettings& settings,
                   const RenderTarget& target, const RenderOptions& options = {});
RenderStats renderTile(const LoadedScene& scene, const Camera& camera, const RenderSettings& settings, const Tile& tile,
                       const RenderTarget& target, const RenderOptions& options = {});

// Field samples of a loaded scene at n points (x[i], y[i], z[i]) with one
// backend: the tape on packets (n need not be a multiple of the lanes) or,
// for Isa::Scalar, the tree walk. d and id receive map(p); dist (optional)
// receives the distance-only tape's (or walk's) value. For tests and benchmarks.
// pruned: packets run the scene's pruned tapes (RenderSettings::pruneTapes);
// jit: the full tape as compiled code where it can be (RenderSettings::tapeJit).
// The values are the same bits either way.
void sampleField(const LoadedScene& scene, Isa isa, const float* x, const float* y, const float* z, std::size_t n,
                 float* d, float* id, float* dist = nullptr, bool pruned = false, bool jit = true);
// Lower and upper bound of the scene's distance over the box [lo, hi] (per
// axis lo <= hi): the tape run with interval arithmetic (docs/bounds.md). Every
// distance any backend computes at a point of the box lies inside.
struct FieldRange {
    float lower, upper;
};
FieldRange fieldBounds(const LoadedScene& scene, const Float3& lo, const Float3& hi);
// Albedo at n points with material ids id[i] (rgb: 3 floats a point).
void sampleAlbedo(const LoadedScene& scene, Isa isa, const float* x, const float* y, const float* z, const float* id,
                  std::size_t n, float* rgb);

// ---------------------------------------------------------------- builder

// A node of a scene being built (a value: cheap to copy, immutable).
class SceneNode {
public:
    SceneNode();
    // This subtree wears the material `name` (SceneBuilder::material), unless
    // a node inside it names its own.
    SceneNode withMaterial(const std::string& name) const;
    struct Impl;
    std::shared_ptr<const Impl> impl;
};

// Builds the same graph a scene file describes, node by node; build() checks
// it exactly like a file (SceneError on a bad value, naming the node's path).
class SceneBuilder {
public:
    SceneBuilder();
    // Primitives (docs/scene-format.md gives their fields and ranges).
    static SceneNode sphere(float radius);
    static SceneNode box(Float3 halfSize);
    static SceneNode roundBox(Float3 halfSize, float radius);
    static SceneNode boxFrame(Float3 halfSize, float edge);
    static SceneNode torus(float majorRadius, float minorRadius);
    static SceneNode cylinder(float halfHeight, float radius);
    static SceneNode capsule(Float3 a, Float3 b, float radius);
    static SceneNode cone(float halfHeight, float radiusBottom, float radiusTop);
    static SceneNode octahedron(float size);
    static SceneNode plane(Float3 normal = {0, 1, 0}, float offset = 0);
    static SceneNode ellipsoid(Float3 radii);
    // Combinations over one or more children (left to right).
    static SceneNode unionOf(const std::vector<SceneNode>& children);
    static SceneNode intersectionOf(const std::vector<SceneNode>& children);
    static SceneNode subtraction(const std::vector<SceneNode>& children);  // the first minus the others
    static SceneNode smoothUnion(float k, const std::vector<SceneNode>& children);
    static SceneNode smoothIntersection(float k, const std::vector<SceneNode>& children);
    static SceneNode smoothSubtraction(float k, const std::vector<SceneNode>& children);
    // Modifiers.
    static SceneNode translate(Float3 offset, const SceneNode& child);
    static SceneNode rotate(Float3 axis, float degrees, const SceneNode& child);
    static SceneNode rotateEuler(Float3 degrees, const SceneNode& child);  // about x, then y, then z
    static SceneNode scale(float factor, const SceneNode& child);
    static SceneNode mirror(const std::string& axes, const SceneNode& child);  // e.g. "x", "xz"
    static SceneNode round(float radius, const SceneNode& child);
    static SceneNode onion(float thickness, const SceneNode& child);
    static SceneNode repeat(Float3 period, const SceneNode& child);  // 0: no repetition along that axis
    static SceneNode repeatLimited(Float3 period, Float3 count, const SceneNode& child);

    // Materials, by name (ids in the order they are added unless given).
    void solid(const std::string& name, Float3 color, int id = -1);
    void checker(const std::string& name, Float3 a, Float3 b, float scale = 1, int id = -1);
    void stripes(const std::string& name, Float3 a, Float3 b, float freq, Float3 dir, int id = -1);
    void palette(const std::string& name, Float3 a, Float3 b, Float3 c, Float3 d, Float3 dir, float gain, int id = -1);

    void setName(const std::string& name);
    void setCamera(const Camera& camera);    // stored as a look-at camera
    // A render setting by its CLI name and CLI text ("max-steps", "128"; "light-dir", "1,2,3"; "stages", "all").
    void setting(const std::string& name, const std::string& value);

    // The scene file of this graph (exactly what build() loads).
    std::string toJson(const SceneNode& root) const;
    LoadedScene build(const SceneNode& root) const;

private:
    struct Data;
    std::shared_ptr<Data> d_;
};

}  // namespace sdfmarch
