#pragma once
// Equivalence of two renders of the same frame (docs/renderer.md section 10): the
// figures a user or a test needs to trust one backend against another.
#include <string>

#include "sdfmarch/builtin.hpp"
#include "sdfmarch/image.hpp"

namespace sdfmarch {

struct CompareReport {
    uint64_t samples = 0, hitIdMismatch = 0, stepMismatch = 0;
    uint64_t pixels = 0, pixelsAgreeing = 0;   // pixels whose samples all agree on hit and id
    int maxDiff = 0;                           // largest 8-bit difference on agreeing pixels
    int maxX = -1, maxY = -1, maxChannel = -1; // where it is
    double meanDiff = 0;                       // mean absolute 8-bit difference over every pixel and channel
    // Budget figures, from the sample count.
    uint64_t allowedHitIdMismatch() const;
    uint64_t allowedStepMismatch() const;
    double hitIdAgreement() const { return samples ? 1.0 - double(hitIdMismatch) / double(samples) : 1.0; }
    double stepAgreement() const { return samples ? 1.0 - double(stepMismatch) / double(samples) : 1.0; }
    bool withinBudget() const;
    std::string text() const;   // one line of figures
};

// Both framebuffers must hold per-sample records (Framebuffer(w, h, aovs, true, aa)).
CompareReport compareFramebuffers(const Framebuffer& a, const Framebuffer& b);

// Renders `settings` with two backends and compares them.
template <class Scene>
CompareReport compareBackends(const Scene& scene, const Camera& cam, const RenderSettings& settings,
                              const RenderOptions& a, const RenderOptions& b) {
    Framebuffer fa(settings.width, settings.height, false, true, settings.aa);
    Framebuffer fb(settings.width, settings.height, false, true, settings.aa);
    render(scene, cam, settings, fa.target(), a);
    render(scene, cam, settings, fb.target(), b);
    return compareFramebuffers(fa, fb);
}
CompareReport compareBuiltin(SceneId id, const Camera& cam, const RenderSettings& settings, const RenderOptions& a,
                             const RenderOptions& b);

}  // namespace sdfmarch
