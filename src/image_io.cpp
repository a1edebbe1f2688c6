#include "sdfmarch/image.hpp"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <stdexcept>

namespace sdfmarch {

namespace OIIO = OIIO_NAMESPACE;

namespace {

std::unique_ptr<OIIO::ImageOutput> createOutput(const std::string& path) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) {
        std::string why = OIIO::geterror();
        throw std::runtime_error("cannot write '" + path + "': unknown or unsupported image format" +
                                 (why.empty() ? std::string() : " (" + why + ")"));
    }
    return out;
}

// Opens `tmp`, writes, closes, then renames onto `path`; removes `tmp` on failure.
void writeWhole(const std::string& path, OIIO::ImageOutput& out, const OIIO::ImageSpec& spec, OIIO::TypeDesc type,
                const void* data) {
    const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
    auto failWith = [&](const std::string& what) {
        std::remove(tmp.c_str());
        throw std::runtime_error("cannot write '" + path + "': " + what);
    };
    if (!out.open(tmp, spec)) failWith(out.geterror().empty() ? "cannot open for writing" : out.geterror());
    if (!out.write_image(type, data)) {
        std::string e = out.geterror();
        out.close();
        failWith(e.empty() ? "write failed" : e);
    }
    if (!out.close()) failWith(out.geterror().empty() ? "close failed" : out.geterror());
    if (std::rename(tmp.c_str(), path.c_str()) != 0) failWith("rename of the finished file failed");
}

bool holdsFloat(OIIO::ImageOutput& out, const std::string& path) {
    std::string fmt = out.format_name();
    return fmt == "openexr" || fmt == "hdr" || fmt == "tiff" || fmt == "fits" || fmt == "pfm";
}
}  // namespace

void checkWritableFormat(const std::string& path) { createOutput(path); }

void writeImage(const std::string& path, const Framebuffer& fb) {
    auto out = createOutput(path);
    if (holdsFloat(*out, path)) {
        OIIO::ImageSpec spec(fb.width, fb.height, 3, OIIO::TypeDesc::FLOAT);
        writeWhole(path, *out, spec, OIIO::TypeDesc::FLOAT, fb.rgb.data());
        return;
    }
    // 8-bit formats get the contract's rounding, from the RGBA buffer.
    writeImage(path, fb.width, fb.height, fb.rgba8.data(), 0);
}

void writeImage(const std::string& path, int width, int height, const uint8_t* rgba8, std::size_t stride) {
    if (width < 1 || height < 1 || !rgba8)
        throw std::invalid_argument("writeImage: an image needs a buffer and a size of at least 1x1");
    const std::size_t rowBytes = stride ? stride : std::size_t(width) * 4;
    if (rowBytes < std::size_t(width) * 4)
        throw std::invalid_argument("writeImage: stride " + std::to_string(stride) + " is below width * 4");
    auto out = createOutput(path);
    std::vector<uint8_t> rgb8(std::size_t(width) * std::size_t(height) * 3);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            for (int k = 0; k < 3; ++k)
                rgb8[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3 + std::size_t(k)] =
                    rgba8[std::size_t(y) * rowBytes + std::size_t(x) * 4 + std::size_t(k)];
    OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
    writeWhole(path, *out, spec, OIIO::TypeDesc::UINT8, rgb8.data());
}

void writeAovExr(const std::string& path, const Framebuffer& fb) {
    if (!fb.hasAovs()) throw std::invalid_argument("writeAovExr: the framebuffer has no per-pixel channels");
    auto out = createOutput(path);
    if (std::string(out->format_name()) != "openexr")
        throw std::runtime_error("cannot write '" + path + "': AOV files are OpenEXR (.exr)");
    const std::vector<std::string> names = {"R", "G", "B", "Z", "N.x", "N.y", "N.z", "albedo.R", "albedo.G", "albedo.B",
                                            "ao", "shadow", "steps", "id", "samples.primary", "samples.normal",
                                            "samples.shadow", "samples.ao"};
    const int nc = int(names.size());
    const std::size_t n = std::size_t(fb.width) * std::size_t(fb.height);
    std::vector<float> px(n * std::size_t(nc));
    for (std::size_t i = 0; i < n; ++i) {
        float* p = &px[i * std::size_t(nc)];
        float v[] = {fb.rgb[i * 3], fb.rgb[i * 3 + 1], fb.rgb[i * 3 + 2], fb.t[i], fb.normal[i * 3], fb.normal[i * 3 + 1],
                     fb.normal[i * 3 + 2], fb.albedo[i * 3], fb.albedo[i * 3 + 1], fb.albedo[i * 3 + 2], fb.ao[i],
                     fb.shadow[i], float(fb.steps[i]), float(fb.id[i]), float(fb.samples[StagePrimary][i]),
                     float(fb.samples[StageNormal][i]), float(fb.samples[StageShadow][i]), float(fb.samples[StageAO][i])};
        for (int k = 0; k < nc; ++k) p[k] = v[k];
    }
    OIIO::ImageSpec spec(fb.width, fb.height, nc, OIIO::TypeDesc::FLOAT);
    spec.channelnames = names;
    spec.z_channel = 3;
    writeWhole(path, *out, spec, OIIO::TypeDesc::FLOAT, px.data());
}

int LoadedImage::channelIndex(const std::string& name) const {
    for (std::size_t i = 0; i < channelNames.size(); ++i)
        if (channelNames[i] == name) return int(i);
    return -1;
}

LoadedImage readImage(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) throw std::runtime_error("cannot read '" + path + "': " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    LoadedImage img;
    img.width = spec.width;
    img.height = spec.height;
    img.channels = spec.nchannels;
    img.channelNames = spec.channelnames;
    img.pixels.resize(std::size_t(img.width) * std::size_t(img.height) * std::size_t(img.channels));
    if (!in->read_image(0, 0, 0, -1, OIIO::TypeDesc::FLOAT, img.pixels.data()))
        throw std::runtime_error("cannot read '" + path + "': " + in->geterror());
    in->close();
    return img;
}

}  // namespace sdfmarch
