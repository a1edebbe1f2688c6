// Frame set-up, pixel output and the tile scheduler shared by every backend.
#include "sdfmarch/detail/frame_context.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "sdfmarch/detail/shading/pixel_out.hpp"
#include "sdfmarch/render.hpp"

namespace sdfmarch {

int32_t materialIdToInt(float id) { return materialIdInt(id); }

const char* stageName(int stage) {
    static const char* names[StageCount] = {"primary", "normal", "shadow", "ao"};
    return stage >= 0 && stage < StageCount ? names[stage] : "?";
}

double RenderStats::totalSamples() const {
    double s = 0;
    for (const StageStats& st : stage) s += double(st.samples);
    return s;
}

void RenderStats::add(const RenderStats& o) {
    pixels += o.pixels;
    raySamples += o.raySamples;
    primarySteps += o.primarySteps;
    partsEvaluated += o.partsEvaluated;
    partsSkipped += o.partsSkipped;
    for (int i = 0; i < StageCount; ++i) {
        stage[i].samples += o.stage[i].samples;
        stage[i].laneSlots += o.stage[i].laneSlots;
    }
}

namespace detail {

FrameContext makeFrameContext(const Camera& cam, const RenderSettings& s) {
    s.validate();
    FrameContext c;
    static std::atomic<uint64_t> frames{0};
    c.frameId = ++frames;
    c.s = s;
    c.cam = cameraBasis(cam);
    const Float3 l = s.lightDir;
    const float len = std::sqrt(l.x * l.x + l.y * l.y + l.z * l.z);
    c.lig = {l.x / len, l.y / len, l.z / len};
    c.aoStep = s.aoSamples > 1 ? s.aoRange / float(s.aoSamples - 1) : 0.0f;
    const bool beauty = s.view == View::Beauty;
    c.needShadow = beauty && s.stages.shadows != ShadowMode::Off;
    c.needAO = beauty && s.stages.ao;
    c.needNormal = s.view == View::Normals || (beauty && (s.stages.lit() || c.needShadow || c.needAO));
    return c;
}

float* threadScratch(std::size_t floats, int slot) {
    struct Block {
        std::vector<float> mem;
        float* aligned = nullptr;
        std::size_t size = 0;
    };
    thread_local Block blocks[5];
    Block& b = blocks[slot];
    if (b.size < floats) {
        b.mem.assign(floats + 16, 0.0f);
        auto addr = reinterpret_cast<std::uintptr_t>(b.mem.data());
        b.aligned = reinterpret_cast<float*>((addr + 63) & ~std::uintptr_t(63));
        b.size = floats;
    }
    return b.aligned;
}

uint8_t toByte(float c) { return toByte8(c); }

Isa resolveIsa(const RenderOptions& opt, bool scenePacketKernels) {
    // Enumerations set from code may hold any integer.
    if (!opt.isaAuto && (int(opt.isa) < 0 || int(opt.isa) > int(Isa::AVX512)))
        throw std::invalid_argument("invalid option isa = " + std::to_string(int(opt.isa)) +
                                    " (not a named value): allowed one of scalar, sse4, avx2, avx512");
    if (int(opt.packets) < 0 || int(opt.packets) > int(PacketMode::Stream))
        throw std::invalid_argument("invalid option packets = " + std::to_string(int(opt.packets)) +
                                    " (not a named value): allowed one of plain, stream");
    Isa isa = opt.isaAuto ? bestIsa() : opt.isa;
    if (!cpuHasIsa(isa))
        throw std::invalid_argument(std::string("ISA '") + isaName(isa) +
                                    "' is not available on this CPU or in this build (" + cpuIsaReport() + ")");
    if (isa != Isa::Scalar && !scenePacketKernels) {
        if (opt.isaAuto) return Isa::Scalar;
        throw std::invalid_argument(std::string("ISA '") + isaName(isa) +
                                    "' asked for, but this scene has no packet kernels (SDFMARCH_PACKET_SCENE and "
                                    "sdfmarch_add_packet_scene)");
    }
    return isa;
}

void checkTarget(const FrameContext& ctx, const RenderTarget& t) {
    const std::size_t W = std::size_t(ctx.s.width);
    if (t.rgba8 && t.rgba8Stride && t.rgba8Stride < W * 4)
        throw std::invalid_argument("render target: rgba8Stride " + std::to_string(t.rgba8Stride) +
                                    " is smaller than width * 4 = " + std::to_string(W * 4));
    if (t.rgb && t.rgbStride && t.rgbStride < W * 3)
        throw std::invalid_argument("render target: rgbStride " + std::to_string(t.rgbStride) +
                                    " is smaller than width * 3 = " + std::to_string(W * 3));
}

void checkTile(const FrameContext& ctx, const Tile& t) {
    if (t.x0 < 0 || t.y0 < 0 || t.x1 > ctx.s.width || t.y1 > ctx.s.height || t.x0 >= t.x1 || t.y0 >= t.y1)
        throw std::invalid_argument("tile [" + std::to_string(t.x0) + "," + std::to_string(t.x1) + ") x [" +
                                    std::to_string(t.y0) + "," + std::to_string(t.y1) + ") is empty or outside the " +
                                    std::to_string(ctx.s.width) + "x" + std::to_string(ctx.s.height) + " image");
}

RenderStats runFrame(const FrameContext& ctx, const RenderOptions& opt, Isa isa, const Tile& region, const TileFn& fn) {
    if (opt.tileSize < 4 || opt.tileSize > 4096 || opt.tileSize % 4 != 0)
        throw std::invalid_argument("invalid option tileSize = " + std::to_string(opt.tileSize) +
                                    ": allowed a multiple of 4 in [4, 4096]");
    if (opt.threads < 0 || opt.threads > 1024)
        throw std::invalid_argument("invalid option threads = " + std::to_string(opt.threads) +
                                    ": allowed [0, 1024] (0 = all cores of the current arena)");
    const auto start = std::chrono::steady_clock::now();
    const int ts = opt.tileSize;
    const int nx = (region.width() + ts - 1) / ts, ny = (region.height() + ts - 1) / ts;
    const int total = nx * ny;
    std::vector<RenderStats> perTile(static_cast<std::size_t>(total));
    std::atomic<int> done{0};
    std::atomic<bool> cancelled{false};
    auto runOne = [&](int k) {
        if (opt.cancel && opt.cancel->load(std::memory_order_acquire)) {  // between tiles only
            cancelled.store(true, std::memory_order_relaxed);
            return;
        }
        Tile t{region.x0 + (k % nx) * ts, region.y0 + (k / nx) * ts, 0, 0};
        t.x1 = std::min(t.x0 + ts, region.x1);
        t.y1 = std::min(t.y0 + ts, region.y1);
        fn(t, perTile[std::size_t(k)]);
        int d = ++done;
        if (opt.progress) opt.progress(d, total);
    };
    auto runAll = [&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, total, 1), [&](const tbb::blocked_range<int>& r) {
            for (int k = r.begin(); k < r.end(); ++k) runOne(k);
        });
    };
    int threads = 1;
    if (opt.threads == 1 || total == 1) {
        for (int k = 0; k < total && !cancelled.load(std::memory_order_relaxed); ++k) runOne(k);
    } else if (opt.threads == 0) {
        threads = tbb::this_task_arena::max_concurrency();
        runAll();
    } else {
        threads = opt.threads;
        tbb::task_arena arena(opt.threads);
        arena.execute(runAll);
    }
    if (cancelled.load()) throw RenderCancelled();
    RenderStats st;
    for (const RenderStats& t : perTile) st.add(t);
    st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    st.isa = isa;
    st.lanes = isaLanes(isa);
    st.threads = threads;
    return st;
}

}  // namespace detail
}  // namespace sdfmarch
