#pragma once
// Plain data shared by every backend and by callers. Nothing here has inline
// code that depends on the instruction set.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

namespace sdfmarch {

struct Float3 {
    float x = 0, y = 0, z = 0;
};

// Instruction sets a backend can use. Order matters: wider is larger.
enum class Isa : int { Scalar = 0, SSE4 = 1, AVX2 = 2, AVX512 = 3 };

// Half-open pixel rectangle [x0, x1) x [y0, y1).
struct Tile {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
};

// Field samples spent, per stage of the renderer.
enum Stage : int { StagePrimary = 0, StageNormal = 1, StageShadow = 2, StageAO = 3, StageCount = 4 };
const char* stageName(int stage);

// Material ids. A scene's map() may return any float as the id (negative, NaN,
// huge): every backend carries it unchanged to albedoAt, and a hit is a hit
// whatever its id. Records and the AOV id channel store it as int32: truncated
// toward zero and clamped to [INT32_MIN, INT32_MAX], with NaN as INT32_MIN.
int32_t materialIdToInt(float id);

// One camera sample (one ray): everything the renderer learned about it.
struct SampleRecord {
    float color[3] = {0, 0, 0};   // final colour of the sample (after gamma), not clamped
    float t = 0;                  // hit distance; +infinity on a miss
    float normal[3] = {0, 0, 0};  // (0,0,0) on a miss or when no normal was needed
    float albedo[3] = {0, 0, 0};
    float shadow = 1, ao = 1;
    int32_t id = -1;              // material id as materialIdToInt stores it; -1 on a miss (t tells a hit of id -1)
    uint32_t steps = 0;           // primary march steps
    uint32_t samples[StageCount] = {0, 0, 0, 0};
};

// Per-pixel channels (AOVs). Every pointer may be null; each covers the whole
// image, row-major, `width` pixels per row. With anti-aliasing, steps and
// samples are summed over the pixel's samples; t, normal, id, albedo, shadow
// and ao are those of the pixel's first sample.
struct AovBuffers {
    float* t = nullptr;            // 1 float
    float* normal = nullptr;       // 3 floats
    int32_t* id = nullptr;         // 1 int (materialIdToInt of the id; -1 on a miss)
    float* albedo = nullptr;       // 3 floats
    float* shadow = nullptr;       // 1 float
    float* ao = nullptr;           // 1 float
    uint32_t* steps = nullptr;     // 1 uint
    uint32_t* samples[StageCount] = {nullptr, nullptr, nullptr, nullptr};
};

// Where a render goes. Buffers belong to the caller and cover the whole
// image; a tile render writes only its own rectangle.
struct RenderTarget {
    uint8_t* rgba8 = nullptr;       // 4 bytes a pixel, sRGB-ish after the gamma stage, alpha 255
    std::size_t rgba8Stride = 0;    // bytes per row; 0 means width*4
    float* rgb = nullptr;           // 3 floats a pixel, the colour before 8-bit rounding
    std::size_t rgbStride = 0;      // floats per row; 0 means width*3
    AovBuffers aov;
    SampleRecord* samples = nullptr;  // optional: width*height*aa*aa records, pixel-major
};

struct StageStats {
    uint64_t samples = 0;        // field evaluations on live lanes
    uint64_t laneSlots = 0;      // W * packet evaluations (== samples for scalar)
};

struct RenderStats {
    uint64_t pixels = 0;
    uint64_t raySamples = 0;     // camera rays (pixels * aa * aa)
    uint64_t primarySteps = 0;
    StageStats stage[StageCount];
    // Skippable parts (RenderSettings::skipParts): packet evaluations of a
    // part made, and left out by the gate, in the primary march, normals and
    // AO (both 0 for a scene without parts, the scalar renderer, or the
    // setting off).
    uint64_t partsEvaluated = 0, partsSkipped = 0;
    double seconds = 0;          // wall time of the render call
    Isa isa = Isa::Scalar;
    int lanes = 1;
    int threads = 1;
    double stepsPerPixel() const { return pixels ? double(primarySteps) / double(pixels) : 0; }
    double samplesPerPixel(int s) const { return pixels ? double(stage[s].samples) / double(pixels) : 0; }
    double totalSamples() const;
    double laneUtilisation(int s) const {
        return stage[s].laneSlots ? double(stage[s].samples) / double(stage[s].laneSlots) : 1.0;
    }
    void add(const RenderStats& o);
};

// How packets are fed (not what they compute; both give the same pixels).
//  plain:  each packet is a block of neighbouring pixels, marched until its slowest ray is done.
//  stream: a lane whose ray finished takes the tile's next ray at once; shading runs on
//          compacted queues of hits, and the shadow march is refilled the same way.
enum class PacketMode { Plain, Stream };
const char* packetModeName(PacketMode m);
bool parsePacketMode(const std::string& s, PacketMode& m);

// How to run a render (not what to render).
struct RenderOptions {
    bool isaAuto = true;          // pick the widest ISA the CPU has
    Isa isa = Isa::Scalar;        // used when isaAuto is false
    int threads = 0;              // 0: run in the caller's TBB arena (all cores by default)
    int tileSize = 32;            // square tiles, a multiple of 4
    PacketMode packets = PacketMode::Stream;
    // Called after each tile with (tiles done, tiles total); may be called from worker threads.
    std::function<void(int, int)> progress;
    // Stops a render between tiles. When *cancel is true (set it from any
    // thread, or from progress), no further tile starts; once the tiles in
    // flight finish, render() and renderTile() throw RenderCancelled and the
    // target holds only the tiles that were done. nullptr (the default), or a
    // flag that stays false: the render runs to the end, byte for byte as
    // without it. The flag must outlive the call. (Kept last: RenderOptions
    // crosses the shared library, so fields are only ever added at the end.)
    const std::atomic<bool>* cancel = nullptr;
};

// Thrown by a render whose RenderOptions::cancel was set (see there).
struct RenderCancelled : std::runtime_error {
    RenderCancelled() : std::runtime_error("render cancelled") {}
};

const char* isaName(Isa isa);
bool parseIsa(const std::string& name, bool& isAuto, Isa& isa);  // auto|scalar|sse4|avx2|avx512
int isaLanes(Isa isa);
bool cpuHasIsa(Isa isa);          // the running CPU can run this ISA (and it was compiled in)
Isa bestIsa();                    // widest ISA this CPU has; SDFMARCH_MAX_ISA=name caps it
std::string cpuIsaReport();       // human-readable: what the CPU has, what is compiled in

}  // namespace sdfmarch
