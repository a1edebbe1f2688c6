#pragma once
// A loaded scene inside the library: the node tree (walked by the scalar
// oracle), the materials, and the tapes the packet backends run. Plain data,
// no kernel code (see tape/tape_interpreter.hpp for the evaluators).
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "sdfmarch/camera.hpp"
#include "sdfmarch/scene_file.hpp"
#include "sdfmarch/transform.hpp"
#include "sdfmarch/types.hpp"

namespace sdfmarch::detail {

enum class NodeKind : uint8_t {
    // primitives
    Sphere, Box, RoundBox, BoxFrame, Torus, Cylinder, Capsule, Cone, Octahedron, Plane, Ellipsoid,
    // combinations (one or more children, folded left to right)
    Union, Intersection, Subtraction, SmoothUnion, SmoothIntersection, SmoothSubtraction,
    // modifiers (one child)
    Translate, Rotate, Scale, Mirror, Round, Onion, Repeat, RepeatLimited,
};
inline bool isPrimitive(NodeKind k) { return k <= NodeKind::Ellipsoid; }
inline bool isCombination(NodeKind k) { return k >= NodeKind::Union && k <= NodeKind::SmoothSubtraction; }
inline bool isRigidOrScale(NodeKind k) { return k == NodeKind::Translate || k == NodeKind::Rotate || k == NodeKind::Scale; }

// One node. Parameters by kind:
//   Sphere f0 radius | Box v0 half size | RoundBox v0 half size, f0 radius | BoxFrame v0 half size, f0 edge
//   Torus f0 major, f1 minor | Cylinder f0 half height, f1 radius | Capsule v0 a, v1 b, f0 radius
//   Cone f0 half height, f1 bottom radius, f2 top radius | Octahedron f0 size | Plane v0 unit normal, f0 offset
//   Ellipsoid v0 radii | Smooth* f0 k | Translate v0 offset | Rotate rot (inv = its transpose) | Scale f0 factor
//   Mirror mask (bit 0 x, 1 y, 2 z) | Round f0 radius | Onion f0 thickness | Repeat v0 period (0: none)
//   RepeatLimited v0 period, v1 count
struct TreeNode {
    NodeKind kind = NodeKind::Sphere;
    int mask = 0;
    float id = 0;  // primitives: the id of the material they wear
    float f[3] = {0, 0, 0};
    Float3 v[2];
    Mat3 rot, inv;
    std::vector<int> children;
    std::string path;  // JSON path, for messages
};

enum class MaterialType : uint8_t { Solid, Checker, Stripes, Palette };
struct MaterialDef {
    std::string name;
    int id = 0;
    MaterialType type = MaterialType::Solid;
    Float3 a, b, c, d, dir;
    float scale = 1, freq = 1, gain = 1;
};

// ---------------------------------------------------------------- the tape

// Primitive opcodes: (kind * 3 + how the point reaches it) * 4 + how the
// value joins the accumulator. The point: 0 as is, 1 minus an offset, 2 an
// affine map with the distance scaled after. The join (TapeJoin): set (and
// the id), union without ids, union with ids, or any other (by comb).
enum TapePrim : uint8_t {
    TPlaneY, TPlane, TSphere, TBox, TRoundBox, TBoxFrame, TTorus, TCylinder, TCapsule, TCone, TOctahedron, TEllipsoid,
    TPrimCount
};
enum TapeJoin : uint8_t { JSet = 0, JUnion = 1, JUnionId = 2, JOther = 3 };
inline uint8_t primOpcode(int prim, int variant, int join) { return uint8_t((prim * 3 + variant) * 4 + join); }
inline int opcodePrim(int op) { return op / 12; }
inline int opcodeVariant(int op) { return (op / 4) % 3; }
inline int opcodeJoin(int op) { return op % 4; }
enum TapeOp : uint8_t {
    OpPrimLast = TPrimCount * 12 - 1,
    OpPush,          // stack[slot] = (D, I)
    OpPop,           // (D, I) = comb(stack[slot], (D, I))
    OpScaleD,        // D *= k
    OpRoundD,        // D -= k
    OpOnionD,        // D = |D| - k
    OpPointSave,     // saved[slot] = P
    OpPointRestore,  // P = saved[slot]
    OpPointTranslate,  // P -= t
    OpPointAffine,   // P = m * (P - t)
    OpPointMirror,   // P = |P| on the axes of mask
    OpPointRep,      // P = opRep(P, t) on the axes of mask
    OpPointRepLimited,  // P = opRepLimited(P, t, a) on the axes of mask
    OpEnd,
};
// How a value joins the accumulator: base * 2, + 1 when the ids must be selected too.
enum TapeComb : uint8_t { CSet = 0, CUnion = 2, CInter = 4, CSub = 6, CSUnion = 8, CSInter = 10, CSSub = 12 };

struct TapeInstr {
    uint8_t op = OpEnd, comb = CSet, slot = 0, mask = 0;
    float id = 0, k = 0, post = 1;
    float t[3] = {0, 0, 0};
    Mat3 m;
    float a[8] = {0, 0, 0, 0, 0, 0, 0, 0};
};

// One child of the root union as a tape of its own, for the packets' skipped
// parts (docs/bounds.md, "Skipped parts"): part >= 0 when the gate may skip
// it (its index among the scene's parts), -1 when it is always evaluated.
struct TapeSegment {
    std::vector<TapeInstr> map, dist;
    int part = -1;
};
constexpr int kTapeParts = 4;  // the parts a scene file may have (TapeScene::skippableParts)

// Stack slots a tape may use (the loader's depth limit keeps tapes inside).
constexpr int kTapeStack = 40;
constexpr int kMaxNodeDepth = 32;
constexpr std::size_t kMaxNodes = 100000;

class RegionTapes;
class TapeJitCache;

struct SceneProgram {
    std::string source, name;
    std::vector<TreeNode> nodes;
    int root = 0;
    std::vector<MaterialDef> materials;
    bool hasCamera = false;
    Camera camera;
    std::vector<std::pair<std::string, std::string>> settings;  // CLI name, CLI text, in the order to apply
    std::vector<TapeInstr> tape;      // map: distance and material id
    std::vector<TapeInstr> distTape;  // distance only
    // Per node, from compileTape: its parent (-1 at the root), the first node
    // of its subtree (nodes come children first, so a subtree is the range
    // [subtreeStart, node]), and the one material id of its subtree or -1.
    std::vector<int32_t> parent, subtreeStart, constIds;
    SceneBounds bounds;
    std::size_t primitives = 0;
    // Unique to this load (never 0, never reused): caches of derived data that
    // outlive a frame (the shadow exit's cells) know the scene by it.
    uint64_t serial = 0;
    // Tapes pruned to regions of space (region_tapes.cpp), for scenes whose
    // tape is long enough to gain from them; null otherwise.
    std::shared_ptr<RegionTapes> regions;
    // The root union's children one by one when some may be skipped
    // (compileTapeParts; scenes without pruned tapes only), else empty.
    std::vector<TapeSegment> segments;
    // The full tapes as machine code, per packet width, made on first use (tape_jit.hpp).
    std::shared_ptr<TapeJitCache> jit;
};

// Compiles prog.nodes into prog.tape and prog.distTape.
void compileTape(SceneProgram& prog);
// Fills prog.segments when the root is a union with children after its first
// that are 1-Lipschitz (no ellipsoid, no repetition), finite, and small enough
// in size and depth for the gate's float margin (docs/bounds.md).
void compileTapeParts(SceneProgram& prog);
// The world box of a node of the tree (after its ancestors' transforms are not
// applied: the node's own frame for a node under a transform; the world for
// the root's children).
SceneBounds nodeBounds(const SceneProgram& prog, int node);
// The same program for points inside the box [lo, hi] only: the children of
// union, intersection and subtraction that interval bounds prove cannot
// decide the value anywhere in the box are left out. At every float point of
// the box the two tapes give the same bits (distance and id); see
// docs/bounds.md, "Pruned tapes".
// parentKept: what this call returned in `kept` for a box holding this one
// (children it left out are left out here unexamined); kept: the combination
// children this compile keeps, as node indices in ascending order. The work
// follows what the parent kept, not the scene's size.
void compilePrunedTapes(const SceneProgram& prog, const Float3& lo, const Float3& hi, std::vector<TapeInstr>& tape,
                        std::vector<TapeInstr>& distTape, const std::vector<int32_t>* parentKept = nullptr,
                        std::vector<int32_t>* kept = nullptr);
// Bounds of a tape's distance over the box (the tape run on intervals; tape_bounds.cpp).
struct TapeRange {
    float lo, hi;
};
TapeRange tapeRange(const TapeInstr* code, const Float3& lo, const Float3& hi);
// The box of the point register after one point instruction, for any point of [lo, hi] before it.
void tapePointBox(const TapeInstr& in, Float3& lo, Float3& hi);
std::string tapeText(const std::vector<TapeInstr>& tape);
SceneBounds computeBounds(const SceneProgram& prog);
// The box of the scene's finite parts (an infinite plane or a repetition left
// out, through unions); false when there are none.
bool finiteCoreBounds(const SceneProgram& prog, Float3& lo, Float3& hi);

}  // namespace sdfmarch::detail
