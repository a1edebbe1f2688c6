#pragma once
// What every backend needs to know about one frame, worked out once.
// Machinery, not API: an embedder reaches it only through sdfmarch::detail.
#include "sdfmarch/camera.hpp"
#include "sdfmarch/settings.hpp"

namespace sdfmarch::detail {

struct FrameContext {
    RenderSettings s;
    CameraBasis cam;
    Float3 lig;            // normalised light direction
    float aoStep = 0;      // distance between AO samples
    // Which stages run: derived from the view and the stage switches only,
    // never from the outputs asked for, so every backend does the same work.
    bool needNormal = false, needShadow = false, needAO = false;
    PacketMode packets = PacketMode::Stream;  // copied from the render options
    // Unique per context made (never 0): per-thread caches of one frame's
    // derived data (the shadow exit's cells) key on it.
    uint64_t frameId = 0;
};

// Validates the settings and the camera (throws std::invalid_argument).
FrameContext makeFrameContext(const Camera& cam, const RenderSettings& s);

// A pixel's samples, gathered in sample order: colours summed one sample at
// a time (so every backend rounds alike), cost summed, the first sample kept.
// The functions that fill it and write pixels are in pixel_out.hpp.
struct PixelAccum {
    float colorSum[3] = {0, 0, 0};
    SampleRecord first;
    uint32_t steps = 0;
    uint32_t samples[StageCount] = {0, 0, 0, 0};
    int count = 0;
};

// Per-thread scratch memory for kernels (64-byte aligned, at least `floats`
// floats, reused across calls on the same thread; slot 0: the stream queues,
// slot 1: the shadow exit's cells of the frame, slot 2: its per-stream rows,
// slot 3: the gamma table of gamma_bytes.hpp, slot 4: the orders of the
// regrouping by place in stream_packets.hpp). Kernel units use no std
// containers of their own, so no ISA-specific copy of library code can exist.
float* threadScratch(std::size_t floats, int slot = 0);

// 8-bit storage rule: round(255 * clamp(c, 0, 1)).
uint8_t toByte(float c);

}  // namespace sdfmarch::detail
