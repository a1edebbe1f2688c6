// sdfmarch_bench: what a frame costs, per backend, stage configuration, scene,
// resolution and thread count, and how close the renderer gets to the bare
// field. Run with --help for the flags; scripts/bench.sh turns the JSON
// output into docs/bench.md and docs/bench.png.
//
// Benchmark names (parsed by scripts/bench_table.py, keep them stable):
//   bare_field/<scene>/<isa>
//   bare_march/<scene>/<isa>
//   render/<scene>/<config>/<isa>/<W>x<H>/threads:<n>[/packets:<mode>][/march:<mode>]
// (the last two only where they differ from the library's defaults).
// Every benchmark uses manual time: the wall time of each render call (or of
// one pass of the bare-field loop), measured with steady_clock.
#include <benchmark/benchmark.h>
#include <sched.h>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bare_field.hpp"
#include "sdfmarch/builtin.hpp"
#include "sdfmarch/scene_file.hpp"
#include "tape/cell_compile.hpp"
#include "tape/region_tapes.hpp"

namespace {

using namespace sdfmarch;
using Clock = std::chrono::steady_clock;

// ---------------------------------------------------------------- options

bool g_smoke = false;        // tiny images, for the ctest smoke run
double g_refMinTime = 0.1;   // seconds spent measuring a reference that did not run as its own benchmark
int g_errors = 0;            // benchmarks that failed (the exit code reports them)

struct Size {
    int w, h;
};
Size defaultSize() { return g_smoke ? Size{64, 36} : Size{640, 360}; }
std::vector<Size> scalingSizes() {
    if (g_smoke) return {{32, 18}, {128, 72}};
    return {{320, 180}, {1280, 720}};
}

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

void fail(benchmark::State& st, const std::string& why) {
    ++g_errors;
    std::fprintf(stderr, "error: %s\n", why.c_str());
    st.SkipWithError(why.c_str());
}

// ---------------------------------------------------------------- stage configurations

// Cumulative: each adds one stage of work to the one before, so the
// difference between neighbouring rows is that stage's cost.
struct StageConfig {
    const char* name;
    const char* what;
    Stages stages;
};

Stages diffuseOnly(ShadowMode shadows, bool ao) {
    Stages s = Stages::none();
    s.diffuse = true;  // the cheapest lit shading: needs the normal, nothing else
    s.shadows = shadows;
    s.ao = ao;
    return s;
}

const std::vector<StageConfig>& stageConfigs() {
    static const std::vector<StageConfig> c = {
        {"primary", "primary march only (every stage off: the silhouette; no normals, shadows or AO)", Stages::none()},
        {"normals", "+ normals (diffuse only; shadows, AO, materials, fog, gamma off)", diffuseOnly(ShadowMode::Off, false)},
        {"shadows", "+ soft shadows", diffuseOnly(ShadowMode::Soft, false)},
        {"ao", "+ ambient occlusion", diffuseOnly(ShadowMode::Soft, true)},
        {"everything", "every stage on (the defaults: specular, materials, fog, gamma too)", Stages()},
    };
    return c;
}

const StageConfig& configByName(const std::string& name) {
    for (const StageConfig& c : stageConfigs())
        if (name == c.name) return c;
    throw std::invalid_argument("unknown stage configuration '" + name + "'");
}

// ---------------------------------------------------------------- machine

int allCores() {
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
    return std::max(1u, std::thread::hardware_concurrency());
}

std::string cpuModel() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) {
            std::size_t c = line.find(':');
            if (c != std::string::npos) return line.substr(line.find_first_not_of(" \t", c + 1));
        }
    return "unknown";
}

std::vector<Isa> availableIsas() {
    std::vector<Isa> v;
    for (Isa i : {Isa::Scalar, Isa::SSE4, Isa::AVX2, Isa::AVX512})
        if (cpuHasIsa(i)) v.push_back(i);
    return v;
}

// ---------------------------------------------------------------- reference cache

// One call of a benchmark function (Google Benchmark calls it once per
// sizing run and once per repetition), or one in-house reference measurement.
struct Timing {
    double seconds = 0;
    double iterations = 0;
    void add(double dt) {
        seconds += dt;
        iterations += 1;
    }
    double mean() const { return iterations > 0 ? seconds / iterations : 0; }
};

// Google Benchmark's loop with manual time: each iteration's wall time of f().
template <class F>
Timing timeIterations(benchmark::State& st, F&& f) {
    Timing t;
    for (auto _ : st) {
        const Clock::time_point a = Clock::now();
        f();
        const double dt = seconds(a, Clock::now());
        st.SetIterationTime(dt);
        t.add(dt);
    }
    return t;
}

// Every call of a benchmark in this process, by name. A reference (the scalar
// time behind a speedup, the one-thread time, the bare-field rate) is the
// fastest of the calls that Google Benchmark reports: those with the most
// iterations (its sizing calls have fewer; repetitions reuse the final
// count). Programs sharing the cores only ever add time, and
// scripts/bench_table.py likewise shows each benchmark's fastest repetition,
// so the table and the counters agree.
struct History {
    std::vector<Timing> calls;
    bool empty() const { return calls.empty(); }
    double best() const {
        double most = 0, b = 0;
        for (const Timing& t : calls) most = std::max(most, t.iterations);
        for (const Timing& t : calls)
            if (t.iterations == most && (b == 0 || t.mean() < b)) b = t.mean();
        return b;
    }
};
std::map<std::string, History> g_timings;

// ---------------------------------------------------------------- render cases

// The library's defaults for how packets are fed and how the primary march
// steps; a case that differs says so in its name.
const PacketMode kDefaultPackets = RenderOptions().packets;
const MarchMode kDefaultMarch = RenderSettings().march;

struct RenderCase {
    SceneId scene;
    std::string config;
    Isa isa;
    Size size;
    int threads;
    PacketMode packets = kDefaultPackets;  // meaningless for scalar, which keeps the default
    MarchMode march = kDefaultMarch;
    bool shadowExit = true;  // RenderSettings::shadowEarlyExit (the default, on); off: the A/B row
    bool tileStart = false;  // RenderSettings::tileStart (the default, off); on: the A/B row
    bool skipParts = true;   // RenderSettings::skipParts (the default, on); off: the A/B row

    std::string name() const {
        std::string n = std::string("render/") + sceneName(scene) + "/" + config + "/" + isaName(isa) + "/" +
                        std::to_string(size.w) + "x" + std::to_string(size.h) + "/threads:" + std::to_string(threads);
        if (packets != kDefaultPackets) n += std::string("/packets:") + packetModeName(packets);
        if (march != kDefaultMarch) n += std::string("/march:") + marchModeName(march);
        if (!shadowExit) n += "/shadow-exit:off";
        if (tileStart) n += "/tile-start:on";
        if (!skipParts) n += "/skip-parts:off";
        return n;
    }
    RenderSettings settings() const {
        RenderSettings s;
        s.width = size.w;
        s.height = size.h;
        s.view = View::Beauty;
        s.stages = configByName(config).stages;
        s.march = march;
        s.shadowEarlyExit = shadowExit;
        s.tileStart = tileStart;
        s.skipParts = skipParts;
        return s;
    }
    RenderOptions options() const {
        RenderOptions o;
        o.isaAuto = false;
        o.isa = isa;
        o.threads = threads;
        o.packets = packets;
        return o;
    }
};

// Owns the image a case renders into; only 8-bit colour is asked for, so the
// timing is the renderer's and not the cost of filling AOVs.
struct Frame {
    RenderCase c;
    RenderSettings s;
    Camera cam;
    RenderOptions opt;
    std::vector<uint8_t> rgba;
    RenderTarget target;

    explicit Frame(const RenderCase& rc)
        : c(rc), s(rc.settings()), cam(defaultCamera(rc.scene)), opt(rc.options()),
          rgba(std::size_t(rc.size.w) * std::size_t(rc.size.h) * 4) {
        target.rgba8 = rgba.data();
    }
    RenderStats render() const { return renderBuiltin(c.scene, cam, s, target, opt); }
};

// Renders the frame until at least g_refMinTime seconds have passed.
Timing timeFrame(Frame& f) {
    Timing t;
    do {
        const Clock::time_point a = Clock::now();
        f.render();
        t.add(seconds(a, Clock::now()));
    } while (t.seconds < g_refMinTime);
    return t;
}

// The frame time of `rc` (see History): from its own benchmark if that ran
// earlier in this process, else measured here (when a filter left it out).
double referenceSeconds(const RenderCase& rc) {
    const std::string key = rc.name();
    auto it = g_timings.find(key);
    if (it != g_timings.end() && !it->second.empty()) return it->second.best();
    Frame f(rc);
    g_timings[key].calls.push_back(timeFrame(f));
    return g_timings[key].best();
}

// The one-thread frame time behind a thread speedup, measured right before
// the multi-thread run (a machine's speed drifts over minutes) with the
// calling thread pinned to each core in turn (at most 8): the cores of a
// virtual machine need not be equally fast, and a one-thread run that lands
// on a slow one would make two threads look better than twice as fast.
// Returns the fastest core's time; `slowest` gets the slowest core's.
double oneThreadPerCore(const RenderCase& one, double& slowest) {
    cpu_set_t orig;
    const bool canPin = sched_getaffinity(0, sizeof(orig), &orig) == 0;
    std::vector<int> cpus;
    for (int c = 0; canPin && c < CPU_SETSIZE && cpus.size() < 8; ++c)
        if (CPU_ISSET(c, &orig)) cpus.push_back(c);
    if (cpus.empty()) cpus.push_back(-1);  // no pinning: wherever the scheduler puts it
    Frame f(one);
    double fastest = 0;
    slowest = 0;
    for (int c : cpus) {
        if (c >= 0) {
            cpu_set_t only;
            CPU_ZERO(&only);
            CPU_SET(c, &only);
            sched_setaffinity(0, sizeof(only), &only);
        }
        const Timing t = timeFrame(f);
        fastest = fastest == 0 ? t.mean() : std::min(fastest, t.mean());
        slowest = std::max(slowest, t.mean());
    }
    if (canPin) sched_setaffinity(0, sizeof(orig), &orig);
    return fastest;
}

double bareFieldRate(SceneId scene, Isa isa);  // field samples per second, below

void BM_Render(benchmark::State& st, RenderCase rc) {
    const uint64_t pixels = uint64_t(rc.size.w) * uint64_t(rc.size.h);
    Timing mine;
    RenderStats last;
    double scalarRef = 0, oneThreadRef = 0, slowestCoreRef = 0, bareRate = 0;
    try {
        Frame f(rc);
        // References are measured (if need be) before this benchmark's own
        // timing starts, so they never disturb it.
        if (rc.isa != Isa::Scalar) {
            RenderCase s = rc;  // same stages, size and march
            s.isa = Isa::Scalar;
            s.threads = 1;
            s.packets = kDefaultPackets;
            scalarRef = referenceSeconds(s);
        }
        if (rc.threads != 1) {
            RenderCase one = rc;
            one.threads = 1;
            oneThreadRef = oneThreadPerCore(one, slowestCoreRef);
        } else {
            bareRate = bareFieldRate(rc.scene, rc.isa);
        }
        mine = timeIterations(st, [&] { last = f.render(); });
    } catch (const std::exception& e) {
        fail(st, rc.name() + ": " + e.what());
        return;
    }
    // Not speed, but a sign that the run measured what its name says.
    if (last.pixels != pixels || last.primarySteps < pixels) {
        fail(st, rc.name() + ": the render reported " + std::to_string(last.pixels) + " pixels and " +
                     std::to_string(last.primarySteps) + " primary steps for a " + std::to_string(pixels) +
                     "-pixel image (expected every pixel, at least one step each)");
        return;
    }
    g_timings[rc.name()].calls.push_back(mine);

    const double per = mine.mean();
    const double px = double(pixels);
    const double samples = last.totalSamples();
    auto& c = st.counters;
    c["ns_per_px"] = per * 1e9 / px;
    c["Mpx_s"] = px / per * 1e-6;
    c["steps_px"] = last.stepsPerPixel();
    c["normal_spp"] = last.samplesPerPixel(StageNormal);
    c["shadow_spp"] = last.samplesPerPixel(StageShadow);
    c["ao_spp"] = last.samplesPerPixel(StageAO);
    c["samples_px"] = samples / px;
    c["ns_per_sample"] = per * 1e9 / samples;
    c["lanes"] = isaLanes(rc.isa);
    c["render_threads"] = rc.threads;  // not "threads": the JSON already has that key (Google Benchmark's own)
    if (rc.isa != Isa::Scalar) {
        c["util_primary"] = last.laneUtilisation(StagePrimary);
        if (last.stage[StageNormal].laneSlots) c["util_normal"] = last.laneUtilisation(StageNormal);
        if (last.stage[StageShadow].laneSlots) c["util_shadow"] = last.laneUtilisation(StageShadow);
        if (last.stage[StageAO].laneSlots) c["util_ao"] = last.laneUtilisation(StageAO);
        if (last.partsEvaluated + last.partsSkipped)
            c["parts_skipped"] = double(last.partsSkipped) / double(last.partsEvaluated + last.partsSkipped);
        c["speedup"] = scalarRef / per;
    } else {
        c["speedup"] = 1.0;
    }
    if (rc.threads != 1) {
        c["thread_speedup"] = oneThreadRef / per;
        c["ref_1thread_ms"] = oneThreadRef * 1e3;
        c["ref_1thread_slowest_core_ms"] = slowestCoreRef * 1e3;
    }
    // Field samples per second while rendering, over the bare-field ceiling.
    if (bareRate > 0) c["efficiency"] = (samples / per) / bareRate;
}

// ---------------------------------------------------------------- bare field

// Points along primary rays of the frame, where the contract's sphere tracer
// (docs/renderer.md section 4) samples the field: the same mix of near, far and grazing points
// the renderer sees, in the same order along each ray, without its control flow.
struct PointSet {
    std::vector<float> x, y, z;
};

template <class Scene>
PointSet collectPoints(const Scene& scene, SceneId id) {
    const Size sz = defaultSize();
    RenderSettings s;
    s.width = sz.w;
    s.height = sz.h;
    const detail::FrameContext ctx = detail::makeFrameContext(defaultCamera(id), s);
    const std::size_t cap = g_smoke ? 4096 : 65536;  // 768 KB of points: stays in L2/L3, not DRAM
    std::vector<std::vector<Float3>> rays;            // every pixel's ray, row by row
    std::size_t total = 0;
    for (int py = 0; py < sz.h; ++py)
        for (int px = 0; px < sz.w; ++px) {
            float u, v;
            screenUV(float(px), float(py), 0.5f, 0.5f, sz.w, sz.h, u, v);
            const Vec3<float> ro(ctx.cam.ro);
            const Vec3<float> rd = camRay(ctx.cam, u, v);
            std::vector<Float3> pts;
            float t = s.tmin;
            for (int i = 0; i < s.maxSteps; ++i) {
                const Vec3<float> p = ro + rd * t;
                pts.push_back({p.x, p.y, p.z});
                const float d = scene.map(p).d;
                if (d < s.surfEps * t) break;
                t += d;
                if (t > s.tmax) break;
            }
            total += pts.size();
            rays.push_back(std::move(pts));
        }
    // Whole rays, evenly spread over the frame, until the cap; cut to a multiple of 16 lanes.
    const std::size_t every = std::max<std::size_t>(1, (total + cap - 1) / cap);
    PointSet out;
    for (std::size_t r = 0; r < rays.size(); r += every)
        for (const Float3& p : rays[r]) {
            out.x.push_back(p.x);
            out.y.push_back(p.y);
            out.z.push_back(p.z);
        }
    const std::size_t n = std::min(out.x.size(), cap) - std::min(out.x.size(), cap) % 16;
    if (n == 0) throw std::runtime_error("bare field: no points collected");
    out.x.resize(n);
    out.y.resize(n);
    out.z.resize(n);
    return out;
}

const PointSet& pointsFor(SceneId id) {
    static std::map<SceneId, PointSet> cache;
    auto it = cache.find(id);
    if (it != cache.end()) return it->second;
    PointSet p;
    p = withBuiltinScene(id, [&](const auto& scene) { return collectPoints(scene, id); });
    return cache.emplace(id, std::move(p)).first->second;
}

float bareField(SceneId id, Isa isa, const PointSet& p, int passes) {
    const std::size_t n = p.x.size();
    switch (isa) {
        case Isa::Scalar: return sdfmarch_bench::bareFieldScalar(id, p.x.data(), p.y.data(), p.z.data(), n, passes);
        case Isa::SSE4: return sdfmarch_bench::bareFieldSse4(id, p.x.data(), p.y.data(), p.z.data(), n, passes);
        case Isa::AVX2: return sdfmarch_bench::bareFieldAvx2(id, p.x.data(), p.y.data(), p.z.data(), n, passes);
        case Isa::AVX512: return sdfmarch_bench::bareFieldAvx512(id, p.x.data(), p.y.data(), p.z.data(), n, passes);
    }
    return 0.0f;
}

std::string bareName(SceneId id, Isa isa) { return std::string("bare_field/") + sceneName(id) + "/" + isaName(isa); }

double bareFieldRate(SceneId scene, Isa isa) {
    const PointSet& p = pointsFor(scene);
    const std::string key = bareName(scene, isa);
    auto it = g_timings.find(key);
    if (it == g_timings.end() || it->second.empty()) {
        Timing t;
        do {
            const Clock::time_point a = Clock::now();
            benchmark::DoNotOptimize(bareField(scene, isa, p, 1));
            t.add(seconds(a, Clock::now()));
        } while (t.seconds < g_refMinTime);
        it = g_timings.emplace(key, History()).first;
        it->second.calls.push_back(t);
    }
    return double(p.x.size()) / it->second.best();
}

void BM_BareField(benchmark::State& st, SceneId scene, Isa isa) {
    Timing mine;
    double scalarRate = 0;
    std::size_t n = 0;
    try {
        const PointSet& p = pointsFor(scene);
        n = p.x.size();
        if (isa != Isa::Scalar) scalarRate = bareFieldRate(scene, Isa::Scalar);
        mine = timeIterations(st, [&] { benchmark::DoNotOptimize(bareField(scene, isa, p, 1)); });
    } catch (const std::exception& e) {
        fail(st, bareName(scene, isa) + ": " + e.what());
        return;
    }
    g_timings[bareName(scene, isa)].calls.push_back(mine);
    const double rate = double(n) / mine.mean();
    st.counters["samples_per_s"] = rate;
    st.counters["ns_per_sample"] = 1e9 / rate;
    st.counters["points"] = double(n);
    st.counters["lanes"] = isaLanes(isa);
    st.counters["speedup"] = isa != Isa::Scalar ? rate / scalarRate : 1.0;
}

// ---------------------------------------------------------------- bare march

// The frame's primary rays, evenly spread, for the bare march (bare_field.hpp).
struct RaySet {
    std::vector<float> x, y, z;
    sdfmarch_bench::MarchParams params;
};

const RaySet& raysFor(SceneId id) {
    static std::map<SceneId, RaySet> cache;
    auto it = cache.find(id);
    if (it != cache.end()) return it->second;
    const Size sz = defaultSize();
    RenderSettings s;
    s.width = sz.w;
    s.height = sz.h;
    const detail::FrameContext ctx = detail::makeFrameContext(defaultCamera(id), s);
    RaySet r;
    r.params = {{ctx.cam.ro.x, ctx.cam.ro.y, ctx.cam.ro.z}, s.tmin, s.tmax, s.surfEps, s.maxSteps};
    const std::size_t pixels = std::size_t(sz.w) * std::size_t(sz.h), cap = g_smoke ? 1024 : 16384;
    const std::size_t every = std::max<std::size_t>(1, pixels / cap);
    for (std::size_t i = 0; i < pixels && r.x.size() < cap; i += every) {
        float u, v;
        screenUV(float(i % std::size_t(sz.w)), float(i / std::size_t(sz.w)), 0.5f, 0.5f, sz.w, sz.h, u, v);
        const Vec3<float> rd = camRay(ctx.cam, u, v);
        r.x.push_back(rd.x);
        r.y.push_back(rd.y);
        r.z.push_back(rd.z);
    }
    const std::size_t n = r.x.size() - r.x.size() % 64;
    r.x.resize(n);
    r.y.resize(n);
    r.z.resize(n);
    return cache.emplace(id, std::move(r)).first->second;
}

constexpr int kBareMarchSteps = 64;  // steps every ray lane takes in one call

float bareMarch(SceneId id, Isa isa, const RaySet& r) {
    const std::size_t n = r.x.size();
    const float *x = r.x.data(), *y = r.y.data(), *z = r.z.data();
    switch (isa) {
        case Isa::Scalar: return sdfmarch_bench::bareMarchScalar(id, r.params, x, y, z, n, kBareMarchSteps);
        case Isa::SSE4: return sdfmarch_bench::bareMarchSse4(id, r.params, x, y, z, n, kBareMarchSteps);
        case Isa::AVX2: return sdfmarch_bench::bareMarchAvx2(id, r.params, x, y, z, n, kBareMarchSteps);
        case Isa::AVX512: return sdfmarch_bench::bareMarchAvx512(id, r.params, x, y, z, n, kBareMarchSteps);
    }
    return 0.0f;
}

std::string bareMarchName(SceneId id, Isa isa) { return std::string("bare_march/") + sceneName(id) + "/" + isaName(isa); }

// Counters: samples_per_s and ns_per_sample of the bare march, and of_field,
// its rate over the bare field's: the share of the field's rate that the march
// step's own work leaves (the ceiling of a renderer of primary steps only).
void BM_BareMarch(benchmark::State& st, SceneId scene, Isa isa) {
    Timing mine;
    double fieldRate = 0;
    std::size_t samples = 0;
    try {
        const RaySet& r = raysFor(scene);
        samples = r.x.size() * std::size_t(kBareMarchSteps);
        fieldRate = bareFieldRate(scene, isa);
        mine = timeIterations(st, [&] { benchmark::DoNotOptimize(bareMarch(scene, isa, r)); });
    } catch (const std::exception& e) {
        fail(st, bareMarchName(scene, isa) + ": " + e.what());
        return;
    }
    const double rate = double(samples) / mine.mean();
    st.counters["samples_per_s"] = rate;
    st.counters["ns_per_sample"] = 1e9 / rate;
    st.counters["lanes"] = isaLanes(isa);
    st.counters["of_field"] = rate / fieldRate;
}

// A setting A/B in one loop: each iteration renders the case's frame with the
// defaults (A) and then with one setting changed (B), so both sides see the
// same moment of a shared machine's drifting speed; the row's time is A's, and
// b_over_a is the median of the per-iteration ratios B/A (below 1: B faster).
// same_bytes: 1 when the last pair of 8-bit images was byte-identical.
// The counters of an A/B row: medians of the per-frame ratios B / A and of
// each side's frame time, and whether the two images were the same bytes.
void setABCounters(benchmark::State& st, std::vector<double> ratio, std::vector<double> ta, std::vector<double> tb,
                   bool same) {
    auto median = [](std::vector<double>& v) {
        std::sort(v.begin(), v.end());
        return v.empty() ? 0.0 : v[v.size() / 2];
    };
    st.counters["b_over_a"] = median(ratio);
    st.counters["a_ms"] = median(ta) * 1e3;
    st.counters["b_ms"] = median(tb) * 1e3;
    st.counters["same_bytes"] = same ? 1 : 0;
}

void BM_SettingAB(benchmark::State& st, RenderCase rc, std::string setting, std::string value) {
    std::vector<double> ratio, ta, tb;
    RenderStats la, lb;
    bool same = false;
    try {
        Frame a(rc), b(rc);
        applySetting(b.s, setting, value);
        a.render();  // first frames (pools, scratch, tables) out of the timing
        b.render();
        for (auto _ : st) {
            const Clock::time_point t0 = Clock::now();
            la = a.render();
            const Clock::time_point t1 = Clock::now();
            lb = b.render();
            const Clock::time_point t2 = Clock::now();
            const double da = seconds(t0, t1), db = seconds(t1, t2);
            st.SetIterationTime(da);
            ta.push_back(da);
            tb.push_back(db);
            ratio.push_back(db / da);
        }
        same = a.rgba == b.rgba;
    } catch (const std::exception& e) {
        fail(st, "ab " + rc.name() + " " + setting + "=" + value + ": " + e.what());
        return;
    }
    setABCounters(st, std::move(ratio), std::move(ta), std::move(tb), same);
    st.counters["a_samples_px"] = la.totalSamples() / double(la.pixels);
    st.counters["b_samples_px"] = lb.totalSamples() / double(lb.pixels);
}

// The shadow exit's cells kept from frame to frame (shadow_exit.hpp) against
// worked out afresh: each iteration renders a frame with another light
// (untimed; it empties every thread's cells), then the frame twice: the first
// bounds its cells anew (B), the second finds them kept (A, the steady state).
void BM_ExitCellsAB(benchmark::State& st, RenderCase rc) {
    std::vector<double> ratio, ta, tb;
    bool same = false;
    try {
        Frame a(rc), other(rc);
        other.s.lightDir = {0.3f, 0.9f, -0.2f};
        std::vector<uint8_t> fresh;
        a.render();
        for (auto _ : st) {
            other.render();
            const Clock::time_point t0 = Clock::now();
            a.render();
            const Clock::time_point t1 = Clock::now();
            fresh = a.rgba;
            a.render();
            const Clock::time_point t2 = Clock::now();
            const double db = seconds(t0, t1), da = seconds(t1, t2);
            st.SetIterationTime(da);
            ta.push_back(da);
            tb.push_back(db);
            ratio.push_back(db / da);
        }
        same = fresh == a.rgba;
    } catch (const std::exception& e) {
        fail(st, "ab " + rc.name() + " exit-cells: " + e.what());
        return;
    }
    setABCounters(st, std::move(ratio), std::move(ta), std::move(tb), same);
}

// The first frame of the process, alone (run first, one iteration, one
// repetition): thread pool start, scratch and framebuffer first touch, the
// per-thread exit tables and queues allocated. The steady state is the
// render/.../1280x720/threads:N rows: frames back to back in one process.
void BM_ColdFrame(benchmark::State& st, RenderCase rc) {
    double dt = 0;
    RenderStats last;
    for (auto _ : st) {
        try {
            Frame f(rc);
            const Clock::time_point a = Clock::now();
            last = f.render();
            dt = seconds(a, Clock::now());
        } catch (const std::exception& e) {
            fail(st, std::string("cold_frame: ") + e.what());
            return;
        }
        st.SetIterationTime(dt);
    }
    st.counters["frame_ms"] = dt * 1e3;
    st.counters["samples_px"] = last.totalSamples() / double(last.pixels);
}

// ---------------------------------------------------------------- registration

// Registration order is run order: bare fields first (the efficiency
// counter needs them), and within each configuration scalar before the
// packet backends, so speedups use the scalar time measured as a benchmark.
void registerAll() {
    const std::vector<Isa> isas = availableIsas();
    std::vector<SceneId> scenes;
    for (const SceneInfo& s : builtinScenes()) scenes.push_back(s.id);
    const Size size = defaultSize();

    auto addRender = [](const RenderCase& rc) {
        benchmark::RegisterBenchmark(rc.name().c_str(), BM_Render, rc)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
    };

    // Steady state at 1280x720, every stage, the default backend: 1 and 2
    // threads, the shadow early exit on (default) and off; and the cold frame.
    const Size big = g_smoke ? Size{128, 72} : Size{1280, 720};
    {
        RenderCase cold{SceneId::Hero, "everything", bestIsa(), big, allCores() >= 2 ? 2 : 1};
        const std::string name = "cold_frame/hero/everything/" + std::string(isaName(cold.isa)) + "/" + std::to_string(big.w) +
                                 "x" + std::to_string(big.h) + "/threads:" + std::to_string(cold.threads);
        benchmark::RegisterBenchmark(name.c_str(), BM_ColdFrame, cold)
            ->Iterations(1)
            ->Repetitions(1)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
    }

    for (SceneId s : scenes)
        for (Isa i : isas)
            benchmark::RegisterBenchmark(bareName(s, i).c_str(), BM_BareField, s, i)
                ->UseManualTime()
                ->Unit(benchmark::kMicrosecond);
    for (SceneId s : scenes)
        for (Isa i : isas)
            benchmark::RegisterBenchmark(bareMarchName(s, i).c_str(), BM_BareMarch, s, i)
                ->UseManualTime()
                ->Unit(benchmark::kMicrosecond);

    for (SceneId s : scenes)
        for (const StageConfig& c : stageConfigs())
            for (Isa i : isas) addRender({s, c.name, i, size, 1});

    for (Size z : scalingSizes())
        for (Isa i : isas) addRender({SceneId::Hero, "everything", i, z, 1});

    // Threads for the default backend (threads:1 is in the matrix above).
    const int cores = allCores();
    std::vector<int> counts;
    if (cores >= 2) counts.push_back(2);
    if (cores > 2) counts.push_back(cores);
    for (SceneId s : scenes)
        for (int n : counts) addRender({s, "everything", bestIsa(), size, n});

    for (int n : {1, 2}) {
        if (n > cores) continue;
        for (bool exitOn : {true, false}) {
            RenderCase rc{SceneId::Hero, "everything", bestIsa(), big, n};
            rc.shadowExit = exitOn;
            if (n == 1 && exitOn) continue;  // in the scaling rows above
            addRender(rc);
        }
    }

    // Tile-started primary rays on (A/B against the default rows, which have
    // it off): fewer primary steps, hits within the surface epsilon.
    for (int n : {1, 2}) {
        if (n > cores) continue;
        RenderCase rc{SceneId::Hero, "everything", bestIsa(), big, n};
        rc.tileStart = true;
        addRender(rc);
    }
    for (SceneId s : scenes)
        for (const char* config : {"primary", "everything"})
            for (Isa i : isas) {
                if (i == Isa::Scalar) continue;
                RenderCase rc{s, config, i, size, 1};
                rc.tileStart = true;
                addRender(rc);
            }

    // Skipped parts off (A/B against the default rows, which have it on): the
    // same image and counts, every part evaluated at every primary step.
    for (SceneId s : scenes)
        for (Isa i : isas) {
            if (i == Isa::Scalar) continue;
            RenderCase rc{s, "everything", i, size, 1};
            rc.skipParts = false;
            addRender(rc);
        }
    for (int n : {1, 2}) {
        if (n > cores) continue;
        RenderCase rc{SceneId::Hero, "everything", bestIsa(), big, n};
        rc.skipParts = false;
        addRender(rc);
    }

    // Setting A/Bs in one loop (BM_SettingAB): the ratio of two settings
    // measured side by side, frame after frame, which a shared machine's
    // drift cannot tilt the way it can two rows run a minute apart.
    auto addAB = [](const RenderCase& rc, const char* setting, const char* value) {
        const std::string name = "ab/" + rc.name().substr(std::string("render/").size()) + "/" + setting + ":" + value;
        benchmark::RegisterBenchmark(name.c_str(), BM_SettingAB, rc, std::string(setting), std::string(value))
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
    };
    for (SceneId s : scenes)
        for (Isa i : isas)
            if (i != Isa::Scalar) addAB({s, "everything", i, size, 1}, "skip-parts", "off");
    for (SceneId s : scenes) addAB({s, "everything", bestIsa(), size, 1}, "shadow-early-exit", "off");
    for (SceneId s : scenes)
        for (Isa i : isas)
            if (i != Isa::Scalar) addAB({s, "everything", i, size, 1}, "lane-refill", "on");
    for (int n : {1, 2}) {
        if (n > cores) continue;
        for (const char* sv : {"skip-parts", "shadow-early-exit", "tile-start", "lane-refill"})
            addAB({SceneId::Hero, "everything", bestIsa(), big, n}, sv,
                  std::string(sv) == "tile-start" || std::string(sv) == "lane-refill" ? "on" : "off");
        const RenderCase rc{SceneId::Hero, "everything", bestIsa(), big, n};
        const std::string name = "ab/" + rc.name().substr(std::string("render/").size()) + "/exit-cells:fresh";
        benchmark::RegisterBenchmark(name.c_str(), BM_ExitCellsAB, rc)->UseManualTime()->Unit(benchmark::kMillisecond);
    }

    // The shadow early exit off (A/B against the default rows above, which
    // have it on): the same image, more shadow samples.
    for (SceneId s : scenes)
        for (const char* config : {"shadows", "everything"})
            for (Isa i : isas) {
                if (i == Isa::Scalar) continue;
                RenderCase rc{s, config, i, size, 1};
                rc.shadowExit = false;
                addRender(rc);
            }

    // The other ways of feeding packets and of marching, side by side with
    // the defaults above (every stage on, one thread). Scalar comes first
    // for the march, so the variant's speedup is over scalar marching alike.
    for (SceneId s : scenes)
        for (PacketMode p : {PacketMode::Plain, PacketMode::Stream}) {
            if (p == kDefaultPackets) continue;
            for (Isa i : isas) {
                if (i == Isa::Scalar) continue;
                RenderCase rc{s, "everything", i, size, 1};
                rc.packets = p;
                addRender(rc);
            }
        }
    for (SceneId s : scenes)
        for (MarchMode m : {MarchMode::Plain, MarchMode::Relaxed}) {
            if (m == kDefaultMarch) continue;
            for (Isa i : isas) {
                RenderCase rc{s, "everything", i, size, 1};
                rc.march = m;
                addRender(rc);
            }
        }
}

#include "scene_file_bench.inc"

void printUsage() {
    std::printf(
        "sdfmarch_bench: frame cost per backend, stage configuration, scene, resolution and thread count.\n"
        "  --smoke        tiny images and a minimal time: checks that every benchmark runs (ctest)\n"
        "  --scene-file=F also time scene file F (scene_file/ cases; scenes/*.json always run)\n"
        "  --big-scene=F  time a large scene file F on the widest ISA (big_scene/ cases: first and steady\n"
        "                 frames, ns a field sample, cells, peak memory; scripts/bench.sh --big makes them)\n"
        "                 (also SDFMARCH_BENCH_SMOKE=1)\n"
        "  default        --benchmark_min_time=0.1 unless given; steadier runs:\n"
        "                 --benchmark_min_time=2 --benchmark_repetitions=5\n"
        "  subsets        --benchmark_filter='render/hero/everything' , 'bare_field' , 'threads:2' , 'packets:|march:'\n"
        "  SDFMARCH_MAX_ISA=avx2 hides wider backends (and makes avx2 the default backend)\n"
        "Counters: ns_per_px, Mpx_s, steps_px, {normal,shadow,ao}_spp (field samples per pixel), samples_px,\n"
        "  ns_per_sample, util_{primary,normal,shadow,ao} (lane utilisation, packet backends), parts_skipped\n"
        "  (share of the primary march's packet part evaluations the gate left out, --skip-parts), speedup (over\n"
        "  scalar, same configuration, same run), thread_speedup (over 1 thread on the fastest core, timed\n"
        "  right before: ref_1thread_ms; ref_1thread_slowest_core_ms), efficiency (renderer field samples/s\n"
        "  over the bare field's, same scene and ISA).\n"
        "Stage configurations:\n");
    for (const StageConfig& c : stageConfigs()) std::printf("  %-11s %s\n", c.name, c.what);
    std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<char*> args;
    bool hasMinTime = false, help = false;
    for (int i = 0; i < argc; ++i) {
        if (std::strcmp(argv[i], "--smoke") == 0) {
            g_smoke = true;
            continue;
        }
        if (std::strncmp(argv[i], "--scene-file=", 13) == 0) {
            g_sceneFiles.push_back(argv[i] + 13);
            continue;
        }
        if (std::strncmp(argv[i], "--big-scene=", 12) == 0) {
            g_bigScenes.push_back(argv[i] + 12);
            continue;
        }
        if (std::strncmp(argv[i], "--benchmark_min_time", 20) == 0) hasMinTime = true;
        if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) help = true;
        args.push_back(argv[i]);
    }
    const char* env = std::getenv("SDFMARCH_BENCH_SMOKE");
    if (env && *env && std::strcmp(env, "0") != 0) g_smoke = true;
    if (help) printUsage();

    std::string minTime = std::string("--benchmark_min_time=") + (g_smoke ? "0.01" : "0.1");
    if (!hasMinTime) args.insert(args.begin() + 1, minTime.data());
    for (char* a : args)
        if (std::strncmp(a, "--benchmark_min_time=", 21) == 0) {
            const double v = std::strtod(a + 21, nullptr);
            if (v > 0) g_refMinTime = std::min(v, 1.0);  // references need a stable mean, not a long one
        }
    int n = int(args.size());
    args.push_back(nullptr);
    benchmark::Initialize(&n, args.data());
    if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;

    registerAll();
    registerSceneFiles();
    registerBigScenes();
    registerCellCompiles();
    std::string backends;
    for (Isa i : availableIsas()) backends += std::string(backends.empty() ? "" : " ") + isaName(i);
    benchmark::AddCustomContext("cpu_model", cpuModel());
    benchmark::AddCustomContext("sdfmarch_backends", backends);
    benchmark::AddCustomContext("sdfmarch_default_backend", isaName(bestIsa()));
    benchmark::AddCustomContext("sdfmarch_default_packets", packetModeName(kDefaultPackets));
    benchmark::AddCustomContext("sdfmarch_default_march", marchModeName(kDefaultMarch));
    benchmark::AddCustomContext("sdfmarch_relax_omega", std::to_string(RenderSettings().relaxOmega));
    benchmark::AddCustomContext("sdfmarch_cores", std::to_string(allCores()));
    benchmark::AddCustomContext("sdfmarch_mode", g_smoke ? "smoke" : "full");
    for (const StageConfig& c : stageConfigs()) benchmark::AddCustomContext(std::string("sdfmarch_stages_") + c.name, c.what);

    const std::size_t ran = benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    if (g_errors > 0) {
        std::fprintf(stderr, "sdfmarch_bench: %d benchmark(s) failed\n", g_errors);
        return 1;
    }
    if (g_smoke && ran == 0) {
        std::fprintf(stderr, "sdfmarch_bench: no benchmark ran\n");
        return 1;
    }
    return 0;
}
