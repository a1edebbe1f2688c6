// Owning frame buffers (no image-file dependency: that is sdfmarch_image).
#include <stdexcept>
#include <string>

#include "sdfmarch/image.hpp"
#include "sdfmarch/memory.hpp"

#include <new>

namespace sdfmarch {

Framebuffer::Framebuffer(int w, int h, bool withAovs, bool withSamples, int aa_, bool floatColour)
    : width(w), height(h), aa(aa_) {
    if (w < 1 || h < 1 || w > 16384 || h > 16384)
        throw std::invalid_argument("framebuffer size " + std::to_string(w) + "x" + std::to_string(h) +
                                    " outside 1..16384");
    const std::string what = "a " + std::to_string(w) + "x" + std::to_string(h) + " framebuffer" +
                             (withAovs ? " with AOVs" : "") + (withSamples ? " with sample records" : "");
    const uint64_t need = framebufferBytes(w, h, withAovs, withSamples, aa_, floatColour);
    checkMemoryFits(need, what);
    try {
        const std::size_t n = std::size_t(w) * std::size_t(h);
        rgba8.assign(n * 4, 0);
        if (floatColour || withAovs) rgb.assign(n * 3, 0.0f);
        if (withAovs) {
            t.assign(n, 0.0f);
            normal.assign(n * 3, 0.0f);
            albedo.assign(n * 3, 0.0f);
            shadow.assign(n, 0.0f);
            ao.assign(n, 0.0f);
            id.assign(n, -1);
            steps.assign(n, 0);
            for (auto& s : samples) s.assign(n, 0);
        }
        if (withSamples) records.assign(n * std::size_t(aa) * std::size_t(aa), SampleRecord());
    } catch (const std::bad_alloc&) {
        throw std::runtime_error("not enough memory: " + what + " needs about " + bytesText(need) +
                                 " and the allocation failed");
    }
}

RenderTarget Framebuffer::target() {
    RenderTarget tg;
    tg.rgba8 = rgba8.data();
    tg.rgb = rgb.empty() ? nullptr : rgb.data();
    if (hasAovs()) {
        tg.aov.t = t.data();
        tg.aov.normal = normal.data();
        tg.aov.albedo = albedo.data();
        tg.aov.shadow = shadow.data();
        tg.aov.ao = ao.data();
        tg.aov.id = id.data();
        tg.aov.steps = steps.data();
        for (int k = 0; k < StageCount; ++k) tg.aov.samples[k] = samples[k].data();
    }
    if (!records.empty()) tg.samples = records.data();
    return tg;
}

}  // namespace sdfmarch
