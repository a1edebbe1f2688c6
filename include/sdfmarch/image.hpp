#pragma once
// Owning frame buffers (library sdfmarch) and image files (library
// sdfmarch_image, target sdfmarch::image, which links OpenImageIO; the render
// core itself does not, so embedding it loads no image libraries).
#include <cstdint>
#include <string>
#include <vector>

#include "sdfmarch/types.hpp"

namespace sdfmarch {

// Buffers for a whole image: 8-bit colour always; linear float colour unless
// floatColour is false (an 8-bit file needs none: 12 of the 16 bytes a pixel);
// per-pixel channels (which include float colour) and per-sample records when
// asked for. target() hands them to render(). Throws std::runtime_error with
// the size when the memory cannot be had (see framebufferBytes in memory.hpp).
struct Framebuffer {
    int width = 0, height = 0, aa = 1;
    std::vector<uint8_t> rgba8;
    std::vector<float> rgb;
    // per-pixel channels (empty unless withAovs)
    std::vector<float> t, normal, albedo, shadow, ao;
    std::vector<int32_t> id;
    std::vector<uint32_t> steps;
    std::vector<uint32_t> samples[StageCount];
    std::vector<SampleRecord> records;  // empty unless withSamples

    Framebuffer() = default;
    Framebuffer(int w, int h, bool withAovs = false, bool withSamples = false, int aa = 1, bool floatColour = true);
    bool hasAovs() const { return !t.empty(); }
    RenderTarget target();
};

// Writes colour to `path`, the format chosen by its extension: .png (and
// other 8-bit formats) from the 8-bit buffer, .exr/.hdr/.tif/... as linear
// float RGB where the format holds floats (the framebuffer needs float
// colour then). Whole or not at all: the file is encoded into a temp file
// created exclusively (mkstemp) in the target's directory, every write, the
// flush to disk (fsync) and the close are checked, and only then is it
// renamed over `path`; on any failure the temp file is removed and an
// existing file at `path` is left as it was. SIGINT, SIGTERM and SIGHUP
// during the write, where they would end the process (default disposition),
// remove the temp file before the signal takes its course.
// Throws std::runtime_error with a clear message (the system's reason
// included) on an unknown extension, an unwritable path or a failed write.
void writeImage(const std::string& path, const Framebuffer& fb);

// Writes a caller's own 8-bit RGBA buffer (alpha dropped; `stride` bytes per
// row, 0 meaning width * 4), format by extension, whole or not at all.
void writeImage(const std::string& path, int width, int height, const uint8_t* rgba8, std::size_t stride = 0);

// Writes an OpenEXR file with colour (R,G,B) and every per-pixel channel:
// Z, N.x/N.y/N.z, albedo.R/G/B, ao, shadow, steps, id, samples.primary,
// samples.normal, samples.shadow, samples.ao. Needs a Framebuffer with AOVs.
void writeAovExr(const std::string& path, const Framebuffer& fb);

// writeImage(path, fb) and writeAovExr(aovPath, fb) as one: both files are
// written and flushed before either is renamed, so a failure of either leaves
// both old files in place.
void writeImageAndAov(const std::string& path, const std::string& aovPath, const Framebuffer& fb);

// Whether writeImage(path, fb) writes float colour (by extension: .exr, .hdr,
// .tif, ...); throws like checkWritableFormat.
bool formatHoldsFloat(const std::string& path);

// Throws std::runtime_error unless OpenImageIO can write this extension.
void checkWritableFormat(const std::string& path);

// Reads any image OpenImageIO reads, as float channels (for tests and tools).
struct LoadedImage {
    int width = 0, height = 0, channels = 0;
    std::vector<std::string> channelNames;
    std::vector<float> pixels;  // width * height * channels
    int channelIndex(const std::string& name) const;  // -1 when absent
};
LoadedImage readImage(const std::string& path);

}  // namespace sdfmarch
