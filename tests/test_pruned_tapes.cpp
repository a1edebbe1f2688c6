// Pruned tapes (src/tape/region_tapes.hpp, RenderSettings::pruneTapes): a
// scene file's tape pruned to a box gives the same bits as the full tape at
// every point of the box (distance, id and the distance-only tape), on every
// ISA; pruning drops most of a large scene's tape near any one object; a
// render with pruned tapes is byte-identical to one without, with the same
// step and sample counts, for every tile size and thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "sdfmarch/detail/hit_order.hpp"
#include "sdfmarch/detail/testing_hooks.hpp"
#include "sdfmarch/scene_file.hpp"
#include "sdfmarch/sdfmarch.hpp"

#include "primitive_nodes.hpp"
#include "render_support.hpp"

using namespace sdfmarch;
using rnd::packetIsas;
using rnd::options;

namespace {

const std::string kScenes = std::string(SDFMARCH_SOURCE_DIR) + "/scenes/";

// A generated scene of every combination (sharp and smooth, nested), point
// modifier and primitive, with several materials, well over the pruning
// threshold: a 6 x 6 grid of groups over a plane.
std::string mixedScene() {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const char* mats[] = {"red", "blue", "pal", "stripes"};
    auto prim = [&](int k) { return std::string(test_scenes::kPrimitiveNodes[k % test_scenes::kPrimitiveKinds]); };
    auto at = [&](float x, float y, float z, const std::string& child, const char* mat) {
        char b[160];
        std::snprintf(b, sizeof b, R"({"type": "translate", "offset": [%.3f, %.3f, %.3f], "material": "%s", "child": )", x,
                      y, z, mat);
        return std::string(b) + child + "}";
    };
    std::string groups;
    int k = 0;
    for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 6; ++i, ++k) {
            const float x = (float(i) - 2.5f) * 1.3f, z = (float(j) - 2.5f) * 1.3f;
            const char* m = mats[k % 4];
            std::string g;
            switch (k % 8) {
                case 0:  // union of three, one rotated
                    g = R"({"type": "union", "children": [)" + at(-0.25f, 0, 0, prim(k), "red") + "," +
                        at(0.25f, 0.1f, 0, R"({"type": "rotate", "euler": [20, 30, 0], "child": )" + prim(k + 1) + "}", "blue") +
                        "," + at(0, 0.4f, 0.1f, prim(k + 2), "pal") + "]}";
                    break;
                case 1:  // subtraction with two cutters
                    g = R"({"type": "subtraction", "children": [)" + at(0, 0, 0, R"({"type": "box", "half-size": [0.4, 0.4, 0.4]})", m) +
                        "," + at(0, 0.35f, 0, R"({"type": "sphere", "radius": 0.3})", "red") + "," +
                        at(0.4f, 0, 0, R"({"type": "cylinder", "half-height": 0.5, "radius": 0.15})", "blue") + "]}";
                    break;
                case 2:  // intersection of three
                    g = R"({"type": "intersection", "children": [)" + at(0, 0, 0, R"({"type": "sphere", "radius": 0.45})", m) + "," +
                        at(0.05f, 0, 0, R"({"type": "box", "half-size": [0.35, 0.35, 0.35]})", "pal") + "," +
                        at(0, 0.1f, 0, R"({"type": "octahedron", "size": 0.6})", "stripes") + "]}";
                    break;
                case 3:  // smooth union around a sharp union
                    g = R"({"type": "smooth-union", "k": 0.15, "children": [)" + at(-0.2f, 0, 0, prim(k), m) + "," +
                        R"({"type": "union", "children": [)" + at(0.2f, 0, 0, prim(k + 3), "blue") + "," +
                        at(0.2f, 0.35f, 0, prim(k + 4), "red") + "]}]}";
                    break;
                case 4:  // mirror of a union
                    g = R"({"type": "mirror", "axes": "xz", "child": {"type": "union", "children": [)" +
                        at(0.25f, 0, 0.25f, prim(k), m) + "," + at(0.2f, 0.3f, 0.15f, prim(k + 5), "pal") + "]}}";
                    break;
                case 5:  // limited repetition of a union
                    g = R"({"type": "repeat", "period": [0.45, 0, 0], "count": [1, 0, 0], "child": {"type": "union", "children": [)" +
                        at(0, 0, 0, R"({"type": "sphere", "radius": 0.15})", m) + "," +
                        at(0, 0.25f, 0, R"({"type": "box", "half-size": [0.1, 0.1, 0.1]})", "red") + "]}}";
                    break;
                case 6:  // scaled onion of a subtraction, rounded union
                    g = R"({"type": "union", "children": [{"type": "scale", "factor": 0.7, "child": {"type": "onion", "thickness": 0.04, "child": )"
                        R"({"type": "subtraction", "children": [)" +
                        at(0, 0, 0, R"({"type": "sphere", "radius": 0.5})", m) + "," +
                        at(0, 0.45f, 0, R"({"type": "box", "half-size": [0.6, 0.3, 0.6]})", "blue") + "]}}}," +
                        R"({"type": "round", "radius": 0.03, "child": )" + at(0.3f, 0.1f, 0.3f, prim(k), "pal") + "}]}";
                    break;
                default:  // smooth intersection and smooth subtraction
                    g = R"({"type": "smooth-subtraction", "k": 0.1, "children": [{"type": "smooth-intersection", "k": 0.1, "children": [)" +
                        at(0, 0, 0, R"({"type": "sphere", "radius": 0.4})", m) + "," +
                        at(0, 0, 0, R"({"type": "box", "half-size": [0.33, 0.33, 0.33]})", "red") + "]}," +
                        at(0, 0.3f, 0, R"({"type": "cylinder", "half-height": 0.3, "radius": 0.12})", "blue") + "]}";
                    break;
            }
            const float y = 0.45f + 0.1f * u(rng);
            groups += (groups.empty() ? "" : ",\n") + at(x, y, z, g, m);
        }
    return R"({"sdfmarch": 1, "name": "mixed",
      "camera": {"target": [0, 0.4, 0], "radius": 9, "yaw": 35, "pitch": 28, "fov": 50},
      "materials": {
        "ground": {"type": "checker"}, "red": {"type": "solid", "color": [0.6, 0.1, 0.08]},
        "blue": {"type": "solid", "color": [0.1, 0.2, 0.6]}, "pal": {"type": "palette"},
        "stripes": {"type": "stripes", "frequency": 9}},
      "scene": {"type": "union", "children": [{"type": "plane", "material": "ground"},
        {"type": "union", "children": [)" +
           groups + "]}]}}";
}

struct Samples {
    std::vector<float> d, id, dist;
};
Samples sample(const LoadedScene& s, Isa isa, const std::vector<float>& x, const std::vector<float>& y,
               const std::vector<float>& z, bool pruned) {
    Samples r;
    const std::size_t n = x.size();
    r.d.resize(n), r.id.resize(n), r.dist.resize(n);
    sampleField(s, isa, x.data(), y.data(), z.data(), n, r.d.data(), r.id.data(), r.dist.data(), pruned);
    return r;
}
bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

void expectSameStats(const RenderStats& a, const RenderStats& b, const std::string& what) {
    EXPECT_EQ(a.primarySteps, b.primarySteps) << what;
    for (int s = 0; s < StageCount; ++s) {
        EXPECT_EQ(a.stage[s].samples, b.stage[s].samples) << what << " stage " << s;
        EXPECT_EQ(a.stage[s].laneSlots, b.stage[s].laneSlots) << what << " stage " << s;
    }
}

// Pruned against the full tape: the same counts but the shadow march's. The
// shadow exit bounds the field over boxes with the tape of a cell holding
// each box, which folds fewer children than the full tape: its bounds are as
// tight or tighter, so it may stop shadow rays sooner, never later. The
// primary march's lane slots differ too: on pruned tapes long camera rays
// are parked and regrouped (docs/renderer.md 4.5), which changes which rays
// share a packet, never a ray's steps.
void expectSameStatsButFewerShadowSamples(const RenderStats& full, const RenderStats& pruned, const std::string& what) {
    EXPECT_EQ(full.primarySteps, pruned.primarySteps) << what;
    for (int s = 0; s < StageCount; ++s) {
        if (s == StageShadow) {
            EXPECT_LE(pruned.stage[s].samples, full.stage[s].samples) << what;
            continue;
        }
        EXPECT_EQ(full.stage[s].samples, pruned.stage[s].samples) << what << " stage " << s;
        if (s != StagePrimary) {
            EXPECT_EQ(full.stage[s].laneSlots, pruned.stage[s].laneSlots) << what << " stage " << s;
        }
    }
}

// A 64x36 render of sc with its own settings, pruned or on the full tape, into rgba.
RenderStats renderSmall(const LoadedScene& sc, bool prune, Isa isa, int threads, int tile, std::vector<uint8_t>& rgba) {
    RenderSettings s;
    sc.applySettings(s);
    s.width = 64;
    s.height = 36;
    s.pruneTapes = prune;
    rgba.assign(std::size_t(s.width) * std::size_t(s.height) * 4, 0);
    RenderTarget t;
    t.rgba8 = rgba.data();
    return render(sc, sc.camera(), s, t, options(isa, threads, tile));
}

// A field of n x n plinths, each with a sphere and a box on it, over the
// plane, in rows of unions as scripts/gen_field_scene.py writes them: about
// 2 n^2 primitives.
std::string bigField(int n) {
    std::string rows;
    for (int j = 0; j < n; ++j) {
        std::string row;
        for (int i = 0; i < n; ++i) {
            const float x = (float(i) - 0.5f * float(n - 1)) * 1.6f, z = (float(j) - 0.5f * float(n - 1)) * 1.6f;
            const float h = 0.1f + 0.05f * float((i * 7 + j * 3) % 5);
            char b[400];
            std::snprintf(b, sizeof b,
                          R"(%s{"type": "translate", "offset": [%.3f, %.3f, %.3f], "child": {"type": "round-box", "half-size": [0.55, %.3f, 0.55], "radius": 0.05}},)"
                          R"({"type": "translate", "offset": [%.3f, %.3f, %.3f], "material": "%s", "child": %s})",
                          row.empty() ? "" : ",", x, h, z, h, x, 2 * h + 0.35f, z, (i + j) % 2 ? "red" : "blue",
                          (i + 2 * j) % 3 ? R"({"type": "sphere", "radius": 0.3})" : R"({"type": "box", "half-size": [0.25, 0.25, 0.25]})");
            row += b;
        }
        rows += std::string(rows.empty() ? "" : ",") + R"({"type": "union", "children": [)" + row + "]}";
    }
    return R"({"sdfmarch": 1, "name": "big field",
      "camera": {"target": [0, 0.4, 1], "radius": 13, "yaw": 30, "pitch": 30, "fov": 55},
      "settings": {"tmax": 60, "shadow-exit-cell": 32},
      "materials": {"ground": {"type": "checker"}, "red": {"type": "solid", "color": [0.55, 0.08, 0.06]},
                    "blue": {"type": "solid", "color": [0.06, 0.16, 0.40]}},
      "scene": {"type": "union", "children": [{"type": "plane", "material": "ground"},
        {"type": "union", "children": [)" + rows + "]}]}}";
}

}  // namespace

TEST(PrunedTapes, OnByDefaultAndANamedSetting) {
    rnd::expectOnOffSetting("prune-tapes", &RenderSettings::pruneTapes, true);
}

// Near one plinth of the field, the tape keeps a few of its 299 primitives;
// a box over the whole scene keeps them all; a bad box is an error.
TEST(PrunedTapes, ABoxNearOneObjectKeepsAFewPrimitives) {
    const LoadedScene field = LoadedScene::fromFile(kScenes + "field.json");
    const std::size_t full = field.tapeLength();
    // The plinth of row 5, column 5 is at x = z = (5 - 5.5) * 1.6 = -0.8.
    const std::size_t near = field.prunedTapeLength({-1.0f, 0.0f, -1.0f}, {-0.6f, 0.5f, -0.6f});
    const std::size_t all = field.prunedTapeLength({-20, -1, -20}, {20, 5, 20});
    std::cout << "[ figures  ] field.json: full tape " << full << ", pruned near one plinth " << near
              << ", over the whole scene " << all << "\n";
    EXPECT_LT(near * 10, full);
    EXPECT_GE(near, 3u);  // the plane, the plinth, its object at least
    EXPECT_EQ(all, full);
    EXPECT_EQ(field.prunedTapeListing({-20, -1, -20}, {20, 5, 20}), field.tapeListing());
    EXPECT_THROW(field.prunedTapeLength({1, 0, 0}, {0, 1, 1}), std::invalid_argument);
    EXPECT_TRUE(field.prunedTapeStats().available);
    // A small scene runs the full tape.
    EXPECT_FALSE(LoadedScene::fromFile(kScenes + "hero.json").prunedTapeStats().available);
}

// A union nested in unions prunes against the whole chain's bound, not only
// its siblings': min is associative, so a leaf above the nearest surface
// everywhere in the box never decides the outer result either. Here the inner
// union's nearest sphere would win among its siblings, yet the outer sphere
// (and then the plane) is nearer everywhere in the box: the inner union goes
// entirely, and a leaf of a deeper union goes while its siblings stay. The
// bits at points in the box stay those of the full tape.
TEST(PrunedTapes, NestedUnionsPruneAgainstTheWholeChain) {
    const std::string text = R"({"sdfmarch": 1, "name": "chain",
      "materials": {"a": {"type": "solid", "color": [0.6, 0.1, 0.1]}, "b": {"type": "solid", "color": [0.1, 0.1, 0.6]}},
      "scene": {"type": "union", "children": [
        {"type": "translate", "offset": [0, 0, 0], "material": "a", "child": {"type": "sphere", "radius": 1}},
        {"type": "translate", "offset": [0, 0, 0], "material": "b", "child": {"type": "union", "children": [
          {"type": "translate", "offset": [3, 0, 0], "child": {"type": "sphere", "radius": 1}},
          {"type": "translate", "offset": [6, 0, 0], "child": {"type": "sphere", "radius": 1}}]}},
        {"type": "union", "children": [
          {"type": "translate", "offset": [0, 1.5, 0], "material": "b", "child": {"type": "sphere", "radius": 0.4}},
          {"type": "union", "children": [
            {"type": "translate", "offset": [0, -1.5, 0], "material": "a", "child": {"type": "box", "half-size": [0.3, 0.3, 0.3]}},
            {"type": "translate", "offset": [0, 5, 0], "material": "b", "child": {"type": "sphere", "radius": 0.5}}]}]}]}})";
    const LoadedScene sc = LoadedScene::fromString(text, "chain");
    const std::size_t full = sc.tapeLength();
    // Inside the first sphere: its distance is at most -0.65 there, every other leaf at least 0.4.
    const std::string inside = sc.prunedTapeListing({-0.2f, -0.2f, -0.2f}, {0.2f, 0.2f, 0.2f});
    EXPECT_EQ(sc.prunedTapeLength({-0.2f, -0.2f, -0.2f}, {0.2f, 0.2f, 0.2f}), 2u) << inside;  // the sphere and the end
    // Between the first sphere and the box below it (both within 0.2 of every point): those two stay;
    // the box's sibling in the deepest union (4.4 away), the sphere at y = 1.5 (2 away) and the
    // spheres at x = 3, 6 go: the sphere, a push, the box, its pop and the end.
    const Float3 lo{-0.1f, -1.15f, -0.1f}, hi{0.1f, -1.05f, 0.1f};
    const std::string between = sc.prunedTapeListing(lo, hi);
    std::cout << "[ figures  ] chain: full tape " << full << " instructions, inside the first sphere 2, between it and the box "
              << sc.prunedTapeLength(lo, hi) << "\n";
    EXPECT_EQ(full, 13u);
    EXPECT_EQ(sc.prunedTapeLength(lo, hi), 5u) << between;
    EXPECT_NE(between.find("box at p - (0, -1.5, 0)"), std::string::npos) << between;
    std::mt19937 rng(5);
    std::vector<float> x, y, z;
    for (const auto& box : {std::pair<Float3, Float3>{{-0.2f, -0.2f, -0.2f}, {0.2f, 0.2f, 0.2f}}, std::pair<Float3, Float3>{lo, hi}}) {
        std::uniform_real_distribution<float> ux(box.first.x, box.second.x), uy(box.first.y, box.second.y),
            uz(box.first.z, box.second.z);
        for (int i = 0; i < 256; ++i) x.push_back(ux(rng)), y.push_back(uy(rng)), z.push_back(uz(rng));
    }
    for (Isa isa : packetIsas()) {
        const Samples f = sample(sc, isa, x, y, z, false), p = sample(sc, isa, x, y, z, true);
        EXPECT_TRUE(sameBits(f.d, p.d)) << isaName(isa);
        EXPECT_TRUE(sameBits(f.id, p.id)) << isaName(isa);
    }
}

// Packets of points clustered in small boxes (so each packet takes a deep
// cell's tape) and scattered (coarse cells, and points outside the octree):
// pruned and full tapes give the same bits on every ISA.
TEST(PrunedTapes, SameBitsAsTheFullTapeOnEveryIsa) {
    const std::vector<LoadedScene> scenes = {LoadedScene::fromFile(kScenes + "field.json"),
                                             LoadedScene::fromString(mixedScene(), "mixed")};
    for (const LoadedScene& sc : scenes) {
        ASSERT_GE(sc.primitiveCount(), 24u) << sc.name();
        std::mt19937 rng(3);
        std::uniform_real_distribution<float> cx(-9.5f, 9.5f), cy(-0.3f, 2.0f), wide(-40.0f, 40.0f);
        std::vector<float> x, y, z;
        for (int c = 0; c < 1500; ++c) {
            const float size = c % 3 == 0 ? 0.02f : (c % 3 == 1 ? 0.2f : 1.0f);
            std::uniform_real_distribution<float> o(-size, size);
            const float px = cx(rng), py = cy(rng), pz = cx(rng);
            for (int l = 0; l < 16; ++l) x.push_back(px + o(rng)), y.push_back(py + o(rng)), z.push_back(pz + o(rng));
        }
        for (int i = 0; i < 4000; ++i) x.push_back(wide(rng)), y.push_back(wide(rng) * 0.2f), z.push_back(wide(rng));
        // Packets far outside the octree's root (it is 4x the objects' extent
        // wide): the outer octree's cells, some beyond even it.
        std::uniform_real_distribution<float> dir(-1.0f, 1.0f), far(60.0f, 400.0f), spread(-0.5f, 0.5f);
        for (int c = 0; c < 600; ++c) {
            float dx = dir(rng), dy = 0.3f + 0.7f * std::fabs(dir(rng)), dz = dir(rng);
            const float len = far(rng) / std::sqrt(dx * dx + dy * dy + dz * dz);
            for (int l = 0; l < 16; ++l)
                x.push_back(dx * len + spread(rng)), y.push_back(dy * len + spread(rng)), z.push_back(dz * len + spread(rng));
        }
        for (Isa isa : packetIsas()) {
            const Samples full = sample(sc, isa, x, y, z, false), pruned = sample(sc, isa, x, y, z, true);
            EXPECT_TRUE(sameBits(full.d, pruned.d)) << sc.name() << " " << isaName(isa);
            EXPECT_TRUE(sameBits(full.id, pruned.id)) << sc.name() << " " << isaName(isa);
            EXPECT_TRUE(sameBits(full.dist, pruned.dist)) << sc.name() << " " << isaName(isa);
        }
        const LoadedScene::PrunedTapeStats st = sc.prunedTapeStats();
        std::cout << "[ figures  ] " << sc.name() << ": " << st.cells << " cells, " << st.distinct
                  << " distinct tapes, mean length " << (st.distinct ? double(st.instructions) / double(st.distinct) : 0.0)
                  << " of " << st.fullLength << " (" << st.outerCells << " cells of the outer octree)\n";
        EXPECT_GT(st.cells, 100u) << sc.name();
        EXPECT_GT(st.outerCells, 10u) << sc.name();
        EXPECT_LT(st.outerCells, st.cells) << sc.name();
        EXPECT_LE(st.distinct, st.cells) << sc.name();
        EXPECT_LT(st.instructions, st.distinct * st.fullLength / 2) << sc.name();  // cells are much shorter on average
    }
}

// Renders with and without pruned tapes: the same bytes and counts, for tile sizes and thread counts.
TEST(PrunedTapes, RendersAreByteIdenticalWithTheSameCounts) {
    const std::vector<LoadedScene> scenes = {LoadedScene::fromFile(kScenes + "field.json"),
                                             LoadedScene::fromString(mixedScene(), "mixed")};
    for (const LoadedScene& sc : scenes) {
        std::vector<uint8_t> off, on;
        for (Isa isa : packetIsas()) {
            for (int tile : {8, 32}) {
                const RenderStats a = renderSmall(sc, false, isa, 1, tile, off);  // lane slots depend on the tile size
                RenderStats one;
                for (int threads : {1, 2}) {
                    const RenderStats b = renderSmall(sc, true, isa, threads, tile, on);
                    const std::string what = sc.name() + " " + isaName(isa) + " threads " + std::to_string(threads) +
                                             " tile " + std::to_string(tile);
                    EXPECT_EQ(off, on) << what;
                    expectSameStatsButFewerShadowSamples(a, b, what);
                    // Pruned renders give the same counts whatever the threads.
                    if (threads == 1) one = b;
                    else expectSameStats(one, b, what);
                }
            }
            // Not a blank frame: the picture has ground and objects in it.
            std::size_t distinct = 0;
            std::vector<bool> seen(256, false);
            for (std::size_t i = 0; i < on.size(); i += 4)
                if (!seen[on[i]]) seen[on[i]] = true, ++distinct;
            EXPECT_GT(distinct, 40u) << sc.name();
        }
    }
}

// A scene of some 1,700 primitives: the octree splits below the 64 cells an
// axis that a few hundred need, so a cell near the field keeps about what it
// keeps in field.json (not eight times as much), and the tapes still give
// the full tape's bits on every ISA, and renders its bytes.
TEST(PrunedTapes, ABigSceneSplitsDeeperWithTheSameBits) {
    const LoadedScene sc = LoadedScene::fromString(bigField(29), "big field");
    ASSERT_GT(sc.primitiveCount(), 1600u);
    const LoadedScene::PrunedTapeStats before = sc.prunedTapeStats();
    ASSERT_TRUE(before.available);
    EXPECT_GE(before.maxLevel, 7);
    // Points in small boxes near the plinths (deep cells), and scattered.
    std::mt19937 rng(26);
    const float half = 0.5f * 29 * 1.6f;
    std::uniform_real_distribution<float> cx(-half, half), cy(-0.2f, 1.5f), wide(-3 * half, 3 * half);
    std::vector<float> x, y, z;
    for (int c = 0; c < 1200; ++c) {
        const float size = c % 2 ? 0.05f : 0.4f;
        std::uniform_real_distribution<float> o(-size, size);
        const float px = cx(rng), py = cy(rng), pz = cx(rng);
        for (int l = 0; l < 16; ++l) x.push_back(px + o(rng)), y.push_back(py + o(rng)), z.push_back(pz + o(rng));
    }
    for (int i = 0; i < 2000; ++i) x.push_back(wide(rng)), y.push_back(0.1f * std::fabs(wide(rng))), z.push_back(wide(rng));
    for (Isa isa : packetIsas()) {
        const Samples full = sample(sc, isa, x, y, z, false), pruned = sample(sc, isa, x, y, z, true);
        EXPECT_TRUE(sameBits(full.d, pruned.d)) << isaName(isa);
        EXPECT_TRUE(sameBits(full.id, pruned.id)) << isaName(isa);
        EXPECT_TRUE(sameBits(full.dist, pruned.dist)) << isaName(isa);
    }
    const LoadedScene::PrunedTapeStats st = sc.prunedTapeStats();
    const double mean = st.distinct ? double(st.instructions) / double(st.distinct) : 0.0;
    std::cout << "[ figures  ] big field: " << sc.primitiveCount() << " primitives, tape " << st.fullLength << ", " << st.cells
              << " cells to level " << st.deepest << " of " << st.maxLevel << ", mean tape " << mean << ", "
              << st.bytes / 1024 << " KB\n";
    EXPECT_GT(st.deepest, 6);
    EXPECT_LT(mean * 20, double(st.fullLength));
    EXPECT_GT(st.bytes, st.instructions * 64);
    // Renders: the same bytes as the full tape on every ISA.
    std::vector<uint8_t> off, on;
    for (Isa isa : packetIsas()) {
        const RenderStats a = renderSmall(sc, false, isa, 1, 16, off);
        const RenderStats b = renderSmall(sc, true, isa, 2, 16, on);
        EXPECT_EQ(off, on) << isaName(isa);
        expectSameStatsButFewerShadowSamples(a, b, isaName(isa));
    }
}

// The hit queue is shaded in the Morton order of the hits' points
// (detail::placeOrder): a permutation, stable among equal cells, whose runs of
// 16 lie in boxes far smaller than runs of the queue's own order.
TEST(HitOrder, MortonOrderIsAStablePermutationThatGroupsNeighbours) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-50.0f, 50.0f);
    const int n = 4000;
    std::vector<float> x(n), y(n), z(n);
    for (int i = 0; i < n; ++i) x[i] = u(rng), y[i] = 0.02f * u(rng), z[i] = u(rng);  // a flat field of hits
    x[7] = x[8] = x[9] = 1.0f, y[7] = y[8] = y[9] = 0.0f, z[7] = z[8] = z[9] = 1.0f;  // three in one cell
    std::vector<uint32_t> order(n), scratch(3 * n);
    ASSERT_TRUE(detail::placeOrder(n, x.data(), y.data(), z.data(), order.data(), scratch.data()));
    std::vector<bool> seen(n, false);
    for (uint32_t i : order) {
        ASSERT_LT(i, uint32_t(n));
        EXPECT_FALSE(seen[i]);
        seen[i] = true;
    }
    const auto at = [&](uint32_t v) { return std::find(order.begin(), order.end(), v) - order.begin(); };
    EXPECT_EQ(at(8), at(7) + 1);
    EXPECT_EQ(at(9), at(8) + 1);
    auto meanRunSide = [&](const std::vector<uint32_t>& o) {
        double sum = 0.0;
        for (int k = 0; k + 16 <= n; k += 16) {
            float lo[2] = {1e30f, 1e30f}, hi[2] = {-1e30f, -1e30f};
            for (int j = k; j < k + 16; ++j) {
                lo[0] = std::min(lo[0], x[o[j]]), hi[0] = std::max(hi[0], x[o[j]]);
                lo[1] = std::min(lo[1], z[o[j]]), hi[1] = std::max(hi[1], z[o[j]]);
            }
            sum += std::max(hi[0] - lo[0], hi[1] - lo[1]);
        }
        return sum / double(n / 16);
    };
    std::vector<uint32_t> identity(n);
    for (int i = 0; i < n; ++i) identity[i] = uint32_t(i);
    const double sorted = meanRunSide(order), queue = meanRunSide(identity);
    std::cout << "[ figures  ] mean side of a run of 16: queue order " << queue << ", Morton order " << sorted << "\n";
    EXPECT_LT(sorted, queue / 5.0);  // about 7.6x here
    // An empty box (every point the same) or a NaN-only box leaves the order alone.
    std::vector<float> same(n, 2.0f);
    EXPECT_FALSE(detail::placeOrder(n, same.data(), same.data(), same.data(), order.data(), scratch.data()));
    EXPECT_EQ(order, identity);
}

// Renders of a 24 x 24 field (some 1,200 primitives) with the hit queue in
// Morton order and rays parked after 24 steps and marched on regrouped
// (StreamPackets::marchStream), and with neither: the same bytes, channels,
// steps and samples of every stage, on every ISA, at 1 and 2 threads. Only
// the lane slots differ (which rays and hits share a packet), and they do in
// both the primary and the shadow march: both regroupings ran.
TEST(HitOrder, SortedHitsRenderTheSameBytesAndCounts) {
    const LoadedScene sc = LoadedScene::fromString(bigField(24), "field24");
    RenderSettings s;
    sc.applySettings(s);
    s.width = 192;
    s.height = 108;
    const std::size_t px = std::size_t(s.width) * std::size_t(s.height);
    struct Frame {
        std::vector<uint8_t> rgba, rgbaWithAovs;
        std::vector<float> normal, shadow;
        std::vector<uint32_t> shadowSamples;
        RenderStats stats;
    };
    auto frame = [&](Isa isa, int threads, bool sortHits) {
        Frame f;
        f.rgba.assign(px * 4, 0);
        f.rgbaWithAovs.assign(px * 4, 0);
        f.normal.assign(px * 3, 0.0f);
        f.shadow.assign(px, 0.0f);
        f.shadowSamples.assign(px, 0u);
        detail::testing::sortHitsByPlace = sortHits;
        RenderTarget t;  // bytes only: the gamma table's path
        t.rgba8 = f.rgba.data();
        f.stats = render(sc, sc.camera(), s, t, options(isa, threads, 64));
        RenderTarget r;  // with channels: the per-sample records' path
        r.rgba8 = f.rgbaWithAovs.data();
        r.aov.normal = f.normal.data();
        r.aov.shadow = f.shadow.data();
        r.aov.samples[StageShadow] = f.shadowSamples.data();
        render(sc, sc.camera(), s, r, options(isa, threads, 64));
        detail::testing::sortHitsByPlace = true;
        return f;
    };
    for (Isa isa : packetIsas()) {
        for (int threads : {1, 2}) {
            const Frame a = frame(isa, threads, true), b = frame(isa, threads, false);
            const std::string what = std::string(isaName(isa)) + " threads " + std::to_string(threads);
            EXPECT_EQ(a.rgba, b.rgba) << what;
            EXPECT_EQ(a.rgbaWithAovs, b.rgbaWithAovs) << what;
            EXPECT_EQ(a.rgba, a.rgbaWithAovs) << what;
            EXPECT_TRUE(sameBits(a.normal, b.normal)) << what;
            EXPECT_TRUE(sameBits(a.shadow, b.shadow)) << what;
            EXPECT_EQ(a.shadowSamples, b.shadowSamples) << what;
            EXPECT_EQ(a.stats.primarySteps, b.stats.primarySteps) << what;
            for (int st = 0; st < StageCount; ++st)
                EXPECT_EQ(a.stats.stage[st].samples, b.stats.stage[st].samples) << what << " stage " << st;
            EXPECT_GT(a.stats.stage[StageShadow].samples, 0u) << what;
            EXPECT_NE(a.stats.stage[StagePrimary].laneSlots, b.stats.stage[StagePrimary].laneSlots) << what;
            EXPECT_NE(a.stats.stage[StageShadow].laneSlots, b.stats.stage[StageShadow].laneSlots) << what;
        }
    }
}
