// Image files (OpenImageIO): what is written is what is read back, the AOV
// file carries every named channel, and failures throw without leaving a file
// (or its temporary) behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "foundation_support.hpp"
#include "sdfmarch/builtin.hpp"
#include "sdfmarch/image.hpp"

using namespace sdfmarch;
namespace fs = std::filesystem;

namespace {

// A scratch directory of this test program alone.
fs::path scratch() {
    static const fs::path dir = [] {
        fs::path d = fs::path(SDFMARCH_TEST_TMPDIR) / ("image_io_" + std::to_string(::getpid()));
        fs::remove_all(d);
        fs::create_directories(d);
        return d;
    }();
    return dir;
}

// Removes the scratch directory after the last test.
struct ScratchCleanup : ::testing::Environment {
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(scratch(), ec);
    }
};
::testing::Environment* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

// Every name in `dir` that starts with `stem` (the file or any temporary of it).
std::vector<std::string> filesStartingWith(const fs::path& dir, const std::string& stem) {
    std::vector<std::string> out;
    if (!fs::exists(dir)) return out;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string n = e.path().filename().string();
        if (n.rfind(stem, 0) == 0) out.push_back(n);
    }
    return out;
}

// A small hero render with every per-pixel channel (sky and hits, t = inf on misses).
const Framebuffer& heroFrame() {
    static const Framebuffer fb = [] {
        RenderSettings s;
        s.width = 48;
        s.height = 27;
        Framebuffer f(s.width, s.height, true);
        renderBuiltin(SceneId::Hero, Camera::heroDefault(), s, f.target(), fdn::scalarOptions());
        return f;
    }();
    return fb;
}

template <class F>
void expectRuntimeError(F&& f, const std::string& word, const std::string& what) {
    try {
        f();
        ADD_FAILURE() << what << ": no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(word), std::string::npos)
            << what << ": message '" << e.what() << "' lacks '" << word << "'";
    } catch (const std::exception& e) {
        ADD_FAILURE() << what << ": wrong exception type: " << e.what();
    }
}

// 8-bit file read back: every RGB byte equals the buffer's (exact for lossless formats).
void expectBytesEqual(const LoadedImage& img, const Framebuffer& fb, const std::string& what) {
    ASSERT_EQ(img.width, fb.width) << what;
    ASSERT_EQ(img.height, fb.height) << what;
    ASSERT_GE(img.channels, 3) << what;
    const std::size_t n = std::size_t(fb.width) * std::size_t(fb.height);
    int mismatches = 0;
    for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) {
            const int got = int(std::lround(255.0f * img.pixels[i * std::size_t(img.channels) + std::size_t(k)]));
            if (got != fb.rgba8[i * 4 + std::size_t(k)]) ++mismatches;
        }
    EXPECT_EQ(mismatches, 0) << what;
}

// Float file read back: every RGB value equals the buffer's.
void expectFloatsEqual(const LoadedImage& img, const Framebuffer& fb, double relTol, const std::string& what) {
    ASSERT_EQ(img.width, fb.width) << what;
    ASSERT_EQ(img.height, fb.height) << what;
    ASSERT_EQ(img.channels, 3) << what;
    double worst = 0;
    for (std::size_t i = 0; i < fb.rgb.size(); ++i) {
        const double want = fb.rgb[i], got = img.pixels[i];
        worst = std::fmax(worst, std::fabs(got - want) / std::fmax(std::fabs(want), 1e-3));
    }
    EXPECT_LE(worst, relTol) << what;
}

}  // namespace

TEST(ImageIO, PngBytesEqualTheRgba8Buffer) {
    const Framebuffer& fb = heroFrame();
    const fs::path p = scratch() / "hero.png";
    writeImage(p.string(), fb);
    ASSERT_TRUE(fs::exists(p));
    LoadedImage img = readImage(p.string());
    EXPECT_EQ(img.channels, 3);  // alpha (always 255) is dropped
    expectBytesEqual(img, fb, "png");
    EXPECT_EQ(filesStartingWith(scratch(), "hero.png").size(), 1u) << "a temporary file remains";
}

TEST(ImageIO, ExrColourEqualsTheFloatBuffer) {
    const Framebuffer& fb = heroFrame();
    const fs::path p = scratch() / "hero.exr";
    writeImage(p.string(), fb);
    LoadedImage img = readImage(p.string());
    ASSERT_EQ(img.channels, 3);
    expectFloatsEqual(img, fb, 0.0, "exr");  // 32-bit float channels: exact
    // the colour is the pre-rounding float (some values lie above 1 before the 8-bit clamp)
    double maxv = 0;
    for (float v : fb.rgb) maxv = std::fmax(maxv, v);
    EXPECT_GT(maxv, 0.5);
}

TEST(ImageIO, AovExrHasEveryNamedChannelWithTheBufferValues) {
    const Framebuffer& fb = heroFrame();
    const fs::path p = scratch() / "hero_aov.exr";
    writeAovExr(p.string(), fb);
    LoadedImage img = readImage(p.string());
    ASSERT_EQ(img.width, fb.width);
    ASSERT_EQ(img.height, fb.height);
    const std::vector<std::string> names = {"R", "G", "B", "Z", "N.x", "N.y", "N.z", "albedo.R", "albedo.G", "albedo.B",
                                            "ao", "shadow", "steps", "id", "samples.primary", "samples.normal",
                                            "samples.shadow", "samples.ao"};
    EXPECT_EQ(img.channels, int(names.size()));
    EXPECT_EQ(img.channelIndex("no-such-channel"), -1);
    const std::size_t n = std::size_t(fb.width) * std::size_t(fb.height);
    // the buffer value of channel `name` at pixel i
    auto want = [&](const std::string& name, std::size_t i) -> float {
        if (name == "R") return fb.rgb[i * 3];
        if (name == "G") return fb.rgb[i * 3 + 1];
        if (name == "B") return fb.rgb[i * 3 + 2];
        if (name == "Z") return fb.t[i];
        if (name == "N.x") return fb.normal[i * 3];
        if (name == "N.y") return fb.normal[i * 3 + 1];
        if (name == "N.z") return fb.normal[i * 3 + 2];
        if (name == "albedo.R") return fb.albedo[i * 3];
        if (name == "albedo.G") return fb.albedo[i * 3 + 1];
        if (name == "albedo.B") return fb.albedo[i * 3 + 2];
        if (name == "ao") return fb.ao[i];
        if (name == "shadow") return fb.shadow[i];
        if (name == "steps") return float(fb.steps[i]);
        if (name == "id") return float(fb.id[i]);
        if (name == "samples.primary") return float(fb.samples[StagePrimary][i]);
        if (name == "samples.normal") return float(fb.samples[StageNormal][i]);
        if (name == "samples.shadow") return float(fb.samples[StageShadow][i]);
        return float(fb.samples[StageAO][i]);
    };
    int infZ = 0;
    for (const std::string& name : names) {
        const int c = img.channelIndex(name);
        ASSERT_GE(c, 0) << "channel " << name << " missing";
        int bad = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const float got = img.pixels[i * std::size_t(img.channels) + std::size_t(c)], w = want(name, i);
            if (!(got == w)) ++bad;  // exact, infinity included (misses' Z)
            if (name == "Z" && std::isinf(got)) ++infZ;
        }
        EXPECT_EQ(bad, 0) << "channel " << name;
    }
    EXPECT_GT(infZ, 0) << "the sky's Z should be infinity";
    // the ids and steps are whole numbers with both hits and misses present
    const int idc = img.channelIndex("id");
    bool sawMiss = false, sawBlob = false;
    for (std::size_t i = 0; i < n; ++i) {
        const float v = img.pixels[i * std::size_t(img.channels) + std::size_t(idc)];
        sawMiss |= v == -1.0f;
        sawBlob |= v == 1.0f;
    }
    EXPECT_TRUE(sawMiss && sawBlob);
}

TEST(ImageIO, AovExrNeedsAovsAndExr) {
    Framebuffer plain(8, 4);
    EXPECT_THROW(writeAovExr((scratch() / "plain_aov.exr").string(), plain), std::invalid_argument);
    EXPECT_TRUE(filesStartingWith(scratch(), "plain_aov").empty());
    expectRuntimeError([&] { writeAovExr((scratch() / "aov_as.png").string(), heroFrame()); }, "exr", "aov png");
    EXPECT_TRUE(filesStartingWith(scratch(), "aov_as").empty());
}

TEST(ImageIO, UnknownExtensionThrowsAndLeavesNoFile) {
    for (const char* name : {"hero.xyz", "hero.notaformat", "hero_no_extension"}) {
        const fs::path p = scratch() / name;
        expectRuntimeError([&] { writeImage(p.string(), heroFrame()); }, p.string(), name);
        expectRuntimeError([&] { checkWritableFormat(p.string()); }, p.string(), name);
        EXPECT_TRUE(filesStartingWith(scratch(), name).empty()) << name << " or its temporary exists";
    }
}

TEST(ImageIO, UnwritablePathThrowsAndLeavesNoFile) {
    // a directory that does not exist
    const fs::path missing = scratch() / "no_such_dir" / "hero.png";
    expectRuntimeError([&] { writeImage(missing.string(), heroFrame()); }, missing.string(), "missing dir");
    EXPECT_FALSE(fs::exists(missing.parent_path()));
    // a "directory" that is a regular file
    const fs::path file = scratch() / "plainfile";
    std::ofstream(file.string()) << "not a directory";
    const fs::path under = file / "hero.exr";
    expectRuntimeError([&] { writeImage(under.string(), heroFrame()); }, under.string(), "file as dir");
    expectRuntimeError([&] { writeAovExr(under.string(), heroFrame()); }, under.string(), "aov file as dir");
    // nothing but the plain file itself in the scratch dir under that stem
    EXPECT_EQ(filesStartingWith(scratch(), "plainfile").size(), 1u);
    EXPECT_TRUE(fs::is_regular_file(file));
}

// Writing over an existing file replaces it whole.
TEST(ImageIO, OverwriteReplacesTheFile) {
    const fs::path p = scratch() / "overwrite.png";
    Framebuffer a(4, 3), b(4, 3);
    for (std::size_t i = 0; i < a.rgba8.size(); ++i) {
        a.rgba8[i] = uint8_t(i * 7);
        b.rgba8[i] = uint8_t(255 - i * 5);
    }
    writeImage(p.string(), a);
    expectBytesEqual(readImage(p.string()), a, "first write");
    writeImage(p.string(), b);
    expectBytesEqual(readImage(p.string()), b, "second write");
    EXPECT_EQ(filesStartingWith(scratch(), "overwrite.png").size(), 1u);
}

// Other formats this OpenImageIO writes: lossless 8-bit ones give the bytes back,
// TIFF holds floats exactly, Radiance HDR to its shared-exponent precision
// (8-bit mantissa: relative error < 2^-7 of the largest channel), JPEG within a
// lossy budget: mean difference under 4 levels (measured 2.6 on this small frame,
// whose checker and silhouette edges suffer from chroma subsampling; a wrong
// channel order or row order gives tens of levels).
TEST(ImageIO, OtherExtensionsWrite) {
    const Framebuffer& fb = heroFrame();
    struct Fmt {
        const char* ext;
        enum { Bytes, Floats, Hdr, Lossy } check;
        bool required;
    } fmts[] = {{".tif", Fmt::Floats, true}, {".tiff", Fmt::Floats, false}, {".bmp", Fmt::Bytes, true},
                {".jpg", Fmt::Lossy, true},  {".jpeg", Fmt::Lossy, false},  {".tga", Fmt::Bytes, false},
                {".ppm", Fmt::Bytes, false}, {".hdr", Fmt::Hdr, false}};
    int written = 0;
    for (const Fmt& f : fmts) {
        const fs::path p = scratch() / (std::string("other") + f.ext);
        try {
            checkWritableFormat(p.string());
        } catch (const std::runtime_error& e) {
            if (f.required) ADD_FAILURE() << f.ext << " should be writable here: " << e.what();
            continue;
        }
        writeImage(p.string(), fb);
        ++written;
        std::printf("wrote and read back %s\n", f.ext);
        LoadedImage img = readImage(p.string());
        ASSERT_EQ(img.width, fb.width) << f.ext;
        ASSERT_EQ(img.height, fb.height) << f.ext;
        switch (f.check) {
            case Fmt::Bytes: expectBytesEqual(img, fb, f.ext); break;
            case Fmt::Floats: expectFloatsEqual(img, fb, 0.0, f.ext); break;
            case Fmt::Hdr: {
                double worst = 0;
                for (std::size_t i = 0; i < fb.rgb.size() / 3; ++i) {
                    const double m = std::fmax(fb.rgb[i * 3], std::fmax(fb.rgb[i * 3 + 1], fb.rgb[i * 3 + 2]));
                    for (int k = 0; k < 3; ++k)
                        worst = std::fmax(worst, std::fabs(img.pixels[i * 3 + std::size_t(k)] - fb.rgb[i * 3 + std::size_t(k)]) /
                                                     std::fmax(m, 1e-3));
                }
                EXPECT_LT(worst, 1.0 / 128) << f.ext;
                break;
            }
            case Fmt::Lossy: {
                double sum = 0;
                const std::size_t n = std::size_t(fb.width) * std::size_t(fb.height);
                for (std::size_t i = 0; i < n; ++i)
                    for (int k = 0; k < 3; ++k)
                        sum += std::fabs(255.0 * img.pixels[i * std::size_t(img.channels) + std::size_t(k)] -
                                         fb.rgba8[i * 4 + std::size_t(k)]);
                EXPECT_LT(sum / double(n * 3), 4.0) << f.ext;
                break;
            }
        }
        EXPECT_EQ(filesStartingWith(scratch(), std::string("other") + f.ext).size(), 1u) << f.ext;
    }
    EXPECT_GE(written, 3);
}

TEST(ImageIO, ReadErrorsAndFramebufferSizes) {
    expectRuntimeError([] { readImage((scratch() / "never_written.png").string()); }, "never_written.png", "read");
    EXPECT_THROW(Framebuffer(0, 4), std::invalid_argument);
    EXPECT_THROW(Framebuffer(4, 16385), std::invalid_argument);
    Framebuffer withAov(5, 3, true, true, 2);
    EXPECT_TRUE(withAov.hasAovs());
    EXPECT_EQ(withAov.records.size(), 5u * 3u * 4u);
    EXPECT_EQ(withAov.t.size(), 15u);
    EXPECT_EQ(withAov.normal.size(), 45u);
    RenderTarget tg = withAov.target();
    EXPECT_EQ(tg.aov.id, withAov.id.data());
    EXPECT_EQ(tg.samples, withAov.records.data());
    Framebuffer plain(5, 3);
    EXPECT_FALSE(plain.hasAovs());
    EXPECT_EQ(plain.target().aov.t, nullptr);
    EXPECT_EQ(plain.target().samples, nullptr);
}
