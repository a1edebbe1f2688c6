// Scene files (issue 9): the shipped files against the compiled built-in
// scenes, the tape against the tree walk on every ISA, the renderers against
// each other, and the loader's errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "sdfmarch/scene_file.hpp"
#include "sdfmarch/sdfmarch.hpp"

using namespace sdfmarch;

namespace {

const std::string kScenes = std::string(SDFMARCH_SOURCE_DIR) + "/scenes/";

std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

RenderOptions isaOpts(Isa isa) {
    RenderOptions o;
    o.isaAuto = false;
    o.isa = isa;
    return o;
}

const Isa kAllIsas[] = {Isa::Scalar, Isa::SSE4, Isa::AVX2, Isa::AVX512};
const Isa kPacketIsas[] = {Isa::SSE4, Isa::AVX2, Isa::AVX512};

RenderSettings small(int w = 160, int h = 90) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    return s;
}

// ---------------------------------------------------------------- the built-in scenes as files

struct Builtin {
    const char* file;
    SceneId id;
};
const Builtin kBuiltins[] = {{"hero.json", SceneId::Hero}, {"grid.json", SceneId::Grid}, {"rings.json", SceneId::Rings}};

TEST(SceneFile, BuiltinFilesLoad) {
    for (const Builtin& b : kBuiltins) {
        const LoadedScene s = LoadedScene::fromFile(kScenes + b.file);
        EXPECT_EQ(s.name(), sceneName(b.id));
        EXPECT_TRUE(s.hasCamera());
        const Camera c = s.camera(), d = defaultCamera(b.id);
        EXPECT_EQ(c.ro.x, d.ro.x);
        EXPECT_EQ(c.ro.y, d.ro.y);
        EXPECT_EQ(c.ro.z, d.ro.z);
        EXPECT_EQ(c.ta.y, d.ta.y);
        EXPECT_EQ(c.fov, d.fov);
        EXPECT_GT(s.tapeLength(), 2u);
        std::cout << "[ tape     ] " << b.file << ": " << s.nodeCount() << " nodes, " << s.tapeLength()
                  << " instructions\n" << s.tapeListing();
    }
}

// The same pixels, ids and step counts as the compiled scene, on every backend:
// the tape runs the same IEEE operations in the same order.
TEST(SceneFile, BuiltinFilesMatchCompiledScenesExactly) {
    for (const Builtin& b : kBuiltins) {
        const LoadedScene file = LoadedScene::fromFile(kScenes + b.file);
        for (Isa isa : kAllIsas) {
            if (!cpuHasIsa(isa)) continue;
            SCOPED_TRACE(std::string(b.file) + " " + isaName(isa));
            for (View view : {View::Beauty, View::Steps}) {
                RenderSettings s = small();
                s.view = view;
                Framebuffer fa(s.width, s.height, true, true), fb(s.width, s.height, true, true);
                renderBuiltin(b.id, defaultCamera(b.id), s, fa.target(), isaOpts(isa));
                render(file, file.camera(), s, fb.target(), isaOpts(isa));
                std::size_t bytesOff = 0, idOff = 0, stepsOff = 0, tOff = 0;
                for (std::size_t i = 0; i < fa.rgba8.size(); ++i) bytesOff += fa.rgba8[i] != fb.rgba8[i];
                for (std::size_t i = 0; i < fa.id.size(); ++i) {
                    idOff += fa.id[i] != fb.id[i];
                    stepsOff += fa.steps[i] != fb.steps[i];
                    tOff += !(fa.t[i] == fb.t[i] || (std::isinf(fa.t[i]) && std::isinf(fb.t[i])));
                }
                EXPECT_EQ(bytesOff, 0u);
                EXPECT_EQ(idOff, 0u);
                EXPECT_EQ(stepsOff, 0u);
                EXPECT_EQ(tOff, 0u);
            }
        }
    }
}

// ---------------------------------------------------------------- every node, tape against tree walk

// A scene that uses every node type, modifier and material, and ids that differ
// across smooth and sharp combinations.
const char* kEverything = R"({
  "sdfmarch": 1,
  "name": "everything",
  "camera": {"eye": [6, 4.5, 7.5], "target": [0, 0.8, 0], "fov": 50},
  "settings": {"max-steps": 200},
  "materials": {
    "ground": {"type": "checker", "a": [0.4, 0.4, 0.35], "b": [0.1, 0.1, 0.12], "scale": 2},
    "red": {"type": "solid", "color": [0.6, 0.1, 0.08]},
    "stripes": {"type": "stripes", "frequency": 9, "direction": [0, 1, 0.5]},
    "pal": {"type": "palette", "d": [0.1, 0.4, 0.7], "direction": [0.3, 0.1, 0.5], "gain": 0.5},
    "blue": {"type": "solid", "color": [0.1, 0.2, 0.6], "id": 9}
  },
  "scene": {"type": "union", "children": [
    {"type": "plane", "normal": [0, 1, 0], "offset": 0, "material": "ground"},
    {"type": "plane", "normal": [1, 0.2, 0], "offset": 6, "material": "blue"},
    {"type": "smooth-union", "k": 0.4, "children": [
      {"type": "translate", "offset": [-2, 0.8, 0], "material": "red", "child": {"type": "sphere", "radius": 0.7}},
      {"type": "translate", "offset": [-1.2, 0.6, 0.3], "material": "pal",
       "child": {"type": "rotate", "axis": [1, 1, 0], "degrees": 30, "child": {"type": "box", "half-size": [0.4, 0.5, 0.3]}}}
    ]},
    {"type": "subtraction", "material": "stripes", "children": [
      {"type": "translate", "offset": [1.5, 0.7, -1], "child": {"type": "round-box", "half-size": [0.6, 0.6, 0.6], "radius": 0.1}},
      {"type": "translate", "offset": [1.5, 0.7, -1], "material": "red", "child": {"type": "sphere", "radius": 0.75}},
      {"type": "translate", "offset": [1.5, 1.3, -1], "child": {"type": "cylinder", "half-height": 0.8, "radius": 0.2}}
    ]},
    {"type": "intersection", "children": [
      {"type": "translate", "offset": [0, 1, 2], "material": "pal", "child": {"type": "octahedron", "size": 0.9}},
      {"type": "translate", "offset": [0, 1, 2], "material": "blue", "child": {"type": "sphere", "radius": 0.6}}
    ]},
    {"type": "smooth-subtraction", "k": 0.2, "material": "pal", "children": [
      {"type": "translate", "offset": [2.2, 0.5, 1.8], "child": {"type": "ellipsoid", "radii": [0.6, 0.4, 0.5]}},
      {"type": "translate", "offset": [2.5, 0.7, 1.8], "material": "red", "child": {"type": "capsule", "a": [0, 0, -1], "b": [0, 0, 1], "radius": 0.15}}
    ]},
    {"type": "smooth-intersection", "k": 0.1, "material": "red", "children": [
      {"type": "translate", "offset": [-2.2, 0.6, 2.2], "child": {"type": "cone", "half-height": 0.6, "radius-bottom": 0.6, "radius-top": 0.1}},
      {"type": "translate", "offset": [-2.2, 0.6, 2.2], "material": "stripes", "child": {"type": "box", "half-size": [0.5, 0.7, 0.5]}}
    ]},
    {"type": "translate", "offset": [0, 0.6, -2.5], "material": "blue",
     "child": {"type": "rotate", "euler": [20, 35, 10], "child": {"type": "box-frame", "half-size": [0.6, 0.5, 0.4], "edge": 0.05}}},
    {"type": "translate", "offset": [-3, 0.3, -2],
     "child": {"type": "scale", "factor": 0.6, "child": {"type": "onion", "thickness": 0.05, "material": "stripes",
       "child": {"type": "subtraction", "children": [{"type": "sphere", "radius": 0.8}, {"type": "translate", "offset": [0, 0.8, 0], "child": {"type": "box", "half-size": [1, 0.5, 1]}}]}}}},
    {"type": "translate", "offset": [3, 0, -2.5], "material": "pal",
     "child": {"type": "mirror", "axes": "xz", "child": {"type": "translate", "offset": [0.5, 0.4, 0.5],
       "child": {"type": "round", "radius": 0.05, "child": {"type": "torus", "major-radius": 0.3, "minor-radius": 0.08}}}}}},
    {"type": "translate", "offset": [0, 0.15, 4], "material": "red",
     "child": {"type": "repeat", "period": [0.7, 0, 0], "count": [3, 0, 0], "child": {"type": "sphere", "radius": 0.15}}},
    {"type": "translate", "offset": [0, -1, 0], "material": "stripes",
     "child": {"type": "rotate", "axis": [0, 1, 0], "degrees": 25,
       "child": {"type": "repeat", "period": [3, 0, 3], "child": {"type": "cylinder", "half-height": 1.1, "radius": 0.08}}}}
  ]}
})";

TEST(SceneFile, TapeAgreesWithTreeWalkOnEveryIsa) {
    std::vector<LoadedScene> scenes = {LoadedScene::fromString(kEverything, "everything")};
    for (const Builtin& b : kBuiltins) scenes.push_back(LoadedScene::fromFile(kScenes + b.file));
    scenes.push_back(LoadedScene::fromFile(kScenes + "field.json"));
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-5.0f, 5.0f), uy(-1.5f, 4.0f);
    const std::size_t n = 20000;
    std::vector<float> x(n), y(n), z(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = u(rng), y[i] = uy(rng), z[i] = u(rng);
    for (const LoadedScene& sc : scenes) {
        std::vector<float> d0(n), id0(n), e0(n);
        sampleField(sc, Isa::Scalar, x.data(), y.data(), z.data(), n, d0.data(), id0.data(), e0.data());
        for (Isa isa : kPacketIsas) {
            if (!cpuHasIsa(isa)) continue;
            std::vector<float> d(n), id(n), e(n);
            sampleField(sc, isa, x.data(), y.data(), z.data(), n, d.data(), id.data(), e.data());
            std::size_t far = 0, idOff = 0;
            double worst = 0;
            for (std::size_t i = 0; i < n; ++i) {
                const double diff = std::fabs(double(d[i]) - double(d0[i]));
                worst = std::max(worst, diff);
                if (diff > 1e-4 * std::max(1.0, std::fabs(double(d0[i])))) ++far;
                if (e[i] != d[i] && std::fabs(double(e[i]) - double(d[i])) > 1e-6) ++far;  // dist tape == map tape
                if (id[i] != id0[i]) ++idOff;
            }
            std::cout << "[ field    ] " << sc.name() << " " << isaName(isa) << ": worst |d - oracle| " << worst
                      << ", id mismatches " << idOff << " of " << n << "\n";
            EXPECT_EQ(far, 0u) << sc.name() << " " << isaName(isa);
            EXPECT_LE(idOff, n / 2000) << sc.name() << " " << isaName(isa);  // only at near-ties of two children
        }
    }
}

TEST(SceneFile, PacketRendersAgreeWithTreeWalkOracle) {
    std::vector<LoadedScene> scenes = {LoadedScene::fromString(kEverything, "everything")};
    for (const Builtin& b : kBuiltins) scenes.push_back(LoadedScene::fromFile(kScenes + b.file));
    scenes.push_back(LoadedScene::fromFile(kScenes + "field.json"));
    for (const LoadedScene& sc : scenes)
        for (Isa isa : kPacketIsas) {
            if (!cpuHasIsa(isa)) continue;
            for (PacketMode pm : {PacketMode::Stream, PacketMode::Plain}) {
                RenderSettings s = small(160, 90);
                sc.applySettings(s);
                s.width = 160, s.height = 90;
                RenderOptions po = isaOpts(isa);
                po.packets = pm;
                const CompareReport r = compareBackends(sc, sc.camera(), s, isaOpts(Isa::Scalar), po);
                std::cout << "[ figures  ] " << sc.name() << " " << isaName(isa) << " " << packetModeName(pm) << ": "
                          << r.text() << std::endl;
                EXPECT_TRUE(r.withinBudget()) << sc.name() << " " << isaName(isa) << " " << r.text();
            }
        }
}

}  // namespace
