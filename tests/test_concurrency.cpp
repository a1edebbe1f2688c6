// render() called at once from plain std::threads (one thread each, so no
// TBB scheduler is involved: ThreadSanitizer can judge every access) gives
// every caller the bytes a lone call gives, also when the callers share one
// scene file whose pruned tapes they build at the same time.
// scripts/sanitizers.sh runs this file under ThreadSanitizer.
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "sdfmarch/builtin.hpp"
#include "sdfmarch/image.hpp"
#include "sdfmarch/scene_file.hpp"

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

// One loaded scene shared by threads that build its pruned-tape cells at the
// same time (the cache starts empty): each gets the unpruned render's bytes.
TEST(Concurrency, ThreadsSharingAScenesPrunedTapesGiveTheUnprunedBytes) {
    const std::string path = std::string(SDFMARCH_SOURCE_DIR) + "/scenes/field.json";
    const LoadedScene reference = LoadedScene::fromFile(path), shared = LoadedScene::fromFile(path);
    ASSERT_TRUE(shared.prunedTapeStats().available);
    RenderSettings s;
    reference.applySettings(s);
    s.width = 48;
    s.height = 27;
    Isa isa = Isa::SSE4;
    for (Isa i : isasHere()) isa = i;  // the widest
    if (isa == Isa::Scalar) GTEST_SKIP() << "no packet ISA here";
    Framebuffer want(s.width, s.height, true);
    s.pruneTapes = false;
    render(reference, reference.camera(), s, want.target(), single(isa));
    s.pruneTapes = true;
    std::vector<Framebuffer> got;
    for (int i = 0; i < 4; ++i) got.emplace_back(s.width, s.height, true);
    std::vector<std::thread> threads;
    for (int i = 0; i < 4; ++i)
        threads.emplace_back([&, i] { render(shared, shared.camera(), s, got[std::size_t(i)].target(), single(isa)); });
    for (std::thread& t : threads) t.join();
    for (const Framebuffer& g : got) {
        EXPECT_EQ(g.rgba8, want.rgba8);
        EXPECT_EQ(g.steps, want.steps);
    }
    EXPECT_GT(shared.prunedTapeStats().cells, 0u);
}
