// Scene files: the shipped files against the compiled built-in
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

#include <sys/wait.h>
#include <unistd.h>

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
       "child": {"type": "round", "radius": 0.05, "child": {"type": "torus", "major-radius": 0.3, "minor-radius": 0.08}}}}},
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
    for (const LoadedScene& sc : scenes) {
        // The large scene's oracle walks 299 primitives a sample: a smaller image.
        const bool large = sc.primitiveCount() > 100;
        RenderSettings s;
        sc.applySettings(s);
        s.width = large ? 64 : 160;
        s.height = large ? 36 : 90;
        Framebuffer oracle(s.width, s.height, false, true);
        render(sc, sc.camera(), s, oracle.target(), isaOpts(Isa::Scalar));
        for (Isa isa : kPacketIsas) {
            if (!cpuHasIsa(isa)) continue;
            for (PacketMode pm : {PacketMode::Stream, PacketMode::Plain}) {
                RenderOptions po = isaOpts(isa);
                po.packets = pm;
                Framebuffer fb(s.width, s.height, false, true);
                render(sc, sc.camera(), s, fb.target(), po);
                const CompareReport r = compareFramebuffers(oracle, fb);
                std::cout << "[ figures  ] " << sc.name() << " " << isaName(isa) << " " << packetModeName(pm) << ": "
                          << r.text() << std::endl;
                EXPECT_TRUE(r.withinBudget()) << sc.name() << " " << isaName(isa) << " " << r.text();
            }
        }
    }
}

// ---------------------------------------------------------------- bad input

struct BadCase {
    const char* name;
    std::string json;
    const char* where;     // "line:column" the message must name
    const char* message;   // a part of the message
};

std::string wrap(const std::string& sceneNode, const std::string& extra = "") {
    return "{\n  \"sdfmarch\": 1,\n" + extra + "  \"scene\": " + sceneNode + "\n}\n";
}

std::vector<BadCase> badCases() {
    const std::string mats = "  \"materials\": {\"red\": {\"type\": \"solid\", \"color\": [1, 0, 0]}},\n";
    return {
        {"malformed_json", "{\n  \"sdfmarch\": 1,\n  \"scene\": {\"type\": \"sphere\" \"radius\": 1}\n}\n", "3:30",
         "invalid JSON: syntax error while parsing object - unexpected string literal; expected '}'"},
        {"truncated", "{\n  \"sdfmarch\": 1,\n  \"scene\": {\"type\": \"sph", "3:21", "invalid JSON: syntax error while parsing value - invalid string: missing closing quote"},
        {"empty_file", "", "1:1", "invalid JSON: syntax error while parsing value - unexpected end of input"},
        {"duplicate_key", wrap("{\"type\": \"sphere\", \"radius\": 1, \"radius\": 2}"), "3:44", "invalid JSON: duplicate key \"radius\" in an object"},
        {"not_an_object", "[1, 2]", "1:1", "$: expected an object (a scene file), got an array"},
        {"missing_version", "{\"scene\": {\"type\": \"sphere\", \"radius\": 1}}", "1:1", "missing \"sdfmarch\""},
        {"wrong_version", "{\"sdfmarch\": 2, \"scene\": {\"type\": \"sphere\", \"radius\": 1}}", "1:14",
         "sdfmarch: expected 1 (the only version of the format), got 2"},
        {"missing_scene", "{\"sdfmarch\": 1}", "1:1", "missing \"scene\""},
        {"unknown_top_field", "{\"sdfmarch\": 1, \"scenes\": {}}", "1:17", "unknown field \"scenes\" in the top level"},
        {"unknown_node", wrap("{\"type\": \"spher\", \"radius\": 1}"), "3:21",
         "scene.type: unknown node type \"spher\": expected one of sphere, box"},
        {"unknown_field", wrap("{\"type\": \"sphere\", \"radius\": 1, \"radiu\": 2}"), "3:44",
         "scene: unknown field \"radiu\" in a sphere node (expected: type, name, material, radius)"},
        {"missing_field", wrap("{\"type\": \"torus\", \"major-radius\": 1}"), "3:12",
         "scene: a torus node needs \"minor-radius\" (a number in (0, 1000000])"},
        {"wrong_type", wrap("{\"type\": \"sphere\", \"radius\": \"big\"}"), "3:41",
         "scene.radius: expected a number in (0, 1000000], got the string \"big\""},
        {"out_of_range", wrap("{\"type\": \"sphere\", \"radius\": -1}"), "3:41",
         "scene.radius: expected a number in (0, 1000000], got -1"},
        {"non_finite", wrap("{\"type\": \"sphere\", \"radius\": 1e999}"), "3:41", "invalid JSON: number overflow parsing '1e999'"},
        {"vector_length", wrap("{\"type\": \"box\", \"half-size\": [1, 2]}"), "3:41",
         "scene.half-size: expected an array of 3 numbers, each number in (0, 1000000], got an array of 2"},
        {"vector_element", wrap("{\"type\": \"translate\", \"offset\": [0, null, 0], \"child\": {\"type\": \"sphere\", \"radius\": 1}}"),
         "3:48", "scene.offset[1]: expected a number in [-1e6, 1e6], got null"},
        {"deep_path", wrap("{\"type\": \"union\", \"children\": [{\"type\": \"sphere\", \"radius\": 1},\n    {\"type\": \"translate\", \"offset\": [0, 1, 0], \"child\": {\"type\": \"box\", \"half-size\": [1, 0, 1]}}]}"),
         "4:90", "scene.children[1].child.half-size[1]: expected a number in (0, 1000000], got 0"},
        {"unknown_material", wrap("{\"type\": \"sphere\", \"radius\": 1, \"material\": \"gold\"}", mats), "4:56",
         "scene.material: unknown material \"gold\": expected one of red"},
        {"bad_material_type", wrap("{\"type\": \"sphere\", \"radius\": 1}", "  \"materials\": {\"m\": {\"type\": \"metal\"}},\n"), "3:31",
         "materials.m.type: unknown material type \"metal\""},
        {"empty_children", wrap("{\"type\": \"union\", \"children\": []}"), "3:42", "scene.children: expected an array of one or more nodes"},
        {"bad_setting", wrap("{\"type\": \"sphere\", \"radius\": 1}", "  \"settings\": {\"max-steps\": 0},\n"), "3:29",
         "settings.max-steps: invalid setting max-steps = 0: allowed integer [1, 100000]"},
        {"unknown_setting", wrap("{\"type\": \"sphere\", \"radius\": 1}", "  \"settings\": {\"max-step\": 10},\n"), "3:16",
         "settings: unknown setting \"max-step\""},
        {"settings_together", wrap("{\"type\": \"sphere\", \"radius\": 1}", "  \"settings\": {\"tmin\": 50},\n"), "3:15",
         "settings: invalid setting tmax = 40: allowed greater than tmin (50)"},
        {"bad_camera", wrap("{\"type\": \"sphere\", \"radius\": 1}", "  \"camera\": {\"radius\": 5, \"pitch\": 90},\n"), "3:36",
         "camera.pitch: expected a number in (-90, 90), got 90"},
        {"round_box_radius", wrap("{\"type\": \"round-box\", \"half-size\": [1, 0.5, 1], \"radius\": 0.6}"), "3:70",
         "scene.radius: expected a number in [0, 0.5], got 0.6"},
        {"mirror_axes", wrap("{\"type\": \"mirror\", \"axes\": \"xw\", \"child\": {\"type\": \"sphere\", \"radius\": 1}}"), "3:39",
         "scene.axes: expected each of x, y, z at most once"},
    };
}

TEST(SceneFileErrors, EachNamesLineColumnPathAndExpectation) {
    for (const BadCase& c : badCases()) {
        SCOPED_TRACE(c.name);
        try {
            LoadedScene::fromString(c.json, "bad.json");
            ADD_FAILURE() << c.name << ": loaded without an error";
        } catch (const SceneError& e) {
            const std::string what = e.what();
            std::cout << "[ error    ] " << c.name << ": " << what << "\n";
            EXPECT_EQ(what.rfind(std::string("bad.json:") + c.where + ": ", 0), 0u) << what;
            EXPECT_NE(what.find(c.message), std::string::npos) << what;
        }
    }
}

std::string nested(int depth) {
    std::string s = "{\"type\": \"sphere\", \"radius\": 1}";
    for (int i = 0; i < depth; ++i) s = "{\"type\": \"translate\", \"offset\": [0, 0, 0], \"child\": " + s + "}";
    return s;
}

TEST(SceneFileErrors, TooDeepOrTooLarge) {
    EXPECT_NO_THROW(LoadedScene::fromString(wrap(nested(30)), "ok.json"));
    try {
        LoadedScene::fromString(wrap(nested(40)), "deep.json");
        ADD_FAILURE() << "a 41-node-deep tree loaded";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("the tree is deeper than 32 nodes"), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).rfind("deep.json:3:", 0), 0u) << e.what();
    }
    // JSON nesting alone (an array in an array ...) stops at the parser's depth limit.
    std::string arrays(100000, '[');
    try {
        LoadedScene::fromString(arrays, "arrays.json");
        ADD_FAILURE();
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("nesting deeper than 200"), std::string::npos) << e.what();
    }
    // More than 100,000 nodes.
    std::string many = "{\"type\": \"union\", \"children\": [";
    for (int i = 0; i < 100001; ++i) many += std::string(i ? "," : "") + "{\"type\": \"sphere\", \"radius\": 1}";
    many += "]}";
    try {
        LoadedScene::fromString(wrap(many), "many.json");
        ADD_FAILURE();
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("more than 100000 nodes"), std::string::npos) << e.what();
    }
    EXPECT_THROW(LoadedScene::fromFile("/nonexistent/scene.json"), SceneError);
}

// Mutations and truncations of the shipped files: only SceneError comes out
// (no crash, hang or other exception; the sanitizer build runs this too), and
// whatever loads also renders a tiny image on the tape.
TEST(SceneFileFuzz, MutationsAndTruncationsGiveSceneErrorsOnly) {
    const std::vector<std::string> files = {"hero.json", "grid.json", "rings.json"};
    std::mt19937 rng(2026);
    const char* tokens[] = {"{", "}", "[", "]", ",", ":", "\"", "0", "-1", "1e999", "null", "true", "\"type\"",
                            "\"sphere\"", "\"children\"", "\"child\"", "\"material\"", "1e-45", "99999999", "\\u0000", "\xff"};
    int loaded = 0, errors = 0;
    RenderSettings s = small(8, 6);
    for (const std::string& f : files) {
        const std::string text = [&] {
            std::ifstream in(kScenes + f, std::ios::binary);
            std::stringstream ss;
            ss << in.rdbuf();
            return ss.str();
        }();
        for (int iter = 0; iter < 700; ++iter) {
            std::string m = text;
            const int kind = iter % 4;
            std::uniform_int_distribution<std::size_t> pos(0, m.size() - 1);
            if (kind == 0) {
                m.resize(pos(rng));  // truncation
            } else if (kind == 1) {
                for (int k = 0; k < 3; ++k) m[pos(rng)] = char(rng() % 128);  // byte flips
            } else if (kind == 2) {
                m.insert(pos(rng), tokens[rng() % (sizeof tokens / sizeof *tokens)]);  // token insertion
            } else {
                const std::size_t a = pos(rng), len = rng() % 40;
                m.erase(a, len);  // deletion
            }
            try {
                const LoadedScene sc = LoadedScene::fromString(m, f);
                ++loaded;
                Framebuffer fb(s.width, s.height);
                render(sc, sc.camera(), s, fb.target());
            } catch (const SceneError&) {
                ++errors;
            } catch (const std::exception& e) {
                ADD_FAILURE() << f << " mutation " << iter << ": not a SceneError: " << e.what();
            }
        }
    }
    std::cout << "[ fuzz     ] " << loaded << " mutants loaded and rendered, " << errors << " refused with SceneError\n";
    EXPECT_GT(errors, 1000);
    EXPECT_GT(loaded, 20);
}

// ---------------------------------------------------------------- builder

TEST(SceneBuilder, BuildsTheHeroExactly) {
    using SB = SceneBuilder;
    SB b;
    b.setName("hero");
    b.setCamera(HeroScene::defaultCamera());
    b.checker("ground", {0.30f, 0.30f, 0.30f}, {0.12f, 0.12f, 0.12f});
    b.palette("blob", {0.5f, 0.5f, 0.5f}, {0.5f, 0.5f, 0.5f}, {1, 1, 1}, {0, 0.33f, 0.67f}, {0.25f, 0.6f, 0}, 0.35f);
    b.stripes("torus", {0.40f, 0.12f, 0.06f}, {0.42f, 0.36f, 0.22f}, 14, {1, 1, 0});
    b.solid("capsule", {0.06f, 0.16f, 0.40f});
    const SceneNode root = SB::unionOf({
        SB::plane().withMaterial("ground"),
        SB::smoothUnion(0.3f, {SB::translate({0, 1, 0}, SB::sphere(1)),
                               SB::translate({1.15f, 0.65f, 0.55f}, SB::roundBox({0.55f, 0.55f, 0.55f}, 0.1f))})
            .withMaterial("blob"),
        SB::translate({-2.1f, 0.3f, 0.9f}, SB::torus(0.75f, 0.3f)).withMaterial("torus"),
        SB::capsule({2.2f, 0.35f, -1.6f}, {1.4f, 1.6f, -2.3f}, 0.35f).withMaterial("capsule"),
    });
    const LoadedScene built = b.build(root);
    EXPECT_EQ(built.name(), "hero");
    EXPECT_EQ(built.tapeListing(), LoadedScene::fromFile(kScenes + "hero.json").tapeListing());
    for (Isa isa : kAllIsas) {
        if (!cpuHasIsa(isa)) continue;
        RenderSettings s = small(96, 54);
        Framebuffer fa(s.width, s.height), fb(s.width, s.height);
        renderBuiltin(SceneId::Hero, defaultCamera(SceneId::Hero), s, fa.target(), isaOpts(isa));
        render(built, built.camera(), s, fb.target(), isaOpts(isa));
        EXPECT_EQ(fa.rgba8, fb.rgba8) << isaName(isa);
    }
    // A bad value is the same SceneError a file gives.
    EXPECT_THROW(b.build(SB::sphere(-1)), SceneError);
    EXPECT_THROW(b.build(SB::sphere(1).withMaterial("nope")), SceneError);
}

// renderTile writes only its rectangle, with the same pixels as the whole frame.
TEST(SceneFile, RenderTileMatchesTheFrame) {
    const LoadedScene sc = LoadedScene::fromString(kEverything, "everything");
    RenderSettings s = small(64, 40);
    for (Isa isa : kAllIsas) {
        if (!cpuHasIsa(isa)) continue;
        Framebuffer whole(s.width, s.height), part(s.width, s.height);
        render(sc, sc.camera(), s, whole.target(), isaOpts(isa));
        std::fill(part.rgba8.begin(), part.rgba8.end(), uint8_t(7));
        const Tile t{8, 4, 40, 28};
        renderTile(sc, sc.camera(), s, t, part.target(), isaOpts(isa));
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x)
                for (int c = 0; c < 4; ++c) {
                    const std::size_t i = (std::size_t(y) * s.width + x) * 4 + c;
                    const bool inside = x >= t.x0 && x < t.x1 && y >= t.y0 && y < t.y1;
                    ASSERT_EQ(part.rgba8[i], inside ? whole.rgba8[i] : uint8_t(7)) << isaName(isa) << " " << x << "," << y;
                }
    }
}

TEST(SceneFile, SettingsAndCameraFromTheFile) {
    const LoadedScene sc = LoadedScene::fromString(R"({"sdfmarch": 1, "name": "x",
      "camera": {"eye": [1, 2, 3], "target": [0, 0.5, 0], "fov": 30},
      "light": {"direction": [1, 1, 0], "strength": 3},
      "settings": {"shadows": "hard", "stages": "diffuse,shadows", "max-steps": 77, "sky-col": [0.1, 0.2, 0.3], "view": "normals"},
      "scene": {"type": "sphere", "radius": 1}})", "x.json");
    EXPECT_EQ(sc.name(), "x");
    EXPECT_TRUE(sc.hasCamera());
    EXPECT_EQ(sc.camera().ro.y, 2.0f);
    EXPECT_EQ(sc.camera().fov, 30.0f);
    RenderSettings s;
    sc.applySettings(s);
    EXPECT_EQ(s.maxSteps, 77);
    EXPECT_EQ(s.view, View::Normals);
    EXPECT_EQ(s.stages.shadows, ShadowMode::Hard);  // stages before shadows, whatever the order in the file
    EXPECT_TRUE(s.stages.diffuse);
    EXPECT_FALSE(s.stages.ao);
    EXPECT_EQ(s.lightDir.x, 1.0f);
    EXPECT_EQ(s.sunStrength, 3.0f);
    EXPECT_EQ(s.skyCol.z, 0.3f);
    EXPECT_EQ(sc.nodeCount(), 1u);
    EXPECT_EQ(sc.tapeLength(), 2u);  // the sphere and the end
    const SceneBounds b = sc.bounds();
    EXPECT_EQ(b.lo.x, -1.0f);
    EXPECT_EQ(b.hi.y, 1.0f);
    EXPECT_TRUE(b.finite());
    const LoadedScene plain = LoadedScene::fromString(R"({"sdfmarch": 1, "scene": {"type": "plane"}})", "dir/flat.json");
    EXPECT_EQ(plain.name(), "flat");
    EXPECT_FALSE(plain.hasCamera());
    EXPECT_FALSE(plain.bounds().finite());
    EXPECT_EQ(plain.bounds().hi.y, 0.0f);  // below the plane y = 0
}

// ---------------------------------------------------------------- command line

int runCli(const std::string& args, std::string& out) {
    const std::string cmd = std::string(SDFMARCH_CLI_PATH) + " " + args + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    out.clear();
    char buf[4096];
    while (p && fgets(buf, sizeof buf, p)) out += buf;
    const int status = p ? pclose(p) : -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(SceneFileCli, RenderCheckAndErrors) {
    const std::string tmp = std::string(SDFMARCH_TEST_TMPDIR) + "/scene_cli";
    std::string out;
    // A file renders the built-in's bytes; options override the file's settings.
    ASSERT_EQ(runCli("render --scene-file " + kScenes + "hero.json --width 64 --height 36 --out " + tmp + "_a.png", out), 0) << out;
    ASSERT_EQ(runCli("render --scene hero --width 64 --height 36 --out " + tmp + "_b.png", out), 0) << out;
    EXPECT_EQ(readText(tmp + "_a.png"), readText(tmp + "_b.png"));
    ASSERT_EQ(runCli("render --scene-file " + kScenes + "field.json --width 32 --height 18 --tmax 5 --out " + tmp + "_c.png", out), 0) << out;
    EXPECT_NE(out.find("field 32x18"), std::string::npos) << out;
    // scene check prints the figures.
    ASSERT_EQ(runCli("scene check " + kScenes + "field.json", out), 0) << out;
    EXPECT_NE(out.find("nodes 775 (299 primitives)"), std::string::npos) << out;
    EXPECT_NE(out.find("tape length"), std::string::npos) << out;
    // A bad file: exit 2, the message names file:line:column, nothing written.
    {
        std::ofstream bad(tmp + "_bad.json");
        bad << "{\"sdfmarch\": 1,\n \"scene\": {\"type\": \"sphere\", \"radius\": 0}}\n";
    }
    std::remove((tmp + "_d.png").c_str());
    EXPECT_EQ(runCli("render --scene-file " + tmp + "_bad.json --out " + tmp + "_d.png", out), 2) << out;
    EXPECT_NE(out.find("_bad.json:2:40: scene.radius: expected a number in (0, 1000000], got 0"), std::string::npos) << out;
    EXPECT_FALSE(std::ifstream(tmp + "_d.png").good());
    EXPECT_EQ(runCli("scene check " + tmp + "_bad.json", out), 2) << out;
    EXPECT_EQ(runCli("scene check " + tmp + "_missing.json", out), 2) << out;
    EXPECT_NE(out.find("cannot open the scene file"), std::string::npos) << out;
    EXPECT_EQ(runCli("compare --scene-file " + kScenes + "rings.json --width 48 --height 27", out), 0) << out;
    EXPECT_EQ(runCli("render --scene hero --scene-file " + kScenes + "hero.json --out " + tmp + "_e.png", out), 2) << out;
}

}  // namespace

// A moved-from LoadedScene holds no program: camera() says so instead of
// dereferencing nothing.
TEST(SceneFile, AMovedFromSceneThrowsFromCamera) {
    LoadedScene a = LoadedScene::fromString(R"({"sdfmarch": 1, "scene": {"type": "sphere", "radius": 1}})");
    const LoadedScene b = std::move(a);
    EXPECT_NO_THROW(b.camera());
    try {
        (void)a.camera();  // the case under test
        ADD_FAILURE() << "no exception";
    } catch (const std::logic_error& e) {
        EXPECT_NE(std::string(e.what()).find("moved from"), std::string::npos) << e.what();
    }
}
