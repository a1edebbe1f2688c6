// Scene files against compiled scenes, included by bench_main.cpp.
//   scene_file/<file>/<isa>/<W>x<H>/threads:1   every stage; the compiled twin (if the
//        file is one of scenes/{hero,grid,rings}.json) is timed in the same benchmark,
//        alternating with the file: counters ns_per_px, compiled_ns_per_px, vs_compiled;
//        first_frame_ms: the first frame alone, before the timed ones
//        (scenes with pruned tapes, field.json, run them, the default: pruned_cells,
//        pruned_mean_length, instructions, of the distinct cell tapes)
//   .../tape-jit:off      the same on the tape's interpreter (not its compiled code)
//   .../prune-tapes:off   the same on the full tape
//   .../lane-refill:on, .../prune-tapes:off/lane-refill:on   both again with stream lanes
//        refilled one by one (RenderSettings::laneRefill) instead of packets refilled whole
//   bare_tape/<file>/<isa>    the tape's map on the bare-field points of its compiled twin:
//        samples_per_s, compiled_samples_per_s, vs_compiled (time ratio)
//   cell_compile/<file>   the pruned compiles of the octree cells on the paths from the
//        root to the leaves holding 64 fixed points of the scene's finite part, each cell
//        from its parent's kept set (as the region tapes build them): us_per_cell,
//        instructions and kept children per cell (scenes/field.json, and every --big-scene file)
// --scene-file=path adds scene_file/ cases for any file (no twin: no ratio).
// (sdfmarch/scene_file.hpp is included at the top of bench_main.cpp)

namespace {

std::vector<std::string> g_sceneFiles;  // --scene-file=...
std::vector<std::string> g_bigScenes;   // --big-scene=...

std::string sceneDir() { return std::string(SDFMARCH_SOURCE_DIR) + "/scenes/"; }

// The built-in scene a shipped file reproduces, if any.
bool twinOf(const std::string& path, SceneId& id) {
    const std::size_t s = path.find_last_of('/');
    std::string n = s == std::string::npos ? path : path.substr(s + 1);
    if (n.size() > 5) n.resize(n.size() - 5);
    return parseScene(n, id) && path.rfind(sceneDir(), 0) == 0;
}

std::string shortName(const std::string& path) {
    const std::size_t s = path.find_last_of('/');
    return s == std::string::npos ? path : path.substr(s + 1);
}

void BM_SceneFile(benchmark::State& st, std::string path, Isa isa, bool prune, bool laneRefill, bool jit) {
    try {
        const LoadedScene scene = LoadedScene::fromFile(path);
        RenderSettings s;
        scene.applySettings(s);
        s.pruneTapes = prune;
        s.laneRefill = laneRefill;
        s.tapeJit = jit;
        s.width = defaultSize().w;
        s.height = defaultSize().h;
        RenderOptions o;
        o.isaAuto = false;
        o.isa = isa;
        o.threads = 1;
        std::vector<uint8_t> rgba(std::size_t(s.width) * std::size_t(s.height) * 4);
        RenderTarget t;
        t.rgba8 = rgba.data();
        SceneId twin;
        const bool hasTwin = twinOf(path, twin);
        Timing mine, compiled;
        RenderStats last;
        // The first frame on its own (it builds the pruned tapes it needs): the loop times frames after it.
        const Clock::time_point f0 = Clock::now();
        render(scene, scene.camera(), s, t, o);
        st.counters["first_frame_ms"] = 1e3 * seconds(f0, Clock::now());
        for (auto _ : st) {
            const Clock::time_point a = Clock::now();
            last = render(scene, scene.camera(), s, t, o);
            const double dt = seconds(a, Clock::now());
            st.SetIterationTime(dt);
            mine.add(dt);
            if (hasTwin) {  // alternate, so both see the same machine
                const Clock::time_point b = Clock::now();
                renderBuiltin(twin, defaultCamera(twin), s, t, o);
                compiled.add(seconds(b, Clock::now()));
            }
        }
        const double px = double(s.width) * double(s.height);
        st.counters["ns_per_px"] = 1e9 * mine.mean() / px;
        st.counters["steps_px"] = last.stepsPerPixel();
        st.counters["samples_px"] = last.totalSamples() / px;
        st.counters["tape_length"] = double(scene.tapeLength());
        st.counters["primitives"] = double(scene.primitiveCount());
        if (prune) {
            const LoadedScene::PrunedTapeStats ps = scene.prunedTapeStats();
            st.counters["pruned_cells"] = double(ps.cells);
            st.counters["pruned_outer_cells"] = double(ps.outerCells);
            st.counters["pruned_mean_length"] = ps.distinct ? double(ps.instructions) / double(ps.distinct) : 0.0;
        }
        if (hasTwin) {
            st.counters["compiled_ns_per_px"] = 1e9 * compiled.mean() / px;
            st.counters["vs_compiled"] = mine.mean() / compiled.mean();
        }
    } catch (const std::exception& e) {
        fail(st, "scene_file/" + path + ": " + e.what());
    }
}

// The bare tape: map() of the file's tape on packets of points, as the bare field.
void BM_BareTape(benchmark::State& st, std::string path, SceneId twin, Isa isa) {
    try {
        const LoadedScene scene = LoadedScene::fromFile(path);
        const PointSet& p = pointsFor(twin);
        const double compiledRate = bareFieldRate(twin, isa);
        const std::size_t n = p.x.size();
        std::vector<float> d(n), id(n);
        const Timing mine = timeIterations(st, [&] {
            sampleField(scene, isa, p.x.data(), p.y.data(), p.z.data(), n, d.data(), id.data());
            benchmark::DoNotOptimize(d.data());
        });
        const double rate = double(n) / mine.mean();
        st.counters["samples_per_s"] = rate;
        st.counters["compiled_samples_per_s"] = compiledRate;
        st.counters["vs_compiled"] = compiledRate / rate;
    } catch (const std::exception& e) {
        fail(st, "bare_tape/" + path + ": " + e.what());
    }
}

void registerSceneFiles() {
    std::vector<std::string> files = {sceneDir() + "hero.json", sceneDir() + "grid.json", sceneDir() + "rings.json",
                                      sceneDir() + "field.json"};
    for (const std::string& f : g_sceneFiles) files.push_back(f);
    const Size size = defaultSize();
    for (const std::string& f : files)
        for (Isa i : availableIsas()) {
            if (i == Isa::Scalar && f.find("field.json") != std::string::npos) continue;  // minutes a frame
            const std::string name = "scene_file/" + shortName(f) + "/" + isaName(i) + "/" + std::to_string(size.w) +
                                     "x" + std::to_string(size.h) + "/threads:1";
            // Pruned tapes are the default where a scene has them (field.json): its
            // default row prunes, and /prune-tapes:off runs the full tape beside it.
            const bool prunable = LoadedScene::fromFile(f).prunedTapeStats().available;
            benchmark::RegisterBenchmark(name.c_str(), BM_SceneFile, f, i, prunable, false, true)
                ->UseManualTime()
                ->Unit(benchmark::kMillisecond);
            // The interpreter beside the compiled tape (RenderSettings::tapeJit).
            if (i != Isa::Scalar)
                benchmark::RegisterBenchmark((name + "/tape-jit:off").c_str(), BM_SceneFile, f, i, prunable, false, false)
                    ->UseManualTime()
                    ->Unit(benchmark::kMillisecond);
            if (!prunable) continue;
            // (the lane-refill rows: scalar has no packets to refill)
            const std::vector<std::pair<const char*, std::pair<bool, bool>>> variants = {
                {"/prune-tapes:off", {false, false}},
                {"/lane-refill:on", {true, true}},
                {"/prune-tapes:off/lane-refill:on", {false, true}}};
            for (const auto& [suffix, v] : variants)
                benchmark::RegisterBenchmark((name + suffix).c_str(), BM_SceneFile, f, i, v.first, v.second, true)
                    ->UseManualTime()
                    ->Unit(benchmark::kMillisecond);
        }
    for (const std::string& f : files) {
        SceneId twin;
        if (!twinOf(f, twin)) continue;
        for (Isa i : availableIsas()) {
            const std::string name = "bare_tape/" + shortName(f) + "/" + isaName(i);
            benchmark::RegisterBenchmark(name.c_str(), BM_BareTape, f, twin, i)->UseManualTime()->Unit(benchmark::kMicrosecond);
        }
    }
}


// A large scene file on the widest ISA, pruned: the load, the first frame
// alone (it builds the cells it needs), then steady frames. ns_per_sample is
// a steady frame's time over its field samples (every stage), so a flat
// curve over scene sizes means a sample costs what lies near it. peak_rss_mb
// is the process's: scripts/bench.sh runs each such file in a process of its own.
void BM_BigScene(benchmark::State& st, std::string path, Size size, int threads) {
    try {
        const Clock::time_point l0 = Clock::now();
        const LoadedScene scene = LoadedScene::fromFile(path);
        const double loadMs = 1e3 * seconds(l0, Clock::now());
        RenderSettings s;
        scene.applySettings(s);
        s.width = size.w;
        s.height = size.h;
        RenderOptions o;
        o.threads = threads;
        std::vector<uint8_t> rgba(std::size_t(s.width) * std::size_t(s.height) * 4);
        RenderTarget t;
        t.rgba8 = rgba.data();
        const Clock::time_point f0 = Clock::now();
        render(scene, scene.camera(), s, t, o);
        const double firstMs = 1e3 * seconds(f0, Clock::now());
        Timing frames;
        RenderStats last;
        for (auto _ : st) {
            const Clock::time_point a = Clock::now();
            last = render(scene, scene.camera(), s, t, o);
            const double dt = seconds(a, Clock::now());
            st.SetIterationTime(dt);
            frames.add(dt);
        }
        const double px = double(s.width) * double(s.height);
        const LoadedScene::PrunedTapeStats ps = scene.prunedTapeStats();
        struct rusage ru;
        getrusage(RUSAGE_SELF, &ru);
        st.counters["primitives"] = double(scene.primitiveCount());
        st.counters["load_ms"] = loadMs;
        st.counters["first_frame_ms"] = firstMs;
        st.counters["frame_ms"] = 1e3 * frames.mean();
        st.counters["first_vs_steady"] = firstMs / (1e3 * frames.mean());
        st.counters["samples_px"] = last.totalSamples() / px;
        st.counters["ns_per_sample"] = 1e9 * frames.mean() * double(threads) / last.totalSamples();
        st.counters["pruned_cells"] = double(ps.cells);
        st.counters["pruned_mean_length"] = ps.distinct ? double(ps.instructions) / double(ps.distinct) : 0.0;
        st.counters["tape_length"] = double(ps.fullLength ? ps.fullLength : scene.tapeLength());
        st.counters["cells_mb"] = double(ps.bytes) / 1048576.0;
        st.counters["deepest_level"] = double(ps.deepest);
        st.counters["peak_rss_mb"] = double(ru.ru_maxrss) / 1024.0;
    } catch (const std::exception& e) {
        fail(st, "big_scene/" + path + ": " + e.what());
    }
}

// The cells' compiles alone (see the list at the top).
void BM_CellCompile(benchmark::State& st, std::string path) {
    try {
        const LoadedScene scene = LoadedScene::fromFile(path);
        const detail::SceneProgram& prog = scene.program();
        const detail::RegionTapes* R = prog.regions.get();
        Float3 lo, hi;
        if (!R || !detail::finiteCoreBounds(prog, lo, hi)) throw std::runtime_error("the scene has no region tapes");
        // The cells: (level, ix, iy, iz) on each point's path, parents first.
        std::vector<std::array<int, 4>> cells;
        std::map<std::array<int, 4>, std::size_t> index;
        std::vector<std::size_t> parentOf;  // index into cells, or ~0 at the root
        uint32_t seed = 12345u;
        auto unit = [&] {
            seed = seed * 1664525u + 1013904223u;
            return float(seed >> 8) * 0x1p-24f;
        };
        const float l[3] = {lo.x, lo.y, lo.z}, h[3] = {hi.x, hi.y, hi.z};
        for (int p = 0; p < 64; ++p) {
            int leaf[3];
            for (int a = 0; a < 3; ++a) leaf[a] = int((l[a] + (h[a] - l[a]) * unit() - R->origin(a)) * R->scale());
            std::size_t parent = ~std::size_t(0);
            for (int level = 0; level <= R->maxLevel(); ++level) {
                const int up = R->maxLevel() - level;
                const std::array<int, 4> c = {level, leaf[0] >> up, leaf[1] >> up, leaf[2] >> up};
                auto it = index.find(c);
                if (it == index.end()) {
                    it = index.emplace(c, cells.size()).first;
                    cells.push_back(c);
                    parentOf.push_back(parent);
                }
                parent = it->second;
            }
        }
        std::vector<std::vector<detail::TapeInstr>> tapes(cells.size());
        std::vector<std::vector<int32_t>> kept(cells.size());
        std::size_t instructions = 0, keptEntries = 0;
        double total = 0;
        for (auto _ : st) {
            const Clock::time_point a = Clock::now();
            for (std::size_t i = 0; i < cells.size(); ++i) {
                Float3 clo, chi;
                R->cellBox(cells[i][0], cells[i][1], cells[i][2], cells[i][3], clo, chi);
                // (the copy out of the thread's buffer, as the octree's arena takes it)
                tapes[i] = detail::compileCellTape(prog, clo, chi, parentOf[i] == ~std::size_t(0) ? nullptr : &kept[parentOf[i]],
                                                   kept[i]);
            }
            const double dt = seconds(a, Clock::now());
            st.SetIterationTime(dt);
            total += dt;
            instructions = keptEntries = 0;
            for (std::size_t i = 0; i < cells.size(); ++i) instructions += tapes[i].size(), keptEntries += kept[i].size();
        }
        const double n = double(cells.size());
        st.counters["cells"] = n;
        st.counters["us_per_cell"] = 1e6 * total / double(std::max<benchmark::IterationCount>(st.iterations(), 1)) / n;
        st.counters["instructions_per_cell"] = double(instructions) / n;
        st.counters["kept_per_cell"] = double(keptEntries) / n;
        st.counters["primitives"] = double(scene.primitiveCount());
    } catch (const std::exception& e) {
        fail(st, "cell_compile/" + path + ": " + e.what());
    }
}

void registerCellCompiles() {
    std::vector<std::string> files = {sceneDir() + "field.json"};
    files.insert(files.end(), g_bigScenes.begin(), g_bigScenes.end());
    for (const std::string& f : files)
        benchmark::RegisterBenchmark(("cell_compile/" + shortName(f)).c_str(), BM_CellCompile, f)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
}

void registerBigScenes() {
    const Isa isa = bestIsa();
    for (const std::string& f : g_bigScenes) {
        const std::size_t prims = LoadedScene::fromFile(f).primitiveCount();
        std::vector<std::pair<Size, int>> cases = {{Size{640, 360}, 1}};
        if (prims >= 50000) cases.push_back({Size{1280, 720}, 2});
        for (const auto& [size, threads] : cases) {
            const std::string name = "big_scene/" + shortName(f) + "/" + isaName(isa) + "/" + std::to_string(size.w) + "x" +
                                     std::to_string(size.h) + "/threads:" + std::to_string(threads);
            benchmark::RegisterBenchmark(name.c_str(), BM_BigScene, f, size, threads)
                ->UseManualTime()
                ->Iterations(g_smoke ? 1 : 3)
                ->Unit(benchmark::kMillisecond);
        }
    }
}

}  // namespace
