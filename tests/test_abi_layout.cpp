// The ABI policy for the plain structs that cross the shared library
// (docs/embedding.md, "ABI"): their layout is recorded per SONAME in
// tests/abi/<soname>.layout, and a layout that is not the one recorded for the
// library's SONAME fails here. So a change to a public struct (a field added,
// moved, removed or resized) needs a SOVERSION bump (SDFMARCH_SOVERSION in
// CMakeLists.txt) and the new layout recorded under the new SONAME: an older
// program then refuses to load the new library instead of misreading it.
#include <sdfmarch/sdfmarch.hpp>

#include <gtest/gtest.h>

#include <cstddef>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>

using namespace sdfmarch;

namespace {

// Converts to anything: T{AnyField x N} compiles for N up to the number of
// initialiser slots of the aggregate T (a field of class type is one slot, an
// array one slot per element). A field added anywhere changes the count, even
// where it fits into padding and leaves sizeof and every offset as they were.
struct AnyField {
    template <class U>
    operator U() const;
};
template <class T, class Seq, class = void>
struct BracedWith : std::false_type {};
template <class T, std::size_t... I>
struct BracedWith<T, std::index_sequence<I...>, std::void_t<decltype(T{(void(I), AnyField{})...})>> : std::true_type {};
template <class T, std::size_t N = 0>
constexpr std::size_t initSlots() {
    if constexpr (BracedWith<T, std::make_index_sequence<N + 1>>::value) {
        return initSlots<T, N + 1>();
    } else {
        return N;
    }
}

// One struct's record. The fields listed must fill its initialiser slots (an
// array field fills one slot per element), so a field added to the struct and
// not listed here fails too.
template <class S>
struct Layout {
    std::ostringstream& out;
    const char* name;
    S obj{};
    std::size_t listed = 0;
    Layout(std::ostringstream& o, const char* n) : out(o), name(n) {
        out << name << " size " << sizeof(S) << " align " << alignof(S) << " slots " << initSlots<S>() << "\n";
    }
    ~Layout() {
        if (listed != initSlots<S>()) {
            ADD_FAILURE() << name << " has " << initSlots<S>() << " initialiser slots but publicLayout() lists fields for "
                          << listed << ": list every field of " << name << " in tests/test_abi_layout.cpp";
        }
    }
    template <class F>
    void field(const char* f, const F& member) {
        const std::ptrdiff_t off = reinterpret_cast<const char*>(&member) - reinterpret_cast<const char*>(&obj);
        out << name << "." << f << " offset " << off << " size " << sizeof(F) << "\n";
        listed += std::is_array<F>::value ? std::extent<F>::value : 1;
    }
};
#define SDFMARCH_FIELD(f) l.field(#f, l.obj.f)

// The recorded structs and fields, one block a struct: the one place to list a
// field added to one of them.
std::string publicLayout() {
    std::ostringstream out;
    {
        Layout<Float3> l(out, "Float3");
        SDFMARCH_FIELD(x), SDFMARCH_FIELD(y), SDFMARCH_FIELD(z);
    }
    {
        Layout<Tile> l(out, "Tile");
        SDFMARCH_FIELD(x0), SDFMARCH_FIELD(y0), SDFMARCH_FIELD(x1), SDFMARCH_FIELD(y1);
    }
    {
        Layout<Camera> l(out, "Camera");
        SDFMARCH_FIELD(ro), SDFMARCH_FIELD(ta), SDFMARCH_FIELD(worldUp), SDFMARCH_FIELD(fov);
    }
    {
        Layout<Stages> l(out, "Stages");
        SDFMARCH_FIELD(diffuse), SDFMARCH_FIELD(specular), SDFMARCH_FIELD(shadows), SDFMARCH_FIELD(ao);
        SDFMARCH_FIELD(fog), SDFMARCH_FIELD(gamma), SDFMARCH_FIELD(materials);
    }
    {
        Layout<RenderSettings> l(out, "RenderSettings");
        SDFMARCH_FIELD(width), SDFMARCH_FIELD(height), SDFMARCH_FIELD(aa), SDFMARCH_FIELD(view);
        SDFMARCH_FIELD(stages), SDFMARCH_FIELD(normals), SDFMARCH_FIELD(tmin), SDFMARCH_FIELD(tmax);
        SDFMARCH_FIELD(maxSteps), SDFMARCH_FIELD(surfEps), SDFMARCH_FIELD(dither), SDFMARCH_FIELD(march);
        SDFMARCH_FIELD(relaxOmega), SDFMARCH_FIELD(relaxRecover), SDFMARCH_FIELD(normalEps);
        SDFMARCH_FIELD(lightDir), SDFMARCH_FIELD(shadowOffset), SDFMARCH_FIELD(shadowMint);
        SDFMARCH_FIELD(shadowTmax), SDFMARCH_FIELD(shadowSteps), SDFMARCH_FIELD(shadowK);
        SDFMARCH_FIELD(shadowHitEps), SDFMARCH_FIELD(softStop), SDFMARCH_FIELD(softStepMin);
        SDFMARCH_FIELD(softStepMax), SDFMARCH_FIELD(shadowEarlyExit), SDFMARCH_FIELD(shadowExitCell);
        SDFMARCH_FIELD(tileStart), SDFMARCH_FIELD(pruneTapes), SDFMARCH_FIELD(tapeJit), SDFMARCH_FIELD(skipParts);
        SDFMARCH_FIELD(laneRefill), SDFMARCH_FIELD(aoSamples), SDFMARCH_FIELD(aoStart);
        SDFMARCH_FIELD(aoRange), SDFMARCH_FIELD(aoFalloff), SDFMARCH_FIELD(aoStrength);
        SDFMARCH_FIELD(sunCol), SDFMARCH_FIELD(skyCol), SDFMARCH_FIELD(fogCol), SDFMARCH_FIELD(bgCol);
        SDFMARCH_FIELD(bgFade), SDFMARCH_FIELD(unlitAlbedo), SDFMARCH_FIELD(sunStrength);
        SDFMARCH_FIELD(skyStrength), SDFMARCH_FIELD(specStrength), SDFMARCH_FIELD(specPower);
        SDFMARCH_FIELD(fogDensity), SDFMARCH_FIELD(gammaValue), SDFMARCH_FIELD(stepsRampMax);
    }
    {
        Layout<RenderOptions> l(out, "RenderOptions");
        SDFMARCH_FIELD(isaAuto), SDFMARCH_FIELD(isa), SDFMARCH_FIELD(threads), SDFMARCH_FIELD(tileSize);
        SDFMARCH_FIELD(packets), SDFMARCH_FIELD(progress), SDFMARCH_FIELD(cancel);
    }
    {
        Layout<SampleRecord> l(out, "SampleRecord");
        SDFMARCH_FIELD(color), SDFMARCH_FIELD(t), SDFMARCH_FIELD(normal), SDFMARCH_FIELD(albedo);
        SDFMARCH_FIELD(shadow), SDFMARCH_FIELD(ao), SDFMARCH_FIELD(id), SDFMARCH_FIELD(steps);
        SDFMARCH_FIELD(samples);
    }
    {
        Layout<AovBuffers> l(out, "AovBuffers");
        SDFMARCH_FIELD(t), SDFMARCH_FIELD(normal), SDFMARCH_FIELD(id), SDFMARCH_FIELD(albedo);
        SDFMARCH_FIELD(shadow), SDFMARCH_FIELD(ao), SDFMARCH_FIELD(steps), SDFMARCH_FIELD(samples);
    }
    {
        Layout<RenderTarget> l(out, "RenderTarget");
        SDFMARCH_FIELD(rgba8), SDFMARCH_FIELD(rgba8Stride), SDFMARCH_FIELD(rgb), SDFMARCH_FIELD(rgbStride);
        SDFMARCH_FIELD(aov), SDFMARCH_FIELD(samples);
    }
    {
        Layout<StageStats> l(out, "StageStats");
        SDFMARCH_FIELD(samples), SDFMARCH_FIELD(laneSlots);
    }
    {
        Layout<RenderStats> l(out, "RenderStats");
        SDFMARCH_FIELD(pixels), SDFMARCH_FIELD(raySamples), SDFMARCH_FIELD(primarySteps), SDFMARCH_FIELD(stage);
        SDFMARCH_FIELD(partsEvaluated), SDFMARCH_FIELD(partsSkipped), SDFMARCH_FIELD(seconds);
        SDFMARCH_FIELD(isa), SDFMARCH_FIELD(lanes), SDFMARCH_FIELD(threads);
    }
    return out.str();
}

std::string readFile(const std::string& path) {
    std::ifstream in(path);
    if (!in) return {};
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// The lines of a that b lacks, each indented.
std::string linesNotIn(const std::string& a, const std::string& b) {
    std::set<std::string> inB;
    std::istringstream sb(b), sa(a);
    for (std::string l; std::getline(sb, l);) inB.insert(l);
    std::string out;
    for (std::string l; std::getline(sa, l);)
        if (!inB.count(l)) out += "  " + l + "\n";
    return out;
}

}  // namespace

TEST(AbiLayout, CountsEveryInitialiserSlot) {
    // The counter itself: a struct with a field that fits into padding.
    struct A {
        int i = 0;
        bool b = false;
    };
    struct B {
        int i = 0;
        bool b = false, c = false;
        float f[3] = {0, 0, 0};
        Float3 v;
    };
    static_assert(sizeof(A) == 8 && initSlots<A>() == 2);
    static_assert(initSlots<B>() == 7);  // i, b, c, f[0..2], v
    static_assert(initSlots<RenderOptions>() == 7);
    SUCCEED();
}

TEST(AbiLayout, PublicStructsAreTheLayoutRecordedForThisSoname) {
    const std::string soname = SDFMARCH_SONAME;
    const std::string recordPath = std::string(SDFMARCH_SOURCE_DIR) + "/tests/abi/" + soname + ".layout";
    const std::string actualPath = std::string(SDFMARCH_TEST_TMPDIR) + "/" + soname + ".layout";
    const std::string actual = publicLayout();
    std::ofstream(actualPath) << actual;
    const std::string recorded = readFile(recordPath);
    if (recorded.empty()) {
        FAIL() << "no layout is recorded for " << soname << " (" << recordPath
               << "). After a SOVERSION bump, record the new layout: cp " << actualPath << " " << recordPath;
    }
    if (recorded != actual) {
        FAIL() << "the public structs' layout is not the one recorded for " << soname << " (" << recordPath
               << "): a program built against " << soname
               << " would misread them. Bump SDFMARCH_SOVERSION in CMakeLists.txt, rebuild, and record the new "
                  "layout under the new SONAME (this test then prints the cp command); keep the old record.\n"
               << "recorded, not built:\n" << linesNotIn(recorded, actual) << "built, not recorded:\n"
               << linesNotIn(actual, recorded);
    }
}
