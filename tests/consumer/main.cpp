// A program built against an installed sdfmarch: renders its own scene with the
// scalar oracle and with every packet ISA this CPU has, checks them against each
// other (docs/renderer.md section 10), renders a built-in frame and writes PNGs.
// Exits non-zero on any failure.
#include <sdfmarch/sdfmarch.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "my_scene.hpp"

using namespace sdfmarch;

namespace {
int failures = 0;
void check(bool ok, const std::string& what) {
    std::printf("%s: %s\n", ok ? "ok  " : "FAIL", what.c_str());
    if (!ok) ++failures;
}
RenderOptions isaOption(Isa isa) {
    RenderOptions o;
    o.isaAuto = false;
    o.isa = isa;
    return o;
}
}  // namespace

int main(int argc, char** argv) {
    const std::string outDir = argc > 1 ? argv[1] : ".";
    try {
        std::printf("%s\n", cpuIsaReport().c_str());
        const consumer::TwoSpheres scene;
        // Odd size so that the centre pixel (80, 45) samples u = v = 0: the camera axis.
        RenderSettings s;
        s.width = 161;
        s.height = 91;
        const Camera cam = Camera::lookAt({0, 1, 6}, {0, 1, 0}, {0, 1, 0}, 45);

        Framebuffer fs(s.width, s.height, true, true, 1);
        const RenderStats ss = render(scene, cam, s, fs.target(), isaOption(Isa::Scalar));
        check(ss.isa == Isa::Scalar && ss.lanes == 1, "scalar render reports isa scalar, 1 lane");
        const std::size_t centre = std::size_t(45) * std::size_t(s.width) + 80;
        // Sphere of radius 1 at distance 6 along the axis: surface at t = 5; the march stops within
        // surfEps * t = 0.0025 before it.
        check(fs.id[centre] == 1 && std::fabs(fs.t[centre] - 5.0f) < 0.003f,
              "centre ray hits the big sphere at t = 5 (t = " + std::to_string(fs.t[centre]) + ", id " +
                  std::to_string(fs.id[centre]) + ")");
        std::size_t hits[3] = {0, 0, 0};
        for (int32_t id : fs.id)
            if (id >= 0 && id < 3) ++hits[id];
        check(hits[0] > 0 && hits[1] > 0 && hits[2] > 0, "the frame shows the ground, both spheres and the sky");
        writeImage(outDir + "/consumer_scalar.png", fs);

        const Isa best = bestIsa();
        check(best != Isa::Scalar, std::string("this CPU has a packet ISA (best: ") + isaName(best) + ")");
        for (Isa isa : {Isa::SSE4, Isa::AVX2, Isa::AVX512}) {
            if (!cpuHasIsa(isa)) {
                std::printf("skip: %s not on this CPU\n", isaName(isa));
                continue;
            }
            // Asking for a packet ISA explicitly throws unless this program's kernels for it were
            // compiled (sdfmarch_add_packet_scene): success proves they are linked in.
            Framebuffer fp(s.width, s.height, false, true, 1);
            const RenderStats sp = render(scene, cam, s, fp.target(), isaOption(isa));
            check(sp.isa == isa && sp.lanes == isaLanes(isa), std::string(isaName(isa)) + " render reports its isa and lanes");
            const CompareReport rep = compareBackends(scene, cam, s, isaOption(Isa::Scalar), isaOption(isa));
            std::printf("      %s vs scalar: %s\n", isaName(isa), rep.text().c_str());
            check(rep.withinBudget(), std::string(isaName(isa)) + " agrees with the scalar oracle within budget");
            if (isa == best) writeImage(outDir + "/consumer_packet.png", fp);
            // The scene lists parts: the gate skips some, and changes no byte.
            RenderSettings noSkip = s;
            noSkip.skipParts = false;
            Framebuffer fo(s.width, s.height, false, true, 1);
            const RenderStats so = render(scene, cam, noSkip, fo.target(), isaOption(isa));
            check(sp.partsSkipped > 0 && so.partsSkipped + so.partsEvaluated == 0 && fo.rgba8 == fp.rgba8 &&
                      fo.rgb == fp.rgb && so.primarySteps == sp.primarySteps,
                  std::string(isaName(isa)) + " skips parts (" + std::to_string(sp.partsSkipped) + " of " +
                      std::to_string(sp.partsSkipped + sp.partsEvaluated) + ") with the same bytes as without");
        }

        // A built-in frame through the library's own entry point.
        RenderSettings hs;
        hs.width = 320;
        hs.height = 180;
        Framebuffer hero(hs.width, hs.height);
        const RenderStats st = renderBuiltin(SceneId::Hero, defaultCamera(SceneId::Hero), hs, hero.target());
        std::printf("      hero %dx%d: %s, %.1f steps/px, %.1f ms\n", hs.width, hs.height, isaName(st.isa),
                    st.stepsPerPixel(), st.seconds * 1e3);
        check(st.isa == best, "the built-in render picks the best ISA");
        const std::string heroPath = outDir + "/hero.png";
        writeImage(heroPath, hero);
        const LoadedImage back = readImage(heroPath);
        check(back.width == hs.width && back.height == hs.height && back.channels == 3, "hero.png reads back at 320x180 RGB");
        double err = 0;
        for (std::size_t i = 0; i < std::size_t(hs.width) * std::size_t(hs.height); ++i)
            for (int k = 0; k < 3; ++k) err = std::fmax(err, std::fabs(back.pixels[i * 3 + k] * 255.0 - hero.rgba8[i * 4 + k]));
        check(err < 0.01, "hero.png holds the rendered bytes");
    } catch (const std::exception& e) {
        std::printf("FAIL: exception: %s\n", e.what());
        return 1;
    }
    std::printf("%s\n", failures ? "consumer: FAILED" : "consumer: all checks passed");
    return failures ? 1 : 0;
}
