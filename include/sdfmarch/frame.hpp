#pragma once
// What every backend needs to know about one frame, worked out once.
#include "sdfmarch/camera.hpp"
#include "sdfmarch/settings.hpp"

namespace sdfmarch {

struct FrameContext {
    RenderSettings s;
    CameraBasis cam;
    Float3 lig;            // normalised light direction
    float aoStep = 0;      // distance between AO samples
    // Which stages run: derived from the view and the stage switches only,
    // never from the outputs asked for, so every backend does the same work.
    bool needNormal = false, needShadow = false, needAO = false, shade = false;
};

// Validates the settings and the camera (throws std::invalid_argument).
FrameContext makeFrameContext(const Camera& cam, const RenderSettings& s);

// A pixel's samples, gathered in sample order: colours summed one sample at
// a time (so every backend rounds alike), cost summed, the first sample kept.
struct PixelAccum {
    float colorSum[3] = {0, 0, 0};
    SampleRecord first;
    uint32_t steps = 0;
    uint32_t samples[StageCount] = {0, 0, 0, 0};
    int count = 0;
    void add(const SampleRecord& r);
};

// Writes every output the target asks for at pixel (x, y): the average
// colour, its 8-bit form and the per-pixel channels.
void finishPixel(const FrameContext& ctx, const RenderTarget& target, int x, int y, const PixelAccum& acc);

// Stores sample `s` of pixel (x, y) when the target keeps sample records.
void storeSampleRecord(const FrameContext& ctx, const RenderTarget& target, int x, int y, int s, const SampleRecord& r);

// Sums a pixel's cost into tile statistics.
void countPixel(RenderStats& stats, const PixelAccum& acc);

// 8-bit storage rule: round(255 * clamp(c, 0, 1)).
uint8_t toByte(float c);

}  // namespace sdfmarch
