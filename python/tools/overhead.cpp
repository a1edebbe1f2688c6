// The C++ side of python/tools/overhead.py: the median wall time of one
// renderBuiltin call (hero, buffers allocated once, rgba8 + float rgb like the
// module) for each size and thread count given on the command line, and the
// median of the call's time outside RenderStats::seconds (the render's own timer).
//   overhead <reps> <width>x<height>:<threads> ...   ->  "<w>x<h>:<threads> <median s> <median outside s>"
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "sdfmarch/builtin.hpp"

int main(int argc, char** argv) {
    using namespace sdfmarch;
    if (argc < 3) {
        std::fprintf(stderr, "usage: overhead <reps> <w>x<h>:<threads> ...\n");
        return 2;
    }
    const int reps = std::atoi(argv[1]);
    for (int a = 2; a < argc; ++a) {
        RenderSettings s;
        RenderOptions o;
        if (std::sscanf(argv[a], "%dx%d:%d", &s.width, &s.height, &o.threads) != 3) return 2;
        std::vector<uint8_t> rgba(std::size_t(s.width) * s.height * 4);
        std::vector<float> rgb(std::size_t(s.width) * s.height * 3);
        RenderTarget t;
        t.rgba8 = rgba.data();
        t.rgb = rgb.data();
        const Camera cam = defaultCamera(SceneId::Hero);
        std::vector<double> times, outside;
        for (int i = 0; i < reps + 1; ++i) {
            const auto t0 = std::chrono::steady_clock::now();
            const RenderStats st = renderBuiltin(SceneId::Hero, cam, s, t, o);
            const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (i == 0) continue;  // the first call warms caches and the thread pool
            times.push_back(dt);
            outside.push_back(dt - st.seconds);  // the call's time outside the library's own timer
        }
        std::sort(times.begin(), times.end());
        std::sort(outside.begin(), outside.end());
        std::printf("%s %.9f %.9f\n", argv[a], times[times.size() / 2], outside[outside.size() / 2]);
    }
    return 0;
}
