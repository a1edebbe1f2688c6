// render_probe: one render with one thread and no image library, for
// instruction counts under callgrind (the CLI loads OpenImageIO, whose start-up
// valgrind cannot run here). A/B of a compiled scene against a scene file:
//   valgrind --tool=callgrind render_probe hero avx512 160 90
//   valgrind --tool=callgrind render_probe scenes/hero.json avx512 160 90
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sdfmarch/builtin.hpp"
#include "sdfmarch/scene_file.hpp"

int main(int argc, char** argv) {
    using namespace sdfmarch;
    if (argc < 3) {
        std::fprintf(stderr, "usage: render_probe <builtin scene | file.json> <isa> [width height]\n");
        return 2;
    }
    const std::string scene = argv[1];
    RenderOptions o;
    if (!parseIsa(argv[2], o.isaAuto, o.isa)) return 2;
    o.threads = 1;
    RenderSettings s;
    s.width = argc > 3 ? std::atoi(argv[3]) : 160;
    s.height = argc > 4 ? std::atoi(argv[4]) : 90;
    std::vector<uint8_t> rgba(std::size_t(s.width) * std::size_t(s.height) * 4);
    RenderTarget t;
    t.rgba8 = rgba.data();
    RenderStats st;
    SceneId id;
    try {
        if (parseScene(scene, id)) {
            st = renderBuiltin(id, defaultCamera(id), s, t, o);
        } else {
            const LoadedScene f = LoadedScene::fromFile(scene);
            RenderSettings fs = s;
            f.applySettings(fs);
            fs.width = s.width, fs.height = s.height;
            st = render(f, f.camera(), fs, t, o);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 2;
    }
    unsigned sum = 0;
    for (uint8_t b : rgba) sum += b;
    std::printf("%s %s: %.3f ms, steps/px %.2f, checksum %u\n", scene.c_str(), isaName(st.isa), st.seconds * 1e3,
                st.stepsPerPixel(), sum);
    return 0;
}
