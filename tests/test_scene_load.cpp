// Loading scene files at scale and with hostile input: linear duplicate-key
// checks, bounded memory per JSON value, the node limit counted exactly,
// FIFOs and directories refused without blocking, messages that quote file
// text escaped and cut, error positions at the offending byte, and numbers
// in range that a float cannot follow refused instead of rendering NaN.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "sdfmarch/scene_file.hpp"
#include "sdfmarch/sdfmarch.hpp"

using namespace sdfmarch;

namespace {

const std::string kTmp = std::string(SDFMARCH_TEST_TMPDIR) + "/scene_load";

std::string wrap(const std::string& sceneNode, const std::string& extra = "") {
    return "{\n  \"sdfmarch\": 1,\n" + extra + "  \"scene\": " + sceneNode + "\n}\n";
}

const std::string kSphere = "{\"type\": \"sphere\", \"radius\": 1}";

// The SceneError message of loading `json`, or "" when it loads.
std::string loadError(const std::string& json, const std::string& name = "t.json") {
    try {
        LoadedScene::fromString(json, name);
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

bool hasControlBytes(const std::string& s) {
    for (std::size_t i = 0; i < s.size(); ++i) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        if (c < 0x20 || c == 0x7F) return true;
        if (c == 0xC2 && i + 1 < s.size() && static_cast<unsigned char>(s[i + 1]) >= 0x80 &&
            static_cast<unsigned char>(s[i + 1]) <= 0x9F)
            return true;
    }
    return false;
}

std::string unionOf(std::size_t children) {
    std::string s = "{\"type\": \"union\", \"children\": [";
    s.reserve(children * 34 + 64);
    for (std::size_t i = 0; i < children; ++i) s += (i ? "," : "") + kSphere;
    return s + "]}";
}

long peakRssKb() {
    struct rusage u;
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss;
}

void prepareTmp() { std::filesystem::create_directories(kTmp); }

}  // namespace

// ---------------------------------------------------------------- scale

// A million keys in one object (12 MB): a pairwise duplicate check takes
// hours here, a hashed one well under a second; the duplicate at the very
// end is still found, at its own line and column.
TEST(SceneLoadScale, DuplicateKeysAreCheckedInLinearTime) {
    const int n = 1000000;
    std::string obj = "{";
    obj.reserve(std::size_t(n) * 14);
    for (int i = 0; i < n; ++i) obj += (i ? ",\"k" : "\"k") + std::to_string(i) + "\": 1";
    const std::string ok = "{\"sdfmarch\": 1, \"description\": \"x\", \"x\": " + obj + "}}";
    // The whole object is read (and checked) before the loader meets the unknown field "x".
    EXPECT_NE(loadError(ok).find("t.json:1:37: $: unknown field \"x\""), std::string::npos) << loadError(ok);
    const std::string dup = "{\"sdfmarch\": 1,\n\"x\": " + obj + ",\n\"k123456\": 2}}";
    const std::string e = loadError(dup);
    EXPECT_EQ(e, "t.json:3:1: invalid JSON: duplicate key \"k123456\" in an object") << e;

    // Materials by the ten thousand: each gets its id in file order.
    std::string mats;
    for (int i = 0; i < 70000; ++i)
        mats += (i ? "," : "") + std::string("\"m") + std::to_string(i) + "\": {\"type\": \"solid\", \"color\": [1, 0, 0]}";
    const LoadedScene s = LoadedScene::fromString(
        wrap("{\"type\": \"sphere\", \"radius\": 1, \"material\": \"m69999\"}", "  \"materials\": {" + mats + "},\n"), "m.json");
    EXPECT_EQ(s.materialCount(), 70000u);
}

// 8 million numbers (16 MB of text) may not cost more than 24 bytes each
// while they are parsed (the tree that kept 144 bytes a value took 1.2 GB).
TEST(SceneLoadScale, MemoryPerJsonValueIsBounded) {
    const std::size_t n = 8u << 20;
    std::string text = "{\"sdfmarch\": 1, \"x\": [";
    text.reserve(2 * n + 64);
    for (std::size_t i = 0; i < n; ++i) text += i ? ",1" : "1";
    text += "]}";
    const long before = peakRssKb();
    EXPECT_NE(loadError(text).find("unknown field \"x\""), std::string::npos);
    const long grew = peakRssKb() - before;
    std::cout << "[ figures  ] " << n << " values: peak RSS grew " << grew / 1024 << " MB (" << double(grew) * 1024 / double(n)
              << " bytes a value)" << std::endl;
    EXPECT_LT(double(grew) * 1024, 24.0 * double(n) + (8 << 20)) << grew << " KB";
}

// The limit is 100,000 nodes, every node counted: a union of 99,999 spheres
// loads, a union of 100,000 spheres (100,001 nodes) does not.
TEST(SceneLoadScale, NodeLimitHoldsExactly) {
    const LoadedScene at = LoadedScene::fromString(wrap(unionOf(99999)), "at.json");
    EXPECT_EQ(at.nodeCount(), 100000u);
    EXPECT_EQ(at.primitiveCount(), 99999u);
    const std::string e = loadError(wrap(unionOf(100000)), "over.json");
    EXPECT_NE(e.find("scene.children[99999]: the scene has more than 100000 nodes (this is node 100001"), std::string::npos)
        << e;
    // Modifiers count too: 50,000 translated spheres are 100,001 nodes with their union.
    std::string tr = "{\"type\": \"union\", \"children\": [";
    for (int i = 0; i < 50000; ++i)
        tr += std::string(i ? "," : "") + "{\"type\": \"translate\", \"offset\": [1, 0, 0], \"child\": " + kSphere + "}";
    tr += "]}";
    EXPECT_NE(loadError(wrap(tr)).find("scene.children[49999].child: the scene has more than 100000 nodes"), std::string::npos);
}

// ---------------------------------------------------------------- files that are not regular files

TEST(SceneLoadFiles, FifoIsRefusedWithoutBlocking) {
    prepareTmp();
    const std::string fifo = kTmp + "/scene.fifo";
    ::unlink(fifo.c_str());
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    auto loading = std::async(std::launch::async, [&] {
        try {
            LoadedScene::fromFile(fifo);
        } catch (const SceneError& e) {
            return std::string(e.what());
        }
        return std::string("loaded");
    });
    if (loading.wait_for(std::chrono::seconds(20)) != std::future_status::ready) {
        ADD_FAILURE() << "fromFile blocked in open() on a FIFO";
        const int w = ::open(fifo.c_str(), O_WRONLY);  // lets the blocked open return (and read EOF)
        if (w >= 0) ::close(w);
    }
    const std::string e = loading.get();
    EXPECT_EQ(e, fifo + ": not a scene file: a FIFO (named pipe), not a regular file");
    // The CLI says the same and exits 2 (it would hang without the check: timeout 60 kills it).
    const cli_test::RunResult r = cli_test::runCaptured(
        "timeout 60 " + std::string(SDFMARCH_CLI_PATH) + " scene check '" + fifo + "'", kTmp + "/.run_fifo");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(cli_test::contains(r.err, "a FIFO (named pipe), not a regular file")) << r.err;
    ::unlink(fifo.c_str());
}

TEST(SceneLoadFiles, DirectoryAndDeviceAreNamedForWhatTheyAre) {
    prepareTmp();
    const std::string dir = kTmp + "/a_directory.json";
    std::filesystem::create_directories(dir);
    try {
        LoadedScene::fromFile(dir);
        ADD_FAILURE() << "a directory loaded";
    } catch (const SceneError& e) {
        EXPECT_EQ(std::string(e.what()), dir + ": not a scene file: a directory, not a regular file");
    }
    try {
        LoadedScene::fromFile("/dev/zero");
        ADD_FAILURE() << "/dev/zero loaded";
    } catch (const SceneError& e) {
        EXPECT_EQ(std::string(e.what()), "/dev/zero: not a scene file: a character device, not a regular file");
    }
    const cli_test::RunResult r = cli_test::runCaptured(
        std::string(SDFMARCH_CLI_PATH) + " render --scene-file '" + dir + "' --out '" + kTmp + "/x.png'", kTmp + "/.run_dir");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(cli_test::contains(r.err, "a directory, not a regular file")) << r.err;
    EXPECT_FALSE(cli_test::contains(r.err, "larger than")) << r.err;
    // A regular file still loads from disk.
    const std::string file = kTmp + "/ok.json";
    std::ofstream(file) << wrap(kSphere);
    EXPECT_EQ(LoadedScene::fromFile(file).nodeCount(), 1u);
}

// ---------------------------------------------------------------- messages

TEST(SceneLoadMessages, FileTextIsCutAndEscaped) {
    // A megabyte-long unknown key: quoted up to about 200 bytes, and said so.
    const std::string longKey(1 << 20, 'k');
    std::string e = loadError("{\"sdfmarch\": 1, \"" + longKey + "\": 1}");
    EXPECT_LT(e.size(), 600u) << e.size();
    EXPECT_NE(e.find("unknown field \"kkkk"), std::string::npos) << e.substr(0, 300);
    EXPECT_NE(e.find("(cut: 1048576 bytes in all)"), std::string::npos) << e.substr(0, 300);

    // Terminal escapes (CSI colour, OSC window title, C1 CSI) never reach the message raw.
    const char* hostile[] = {"\\u001b[31mred", "\\u001b]0;pwned\\u0007", "\\u009b2J", "a\\nb\\r\\t"};
    for (const char* h : hostile) {
        SCOPED_TRACE(h);
        e = loadError("{\"sdfmarch\": 1, \"" + std::string(h) + "\": 1}");
        EXPECT_NE(e.find("unknown field"), std::string::npos) << e;
        EXPECT_FALSE(hasControlBytes(e)) << e;
        // As a material name, in the path and in the list of names an unknown material gets.
        e = loadError(wrap("{\"type\": \"sphere\", \"radius\": 1, \"material\": \"nope\"}",
                           "  \"materials\": {\"" + std::string(h) + "\": {\"type\": \"solid\", \"color\": [1, 0, 0]}},\n"));
        EXPECT_NE(e.find("unknown material \"nope\": expected one of \""), std::string::npos) << e;
        EXPECT_FALSE(hasControlBytes(e)) << e;
        e = loadError(wrap(kSphere, "  \"materials\": {\"" + std::string(h) + "\": {\"type\": \"gold\"}},\n"));
        EXPECT_NE(e.find("materials[\""), std::string::npos) << e;
        EXPECT_FALSE(hasControlBytes(e)) << e;
        e = loadError(wrap("{\"type\": \"" + std::string(h) + "\"}"));
        EXPECT_NE(e.find("unknown node type \""), std::string::npos) << e;
        EXPECT_FALSE(hasControlBytes(e)) << e;
    }
    // Values that other modules' messages quote (settings, the light) are cut and escaped too.
    e = loadError(wrap(kSphere, "  \"settings\": {\"stages\": \"\\u001b[31m" + std::string(100000, 'x') + "\"},\n"));
    EXPECT_NE(e.find("settings.stages: unknown stage '\\u001b[31mxxx"), std::string::npos) << e.substr(0, 300);
    EXPECT_NE(e.find("(cut: 100"), std::string::npos) << e.substr(0, 300);
    EXPECT_LT(e.size(), 600u);
    EXPECT_FALSE(hasControlBytes(e)) << e;
    e = loadError(wrap(kSphere, "  \"light\": {\"direction\": \"\\u001b]0;t\\u0007\"},\n"));
    EXPECT_NE(e.find("light.direction: light-dir:"), std::string::npos) << e;
    EXPECT_FALSE(hasControlBytes(e)) << e;
    e = loadError(wrap("{\"type\": \"\\u001b[31m\"}"));
    EXPECT_NE(e.find("unknown node type \"\\u001b[31m\""), std::string::npos) << e;
    // 70,000 material names are not all listed.
    std::string mats;
    for (int i = 0; i < 70000; ++i)
        mats += (i ? "," : "") + std::string("\"m") + std::to_string(i) + "\": {\"type\": \"solid\", \"color\": [1, 0, 0]}";
    e = loadError(wrap("{\"type\": \"sphere\", \"radius\": 1, \"material\": \"nope\"}", "  \"materials\": {" + mats + "},\n"));
    EXPECT_LT(e.size(), 500u) << e.substr(0, 600);
    EXPECT_NE(e.find("... (70000 in all)"), std::string::npos) << e.substr(0, 600);
}

TEST(SceneLoadMessages, NulByteIsAnErrorNotTheEnd) {
    const std::string doc = wrap(kSphere);
    ASSERT_EQ(loadError(doc), "");
    std::string e = loadError(doc + std::string("\0garbage", 8));
    EXPECT_EQ(e, "t.json:5:1: invalid JSON: syntax error while parsing value - unexpected NUL byte; expected end of input") << e;
    std::string inside = wrap("{\"type\": \"sph\0ere\", \"radius\": 1}");
    inside = wrap(std::string("{\"type\": \"sph") + '\0' + "ere\", \"radius\": 1}");
    e = loadError(inside);
    EXPECT_NE(e.find("t.json:3:25: invalid JSON: syntax error while parsing value - invalid string: control character U+0000"),
              std::string::npos)
        << e;
    e = loadError(std::string("{\"sdfmarch\": 1,\0 \"scene\": ") + kSphere + "}");
    EXPECT_NE(e.find("t.json:1:16: invalid JSON"), std::string::npos) << e;
}

TEST(SceneLoadMessages, SyntaxErrorsPointAtTheErrorItself) {
    struct Case {
        std::string json, where, what;
    };
    const std::string lines7 = "{\n  \"sdfmarch\": 1,\n  \"scene\": {\n    \"type\": \"box\",\n    \"name\": \"b\",\n    \"half-size\": [\n      1,\n";
    const Case cases[] = {
        // NaN on line 8 (nlohmann reported the start of its last token, 4:6)
        {lines7 + "      NaN,\n      1\n    ]\n  }\n}\n", "8:7", "invalid literal \"NaN\" (JSON has no NaN or Infinity)"},
        {lines7 + "      -Infinity,\n      1\n    ]\n  }\n}\n", "8:7", "invalid literal \"-Infinity\" (JSON has no NaN or Infinity)"},
        // a trailing comma on 6:3 (reported at 5:8)
        {"{\n  \"sdfmarch\": 1,\n  \"scene\": {\n    \"type\": \"sphere\",\n    \"radius\": 1\n  },\n}\n", "6:4",
         "a comma before '}' (JSON allows no trailing comma)"},
        {"{\"sdfmarch\": 1, \"scene\": {\"type\": \"box\", \"half-size\": [1, 1, 1,]}}", "1:63", "a comma before ']'"},
        {"{\"sdfmarch\": 1, \"scene\": {\"type\": \"sphere\", \"radius\": 01}}", "1:56", "may not start with 0"},
        {"{\"sdfmarch\": 1, \"scene\": {\"type\": \"sphere\", \"radius\": 1.}}", "1:57", "expected a digit after '.'"},
        {"{\"sdfmarch\": 1, \"scene\": {\"type\": \"sphere\", \"radius\": tru}}", "1:55", "invalid literal \"tru\""},
        {"{\"sdfmarch\": 1, \"scene\": {\"type\": \"sph\\qere\"}}", "1:39", "forbidden character after backslash"},
        {"{\"sdfmarch\": 1, \"scene\": {\"type\": \"sphere\", \"radius\": 1}} x", "1:59", "unexpected literal \"x\"; expected end of input"},
        {"{\"sdfmarch\": 1, \"scene\" {}}", "1:25", "unexpected '{'; expected ':'"},
        {"{\"sdfmarch\": 1, \"scene\": {\"type\": \"sph\xff\"}}", "1:39", "ill-formed UTF-8 byte 0xFF"},
        {"{\"sdfmarch\": 1, \"scene\": {\"type\": \"\\ud800x\"}}", "1:36", "must be followed by a low one"},
    };
    for (const Case& c : cases) {
        const std::string e = loadError(c.json);
        EXPECT_EQ(e.rfind("t.json:" + c.where + ": invalid JSON: ", 0), 0u) << e << "\n(expected at " << c.where << ")";
        EXPECT_NE(e.find(c.what), std::string::npos) << e;
    }
    // Escapes decode as before.
    const LoadedScene s = LoadedScene::fromString(
        "{\"sdfmarch\": 1, \"name\": \"a\\u00e9\\ud83d\\ude00\\n\", \"scene\": {\"type\": \"sph\\u0065re\", \"radius\": 1}}", "e.json");
    EXPECT_EQ(s.name(), "a\xc3\xa9\xf0\x9f\x98\x80\n");
}

TEST(SceneLoadMessages, WhatIsWrongIsSaidTruly) {
    std::string e = loadError("{\"sdfmarch\": 1.0, \"scene\": " + kSphere + "}");
    EXPECT_EQ(e, "t.json:1:14: sdfmarch: expected the integer 1 (the only version of the format), got 1.0: write the "
                 "version without a fraction or exponent")
        << e;
    e = loadError("{\"sdfmarch\": 1e0, \"scene\": " + kSphere + "}");
    EXPECT_NE(e.find("got 1e0"), std::string::npos) << e;
    // A half-size that a float holds only as 0: refused where it is written, not as an edge in (0, 0].
    e = loadError(wrap("{\"type\": \"box-frame\", \"half-size\": [1e-50, 1, 1], \"edge\": 0.1}"));
    EXPECT_EQ(e.rfind("t.json:3:48: scene.half-size[0]: expected a number in (0, 1000000], got 1e-50, below the smallest "
                      "normal float (1.17549435e-38)",
                      0),
              0u)
        << e;
    EXPECT_EQ(e.find("(0, 0]"), std::string::npos) << e;
    e = loadError(wrap("{\"type\": \"sphere\", \"radius\": 1e-40}"));
    EXPECT_NE(e.find("scene.radius: expected a number in (0, 1000000], got 1e-40, below the smallest normal float"),
              std::string::npos)
        << e;
    // A number too small for a double is 0, as JSON parsers read it (then refused here as a length).
    e = loadError(wrap("{\"type\": \"sphere\", \"radius\": 1e-400}"));
    EXPECT_NE(e.find("got 1e-400"), std::string::npos) << e;
    EXPECT_EQ(loadError(wrap("{\"type\": \"translate\", \"offset\": [1e-400, 0, 0], \"child\": " + kSphere + "}")), "");
}

// ---------------------------------------------------------------- in range, yet NaN in a float

TEST(SceneLoadFloat, NumbersAFloatCannotFollowAreRefused) {
    std::string e = loadError(wrap("{\"type\": \"ellipsoid\", \"radii\": [1e-30, 1, 1]}"));
    EXPECT_EQ(e.rfind("t.json:3:44: scene.radii[0]: expected a number in [0.0001, 1000000], got 1e-30", 0), 0u) << e;
    e = loadError(wrap("{\"type\": \"ellipsoid\", \"radii\": [1, 1e-12, 1]}"));
    EXPECT_EQ(e.rfind("t.json:3:47: scene.radii[1]: expected a number in [0.0001, 1000000], got 1e-12", 0), 0u) << e;
    // Ten nested scales of 1e-4, each in range: their product (1e-40) is not.
    std::string s = kSphere;
    for (int i = 0; i < 10; ++i) s = "{\"type\": \"scale\", \"factor\": 1e-4, \"child\": " + s + "}";
    e = loadError(wrap(s));
    EXPECT_NE(e.find("scene.child.factor: the scale factors from the root down to here multiply to 1e-08: expected a "
                     "product in [1e-4, 1e4]"),
              std::string::npos)
        << e;
    s = kSphere;
    for (int i = 0; i < 3; ++i) s = "{\"type\": \"scale\", \"factor\": 100, \"child\": " + s + "}";
    e = loadError(wrap(s));
    EXPECT_NE(e.find("scene.child.child.factor: the scale factors from the root down to here multiply to 1000000"), std::string::npos)
        << e;
    // Products that come back into range on the way down are fine; siblings do not multiply.
    EXPECT_EQ(loadError(wrap("{\"type\": \"scale\", \"factor\": 1e-4, \"child\": {\"type\": \"scale\", \"factor\": 1e4, "
                             "\"child\": " + kSphere + "}}")),
              "");
    EXPECT_EQ(loadError(wrap("{\"type\": \"union\", \"children\": [{\"type\": \"scale\", \"factor\": 0.01, \"child\": " + kSphere +
                             "}, {\"type\": \"scale\", \"factor\": 0.01, \"child\": " + kSphere + "}]}")),
              "");
}

// The extremes still accepted (the smallest and largest composed scales, the
// flattest ellipsoids) render alike on the scalar oracle and every packet
// backend, with pruned tapes (31 primitives) as without.
TEST(SceneLoadFloat, ExtremesStillAcceptedRenderAlike) {
    std::string children = "{\"type\": \"plane\", \"offset\": 1}";
    const char* kinds[3] = {
        "{\"type\": \"scale\", \"factor\": 0.01, \"child\": {\"type\": \"scale\", \"factor\": 0.01, \"child\": "
        "{\"type\": \"ellipsoid\", \"radii\": [0.0001, 4000, 4000]}}}",
        "{\"type\": \"ellipsoid\", \"radii\": [0.4, 0.0001, 0.4]}",
        "{\"type\": \"scale\", \"factor\": 10000, \"child\": {\"type\": \"ellipsoid\", \"radii\": [0.0001, 0.00013, 0.0001]}}"};
    for (int i = 0; i < 30; ++i) {
        char offset[64];
        std::snprintf(offset, sizeof offset, "[%g, 0, %g]", (i % 6 - 2.5) * 1.2, (i / 6 - 2) * 1.2);
        children += std::string(", {\"type\": \"translate\", \"offset\": ") + offset + ", \"child\": " + kinds[i % 3] + "}";
    }
    const std::string scene = wrap("{\"type\": \"union\", \"children\": [" + children + "]}",
                                   "  \"camera\": {\"eye\": [0, 4, 7], \"target\": [0, 0, 0]},\n");
    const LoadedScene sc = LoadedScene::fromString(scene, "extreme.json");
    ASSERT_EQ(sc.primitiveCount(), 31u);
    RenderSettings s;
    sc.applySettings(s);
    s.width = 96;
    s.height = 54;
    RenderOptions o;
    o.isaAuto = false;
    o.isa = Isa::Scalar;
    Framebuffer oracle(s.width, s.height, false, true);
    render(sc, sc.camera(), s, oracle.target(), o);
    for (Isa isa : {Isa::SSE4, Isa::AVX2, Isa::AVX512}) {
        if (!cpuHasIsa(isa)) continue;
        o.isa = isa;
        Framebuffer fb(s.width, s.height, false, true);
        render(sc, sc.camera(), s, fb.target(), o);
        const CompareReport r = compareFramebuffers(oracle, fb);
        EXPECT_TRUE(r.withinBudget()) << isaName(isa) << " " << r.text();
    }
    // The field is finite across the view, on every backend.
    std::vector<float> x, y, z;
    for (int i = -20; i <= 20; ++i)
        for (int j = -20; j <= 20; ++j) {
            x.push_back(float(i) * 0.5f);
            y.push_back(float(j) * 0.25f);
            z.push_back(float(i + j) * 0.3f);
        }
    for (Isa isa : {Isa::Scalar, Isa::SSE4, Isa::AVX2, Isa::AVX512}) {
        if (!cpuHasIsa(isa)) continue;
        std::vector<float> d(x.size()), id(x.size());
        for (bool pruned : {false, true}) {
            sampleField(sc, isa, x.data(), y.data(), z.data(), x.size(), d.data(), id.data(), nullptr, pruned);
            for (std::size_t k = 0; k < d.size(); ++k) ASSERT_TRUE(std::isfinite(d[k])) << isaName(isa) << " at " << k;
        }
    }
}
