// Placeholder until the benchmark suite lands (it is being written now).
#include <benchmark/benchmark.h>
#include "sdfmarch/builtin.hpp"
static void BM_HeroScalar(benchmark::State& st) {
    sdfmarch::RenderSettings s; s.width = 64; s.height = 36;
    std::vector<uint8_t> px(64 * 36 * 4);
    sdfmarch::RenderTarget t; t.rgba8 = px.data();
    sdfmarch::RenderOptions o; o.isaAuto = false; o.threads = 1;
    for (auto _ : st) sdfmarch::renderBuiltin(sdfmarch::SceneId::Hero, sdfmarch::defaultCamera(sdfmarch::SceneId::Hero), s, t, o);
}
BENCHMARK(BM_HeroScalar);
BENCHMARK_MAIN();
