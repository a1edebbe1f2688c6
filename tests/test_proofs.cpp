// The proofs behind the skips, tested where each rule is decided, not only
// where its effect shows (a final value or image has slack that can hide an
// unsound rule):
// - ties: the first child wins an exact tie (sharp and smooth union,
//   intersection, nested, under transforms), in the oracle's tree walk, the
//   tape, the pruned tapes, and renders on every ISA and packet feed;
// - pruning: every child a pruned compile drops cannot decide its fold, by
//   the intervals the decision used (and those intervals hold at points of the
//   box); the pruned tape gives the full tape's bits in the box;
// - the shadow exit: every bound its table takes is at most the field at any
//   point of the box it covers, on every ISA;
// - the skipped-parts gate: every lower bound it tests a part with is at most
//   the part's value at the sample, and a skipped part is above the union.
// Each checker is also run on a deliberately unsound variant (testing_hooks.hpp:
// the tie to the later child, a pruning margin of 1e-3, a shadow-exit bound
// 1.01x too large) and must report it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "sdfmarch/detail/testing_hooks.hpp"
#include "sdfmarch/scene_file.hpp"
#include "sdfmarch/sdfmarch.hpp"
#include "tape/bound_tree.hpp"
#include "tape/prune_trace.hpp"

#include "proofs/checked_gate_scene.hpp"
#include "render_support.hpp"

using namespace sdfmarch;
using detail::PruneFold;
namespace hooks = sdfmarch::detail::testing;

namespace {

const std::string kScenes = std::string(SDFMARCH_SOURCE_DIR) + "/scenes/";

// Sets a hook for a scope, and puts it back.
template <class V>
struct HookScope {
    V& ref;
    const V saved;
    HookScope(V& r, V v) : ref(r), saved(r) { ref = v; }
    ~HookScope() { ref = saved; }
};

// Points of the box [lo, hi]: its 8 corners, 6 face centres, centre, random
// points inside and on each face.
struct Points {
    std::vector<float> x, y, z;
    void add(float a, float b, float c) { x.push_back(a), y.push_back(b), z.push_back(c); }
    std::size_t size() const { return x.size(); }
};
Points boxPoints(const Float3& lo, const Float3& hi, std::mt19937& rng, int inside, int perFace) {
    Points p;
    const float l[3] = {lo.x, lo.y, lo.z}, h[3] = {hi.x, hi.y, hi.z};
    for (int c = 0; c < 8; ++c) p.add(c & 1 ? h[0] : l[0], c & 2 ? h[1] : l[1], c & 4 ? h[2] : l[2]);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    auto at = [&](int a, float f) {
        const float v = l[a] + (h[a] - l[a]) * f;
        return std::min(std::max(v, l[a]), h[a]);
    };
    p.add(at(0, 0.5f), at(1, 0.5f), at(2, 0.5f));
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
            float q[3] = {at(0, 0.5f), at(1, 0.5f), at(2, 0.5f)};
            q[axis] = side ? h[axis] : l[axis];
            p.add(q[0], q[1], q[2]);
            for (int k = 0; k < perFace; ++k) {
                float r[3] = {at(0, u(rng)), at(1, u(rng)), at(2, u(rng))};
                r[axis] = side ? h[axis] : l[axis];
                p.add(r[0], r[1], r[2]);
            }
        }
    for (int k = 0; k < inside; ++k) p.add(at(0, u(rng)), at(1, u(rng)), at(2, u(rng)));
    return p;
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// ================================================================ ties

// A scene file of `body` over no ground, in materials a (id 1), b (id 2) and
// c (id 3): every test scene below gives the first child (material a) every
// exact tie.
std::string tieScene(const std::string& name, const std::string& body) {
    return R"({"sdfmarch": 1, "name": ")" + name + R"(",
      "camera": {"target": [0, 0.6, 0], "radius": 4.5, "yaw": 30, "pitch": 25, "fov": 50},
      "materials": {"a": {"type": "solid", "color": [0.6, 0.1, 0.1], "id": 1},
                    "b": {"type": "solid", "color": [0.1, 0.1, 0.6], "id": 2},
                    "c": {"type": "solid", "color": [0.1, 0.6, 0.1], "id": 3}},
      "scene": )" + body + "}";
}
// The same subtree twice, in materials a and b (the subtree names its
// material MAT, on its top node or deeper).
std::string withMaterial(std::string child, const char* mat) {
    for (std::size_t at; (at = child.find("MAT")) != std::string::npos;) child.replace(at, 3, mat);
    return child;
}
std::string pairOf(const char* comb, const std::string& child, const char* extra = "") {
    return std::string(R"({"type": ")") + comb + "\"" + extra + R"(, "children": [)" + withMaterial(child, "a") + ", " +
           withMaterial(child, "b") + "]}";
}

struct TieCase {
    std::string name, text;
    bool hookFlips;  // the oracle hook (a union's tie to the later child) applies
};
std::vector<TieCase> tieCases() {
    const std::string sphere =
        R"({"type": "translate", "offset": [0, 0.7, 0], "material": "MAT", "child": {"type": "sphere", "radius": 0.8}})";
    const std::string turned =
        R"({"type": "translate", "offset": [0.1, 0.7, -0.2], "material": "MAT", "child": {"type": "rotate", "euler": [20, 35, 10], "child":
             {"type": "scale", "factor": 0.9, "child": {"type": "round-box", "half-size": [0.6, 0.4, 0.5], "radius": 0.08}}}})";
    const std::string torus =
        R"({"type": "translate", "offset": [0, 0.5, 0], "material": "MAT", "child": {"type": "torus", "major-radius": 0.8, "minor-radius": 0.25}})";
    std::vector<TieCase> v;
    // Sharp unions: two children (one instruction each: the tie is decided
    // where a primitive joins the accumulator), three, and two unions of two
    // (the tie at the pop of a pushed value).
    v.push_back({"sharp", tieScene("sharp", pairOf("union", sphere)), true});
    v.push_back({"three", tieScene("three", R"({"type": "union", "children": [)" + withMaterial(turned, "a") + ", " +
                                               withMaterial(turned, "b") + ", " + withMaterial(turned, "c") + "]}"),
                 true});
    v.push_back({"nested", tieScene("nested", pairOf("union", R"({"type": "union", "children": [)" + sphere + "," + torus + "]}")),
                 true});
    // Smooth union (its id follows the sharp rule), and a sharp tie inside a smooth union.
    v.push_back({"smooth", tieScene("smooth", pairOf("smooth-union", torus, R"(, "k": 0.3)")), true});
    v.push_back({"sharp-in-smooth",
                 tieScene("sharp-in-smooth", R"({"type": "smooth-union", "k": 0.2, "children": [)" + pairOf("union", sphere) +
                                                 R"(, {"type": "translate", "offset": [0.9, 0.3, 0], "material": "a", "child": {"type": "box", "half-size": [0.3, 0.3, 0.3]}}]})"),
                 true});
    // Under transforms: of each child (an affine map folded into the
    // primitive), and of the pair (a mirror, a repetition, a rotation).
    v.push_back({"transforms", tieScene("transforms", pairOf("union", turned)), true});
    v.push_back({"mirrored", tieScene("mirrored", R"({"type": "mirror", "axes": "x", "child": {"type": "translate", "offset": [0.6, 0, 0], "child": )" +
                                                      pairOf("union", turned) + "}}"),
                 true});
    v.push_back({"repeated",
                 tieScene("repeated", R"({"type": "repeat", "period": [1.4, 0, 0], "count": [1, 0, 0], "child": {"type": "rotate", "euler": [0, 30, 0], "child": )" +
                                          pairOf("union", sphere) + "}}"),
                 true});
    // Intersection: the first child also wins its exact ties.
    v.push_back({"intersection", tieScene("intersection", pairOf("intersection", turned)), false});
    // Pruned tapes: 14 tied pairs in one union (28 primitives: the scene has region tapes).
    std::string row;
    for (int i = 0; i < 14; ++i) {
        char b[200];
        std::snprintf(b, sizeof b, R"({"type": "translate", "offset": [%.2f, 0.3, %.2f], "material": "MAT", "child": {"type": "sphere", "radius": 0.3}})",
                      -2.0 + 0.31 * i, 0.2 * (i % 3));
        row += std::string(row.empty() ? "" : ",") + withMaterial(b, "a") + "," + withMaterial(b, "b");
    }
    v.push_back({"pruned", tieScene("pruned", R"({"type": "union", "children": [)" + row + "]}"), true});
    return v;
}

// Field samples at points around the scene: the number of points whose id is
// not the first child's (1), for the tree walk (Isa::Scalar) and the tape
// (full and pruned) on every ISA; and points where a tape's id differs from the
// walk's. The tie rule defines every id of these scenes.
struct TieReport {
    std::size_t points = 0, notFirst = 0, tapeAgainstWalk = 0;
    std::string where;
};
TieReport tiePointCheck(const LoadedScene& sc) {
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> u(-3.0f, 3.0f), uy(-1.0f, 2.5f);
    Points p;
    for (int i = 0; i < 3000; ++i) p.add(u(rng), uy(rng), u(rng));
    // And near the surface: on rays from the centre.
    std::uniform_real_distribution<float> d(-1.0f, 1.0f), r(0.0f, 1.6f);
    for (int i = 0; i < 1000; ++i) {
        const float a = d(rng), b = d(rng), c = d(rng), len = std::sqrt(a * a + b * b + c * c) + 1e-6f, s = r(rng) / len;
        p.add(a * s, 0.6f + b * s, c * s);
    }
    const std::size_t n = p.size();
    TieReport rep;
    std::vector<float> d0(n), id0(n);
    sampleField(sc, Isa::Scalar, p.x.data(), p.y.data(), p.z.data(), n, d0.data(), id0.data());
    auto count = [&](const std::vector<float>& id, const std::string& what) {
        rep.points += n;
        for (std::size_t i = 0; i < n; ++i)
            if (id[i] != 1.0f) {
                if (rep.notFirst++ == 0) rep.where += what + " id " + std::to_string(id[i]) + "; ";
            }
    };
    count(id0, "tree walk");
    for (Isa isa : rnd::packetIsas())
        for (bool pruned : {false, true}) {
            std::vector<float> dd(n), id(n);
            sampleField(sc, isa, p.x.data(), p.y.data(), p.z.data(), n, dd.data(), id.data(), nullptr, pruned);
            const std::string what = std::string(isaName(isa)) + (pruned ? " pruned" : " full");
            count(id, what);
            for (std::size_t i = 0; i < n; ++i)
                if (id[i] != id0[i]) ++rep.tapeAgainstWalk;
        }
    return rep;
}

// Renders on the oracle and on every ISA and feed (stream packets with lanes
// refilled whole and one by one, plain packets): hit pixels in another
// material than the first child's, and pixels that both the oracle and a
// packet render hit with different ids.
struct TieRenderReport {
    std::size_t hits = 0, notFirst = 0, againstOracle = 0;
    std::string where;
};
TieRenderReport tieRenderCheck(const LoadedScene& sc, int w = 48, int h = 32) {
    RenderSettings s;
    sc.applySettings(s);
    s.width = w;
    s.height = h;
    TieRenderReport rep;
    auto run = [&](Isa isa, PacketMode mode, bool refill) {
        Framebuffer fb(w, h, true);
        RenderSettings rs = s;
        rs.laneRefill = refill;
        RenderOptions o = rnd::options(isa, 1, 16);
        o.packets = mode;
        render(sc, sc.camera(), rs, fb.target(), o);
        return fb;
    };
    const Framebuffer oracle = run(Isa::Scalar, PacketMode::Stream, false);
    auto count = [&](const Framebuffer& fb, const std::string& what) {
        for (std::size_t i = 0; i < fb.id.size(); ++i) {
            if (fb.id[i] < 0) continue;
            ++rep.hits;
            if (fb.id[i] != 1 && rep.notFirst++ == 0) rep.where += what + " id " + std::to_string(fb.id[i]) + "; ";
            if (&fb != &oracle && oracle.id[i] >= 0 && oracle.id[i] != fb.id[i]) ++rep.againstOracle;
        }
    };
    count(oracle, "oracle");
    for (Isa isa : rnd::packetIsas())
        for (int feed = 0; feed < 3; ++feed) {
            const Framebuffer fb = run(isa, feed == 2 ? PacketMode::Plain : PacketMode::Stream, feed == 1);
            count(fb, std::string(isaName(isa)) + (feed == 0 ? " stream" : feed == 1 ? " stream, lanes refilled" : " plain"));
        }
    return rep;
}

TEST(Ties, TheFirstChildWinsEveryExactTieInTheWalkAndEveryTape) {
    for (const TieCase& c : tieCases()) {
        const LoadedScene sc = LoadedScene::fromString(c.text, c.name);
        if (c.name == "pruned") {
            ASSERT_TRUE(sc.prunedTapeStats().available) << "the scene is meant to have region tapes";
        }
        const TieReport r = tiePointCheck(sc);
        EXPECT_EQ(r.notFirst, 0u) << c.name << ": " << r.where;
        EXPECT_EQ(r.tapeAgainstWalk, 0u) << c.name;
        EXPECT_GT(r.points, 0u);
    }
}

TEST(Ties, RendersGiveTheFirstChildOnEveryIsaAndFeed) {
    for (const TieCase& c : tieCases()) {
        const LoadedScene sc = LoadedScene::fromString(c.text, c.name);
        const TieRenderReport r = tieRenderCheck(sc);
        std::cout << "[ figures  ] ties, " << c.name << ": " << r.hits << " hit pixels over 10 renders\n";
        EXPECT_EQ(r.notFirst, 0u) << c.name << ": " << r.where;
        EXPECT_EQ(r.againstOracle, 0u) << c.name;
        EXPECT_GT(r.hits, 200u) << c.name << ": the objects are in view";
    }
}

// The tie given to the later child (in the oracle's walk: the tape's rule is
// in its kernels): both checkers above report it on every scene it applies to.
TEST(Ties, CheckersReportATieGivenToTheLaterChild) {
    HookScope<bool> flip(hooks::oracleTieToLater, true);
    for (const TieCase& c : tieCases()) {
        if (!c.hookFlips) continue;
        const LoadedScene sc = LoadedScene::fromString(c.text, c.name);
        const TieReport r = tiePointCheck(sc);
        EXPECT_GT(r.notFirst, 0u) << c.name;
        EXPECT_GT(r.tapeAgainstWalk, 0u) << c.name;
        const TieRenderReport rr = tieRenderCheck(sc, 24, 16);
        EXPECT_GT(rr.notFirst, 0u) << c.name;
        EXPECT_GT(rr.againstOracle, 0u) << c.name;
    }
}

// ================================================================ pruning

// A generated scene of sharp and smooth combinations, repetitions, mirrors and
// rotations, nested, with objects close together (many decisions are close).
std::string combinationsScene() {
    std::mt19937 rng(23);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const char* mats[] = {"a", "b", "c"};
    const char* prims[] = {R"({"type": "sphere", "radius": 0.3})", R"({"type": "box", "half-size": [0.25, 0.2, 0.3]})",
                           R"({"type": "torus", "major-radius": 0.25, "minor-radius": 0.08})",
                           R"({"type": "octahedron", "size": 0.35})", R"({"type": "cylinder", "half-height": 0.3, "radius": 0.15})",
                           R"({"type": "ellipsoid", "radii": [0.3, 0.2, 0.25]})"};
    int k = 0;
    auto leaf = [&]() {
        char b[300];
        std::snprintf(b, sizeof b, R"({"type": "translate", "offset": [%.3f, %.3f, %.3f], "material": "%s", "child": {"type": "rotate", "euler": [%.0f, %.0f, 0], "child": %s}})",
                      0.4 * u(rng), 0.3 * u(rng), 0.4 * u(rng), mats[k % 3], 40 * u(rng), 90 * u(rng), prims[k % 6]);
        ++k;
        return std::string(b);
    };
    auto group = [&](int kind) {
        switch (kind % 7) {
            case 0: return R"({"type": "union", "children": [)" + leaf() + "," + leaf() + "," + leaf() + "]}";
            case 1: return R"({"type": "intersection", "children": [)" + leaf() + "," + leaf() + "," + leaf() + "]}";
            case 2: return R"({"type": "subtraction", "children": [)" + leaf() + "," + leaf() + "," + leaf() + "]}";
            case 3:
                return R"({"type": "smooth-union", "k": 0.1, "children": [)" + leaf() + R"(, {"type": "union", "children": [)" +
                       leaf() + "," + leaf() + "]}]}";
            case 4: return R"({"type": "mirror", "axes": "xz", "child": {"type": "union", "children": [)" + leaf() + "," + leaf() + "]}}";
            case 5:
                return R"({"type": "repeat", "period": [0.9, 0, 0], "count": [2, 0, 0], "child": {"type": "union", "children": [)" +
                       leaf() + "," + leaf() + "]}}";
            default:
                return R"({"type": "union", "children": [{"type": "subtraction", "children": [)" + leaf() + "," + leaf() +
                       R"(]}, {"type": "intersection", "children": [)" + leaf() + "," + leaf() + "]}]}";
        }
    };
    std::string rows;
    for (int j = 0; j < 4; ++j) {
        std::string row;
        for (int i = 0; i < 7; ++i) {
            char b[120];
            std::snprintf(b, sizeof b, R"({"type": "translate", "offset": [%.2f, 0.5, %.2f], "child": )", (i - 3) * 1.1, (j - 1.5) * 1.1);
            row += std::string(row.empty() ? "" : ",") + b + group(i + 3 * j) + "}";
        }
        rows += std::string(rows.empty() ? "" : ",") + R"({"type": "union", "children": [)" + row + "]}";
    }
    return tieScene("combinations", R"({"type": "union", "children": [{"type": "plane", "material": "c"}, )" + rows + "]}");
}

// Children close to deciding their folds: two spheres 2.4 apart (union),
// overlapping (intersection), a box and its cutter; the boxes below sit on the
// surfaces where the two sides are equal.
std::string nearScene() {
    return tieScene("near", R"({"type": "union", "children": [
      {"type": "union", "children": [
        {"type": "translate", "offset": [-1.2, 0, 0], "material": "a", "child": {"type": "sphere", "radius": 1}},
        {"type": "translate", "offset": [1.2, 0, 0], "material": "b", "child": {"type": "sphere", "radius": 1}}]},
      {"type": "translate", "offset": [0, 0, 8], "child": {"type": "intersection", "children": [
        {"type": "translate", "offset": [-0.5, 0, 0], "material": "a", "child": {"type": "sphere", "radius": 1}},
        {"type": "translate", "offset": [0.5, 0, 0], "material": "b", "child": {"type": "sphere", "radius": 1}}]}},
      {"type": "translate", "offset": [0, 0, -8], "child": {"type": "subtraction", "children": [
        {"type": "box", "half-size": [1, 1, 1], "material": "a"},
        {"type": "translate", "offset": [0, 1.5, 0], "material": "b", "child": {"type": "box", "half-size": [2, 1, 2]}}]}}]})");
}
// Boxes on those surfaces (x = 0 for the two pairs; for the box and its
// cutter, where -cutter = base), widths 1e-7 to 1e-2.
std::vector<std::pair<Float3, Float3>> nearBoxes() {
    std::mt19937 rng(31);
    std::uniform_real_distribution<float> u(-0.8f, 0.8f), lw(-7.0f, -2.0f);
    std::vector<std::pair<Float3, Float3>> v;
    for (int i = 0; i < 60; ++i) {
        const float w = std::pow(10.0f, lw(rng));
        Float3 c;
        if (i % 3 == 0) c = {0, u(rng), u(rng)};
        else if (i % 3 == 1) c = {0, u(rng) * 0.5f, 8 + u(rng) * 0.5f};
        else {  // inside the box, -cutter = y - 0.5 equals the base's |x| - 1 where y = |x| - 0.5
            const float x = 0.6f + 0.2f * (u(rng) + 0.8f);
            c = {x, x - 0.5f, -8 + 0.3f * u(rng)};
        }
        v.push_back({{c.x - w, c.y - w, c.z - w}, {c.x + w, c.y + w, c.z + w}});
    }
    return v;
}

// Boxes over a scene: centres in its finite parts (grown by 2 units), sides
// log-uniform from 1e-4 to 8 units, and the whole of it.
std::vector<std::pair<Float3, Float3>> boxesOver(const LoadedScene& sc, int count, unsigned seed) {
    Float3 lo, hi;
    detail::finiteCoreBounds(sc.program(), lo, hi);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> ux(lo.x - 2, hi.x + 2), uy(lo.y - 1, hi.y + 2), uz(lo.z - 2, hi.z + 2),
        lw(-4.0f, std::log10(8.0f)), f(0.3f, 1.0f);
    std::vector<std::pair<Float3, Float3>> v;
    for (int i = 0; i + 1 < count; ++i) {
        const float w = std::pow(10.0f, lw(rng)), x = ux(rng), y = uy(rng), z = uz(rng);
        const float wx = w * f(rng), wy = w * f(rng), wz = w * f(rng);
        v.push_back({{x - wx, y - wy, z - wz}, {x + wx, y + wy, z + wz}});
    }
    v.push_back({{lo.x - 1, lo.y - 1, lo.z - 1}, {hi.x + 1, hi.y + 1, hi.z + 1}});
    return v;
}

struct PruneReport {
    std::size_t boxes = 0, folds = 0, dropped = 0, kept = 0;
    std::size_t badDecisions = 0;  // a dropped child that could decide its fold, by the decision's own intervals
    std::size_t badRanges = 0;     // an interval the decision used, not holding at a point of the box
    std::size_t badBits = 0;       // points where the pruned tape's bits differ from the full tape's
    std::size_t points = 0;
    std::string first;
    void note(const std::string& s) {
        if (first.size() < 600) first += s + "\n";
    }
};

std::string boxText(const Float3& lo, const Float3& hi) {
    char b[200];
    std::snprintf(b, sizeof b, "[%.9g %.9g %.9g]-[%.9g %.9g %.9g]", lo.x, lo.y, lo.z, hi.x, hi.y, hi.z);
    return b;
}

// The decision rule, on the intervals the compile recorded: a dropped union
// child is above the least upper bound of the fold (the enclosing unions'
// bound, what every child's leaves promise, the kept children's ranges); a
// dropped intersection child below the greatest lower bound of the kept; a
// dropped cutter's negation below max(base, kept cutters' negations).
void checkDecisions(const std::vector<PruneFold>& trace, PruneReport& rep) {
    for (const PruneFold& f : trace) {
        ++rep.folds;
        const std::size_t n = f.children.size();
        if (f.kind == detail::NodeKind::Union) {
            float m = f.outer;
            for (const auto& c : f.children)
                if (c.examined) m = std::fmin(m, c.upper);
            for (const auto& c : f.children)
                if (c.kept) m = std::fmin(m, c.range.hi);
            for (const auto& c : f.children)
                if (c.examined && !c.kept && !(c.range.lo > m)) {
                    ++rep.badDecisions;
                    rep.note("union node " + std::to_string(f.node) + " dropped child " + std::to_string(c.node) + " with lo " +
                             std::to_string(c.range.lo) + " <= bound " + std::to_string(m) + " in " + boxText(f.lo, f.hi));
                }
        } else if (f.kind == detail::NodeKind::Intersection) {
            float m = -std::numeric_limits<float>::infinity();
            for (const auto& c : f.children)
                if (c.kept) m = std::fmax(m, c.range.lo);
            for (const auto& c : f.children)
                if (c.examined && !c.kept && !(c.range.hi < m)) {
                    ++rep.badDecisions;
                    rep.note("intersection node " + std::to_string(f.node) + " dropped a child with hi " +
                             std::to_string(c.range.hi) + " >= " + std::to_string(m));
                }
        } else {
            if (!f.children[0].kept) {
                ++rep.badDecisions;
                rep.note("subtraction dropped its base");
            }
            float m = f.children[0].range.lo;
            for (std::size_t k = 1; k < n; ++k)
                if (f.children[k].kept) m = std::fmax(m, -f.children[k].range.hi);
            for (std::size_t k = 1; k < n; ++k) {
                const auto& c = f.children[k];
                if (c.examined && !c.kept && !(-c.range.lo < m)) {
                    ++rep.badDecisions;
                    rep.note("subtraction node " + std::to_string(f.node) + " dropped a cutter with -lo " +
                             std::to_string(-c.range.lo) + " >= " + std::to_string(m));
                }
            }
        }
        for (const auto& c : f.children) (c.kept ? rep.kept : rep.dropped) += c.examined ? 1 : 0;
    }
}

// The intervals hold: at points of each fold's box every examined child's
// code for the box gives a value inside its range; its value (its unpruned
// code) is at most its upper bound; and an enclosing union bound is at least
// the chain's result (the least of the outermost fold's children). Sampled on `isa`.
void checkRanges(const detail::SceneProgram& prog, const std::vector<PruneFold>& trace, Isa isa, std::mt19937& rng,
                 PruneReport& rep) {
    std::vector<std::vector<float>> values(trace.size());  // per outermost fold: its value at its points
    std::vector<Points> pts(trace.size());
    for (std::size_t fi = 0; fi < trace.size(); ++fi) {
        const PruneFold& f = trace[fi];
        // A fold under an enclosing union sits in its box (translations only between them): its points.
        int root = int(fi);
        while (trace[std::size_t(root)].enclosing >= 0) root = trace[std::size_t(root)].enclosing;
        if (root != int(fi)) {
            const PruneFold& r = trace[std::size_t(root)];
            if (std::memcmp(&r.lo, &f.lo, sizeof(Float3)) || std::memcmp(&r.hi, &f.hi, sizeof(Float3))) {
                ++rep.badRanges;
                rep.note("a fold under an enclosing union has another box");
                continue;
            }
        }
        const Points& p = root != int(fi) ? pts[std::size_t(root)] : (pts[fi] = boxPoints(f.lo, f.hi, rng, 6, 2));
        const std::size_t n = p.size();
        std::vector<float> least(n, std::numeric_limits<float>::infinity()), d(n), id(n);
        for (const auto& c : f.children) {
            if (!c.examined) continue;
            if (!c.code.empty()) {
                detail::sampleTape(prog, c.code, isa, p.x.data(), p.y.data(), p.z.data(), n, d.data(), id.data(), nullptr);
                for (std::size_t i = 0; i < n; ++i)
                    if (!(c.range.lo <= d[i] && d[i] <= c.range.hi)) {
                        ++rep.badRanges;
                        rep.note("child " + std::to_string(c.node) + " is " + std::to_string(d[i]) + " outside [" +
                                 std::to_string(c.range.lo) + ", " + std::to_string(c.range.hi) + "] in " + boxText(f.lo, f.hi));
                    }
            }
            detail::sampleTape(prog, c.fullCode, isa, p.x.data(), p.y.data(), p.z.data(), n, d.data(), id.data(), nullptr);
            for (std::size_t i = 0; i < n; ++i) {
                least[i] = std::fmin(least[i], d[i]);
                if (!(d[i] <= c.upper)) {
                    ++rep.badRanges;
                    rep.note("child " + std::to_string(c.node) + " is " + std::to_string(d[i]) + " above its upper bound " +
                             std::to_string(c.upper));
                }
            }
        }
        if (root == int(fi)) values[fi] = least;
        if (f.enclosing >= 0)
            for (std::size_t i = 0; i < n; ++i)
                if (!(f.outer >= values[std::size_t(root)][i])) {
                    ++rep.badRanges;
                    rep.note("enclosing bound " + std::to_string(f.outer) + " below the chain's result " +
                             std::to_string(values[std::size_t(root)][i]));
                }
        rep.points += n;
    }
}

// The pruned tape and the full tape at points of the box: the same bits of
// distance, id and the distance-only tape, on every ISA.
void checkBits(const LoadedScene& sc, const std::vector<detail::TapeInstr>& pruned, const Float3& lo, const Float3& hi,
               std::mt19937& rng, PruneReport& rep) {
    const Points p = boxPoints(lo, hi, rng, 40, 6);
    const std::size_t n = p.size();
    for (Isa isa : rnd::packetIsas()) {
        std::vector<float> d0(n), i0(n), e0(n), d1(n), i1(n), e1(n);
        detail::sampleTape(sc.program(), sc.program().tape, isa, p.x.data(), p.y.data(), p.z.data(), n, d0.data(), i0.data(),
                           e0.data());
        detail::sampleTape(sc.program(), pruned, isa, p.x.data(), p.y.data(), p.z.data(), n, d1.data(), i1.data(), e1.data());
        for (std::size_t i = 0; i < n; ++i)
            if (!sameBits(d0[i], d1[i]) || !sameBits(i0[i], i1[i]) || !sameBits(e0[i], e1[i])) {
                if (rep.badBits++ == 0)
                    rep.note(std::string(isaName(isa)) + ": at (" + std::to_string(p.x[i]) + ", " + std::to_string(p.y[i]) +
                             ", " + std::to_string(p.z[i]) + ") full " + std::to_string(d0[i]) + " id " +
                             std::to_string(i0[i]) + ", pruned " + std::to_string(d1[i]) + " id " + std::to_string(i1[i]) +
                             " in " + boxText(lo, hi));
            }
    }
}

PruneReport pruneCheck(const LoadedScene& sc, const std::vector<std::pair<Float3, Float3>>& boxes, unsigned seed,
                       int rangeEvery = 1) {
    PruneReport rep;
    std::mt19937 rng(seed);
    const std::vector<Isa> isas = rnd::packetIsas();
    for (std::size_t b = 0; b < boxes.size(); ++b) {
        std::vector<detail::TapeInstr> tape, dist;
        std::vector<PruneFold> trace;
        detail::compilePrunedTapesTraced(sc.program(), boxes[b].first, boxes[b].second, tape, dist, trace);
        ++rep.boxes;
        checkDecisions(trace, rep);
        if (b % std::size_t(rangeEvery) == 0) checkRanges(sc.program(), trace, isas[b % isas.size()], rng, rep);
        checkBits(sc, tape, boxes[b].first, boxes[b].second, rng, rep);
    }
    return rep;
}

struct PruneScene {
    std::string name;
    LoadedScene scene;
    std::vector<std::pair<Float3, Float3>> boxes;
    int rangeEvery;
};
std::vector<PruneScene> pruneScenes() {
    std::vector<PruneScene> v;
    auto add = [&](const std::string& name, LoadedScene sc, int boxes, int rangeEvery) {
        std::vector<std::pair<Float3, Float3>> b = boxesOver(sc, boxes, unsigned(v.size() + 5));
        v.push_back({name, std::move(sc), std::move(b), rangeEvery});
    };
    add("field.json", LoadedScene::fromFile(kScenes + "field.json"), 200, 1);
    add("snowman.json", LoadedScene::fromFile(kScenes + "snowman.json"), 200, 1);
    add("field 40x40", LoadedScene::fromFile(SDFMARCH_BIG_FIELD), 40, 2);
    add("combinations", LoadedScene::fromString(combinationsScene(), "combinations"), 300, 1);
    LoadedScene near = LoadedScene::fromString(nearScene(), "near");
    v.push_back({"near", near, nearBoxes(), 1});
    return v;
}

std::string summary(const std::string& name, const PruneReport& r) {
    return name + ": " + std::to_string(r.boxes) + " boxes, " + std::to_string(r.folds) + " folds, " +
           std::to_string(r.dropped) + " children dropped, " + std::to_string(r.kept) + " kept, " +
           std::to_string(r.points) + " range samples; bad decisions " + std::to_string(r.badDecisions) + ", bad ranges " +
           std::to_string(r.badRanges) + ", bit mismatches " + std::to_string(r.badBits);
}

TEST(PruneProofs, EveryDroppedChildCannotDecideAndThePrunedTapeKeepsEveryBit) {
    for (const PruneScene& ps : pruneScenes()) {
        const PruneReport r = pruneCheck(ps.scene, ps.boxes, 41, ps.rangeEvery);
        std::cout << "[ figures  ] " << summary(ps.name, r) << "\n";
        EXPECT_EQ(r.badDecisions, 0u) << ps.name << "\n" << r.first;
        EXPECT_EQ(r.badRanges, 0u) << ps.name << "\n" << r.first;
        EXPECT_EQ(r.badBits, 0u) << ps.name << "\n" << r.first;
        EXPECT_GT(r.dropped, 0u) << ps.name << ": the boxes make the compile drop children";
        EXPECT_GT(r.kept, 0u) << ps.name;
    }
}

// A margin of 1e-3 in the pruning (a child dropped when its lower bound is
// within 1e-3 of the fold's bound): the decision check reports it on every
// scene, and so does the bit check on the scene of close decisions.
TEST(PruneProofs, CheckersReportAPruningMarginOf1e3) {
    HookScope<float> margin(hooks::pruneMargin, 1e-3f);
    for (const PruneScene& ps : pruneScenes()) {
        const PruneReport r = pruneCheck(ps.scene, ps.boxes, 41, 1000000);
        std::cout << "[ figures  ] margin 1e-3: " << summary(ps.name, r) << "\n";
        EXPECT_GT(r.badDecisions, 0u) << ps.name;
        if (ps.name == "near") {
            EXPECT_GT(r.badBits, 0u);
        }
    }
}

// ================================================================ shadow exit

// Every bound the shadow exit's table takes, with its box.
struct ExitProbe {
    struct Entry {
        Float3 lo, hi;
        float bound;
    };
    std::mutex m;
    std::vector<Entry> entries;
    static void record(void* user, const Float3& lo, const Float3& hi, float bound) {
        ExitProbe* p = static_cast<ExitProbe*>(user);
        std::lock_guard<std::mutex> lock(p->m);
        p->entries.push_back({lo, hi, bound});
    }
};

struct ExitReport {
    std::size_t entries = 0, checked = 0, proving = 0, points = 0, violations = 0;
    std::string first;
};

// Renders the scene (loaded anew, so that no kept row serves) on each ISA with
// the probe on, hard and soft shadows, then samples the field's distance (on
// every ISA) at points of each box: no bound may exceed a value there.
ExitReport exitCheck(const std::string& text, const std::string& name, int w, int h, std::size_t maxChecked) {
    ExitReport rep;
    std::mt19937 rng(13);
    for (Isa isa : rnd::packetIsas())
        for (ShadowMode mode : {ShadowMode::Soft, ShadowMode::Hard}) {
            const LoadedScene sc = LoadedScene::fromString(text, name);
            RenderSettings s;
            sc.applySettings(s);
            s.width = w, s.height = h;
            s.stages.shadows = mode;
            ExitProbe probe;
            {
                HookScope<decltype(hooks::shadowExit.probe)> on(hooks::shadowExit.probe, &ExitProbe::record);
                HookScope<void*> user(hooks::shadowExit.user, &probe);
                std::vector<uint8_t> px(std::size_t(w) * std::size_t(h) * 4);
                RenderTarget t;
                t.rgba8 = px.data();
                render(sc, sc.camera(), s, t, rnd::options(isa, 1, 16));
            }
            rep.entries += probe.entries.size();
            // Every entry, or an even subset of them.
            const std::size_t stride = std::max<std::size_t>(1, probe.entries.size() / maxChecked);
            Points p;
            std::vector<std::size_t> owner;
            for (std::size_t e = 0; e < probe.entries.size(); e += stride) {
                const ExitProbe::Entry& en = probe.entries[e];
                if (!(en.bound > -std::numeric_limits<float>::infinity())) continue;
                ++rep.checked;
                if (en.bound > 0) ++rep.proving;
                const Points q = boxPoints(en.lo, en.hi, rng, 24, 3);
                for (std::size_t i = 0; i < q.size(); ++i) p.add(q.x[i], q.y[i], q.z[i]), owner.push_back(e);
            }
            const std::size_t n = p.size();
            rep.points += n;
            for (Isa on : rnd::packetIsas()) {
                std::vector<float> d(n), id(n), dist(n);
                sampleField(sc, on, p.x.data(), p.y.data(), p.z.data(), n, d.data(), id.data(), dist.data());
                for (std::size_t i = 0; i < n; ++i) {
                    const ExitProbe::Entry& en = probe.entries[owner[i]];
                    if (en.bound > dist[i]) {
                        if (rep.violations++ == 0) {
                            rep.first = std::string("table of ") + isaName(isa) + ", field on " + isaName(on) + ": bound " +
                                        std::to_string(en.bound) + " > " + std::to_string(dist[i]) + " in " +
                                        boxText(en.lo, en.hi);
                        }
                    }
                }
            }
        }
    return rep;
}

std::string fileText(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw std::runtime_error("cannot read " + path);
    std::string s;
    char buf[4096];
    std::size_t k;
    while ((k = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, k);
    std::fclose(f);
    return s;
}

// Ground only: the plane's bound over a box is exact (its lowest y), so a
// bound made any larger exceeds the field at the box's lower corners.
std::string groundScene() {
    return tieScene("ground", R"({"type": "union", "children": [{"type": "plane", "material": "a"},
      {"type": "translate", "offset": [0, 0.5, 0], "material": "b", "child": {"type": "sphere", "radius": 0.5}}]})");
}

struct ExitScene {
    std::string name, text;
    int w, h;
};
std::vector<ExitScene> exitScenes() {
    return {{"ground", groundScene(), 48, 32},
            {"hero.json", fileText(kScenes + "hero.json"), 48, 27},
            {"snowman.json", fileText(kScenes + "snowman.json"), 48, 27},
            {"field.json", fileText(kScenes + "field.json"), 32, 18}};
}

TEST(ShadowExitProofs, EveryBoundIsAtMostTheFieldInItsBox) {
    for (const ExitScene& es : exitScenes()) {
        const ExitReport r = exitCheck(es.text, es.name, es.w, es.h, 400);
        std::cout << "[ figures  ] " << es.name << ": " << r.entries << " bounds taken, " << r.checked << " checked ("
                  << r.proving << " positive) at " << r.points << " points; violations " << r.violations << "\n";
        EXPECT_EQ(r.violations, 0u) << es.name << ": " << r.first;
        EXPECT_GT(r.proving, 10u) << es.name << ": the table proves something";
    }
}

// A bound 1.01x too large: reported.
TEST(ShadowExitProofs, CheckerReportsABound1Point01xTooLarge) {
    HookScope<float> scale(hooks::shadowExit.boundScale, 1.01f);
    for (const ExitScene& es : exitScenes()) {
        const ExitReport r = exitCheck(es.text, es.name, es.w, es.h, 400);
        std::cout << "[ figures  ] bound x1.01: " << es.name << ": violations " << r.violations << " of " << r.checked
                  << " bounds checked\n";
        if (es.name != "field.json") {  // (the field's bounds are looser than 1%)
            EXPECT_GT(r.violations, 0u) << es.name;
        }
    }
}

// ================================================================ bound tree

// The bound tree (src/tape/bound_tree.hpp) over boxes of scenes with pruned
// tapes, near the surfaces and high above them (where shadow rays go), with
// sides from 1e-4 to 20 units. Its bound must stay at or below the field at
// points of the box on every ISA, and at or above the full tape's interval
// bound (it skips only units whose floor proves them above the bound so far);
// told `enough`, at least min(enough, the full bound); told `giveUp`, -inf
// only when the full bound is below giveUp. A scene of many units without a
// floor takes the cells' bounds instead, which must hold the same way.
struct TreeReport {
    std::size_t boxes = 0, tighter = 0, capped = 0, gaveUp = 0, points = 0;
    std::size_t violations = 0, looser = 0, badCap = 0, badGiveUp = 0;
    std::string first;
    void note(const std::string& s) {
        if (first.size() < 600) first += s + "\n";
    }
};
std::vector<std::pair<Float3, Float3>> treeBoxes(const LoadedScene& sc, unsigned seed) {
    std::vector<std::pair<Float3, Float3>> v = boxesOver(sc, 200, seed);
    Float3 lo, hi;
    detail::finiteCoreBounds(sc.program(), lo, hi);
    std::mt19937 rng(seed + 100);
    std::uniform_real_distribution<float> ux(lo.x, hi.x), uz(lo.z, hi.z), uy(hi.y, hi.y + 30), lw(-1.0f, std::log10(20.0f));
    for (int i = 0; i < 100; ++i) {
        const float w = std::pow(10.0f, lw(rng)), x = ux(rng), y = uy(rng), z = uz(rng);
        v.push_back({{x - w, y, z - w}, {x + w, y + w, z + 0.5f * w}});
    }
    return v;
}
TreeReport treeCheck(const LoadedScene& sc, const std::vector<std::pair<Float3, Float3>>& boxes) {
    TreeReport rep;
    std::mt19937 rng(17);
    const float inf = std::numeric_limits<float>::infinity();
    const detail::SceneProgram& prog = sc.program();
    Points p;
    std::vector<std::size_t> owner;
    std::vector<float> bound;  // per box: the least of its bounds that must hold
    for (const auto& [lo, hi] : boxes) {
        const std::size_t b = rep.boxes++;
        const float full = fieldBounds(sc, lo, hi).lower;
        const float L = detail::boundTreeBelow(prog, lo, hi, -inf, inf);
        if (L < full) {
            ++rep.looser;
            rep.note("looser than the full tape: " + std::to_string(L) + " < " + std::to_string(full) + " in " + boxText(lo, hi));
        }
        if (L > full) ++rep.tighter;
        float most = L;
        for (float enough : {full, 0.5f * std::fabs(full) + 1e-3f, full + 0.02f, 2.0f * std::fabs(full) + 0.1f}) {
            const float c = detail::boundTreeBelow(prog, lo, hi, -inf, enough);
            if (!(c >= std::fmin(enough, full))) {
                ++rep.badCap;
                rep.note("enough " + std::to_string(enough) + ": " + std::to_string(c) + ", full " + std::to_string(full));
            }
            if (c == enough) ++rep.capped;
            most = std::fmax(most, c);
        }
        for (float giveUp : {full + 1e-3f, 0.5f * full, full - 0.1f}) {
            const float g = detail::boundTreeBelow(prog, lo, hi, giveUp, inf);
            if (g == -inf && full > -inf) {
                ++rep.gaveUp;
                if (!(full < giveUp)) {
                    ++rep.badGiveUp;
                    rep.note("gave up at " + std::to_string(giveUp) + " with the full bound " + std::to_string(full));
                }
            } else {
                most = std::fmax(most, g);
            }
        }
        bound.push_back(most);
        const Points q = boxPoints(lo, hi, rng, 24, 3);
        for (std::size_t i = 0; i < q.size(); ++i) p.add(q.x[i], q.y[i], q.z[i]), owner.push_back(b);
    }
    const std::size_t n = p.size();
    for (Isa on : rnd::packetIsas()) {
        std::vector<float> d(n), id(n), dist(n);
        sampleField(sc, on, p.x.data(), p.y.data(), p.z.data(), n, d.data(), id.data(), dist.data());
        rep.points += n;
        for (std::size_t i = 0; i < n; ++i)
            if (bound[owner[i]] > dist[i] && rep.violations++ < 4)
                rep.note(std::string("on ") + isaName(on) + ": bound " + std::to_string(bound[owner[i]]) + " > " +
                         std::to_string(dist[i]) + " in " + boxText(boxes[owner[i]].first, boxes[owner[i]].second));
    }
    return rep;
}
// 40 mirrored pairs of spheres: units without a floor, more of them than the
// tree runs for every box (BoundTree::kMaxAlways), so the cells' tapes bound the boxes.
std::string mirrorsScene() {
    std::string groups;
    for (int i = 0; i < 40; ++i) {
        char b[400];
        std::snprintf(b, sizeof b, R"(, {"type": "translate", "offset": [%d, 0.6, %d], "material": "%s", "child": {"type": "mirror", "axes": "x", "child": {"type": "union", "children": [{"type": "translate", "offset": [0.4, 0, 0], "child": {"type": "sphere", "radius": 0.3}}, {"type": "translate", "offset": [0.3, 0.5, 0], "child": {"type": "sphere", "radius": 0.2}}]}}})",
                      (i % 8) * 2 - 7, (i / 8) * 2 - 4, i % 2 ? "a" : "b");
        groups += b;
    }
    return tieScene("mirrors", R"({"type": "union", "children": [{"type": "plane", "material": "c"})" + groups + "]}");
}
std::vector<std::pair<std::string, std::string>> treeScenes() {
    return {{"field.json", fileText(kScenes + "field.json")},
            {"field 40x40", fileText(SDFMARCH_BIG_FIELD)},
            {"combinations", combinationsScene()},
            {"mirrors", mirrorsScene()}};
}

TEST(BoundTreeProofs, BoundsHoldAtEveryPointAndAreAtLeastTheFullTapes) {
    unsigned seed = 3;
    for (const auto& [name, text] : treeScenes()) {
        const LoadedScene sc = LoadedScene::fromString(text, name);
        ASSERT_TRUE(sc.prunedTapeStats().available) << name;
        const TreeReport r = treeCheck(sc, treeBoxes(sc, seed++));
        std::cout << "[ figures  ] " << name << ": " << r.boxes << " boxes, tighter than the full tape in " << r.tighter
                  << ", capped " << r.capped << ", gave up " << r.gaveUp << ", " << r.points << " points; violations "
                  << r.violations << ", looser " << r.looser << ", bad caps " << r.badCap << ", bad give-ups "
                  << r.badGiveUp << "\n";
        EXPECT_EQ(r.violations, 0u) << name << "\n" << r.first;
        EXPECT_EQ(r.looser, 0u) << name << "\n" << r.first;
        EXPECT_EQ(r.badCap, 0u) << name << "\n" << r.first;
        EXPECT_EQ(r.badGiveUp, 0u) << name << "\n" << r.first;
        if (name != "mirrors") {  // (there the cells' tapes bound the boxes: no caps, no giving up)
            EXPECT_GT(r.capped, 50u) << name << ": caps are reached";
            EXPECT_GT(r.gaveUp, 50u) << name << ": give-ups happen";
        } else {
            EXPECT_EQ(r.tighter, 0u) << name << ": the cells' bounds are the full tape's";
        }
    }
}

// Floors raised by 0.05 (every unit's slack lowered): the checker reports
// bounds above the field on the fields.
TEST(BoundTreeProofs, CheckerReportsFloorsRaisedBy0Point05) {
    HookScope<float> shift(detail::boundTreeSlackShift, -0.05f);
    unsigned seed = 3;
    for (const auto& [name, text] : treeScenes()) {
        const LoadedScene sc = LoadedScene::fromString(text, name);  // a new tree, built with the shift
        const TreeReport r = treeCheck(sc, treeBoxes(sc, seed++));
        std::cout << "[ figures  ] floors + 0.05: " << name << ": violations " << r.violations << ", looser " << r.looser << "\n";
        if (name == "field.json" || name == "field 40x40") {  // (the others' floors are looser than 0.05, or unused)
            EXPECT_GT(r.violations, 0u) << name;
        }
    }
}

// ================================================================ skipped parts

struct GateReport {
    uint64_t lanes = 0, boundAbovePart = 0, skipNotAbove = 0, skipped = 0;
    std::vector<uint8_t> pixels;
};
GateReport gateCheck(Isa isa, PacketMode mode, const Camera& cam, int w, int h) {
    gate_check::lanesChecked = 0;
    gate_check::boundAbovePart = 0;
    gate_check::skipNotAbove = 0;
    RenderSettings s;
    s.width = w, s.height = h;
    GateReport rep;
    rep.pixels.resize(std::size_t(w) * std::size_t(h) * 4);
    RenderTarget t;
    t.rgba8 = rep.pixels.data();
    RenderOptions o = rnd::options(isa, 1, 16);
    o.packets = mode;
    const RenderStats st = render(gate_check::CheckedHeroScene{}, cam, s, t, o);
    rep.lanes = gate_check::lanesChecked;
    rep.boundAbovePart = gate_check::boundAbovePart;
    rep.skipNotAbove = gate_check::skipNotAbove;
    rep.skipped = st.partsSkipped;
    return rep;
}
std::vector<std::pair<std::string, Camera>> gateCameras() {
    Camera low = Camera::heroDefault();
    low.ro = {6.5f, 0.35f, 3.0f};  // grazing the ground
    Camera above = Camera::heroDefault();
    above.ro = {0.5f, 9.0f, 0.6f};
    return {{"default", Camera::heroDefault()}, {"grazing", low}, {"above", above}};
}

TEST(PartGateProofs, EveryBoundIsAtMostThePartAndEverySkipIsAboveTheUnion) {
    for (Isa isa : rnd::packetIsas())
        for (PacketMode mode : {PacketMode::Stream, PacketMode::Plain})
            for (const auto& cam : gateCameras()) {
                const GateReport r = gateCheck(isa, mode, cam.second, 96, 54);
                const std::string what = std::string(isaName(isa)) + " " + packetModeName(mode) + " " + cam.first;
                std::cout << "[ figures  ] gate, " << what << ": " << r.lanes << " lanes checked, " << r.skipped
                          << " part evaluations skipped\n";
                EXPECT_EQ(r.boundAbovePart, 0u) << what << ", of " << r.lanes << " lanes";
                EXPECT_EQ(r.skipNotAbove, 0u) << what;
                EXPECT_GT(r.lanes, 10000u) << what << ": the gate is asked";
                EXPECT_GT(r.skipped, 1000u) << what << ": the gate skips";
                // The check changes nothing: the hero's own bytes.
                std::vector<uint8_t> hero(r.pixels.size());
                RenderSettings s;
                s.width = 96, s.height = 54;
                RenderTarget t;
                t.rgba8 = hero.data();
                RenderOptions o = rnd::options(isa, 1, 16);
                o.packets = mode;
                render(HeroScene{}, cam.second, s, t, o);
                EXPECT_TRUE(rnd::sameBytes(hero, r.pixels)) << what;
            }
}

// The gate's distance `far` 1% short (a lower bound 1% of t too large): reported.
TEST(PartGateProofs, CheckerReportsAGateDistance1PercentShort) {
    HookScope<float> scale(hooks::partGateFarScale, 0.99f);
    for (Isa isa : rnd::packetIsas()) {
        const GateReport r = gateCheck(isa, PacketMode::Stream, Camera::heroDefault(), 96, 54);
        std::cout << "[ figures  ] gate distance x0.99, " << isaName(isa) << ": bound above the part on " << r.boundAbovePart
                  << " of " << r.lanes << " lanes, skips not above the union " << r.skipNotAbove << "\n";
        EXPECT_GT(r.boundAbovePart, 0u) << isaName(isa);
    }
}

}  // namespace
