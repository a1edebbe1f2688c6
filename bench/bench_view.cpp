// sdfmarch_view_bench: the viewer's frame loop without a window, as
// `sdfmarch view --bench` runs it minus SDL: each iteration renders the next
// frame along a fixed orbit (one turn of yaw over 60 frames; hero, every
// stage, full resolution), lays out and rasterises the overlay in the bitmap
// font and blends it onto a copy of the frame (what the window's texture
// upload and blend do). Names: view_frame/<scene>/<W>x<H>/threads:<n>.
// Counters: fps (frames a second), render_ms (the render call alone),
// overlay_ms (overlay text and blend, plus the frame copy).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "../src/viewer/frame_loop.hpp"
#include "../src/viewer/overlay.hpp"

namespace {

using namespace sdfmarch;
using namespace sdfmarch::viewer;
using Clock = std::chrono::steady_clock;

void BM_ViewFrame(benchmark::State& st, SceneId id, int w, int h, int threads) {
    FrameRequest r;
    r.scene = SceneSource::builtin(id);
    r.state.settings.width = w;
    r.state.settings.height = h;
    r.state.options.threads = threads;
    const Camera c = r.scene.defaultCamera();
    const float dx = c.ro.x - c.ta.x, dy = c.ro.y - c.ta.y, dz = c.ro.z - c.ta.z;
    const float radius = std::sqrt(dx * dx + dy * dy + dz * dz);
    r.state.orbit = {c.ta, radius, std::atan2(dx, dz) * 57.2957795f, std::asin(dy / radius) * 57.2957795f, c.fov};
    const float yaw0 = r.state.orbit.yaw;
    Frame f;
    PanelImage panel;
    std::vector<uint8_t> screen;
    double renderMs = 0, overlayMs = 0;
    int k = 0;
    for (auto _ : st) {
        r.state.orbit.yaw = yaw0 + 6.0f * float(k++ % 60);
        renderFrame(r, f);
        if (!f.error.empty()) {
            st.SkipWithError(f.error.c_str());
            break;
        }
        const auto t0 = Clock::now();
        screen.assign(f.rgba.begin(), f.rgba.end());  // the texture upload's copy
        drawPanel(overlayLines(f, 1000.0 / f.ms, "", ""), w >= 900 ? 2 : 1, panel);
        blendPanel(panel, 8, 8, screen.data(), f.width, f.height);
        benchmark::DoNotOptimize(screen.data());
        renderMs += f.ms;
        overlayMs += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    }
    const double n = double(st.iterations());
    st.counters["fps"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
    if (n > 0) {
        st.counters["render_ms"] = renderMs / n;
        st.counters["overlay_ms"] = overlayMs / n;
    }
}

const int kRegistered = [] {
    for (auto sz : {std::pair<int, int>{64, 36}, {640, 360}, {1280, 720}})
        for (int threads : {0, 1}) {
            const std::string name = "view_frame/hero/" + std::to_string(sz.first) + "x" + std::to_string(sz.second) +
                                     "/threads:" + std::to_string(threads);
            benchmark::RegisterBenchmark(name.c_str(), BM_ViewFrame, SceneId::Hero, sz.first, sz.second, threads)
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime();
        }
    return 0;
}();

}  // namespace

BENCHMARK_MAIN();
