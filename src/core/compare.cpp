#include "sdfmarch/compare.hpp"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace sdfmarch {

uint64_t CompareReport::allowedHitIdMismatch() const { return samples < 10000 ? 1 : samples / 10000; }
uint64_t CompareReport::allowedStepMismatch() const { return samples < 4000 ? 2 : samples * 5 / 10000; }

bool CompareReport::withinBudget() const {
    return hitIdMismatch <= allowedHitIdMismatch() && stepMismatch <= allowedStepMismatch() && maxDiff <= 2 &&
           meanDiff <= 0.02;
}

std::string CompareReport::text() const {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "samples %llu | hit+id agree %.4f%% (%llu off, budget %llu) | steps agree %.4f%% (%llu off, budget "
                  "%llu) | colour max %d levels at (%d,%d) ch %d, mean %.5f levels over %llu px (%llu agreeing) | %s",
                  (unsigned long long)samples, 100.0 * hitIdAgreement(), (unsigned long long)hitIdMismatch,
                  (unsigned long long)allowedHitIdMismatch(), 100.0 * stepAgreement(), (unsigned long long)stepMismatch,
                  (unsigned long long)allowedStepMismatch(), maxDiff, maxX, maxY, maxChannel, meanDiff,
                  (unsigned long long)pixels, (unsigned long long)pixelsAgreeing, withinBudget() ? "PASS" : "FAIL");
    return buf;
}

CompareReport compareFramebuffers(const Framebuffer& a, const Framebuffer& b) {
    if (a.width != b.width || a.height != b.height || a.aa != b.aa)
        throw std::invalid_argument("compare: the two renders differ in size or anti-aliasing");
    if (a.records.empty() || b.records.empty())
        throw std::invalid_argument("compare: both framebuffers need per-sample records");
    CompareReport r;
    const std::size_t spp = std::size_t(a.aa) * std::size_t(a.aa);
    const std::size_t npx = std::size_t(a.width) * std::size_t(a.height);
    r.pixels = npx;
    r.samples = npx * spp;
    double sum = 0;
    for (std::size_t i = 0; i < npx; ++i) {
        bool agree = true;
        for (std::size_t s = 0; s < spp; ++s) {
            const SampleRecord& ra = a.records[i * spp + s];
            const SampleRecord& rb = b.records[i * spp + s];
            if (ra.id != rb.id) {
                ++r.hitIdMismatch;
                agree = false;
            }
            if (ra.steps != rb.steps) ++r.stepMismatch;
        }
        for (int k = 0; k < 3; ++k) {
            int d = std::abs(int(a.rgba8[i * 4 + k]) - int(b.rgba8[i * 4 + k]));
            sum += d;
            if (agree && d > r.maxDiff) {
                r.maxDiff = d;
                r.maxX = int(i % std::size_t(a.width));
                r.maxY = int(i / std::size_t(a.width));
                r.maxChannel = k;
            }
        }
        if (agree) ++r.pixelsAgreeing;
    }
    r.meanDiff = sum / double(npx * 3);
    return r;
}

CompareReport compareBuiltin(SceneId id, const Camera& cam, const RenderSettings& settings, const RenderOptions& a,
                             const RenderOptions& b) {
    return withBuiltinScene(id, [&](const auto& scene) { return compareBackends(scene, cam, settings, a, b); });
}

}  // namespace sdfmarch
