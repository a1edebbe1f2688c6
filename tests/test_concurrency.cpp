// render() called at once from plain std::threads (one thread each, so no
// TBB scheduler is involved: ThreadSanitizer can judge every access) gives
// every caller the bytes a lone call gives. scripts/sanitizers.sh runs this
// file under ThreadSanitizer.
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "sdfmarch/builtin.hpp"
#include "sdfmarch/image.hpp"

using namespace sdfmarch;

namespace {

RenderOptions single(Isa isa) {
    RenderOptions o;
    o.isaAuto = false;
    o.isa = isa;
    o.threads = 1;
    o.tileSize = 16;
    return o;
}

std::vector<Isa> isasHere() {
    std::vector<Isa> v;
    for (Isa i : {Isa::Scalar, Isa::SSE4, Isa::AVX2, Isa::AVX512})
        if (cpuHasIsa(i)) v.push_back(i);
    return v;
}

}  // namespace

TEST(Concurrency, SimultaneousRendersFromPlainThreadsGiveTheLoneRendersBytes) {
    RenderSettings s;
    s.width = 40;
    s.height = 24;
    const std::vector<Isa> isas = isasHere();
    const std::vector<SceneInfo>& scenes = builtinScenes();
    // every scene on every ISA, each job twice, all at once
    struct Job {
        SceneId scene;
        Isa isa;
        PacketMode packets;
    };
    std::vector<Job> jobs;
    for (const SceneInfo& sc : scenes)
        for (Isa isa : isas)
            for (PacketMode pm : {PacketMode::Stream, PacketMode::Plain}) {
                if (isa == Isa::Scalar && pm == PacketMode::Plain) continue;
                jobs.push_back({sc.id, isa, pm});
            }
    auto renderJob = [&](const Job& j, Framebuffer& fb) {
        RenderOptions o = single(j.isa);
        o.packets = j.packets;
        renderBuiltin(j.scene, defaultCamera(j.scene), s, fb.target(), o);
    };
    // lone references, one after another
    std::vector<Framebuffer> ref;
    for (const Job& j : jobs) {
        ref.emplace_back(s.width, s.height, true);
        renderJob(j, ref.back());
    }
    const int copies = 2;
    std::vector<Framebuffer> got;
    for (std::size_t i = 0; i < jobs.size() * copies; ++i) got.emplace_back(s.width, s.height, true);
    std::vector<std::string> errors(got.size());
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < got.size(); ++i)
        threads.emplace_back([&, i] {
            try {
                renderJob(jobs[i % jobs.size()], got[i]);
            } catch (const std::exception& e) {
                errors[i] = e.what();
            }
        });
    for (std::thread& t : threads) t.join();
    for (std::size_t i = 0; i < got.size(); ++i) {
        const Job& j = jobs[i % jobs.size()];
        const std::string what = std::string(sceneName(j.scene)) + " " + isaName(j.isa) + " " + packetModeName(j.packets);
        EXPECT_EQ(errors[i], "") << what;
        const Framebuffer& r = ref[i % jobs.size()];
        EXPECT_EQ(got[i].rgba8, r.rgba8) << what;
        EXPECT_EQ(got[i].rgb, r.rgb) << what;
        EXPECT_EQ(got[i].steps, r.steps) << what;
        EXPECT_EQ(got[i].id, r.id) << what;
    }
    std::printf("%zu renders on %zu threads at once (%zu scenes, %zu ISAs)\n", got.size(), threads.size(), scenes.size(),
                isas.size());
}
