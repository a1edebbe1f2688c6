// Compiled tapes (src/tape/tape_jit.hpp, RenderSettings::tapeJit): on every
// packet ISA this CPU runs, the machine code gives the interpreter's bits
// (distance, id and the distance-only tape) for every node kind, every way a
// primitive joins, under register pressure that spills, and at special
// inputs (zeros of both signs, infinities, NaN); renders of every shipped
// scene file are byte for byte those of the interpreter; a tape the compiler
// does not take runs on the interpreter and says so.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "primitive_nodes.hpp"
#include "render_support.hpp"
#include "scene_file/program.hpp"
#include "sdfmarch/scene_file.hpp"
#include "sdfmarch/sdfmarch.hpp"
#include "tape/tape_jit.hpp"

using namespace sdfmarch;

namespace {

const std::string kScenes = std::string(SDFMARCH_SOURCE_DIR) + "/scenes/";

std::string compiledName(Isa isa) { return std::string("compiled (") + isaName(isa) + ")"; }

// Random points in [-r, r]^3, then the special ones.
struct Points {
    std::vector<float> x, y, z;
    void add(float a, float b, float c) { x.push_back(a), y.push_back(b), z.push_back(c); }
    explicit Points(float r, int n = 20000) {
        std::mt19937 rng(12345);
        std::uniform_real_distribution<float> u(-r, r);
        for (int i = 0; i < n; ++i) add(u(rng), u(rng), u(rng));
        const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
        const float specials[] = {0.0f, -0.0f, 1e-40f, -1e-40f, 1e30f, -1e30f, inf, -inf, nan, 0.5f, -0.25f, 2.0f};
        for (float a : specials)
            for (float b : specials) {
                add(a, b, 0.25f);
                add(0.25f, a, b);
                add(b, 0.25f, a);
            }
    }
    std::size_t size() const { return x.size(); }
};

// The same bits, but any NaN matches any NaN: which NaN an operation on two
// of them returns follows the order of its operands, which the compiler of
// the interpreter may swap for an add or a multiply (x86 keeps the first's).
bool sameFloats(const std::vector<float>& a, const std::vector<float>& b, std::size_t& first) {
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::memcmp(&a[i], &b[i], sizeof(float)) != 0 && !(std::isnan(a[i]) && std::isnan(b[i]))) {
            first = i;
            return false;
        }
    return true;
}

// The scene's field at the points through compiled code and through the
// interpreter on `isa`: the same bits. Returns how many distances were finite.
std::size_t expectJitMatchesInterpreter(const LoadedScene& s, Isa isa, const Points& p, const std::string& what) {
    EXPECT_EQ(s.tapePath(isa).rfind(compiledName(isa), 0), 0u) << what << ": " << s.tapePath(isa);
    const std::size_t n = p.size();
    std::vector<float> d[2], id[2], dist[2];
    for (int j = 0; j < 2; ++j) {
        d[j].assign(n, 0.0f), id[j].assign(n, 0.0f), dist[j].assign(n, 0.0f);
        sampleField(s, isa, p.x.data(), p.y.data(), p.z.data(), n, d[j].data(), id[j].data(), dist[j].data(),
                    /*pruned=*/false, /*jit=*/j == 1);
    }
    std::size_t at = 0;
    EXPECT_TRUE(sameFloats(d[0], d[1], at)) << what << " on " << isaName(isa) << ": distance at (" << p.x[at] << ", "
                                            << p.y[at] << ", " << p.z[at] << "): interpreter " << d[0][at]
                                            << ", compiled " << d[1][at];
    EXPECT_TRUE(sameFloats(id[0], id[1], at)) << what << " on " << isaName(isa) << ": id at point " << at << ": "
                                              << id[0][at] << " against " << id[1][at];
    EXPECT_TRUE(sameFloats(dist[0], dist[1], at)) << what << " on " << isaName(isa) << ": distance-only tape at point "
                                                  << at << ": " << dist[0][at] << " against " << dist[1][at];
    std::size_t finite = 0;
    for (float v : d[1]) finite += std::isfinite(v) && v != 0.0f;
    return finite;
}

std::string sceneJson(const std::string& root) {
    return R"({"sdfmarch": 1, "materials": {"a": {"type": "solid", "color": [1, 0, 0]},
               "b": {"type": "solid", "color": [0, 1, 0]}, "c": {"type": "solid", "color": [0, 0, 1]}},
               "scene": )" + root + "}";
}

// Every primitive, as is, moved, and turned and scaled, joined to the
// accumulator every way the tape joins (set, union with and without ids,
// intersection, subtraction, the smooth ones), under each modifier.
std::vector<std::pair<std::string, std::string>> nodeScenes() {
    std::vector<std::pair<std::string, std::string>> v;
    for (int k = 0; k < test_scenes::kPrimitiveKinds; ++k) {
        const std::string prim = test_scenes::kPrimitiveNodes[k];
        const std::string moved = R"({"type": "translate", "offset": [0.3, -0.2, 0.1], "child": )" + prim + "}";
        const std::string turned = R"({"type": "translate", "offset": [-0.2, 0.1, 0.3], "child": {"type": "scale", "factor": 1.7, "child": {"type": "rotate", "axis": [1, 2, 0.5], "degrees": 37, "child": )" + prim + "}}}";
        for (const char* comb : {"union", "intersection", "subtraction", "smooth-union", "smooth-intersection",
                                 "smooth-subtraction"}) {
            const std::string k2 = std::string(comb).rfind("smooth", 0) == 0 ? R"("k": 0.2, )" : "";
            const std::string other = R"({"type": "sphere", "radius": 0.3, "material": "b"})";
            v.push_back({std::string(comb) + " of primitive " + std::to_string(k),
                         R"({"type": ")" + std::string(comb) + R"(", )" + k2 + R"("children": [)" + R"({"type": "plane", "normal": [0, 1, 0], "offset": 0.7, "material": "c"}, )" +
                             prim.substr(0, prim.size() - 1) + R"(, "material": "a"}, )" + moved + ", " + turned + ", " + other + "]}"});
        }
        v.push_back({"modifiers of primitive " + std::to_string(k),
                     R"({"type": "union", "children": [
                        {"type": "round", "radius": 0.05, "child": )" + moved + R"(},
                        {"type": "onion", "thickness": 0.03, "child": )" + turned + R"(},
                        {"type": "mirror", "axes": "xz", "child": {"type": "translate", "offset": [0.8, 0, 0.4], "child": )" + prim + R"(}},
                        {"type": "repeat", "period": [1.5, 0, 1.5], "child": )" + prim + R"(},
                        {"type": "translate", "offset": [0, 2, 0], "child": {"type": "repeat", "period": [0.9, 0.9, 0], "count": [2, 1, 0], "child": )" + prim + R"(}}]})"});
    }
    return v;
}

// A w x h render of s with every AOV on `isa`, its settings as the file's and then set(settings).
template <class Set>
rnd::Rendered renderFile(const LoadedScene& s, Isa isa, int w, int h, Set&& set) {
    RenderSettings st;
    s.applySettings(st);
    st.width = w;
    st.height = h;
    set(st);
    rnd::Rendered r;
    r.fb = Framebuffer(st.width, st.height, true, true);
    r.st = render(s, s.camera(), st, r.fb.target(), rnd::options(isa));
    return r;
}

TEST(TapeJit, SettingByName) { rnd::expectOnOffSetting("tape-jit", &RenderSettings::tapeJit, true); }

TEST(TapeJit, SaysWhichPathRuns) {
    const LoadedScene s = LoadedScene::fromFile(kScenes + "hero.json");
    EXPECT_EQ(s.tapePath(Isa::Scalar), "tree walk (scalar oracle)");
    for (Isa isa : rnd::packetIsas()) {
        EXPECT_EQ(s.tapePath(isa), compiledName(isa));
        EXPECT_EQ(s.tapePath(isa, false), "interpreter (tape-jit off)");
    }
}

TEST(TapeJit, EveryNodeKindBitForBit) {
    const Points p(2.5f);
    for (const auto& [what, root] : nodeScenes()) {
        const LoadedScene s = LoadedScene::fromString(sceneJson(root), what);
        for (Isa isa : rnd::packetIsas()) {
            const std::size_t finite = expectJitMatchesInterpreter(s, isa, p, what);
            EXPECT_GT(finite, p.size() / 2) << what;  // not a field of zeros or NaN
            if (::testing::Test::HasFailure()) return;
        }
    }
}

// Deep nesting keeps many values alive at once (pushed accumulators, saved
// points): more than the 15 (SSE), 16 (AVX2) or 32 (AVX-512) registers, so
// values go to stack slots and come back.
TEST(TapeJit, SpillsAndStillMatches) {
    std::string node = R"({"type": "sphere", "radius": 0.2, "material": "a"})";
    for (int i = 0; i < 14; ++i) {  // 2 levels of nodes each: the loader's depth limit is 32
        const std::string mat = i % 3 == 0 ? "a" : i % 3 == 1 ? "b" : "c";
        const std::string kind = i % 2 ? "smooth-union" : "union";
        node = R"({"type": ")" + kind + R"(", "k": 0.1, "children": [{"type": "translate", "offset": [)" +
               std::to_string(0.1 * (i % 5)) + ", " + std::to_string(0.05 * i) + R"(, 0], "child": {"type": "rotate", "axis": [0, 1, 1], "degrees": )" +
               std::to_string(7 * i) + R"(, "child": {"type": "box", "half-size": [0.3, 0.1, 0.2], "material": ")" + mat +
               R"("}}}, {"type": "mirror", "axes": "x", "child": )" + node +
               R"(}, {"type": "translate", "offset": [0.2, -0.1, 0.05], "child": {"type": "sphere", "radius": 0.15, "material": ")" + mat + R"("}}]})";
        if (kind == "union") node.replace(node.find(R"("k": 0.1, )"), 10, "");
    }
    const LoadedScene s = LoadedScene::fromString(sceneJson(node), "nested");
    const Points p(2.0f);
    for (Isa isa : rnd::packetIsas()) {
        detail::JitTarget t = isa == Isa::SSE4 ? detail::JitTarget::Sse4
                            : isa == Isa::AVX2 ? detail::JitTarget::Avx2 : detail::JitTarget::Avx512;
        std::string why;
        const auto code = detail::compileTapeJit(s.program().tape.data(), true, t, &why);
        ASSERT_TRUE(code) << why;
        EXPECT_GT(code->spillSlots, 0) << isaName(isa) << ": the test meant to spill";
        EXPECT_GT(expectJitMatchesInterpreter(s, isa, p, "nested"), p.size() / 2);
    }
}

TEST(TapeJit, ShippedScenesRenderTheSameBytes) {
    for (const char* file : {"hero.json", "grid.json", "rings.json", "snowman.json", "field.json"}) {
        const LoadedScene s = LoadedScene::fromFile(kScenes + file);
        for (Isa isa : rnd::packetIsas()) {
            rnd::Rendered r[2];
            for (int j = 0; j < 2; ++j)
                r[j] = renderFile(s, isa, 120, 72, [&](RenderSettings& st) {
                    st.pruneTapes = false;  // the full tape everywhere: the path compiled
                    st.tapeJit = j == 1;
                });
            rnd::expectSameRender(r[0], r[1], std::string(file) + " on " + isaName(isa), true);
            // and the image is not empty sky: some pixels hit
            std::size_t hits = 0;
            for (float t : r[1].fb.t) hits += std::isfinite(t) && t > 0.0f;
            EXPECT_GT(hits, r[1].fb.t.size() / 10) << file;
        }
    }
}

TEST(TapeJit, LongTapesStayOnTheInterpreter) {
    std::string kids;
    for (std::size_t i = 0; i <= detail::kJitMaxTape; ++i)
        kids += std::string(i ? ", " : "") + R"({"type": "translate", "offset": [)" + std::to_string(0.01 * double(i % 97)) +
                ", 0, " + std::to_string(0.01 * double(i / 97)) + R"(], "child": {"type": "sphere", "radius": 0.05}})";
    const LoadedScene s = LoadedScene::fromString(sceneJson(R"({"type": "union", "children": [)" + kids + "]}"), "long");
    for (Isa isa : rnd::packetIsas()) {
        EXPECT_EQ(s.tapePath(isa).rfind("interpreter (tape longer than", 0), 0u) << s.tapePath(isa);
        const float x = 0.0f, y = 0.0f, z = 0.0f;
        float d = 0, id = 0;
        sampleField(s, isa, &x, &y, &z, 1, &d, &id);
        EXPECT_FLOAT_EQ(d, -0.05f);  // inside the first sphere
    }
}

}  // namespace

// Skipped parts on scene files (TapeScene::mapGated, SceneProgram::segments):
// the root union's later children that are 1-Lipschitz, finite and small
// enough for the gate's margin are parts; with the gate on and off, and on
// compiled code and the interpreter, every render is byte for byte the same,
// and the gate does skip.
namespace {

std::vector<int> partsOf(const LoadedScene& s) {
    std::vector<int> v;
    for (const detail::TapeSegment& sg : s.program().segments) v.push_back(sg.part);
    return v;
}

TEST(TapeParts, WhichChildrenArePartsOfTheRootUnion) {
    EXPECT_TRUE(partsOf(LoadedScene::fromFile(kScenes + "hero.json")).empty()) << "parts of one or two instructions";
    EXPECT_EQ(partsOf(LoadedScene::fromFile(kScenes + "rings.json")), (std::vector<int>{-1, 0, 1}));
    EXPECT_TRUE(partsOf(LoadedScene::fromFile(kScenes + "grid.json")).empty()) << "a repetition is no part";
    EXPECT_TRUE(partsOf(LoadedScene::fromFile(kScenes + "field.json")).empty()) << "pruned tapes instead";
    const auto scene = [](const std::string& kids) {
        return LoadedScene::fromString(sceneJson(R"({"type": "union", "children": [{"type": "plane", "normal": [0, 1, 0], "offset": 0}, )" + kids + "]}"));
    };
    // unions of three: one with an ellipsoid (not 1-Lipschitz), one too far out for the margin, four
    // that are parts, and a fifth past the four; a lone sphere is too short to pay
    const auto three = [](const std::string& a, float x) {
        return R"({"type": "union", "children": [)" + a + R"(, {"type": "translate", "offset": [)" + std::to_string(x) +
               R"(, 0, 0], "child": {"type": "sphere", "radius": 0.5}}, {"type": "box", "half-size": [0.3, 0.3, 0.3]}]})";
    };
    const std::string ball = R"({"type": "sphere", "radius": 1})";
    EXPECT_EQ(partsOf(scene(three(R"({"type": "ellipsoid", "radii": [1, 0.5, 0.5]})", 1) + ", " + three(ball, 300) + ", " +
                            ball + ", " + three(ball, 1) + ", " + three(ball, 2) + ", " + three(ball, 3) + ", " +
                            three(ball, 4) + ", " + three(ball, 5))),
              (std::vector<int>{-1, -1, -1, -1, 0, 1, 2, 3, -1}));
    EXPECT_TRUE(partsOf(scene(R"({"type": "repeat", "period": [2, 0, 2], "child": {"type": "sphere", "radius": 0.5}})")).empty());
}

TEST(TapeParts, GateOnAndOffRenderTheSameBytes) {
    const std::string blobs = sceneJson(R"({"type": "union", "children": [{"type": "plane", "normal": [0, 1, 0], "offset": 0, "material": "c"},
        {"type": "union", "material": "a", "children": [{"type": "translate", "offset": [-1, 0.5, 0], "child": {"type": "sphere", "radius": 0.5}},
            {"type": "translate", "offset": [-1.6, 0.3, 0.4], "child": {"type": "box", "half-size": [0.3, 0.3, 0.3]}},
            {"type": "translate", "offset": [-1.3, 0.9, -0.3], "child": {"type": "torus", "major-radius": 0.3, "minor-radius": 0.08}}]},
        {"type": "smooth-union", "k": 0.2, "material": "b", "children": [{"type": "translate", "offset": [1, 0.5, 0], "child": {"type": "sphere", "radius": 0.5}},
            {"type": "translate", "offset": [1.5, 0.4, 0.4], "child": {"type": "capsule", "a": [0, 0, 0], "b": [0, 0.5, 0], "radius": 0.2}},
            {"type": "translate", "offset": [1.2, 1.0, -0.3], "child": {"type": "rotate", "axis": [1, 0, 0], "degrees": 30, "child": {"type": "cone", "half-height": 0.3, "radius-bottom": 0.2, "radius-top": 0.05}}}]}]})");
    for (const std::string file : {"rings.json", "blobs"}) {
        const LoadedScene s = file == "blobs" ? LoadedScene::fromString(blobs, "blobs") : LoadedScene::fromFile(kScenes + file);
        ASSERT_FALSE(s.program().segments.empty()) << file;
        for (Isa isa : rnd::packetIsas())
            for (bool jit : {true, false}) {
                rnd::Rendered r[2];
                for (int j = 0; j < 2; ++j)
                    r[j] = renderFile(s, isa, 160, 90, [&](RenderSettings& st) {
                        st.tapeJit = jit;
                        st.skipParts = j == 1;
                    });
                const std::string what = file + " on " + isaName(isa) + (jit ? ", compiled" : ", interpreted");
                rnd::expectSameRender(r[0], r[1], what, true);
                EXPECT_EQ(r[0].st.partsEvaluated + r[0].st.partsSkipped, 0u) << what << ": the gate is off";
                EXPECT_GT(r[1].st.partsSkipped, r[1].st.partsEvaluated / 4) << what << ": the gate skipped little";
            }
    }
}

}  // namespace
