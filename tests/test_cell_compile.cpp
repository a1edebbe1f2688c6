// The octree cells' compiles (tape_compiler.cpp, compilePrunedTapes): the
// tapes and kept sets of a fixed set of cells of field, scatter and mixed
// scenes against hashes recorded with the compiler as it was before its cost
// was made to follow what a cell keeps. Any change to what a cell keeps, to
// the order of its code or to a single instruction's bytes shows here: the
// tapes must stay the same bits, so the images and counts do too.
//
// The scenes: scenes/field.json and snowman.json, a 24 x 24 field and a
// scatter of 4,000 capsules (generated at build time, tests/cell_compile.cmake),
// and a generated scene of every combination and point modifier.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "scene_file/program.hpp"
#include "sdfmarch/detail/testing_hooks.hpp"
#include "sdfmarch/scene_file.hpp"
#include "tape/cell_compile.hpp"
#include "tape/prune_trace.hpp"

using namespace sdfmarch;
using detail::TapeInstr;

namespace {

const std::string kScenes = std::string(SDFMARCH_SOURCE_DIR) + "/scenes/";

struct Hash {
    uint64_t h = 1469598103934665603ull;  // FNV-1a
    void add(const void* p, std::size_t n) {
        const unsigned char* b = static_cast<const unsigned char*>(p);
        for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
    }
    template <class T>
    void addVec(const std::vector<T>& v) {
        const uint64_t n = v.size();
        add(&n, sizeof n);
        add(v.data(), v.size() * sizeof(T));
    }
};

// A float in [0, 1) from the generator's raw output (the same on every standard library).
float unit(std::mt19937& rng) { return float(rng() >> 8) * 0x1p-24f; }

// Every combination and point modifier, nested, objects close together.
std::string mixedScene() {
    std::mt19937 rng(7);
    auto u = [&] { return 2.0f * unit(rng) - 1.0f; };
    const char* prims[] = {R"({"type": "sphere", "radius": 0.3})", R"({"type": "box", "half-size": [0.25, 0.2, 0.3]})",
                           R"({"type": "torus", "major-radius": 0.25, "minor-radius": 0.08})",
                           R"({"type": "octahedron", "size": 0.35})",
                           R"({"type": "cylinder", "half-height": 0.3, "radius": 0.15})",
                           R"({"type": "ellipsoid", "radii": [0.3, 0.2, 0.25]})",
                           R"({"type": "capsule", "a": [-0.2, 0, 0], "b": [0.2, 0.1, 0], "radius": 0.1})",
                           R"({"type": "cone", "half-height": 0.3, "radius-bottom": 0.2, "radius-top": 0.05})",
                           R"({"type": "box-frame", "half-size": [0.3, 0.25, 0.2], "edge": 0.03})",
                           R"({"type": "round-box", "half-size": [0.2, 0.2, 0.2], "radius": 0.05})"};
    const char* mats[] = {"a", "b", "c"};
    int k = 0;
    auto leaf = [&]() {
        char b[400];
        const int turn = k % 3;
        if (turn == 0) {
            std::snprintf(b, sizeof b, R"({"type": "translate", "offset": [%.3f, %.3f, %.3f], "material": "%s", "child": %s})",
                          0.4 * u(), 0.3 * u(), 0.4 * u(), mats[k % 3], prims[k % 10]);
        } else if (turn == 1) {
            std::snprintf(b, sizeof b,
                          R"({"type": "translate", "offset": [%.3f, %.3f, %.3f], "material": "%s", "child": {"type": "rotate", "euler": [%.0f, %.0f, 0], "child": %s}})",
                          0.4 * u(), 0.3 * u(), 0.4 * u(), mats[k % 3], 40 * u(), 90 * u(), prims[k % 10]);
        } else {
            std::snprintf(b, sizeof b,
                          R"({"type": "translate", "offset": [%.3f, %.3f, %.3f], "material": "%s", "child": {"type": "scale", "factor": %.2f, "child": %s}})",
                          0.4 * u(), 0.3 * u(), 0.4 * u(), mats[k % 3], 1.0 + 0.3 * u(), prims[k % 10]);
        }
        ++k;
        return std::string(b);
    };
    auto three = [&] { return leaf() + "," + leaf() + "," + leaf(); };
    auto group = [&](int kind) -> std::string {
        switch (kind % 11) {
            case 0: return R"({"type": "union", "children": [)" + three() + "]}";
            case 1: return R"({"type": "intersection", "children": [)" + three() + "]}";
            case 2: return R"({"type": "subtraction", "children": [)" + three() + "]}";
            case 3:
                return R"({"type": "smooth-union", "k": 0.1, "children": [)" + leaf() + R"(, {"type": "union", "children": [)" +
                       leaf() + "," + leaf() + "]}]}";
            case 4: return R"({"type": "mirror", "axes": "xz", "child": {"type": "union", "children": [)" + three() + "]}}";
            case 5:
                return R"({"type": "repeat", "period": [0.9, 0, 0], "count": [2, 0, 0], "child": {"type": "union", "children": [)" +
                       three() + "]}}";
            case 6:
                return R"({"type": "union", "children": [{"type": "subtraction", "children": [)" + leaf() + "," + leaf() +
                       R"(]}, {"type": "intersection", "children": [)" + leaf() + "," + leaf() + "]}, " + leaf() + "]}";
            case 7:
                return R"({"type": "rotate", "euler": [0, 25, 10], "child": {"type": "union", "children": [)" + three() +
                       R"(, {"type": "union", "children": [)" + three() + "]}]}}";
            case 8:
                return R"({"type": "round", "radius": 0.04, "child": {"type": "union", "children": [)" + three() + "]}}";
            case 9:
                return R"({"type": "onion", "thickness": 0.03, "child": {"type": "intersection", "children": [)" + three() +
                       "]}}";
            default:
                return R"({"type": "scale", "factor": 1.2, "child": {"type": "union", "children": [{"type": "union", "children": [)" +
                       three() + "]}, " + leaf() + "]}}";
        }
    };
    std::string rows;
    for (int j = 0; j < 5; ++j) {
        std::string row;
        for (int i = 0; i < 8; ++i) {
            char b[120];
            std::snprintf(b, sizeof b, R"({"type": "translate", "offset": [%.2f, 0.5, %.2f], "child": )", (i - 3.5) * 1.1,
                          (j - 2.0) * 1.1);
            row += std::string(row.empty() ? "" : ",") + b + group(i + 3 * j) + "}";
        }
        rows += std::string(rows.empty() ? "" : ",") + R"({"type": "union", "children": [)" + row + "]}";
    }
    return R"({"sdfmarch": 1, "name": "mixed", "materials": {"a": {"type": "solid", "color": [1, 0, 0]},
        "b": {"type": "solid", "color": [0, 1, 0]}, "c": {"type": "solid", "color": [0, 0, 1]}},
        "scene": {"type": "union", "children": [{"type": "plane", "material": "c"}, )" +
           rows + "]}}";
}

struct CellHashes {
    uint64_t chained = 0;     // each cell from its parent's kept set
    uint64_t skipped = 0;     // each cell from its grandparent's kept set
    uint64_t unchained = 0;   // each cell from the whole scene
    uint64_t cellTapes = 0;   // compileCellTape, each cell from its parent's kept set
    std::size_t cells = 0, instructions = 0, kept = 0;
};

// The cells of an octree like RegionTapes::forScene's (a cube four times the
// finite parts' extent) on the paths from the root to the leaves of level
// `levels` holding `paths` pseudo-random points of the finite parts' box.
CellHashes hashCells(const LoadedScene& scene, int levels, int paths, unsigned seed) {
    const detail::SceneProgram& prog = scene.program();
    Float3 lo, hi;
    EXPECT_TRUE(detail::finiteCoreBounds(prog, lo, hi));
    const float extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-3f});
    const float size = 4.0f * extent;
    const float origin[3] = {0.5f * (lo.x + hi.x) - 0.5f * size, 0.5f * (lo.y + hi.y) - 0.5f * size,
                             0.5f * (lo.z + hi.z) - 0.5f * size};
    const float l[3] = {lo.x, lo.y, lo.z}, h[3] = {hi.x, hi.y, hi.z};
    auto box = [&](int level, const int* idx, Float3& blo, Float3& bhi) {
        const float cell = size / float(1 << level);
        float a[3], b[3];
        for (int k = 0; k < 3; ++k) {
            const float m = cell * 0x1p-10f;
            a[k] = origin[k] + cell * float(idx[k]) - m;
            b[k] = origin[k] + cell * float(idx[k] + 1) + m;
        }
        blo = {a[0], a[1], a[2]};
        bhi = {b[0], b[1], b[2]};
    };
    struct Done {
        std::vector<int32_t> kept;
    };
    std::map<std::tuple<int, int, int, int>, Done> done;
    Hash chained, skipped, unchained, cellTapes;
    CellHashes r;
    std::mt19937 rng(seed);
    for (int p = 0; p < paths; ++p) {
        float pt[3];
        for (int k = 0; k < 3; ++k) pt[k] = l[k] + (h[k] - l[k]) * unit(rng);
        const std::vector<int32_t>* parentKept = nullptr;
        const std::vector<int32_t>* grandKept = nullptr;
        for (int level = 0; level <= levels; ++level) {
            int idx[3];
            for (int k = 0; k < 3; ++k) idx[k] = int((pt[k] - origin[k]) / size * float(1 << level));
            const auto key = std::make_tuple(level, idx[0], idx[1], idx[2]);
            auto it = done.find(key);
            if (it == done.end()) {
                Float3 blo, bhi;
                box(level, idx, blo, bhi);
                std::vector<TapeInstr> tape, dist;
                Done d;
                detail::compilePrunedTapes(prog, blo, bhi, tape, dist, parentKept, &d.kept);
                chained.add(&key, sizeof key);
                chained.addVec(tape);
                chained.addVec(dist);
                chained.addVec(d.kept);
                r.cells += 1;
                r.instructions += tape.size();
                r.kept += d.kept.size();
                // The region tapes' own entry: the same tape and kept set.
                std::vector<int32_t> cellKept;
                const std::vector<TapeInstr> cellTape = detail::compileCellTape(prog, blo, bhi, parentKept, cellKept);
                EXPECT_EQ(cellTape.size(), tape.size());
                EXPECT_TRUE(cellTape.size() == tape.size() &&
                            std::memcmp(cellTape.data(), tape.data(), tape.size() * sizeof(TapeInstr)) == 0);
                EXPECT_EQ(cellKept, d.kept);
                cellTapes.add(&key, sizeof key);
                cellTapes.addVec(cellTape);
                cellTapes.addVec(cellKept);
                if (grandKept) {
                    std::vector<int32_t> k2;
                    detail::compilePrunedTapes(prog, blo, bhi, tape, dist, grandKept, &k2);
                    skipped.add(&key, sizeof key);
                    skipped.addVec(tape);
                    skipped.addVec(k2);
                }
                if (level % 3 == 0) {
                    std::vector<int32_t> k3;
                    detail::compilePrunedTapes(prog, blo, bhi, tape, dist, nullptr, &k3);
                    unchained.add(&key, sizeof key);
                    unchained.addVec(tape);
                    unchained.addVec(k3);
                }
                it = done.emplace(key, std::move(d)).first;
            }
            grandKept = parentKept;
            parentKept = &it->second.kept;
        }
    }
    r.chained = chained.h;
    r.skipped = skipped.h;
    r.unchained = unchained.h;
    r.cellTapes = cellTapes.h;
    return r;
}

struct Expected {
    const char* name;
    uint64_t chained, skipped, unchained;
    std::size_t cells, instructions, kept;
};

void check(const std::string& name, const LoadedScene& scene, int levels, int paths, const Expected& e) {
    const CellHashes r = hashCells(scene, levels, paths, 11);
    char got[300];
    std::snprintf(got, sizeof got, "{\"%s\", 0x%016llxull, 0x%016llxull, 0x%016llxull, %zu, %zu, %zu}", name.c_str(),
                  (unsigned long long)r.chained, (unsigned long long)r.skipped, (unsigned long long)r.unchained, r.cells,
                  r.instructions, r.kept);
    std::printf("[ figures  ] %s\n", got);
    EXPECT_EQ(r.cells, e.cells) << got;
    EXPECT_EQ(r.instructions, e.instructions) << got;
    EXPECT_EQ(r.kept, e.kept) << got;
    EXPECT_EQ(r.chained, e.chained) << got;
    EXPECT_EQ(r.skipped, e.skipped) << got;
    EXPECT_EQ(r.unchained, e.unchained) << got;
}

// Recorded with the compiler before its cost followed what a cell keeps
// (every fold's children compiled apart, each child's range from a run of its code).
const Expected kExpected[] = {
    {"field.json", 0xbf54ce7dd7f5312aull, 0xc023049e9e632d46ull, 0x248bcdd4af24a6ecull, 267, 15649, 12351},
    {"snowman.json", 0x36e43e36dfe67eb4ull, 0x301915de49fed894ull, 0x0a789b4ec192f895ull, 99, 1174, 426},
    {"field 24x24", 0x545fcdae88b4a97eull, 0x728045868f56c9a9ull, 0xddd8e590eb68e118ull, 345, 57351, 40258},
    {"scatter 4000", 0x4220a1b146c7ef96ull, 0xaa4b4b01e9767e69ull, 0xbbc8cff6945fe4bcull, 336, 107253, 106917},
    {"mixed", 0x0a8a141eb1c7c150ull, 0xfd3e6d0ebedcc49cull, 0x4ec7d38249ac2aa7ull, 397, 24706, 22407},
};

}  // namespace

TEST(CellCompile, FieldTapesAreTheRecordedOnes) {
    check("field.json", LoadedScene::fromFile(kScenes + "field.json"), 7, 80, kExpected[0]);
    check("snowman.json", LoadedScene::fromFile(kScenes + "snowman.json"), 7, 20, kExpected[1]);
}

TEST(CellCompile, BigFieldTapesAreTheRecordedOnes) {
    check("field 24x24", LoadedScene::fromFile(SDFMARCH_CELL_FIELD), 8, 80, kExpected[2]);
}

TEST(CellCompile, ScatterTapesAreTheRecordedOnes) {
    check("scatter 4000", LoadedScene::fromFile(SDFMARCH_CELL_SCATTER), 9, 60, kExpected[3]);
}

TEST(CellCompile, MixedCombinationTapesAreTheRecordedOnes) {
    check("mixed", LoadedScene::fromString(mixedScene(), "mixed"), 7, 150, kExpected[4]);
}

// The hashes see a change of a single decision: with the tests' unsound
// pruning margin (a child dropped when its bound is within 1e-3 of deciding
// the fold) the same cells give other tapes.
TEST(CellCompile, AMarginOf1e3InThePruningChangesTheHashes) {
    float& margin = detail::testing::pruneMargin;
    const float saved = margin;
    margin = 1e-3f;
    const CellHashes field = hashCells(LoadedScene::fromFile(SDFMARCH_CELL_FIELD), 8, 80, 11);
    const CellHashes scatter = hashCells(LoadedScene::fromFile(SDFMARCH_CELL_SCATTER), 9, 60, 11);
    const CellHashes mixed = hashCells(LoadedScene::fromString(mixedScene(), "mixed"), 7, 150, 11);
    margin = saved;
    EXPECT_NE(field.chained, kExpected[2].chained);
    EXPECT_NE(scatter.chained, kExpected[3].chained);
    EXPECT_NE(mixed.chained, kExpected[4].chained);
}

// A fold's range is taken from its kept children's ranges, not from a run of
// its code: over boxes of every size in the mixed scene and the 24 x 24
// field, every examined child's range (as the decision used it) has the bits
// of the interval run of the child's code on the fold's box.
TEST(CellCompile, EveryChildsRangeIsTheIntervalRunOfItsCode) {
    std::size_t checked = 0, folds = 0;
    for (const LoadedScene& scene :
         {LoadedScene::fromString(mixedScene(), "mixed"), LoadedScene::fromFile(SDFMARCH_CELL_FIELD)}) {
        const detail::SceneProgram& prog = scene.program();
        Float3 lo, hi;
        ASSERT_TRUE(detail::finiteCoreBounds(prog, lo, hi));
        std::mt19937 rng(5);
        for (int b = 0; b < 120; ++b) {
            const float side = (hi.x - lo.x) * std::pow(2.0f, -float(b % 10));
            const Float3 c{lo.x + (hi.x - lo.x) * unit(rng), lo.y + (hi.y - lo.y) * unit(rng), lo.z + (hi.z - lo.z) * unit(rng)};
            const Float3 blo{c.x - 0.5f * side, c.y - 0.5f * side, c.z - 0.5f * side};
            const Float3 bhi{c.x + 0.5f * side, c.y + 0.5f * side, c.z + 0.5f * side};
            std::vector<TapeInstr> tape, dist;
            std::vector<detail::PruneFold> trace;
            detail::compilePrunedTapesTraced(prog, blo, bhi, tape, dist, trace);
            for (const detail::PruneFold& f : trace) {
                ++folds;
                for (const detail::PruneFold::Child& ch : f.children) {
                    if (!ch.examined || ch.code.empty()) continue;
                    const detail::TapeRange r = detail::tapeRange(ch.code.data(), f.lo, f.hi);
                    EXPECT_EQ(std::memcmp(&r.lo, &ch.range.lo, sizeof r.lo), 0) << "node " << ch.node << ": " << r.lo << " vs " << ch.range.lo;
                    EXPECT_EQ(std::memcmp(&r.hi, &ch.range.hi, sizeof r.hi), 0) << "node " << ch.node << ": " << r.hi << " vs " << ch.range.hi;
                    ++checked;
                }
            }
        }
    }
    std::printf("[ figures  ] %zu folds, %zu children's ranges checked\n", folds, checked);
    EXPECT_GT(checked, 1000u);
}
