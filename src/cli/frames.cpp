#include "frames.hpp"

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <iostream>
#include <set>
#include <stdexcept>
#include <vector>

#include "../image/image_api.hpp"
#include "../mpi/cluster.hpp"
#include "commands.hpp"
#include "scene_cmd.hpp"
#include "sdfmarch/builtin.hpp"
#include "sdfmarch/image.hpp"

namespace sdfmarch::cli {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

// A frame number: a whole decimal number (the rule of every option) in [0, 999999999].
bool parseInt(const std::string& s, long& v) { return detail::parseInteger(s, v) && v >= 0 && v <= 999999999; }

// ------------------------------------------------------------ test hook
//
// SDFMARCH_TEST_FAIL=<kind>:<rank>[:<item>] makes one rank fail on purpose, for
// the tests of the failure paths: kind `load` (the rank's set-up fails as if
// it could not load the scene), `write` (writing the frame fails after it was
// rendered), `die` (the rank kills itself with SIGKILL when it starts the
// item). <rank> and <item> (a frame number, or a band index for one large
// frame) are numbers or *; <item> defaults to *.
struct TestFailure {
    std::string kind;
    int rank = -2, item = -2;  // -1: any
    bool matches(const char* k, int r, int i) const {
        return kind == k && (rank == -1 || rank == r) && (item == -1 || item == i);
    }
};

TestFailure testFailure() {
    TestFailure f;
    const char* env = std::getenv("SDFMARCH_TEST_FAIL");
    if (!env || !*env) return f;
    const std::string s = env;
    std::vector<std::string> parts;
    std::size_t pos = 0;
    for (;;) {
        const std::size_t colon = s.find(':', pos);
        parts.push_back(s.substr(pos, colon == std::string::npos ? std::string::npos : colon - pos));
        if (colon == std::string::npos) break;
        pos = colon + 1;
    }
    auto num = [&](const std::string& p) -> int {
        long v = 0;
        if (p == "*") return -1;
        if (!parseInt(p, v)) throw std::invalid_argument("SDFMARCH_TEST_FAIL='" + s + "': '" + p + "' is not a number or *");
        return int(v);
    };
    if (parts.size() < 2 || parts.size() > 3 || (parts[0] != "load" && parts[0] != "write" && parts[0] != "die"))
        throw std::invalid_argument("SDFMARCH_TEST_FAIL='" + s + "': expected load|write|die:<rank>[:<item>]");
    f.kind = parts[0];
    f.rank = num(parts[1]);
    f.item = parts.size() == 3 ? num(parts[2]) : -1;
    return f;
}

// ------------------------------------------------------------ set-up

enum class RankIsa { Same, Own };

// What every rank renders: a scene as one function of the camera and a
// rectangle of the image (the whole image for a frame of an animation).
using TileRenderer = std::function<RenderStats(const Camera&, const RenderSettings&, const Tile&, const RenderTarget&,
                                               const RenderOptions&)>;

struct Setup {
    std::string sceneName;
    TileRenderer renderTile;
    RenderSettings s;
    RenderOptions opt;
    Isa isa = Isa::Scalar;
    bool anim = false;
    FrameRange range;
    FramePattern outPat, aovPat;
    OrbitDefaults from, to;
    Camera cam;  // one frame
    std::string out, aov;
    RankIsa rankIsa = RankIsa::Same;
};

// The temp files a write leaves when the process is killed (SIGKILL, a power
// cut) before it can clean up: the names of detail::tempPrefix beside the
// target. A resume removes those of its own frames, scanning each directory
// the frames go to once; it runs on rank 0 while setting up, before any rank
// can start a frame (every rank waits for rank 0's broadcast), so no write in
// flight loses its temp file.
void removeStaleTemps(const FrameRange& range, const std::vector<const FramePattern*>& patterns) {
    namespace fs = std::filesystem;
    std::set<std::string> dirs, hashed;  // hashed: the temp prefixes of names too long to keep whole in one
    for (int f = range.first; f <= range.last; ++f)
        for (const FramePattern* pat : patterns) {
            const fs::path target(pat->format(f));
            dirs.insert(target.parent_path().string());
            const std::string base = target.filename().string(), prefix = detail::tempPrefix(base);
            if (prefix != base + detail::kTempMark) hashed.insert((target.parent_path() / prefix).string());
        }
    const std::size_t tail = detail::kTempMarkSize + detail::kTempRandom;
    for (const std::string& d : dirs) {
        std::error_code ec;
        for (fs::directory_iterator it(d.empty() ? fs::path(".") : fs::path(d), ec), end; !ec && it != end;
             it.increment(ec)) {
            const std::string name = it->path().filename().string();
            if (name.size() <= tail) continue;
            const std::string prefix = name.substr(0, name.size() - detail::kTempRandom);
            const std::string target = (fs::path(d) / name.substr(0, name.size() - tail)).string();
            bool ours = detail::isTempWithPrefix(name, prefix) && hashed.count((fs::path(d) / prefix).string()) > 0;
            for (const FramePattern* pat : patterns) {
                const int f = pat->frameOf(target);
                ours = ours || (f >= range.first && f <= range.last && detail::isTempOf(name, name.substr(0, name.size() - tail)));
            }
            std::error_code ignored;
            if (ours && fs::is_regular_file(fs::symlink_status(it->path(), ignored))) fs::remove(it->path(), ignored);
        }
    }
}

// `writer`: this rank checks the output names (rank 0) and, for an animation,
// removes the stale temp files of its frames; every rank writes an animation's frames.
Setup makeSetup(const RenderArgs& args, const FrameArgs& fa, const std::string& out, const std::string& aov, bool writer) {
    Setup su;
    // Every rank loads the file itself: a rank that cannot is named by rank 0.
    const SceneChoice scene = SceneChoice::resolve(args);
    su.sceneName = scene.name();
    const OrbitDefaults d = scene.orbit();
    su.s = scene.settings(args);
    if (const LoadedScene* f = scene.file()) {
        auto file = std::make_shared<const LoadedScene>(*f);
        su.renderTile = [file](const Camera& cam, const RenderSettings& s, const Tile& t, const RenderTarget& target,
                               const RenderOptions& o) { return sdfmarch::renderTile(*file, cam, s, t, target, o); };
    } else {
        const SceneId id = args.sceneId();
        su.renderTile = [id](const Camera& cam, const RenderSettings& s, const Tile& t, const RenderTarget& target,
                             const RenderOptions& o) { return renderBuiltinTile(id, cam, s, t, target, o); };
    }
    su.opt = args.resolveOptions();
    su.out = out;
    su.aov = aov;
    if (fa.rankIsa == "same") su.rankIsa = RankIsa::Same;
    else if (fa.rankIsa == "own") su.rankIsa = RankIsa::Own;
    else throw std::invalid_argument("--rank-isa '" + fa.rankIsa + "': expected same or own");
    if (fa.bandRows < 0 || fa.bandRows > 16384) throw std::invalid_argument("--band-rows: allowed 0 (auto) to 16384");
    su.isa = su.opt.isaAuto ? bestIsa() : su.opt.isa;  // built-in scenes and scene files run on every ISA
    su.anim = fa.animation();
    const bool ends = (fa.yawEndOpt && fa.yawEndOpt->count()) || (fa.pitchEndOpt && fa.pitchEndOpt->count()) ||
                      (fa.radiusEndOpt && fa.radiusEndOpt->count());
    if (!su.anim) {
        if (ends) throw std::invalid_argument("--yaw-end, --pitch-end and --radius-end need --frames A:B");
        su.cam = args.resolveCamera(d);
        if (!writer) return su;
        checkOutputPath(out, "--out");
        if (!aov.empty()) checkAovPath(aov, "--aov");
        if (!aov.empty() && std::filesystem::absolute(out) == std::filesystem::absolute(aov))
            throw std::invalid_argument("--out and --aov name the same file '" + out + "'");
        return su;
    }
    if (args.hasLookFrom())
        throw std::invalid_argument("--frames sweeps an orbit camera (--yaw/--pitch/--radius to --yaw-end/--pitch-end/"
                                    "--radius-end): --look-from is not an orbit");
    su.range = FrameRange::parse(fa.frames);
    su.outPat = FramePattern::parse(out, "--out");
    if (!aov.empty()) su.aovPat = FramePattern::parse(aov, "--aov");
    su.from = args.resolveOrbit(d);
    su.to = su.from;
    if (fa.yawEndOpt->count()) su.to.yaw = fa.yawEnd;
    if (fa.pitchEndOpt->count()) su.to.pitch = fa.pitchEnd;
    if (fa.radiusEndOpt->count()) su.to.radius = fa.radiusEnd;
    // Both ends are valid orbits, so every frame between is (pitch and radius are linear).
    cameraBasis(orbitAt(su.from, su.to, su.range, su.range.first));
    cameraBasis(orbitAt(su.from, su.to, su.range, su.range.last));
    // Each directory the frames go to, checked once (format, exists, writable).
    std::set<std::string> dirs;
    for (int f = su.range.first; f <= su.range.last; ++f) {
        const std::string p = su.outPat.format(f);
        if (dirs.insert(std::filesystem::path(p).parent_path().string()).second) checkOutputPath(p, "--out");
        if (!aov.empty()) {
            const std::string a = su.aovPat.format(f);
            if (p == a) throw std::invalid_argument("--out and --aov name the same file '" + p + "' for frame " + std::to_string(f));
            if (dirs.insert("aov:" + std::filesystem::path(a).parent_path().string()).second) checkAovPath(a, "--aov");
        }
    }
    if (writer) {
        std::vector<const FramePattern*> patterns{&su.outPat};
        if (!aov.empty()) patterns.push_back(&su.aovPat);
        removeStaleTemps(su.range, patterns);
    }
    return su;
}

// "avx512x16 on every rank (rank 0's)" or "rank 0 avx512, rank 1 avx2 (--rank-isa own)".
std::string isaText(const std::vector<int>& isas, RankIsa mode) {
    bool same = true;
    for (int i : isas) same = same && i == isas[0];
    const Isa first = Isa(isas[0]);
    if (isas.size() == 1) return std::string(isaName(first)) + "x" + std::to_string(isaLanes(first));
    if (same)
        return std::string(isaName(first)) + "x" + std::to_string(isaLanes(first)) + " on every rank" +
               (mode == RankIsa::Same ? " (rank 0's)" : " (--rank-isa own)");
    std::string t;
    for (std::size_t r = 0; r < isas.size(); ++r)
        t += (t.empty() ? "" : ", ") + std::string("rank ") + std::to_string(r) + " " + isaName(Isa(isas[r]));
    return t + " (--rank-isa own: frames may differ in the last bits)";
}

std::string ranksText(int n, int threads) {
    return std::to_string(n) + (n == 1 ? " rank" : " ranks") + " x " +
           (threads == 0 ? std::string("all cores") : std::to_string(threads) + (threads == 1 ? " thread" : " threads"));
}

// Points a target made for rows [y0, y0 + h) of a width-W image at row 0, so
// a render of the band writes its rows at the start of the buffers. Address
// arithmetic on integers: the shifted pointer is never dereferenced outside the band.
template <class T>
T* shiftRows(T* p, std::size_t rows, std::size_t perRow) {
    if (!p) return nullptr;
    return reinterpret_cast<T*>(reinterpret_cast<std::uintptr_t>(p) - rows * perRow * sizeof(T));
}

RenderTarget bandTarget(Framebuffer& fb, int y0) {
    RenderTarget t = fb.target();
    const std::size_t W = std::size_t(fb.width), y = std::size_t(y0);
    t.rgba8 = shiftRows(t.rgba8, y, W * 4);
    t.rgb = shiftRows(t.rgb, y, W * 3);
    t.aov.t = shiftRows(t.aov.t, y, W);
    t.aov.normal = shiftRows(t.aov.normal, y, W * 3);
    t.aov.albedo = shiftRows(t.aov.albedo, y, W * 3);
    t.aov.shadow = shiftRows(t.aov.shadow, y, W);
    t.aov.ao = shiftRows(t.aov.ao, y, W);
    t.aov.id = shiftRows(t.aov.id, y, W);
    t.aov.steps = shiftRows(t.aov.steps, y, W);
    for (auto& s : t.aov.samples) s = shiftRows(s, y, W);
    return t;
}

// A band's bytes, in this order: rgba8, then rgb when `withRgb`, then every AOV channel.
template <class F>
void forEachChannel(Framebuffer& fb, bool withRgb, F f) {
    f(fb.rgba8.data(), std::size_t(4), sizeof(uint8_t));
    if (withRgb) f(reinterpret_cast<uint8_t*>(fb.rgb.data()), std::size_t(3), sizeof(float));
    if (!fb.hasAovs()) return;
    f(reinterpret_cast<uint8_t*>(fb.t.data()), std::size_t(1), sizeof(float));
    f(reinterpret_cast<uint8_t*>(fb.normal.data()), std::size_t(3), sizeof(float));
    f(reinterpret_cast<uint8_t*>(fb.albedo.data()), std::size_t(3), sizeof(float));
    f(reinterpret_cast<uint8_t*>(fb.shadow.data()), std::size_t(1), sizeof(float));
    f(reinterpret_cast<uint8_t*>(fb.ao.data()), std::size_t(1), sizeof(float));
    f(reinterpret_cast<uint8_t*>(fb.id.data()), std::size_t(1), sizeof(int32_t));
    f(reinterpret_cast<uint8_t*>(fb.steps.data()), std::size_t(1), sizeof(uint32_t));
    for (auto& s : fb.samples) f(reinterpret_cast<uint8_t*>(s.data()), std::size_t(1), sizeof(uint32_t));
}

std::vector<uint8_t> packBand(Framebuffer& band, bool withRgb) {
    std::size_t bytes = 0;
    const std::size_t n = std::size_t(band.width) * std::size_t(band.height);
    forEachChannel(band, withRgb, [&](uint8_t*, std::size_t comps, std::size_t size) { bytes += n * comps * size; });
    std::vector<uint8_t> out(bytes);
    std::size_t at = 0;
    forEachChannel(band, withRgb, [&](uint8_t* p, std::size_t comps, std::size_t size) {
        std::memcpy(out.data() + at, p, n * comps * size);
        at += n * comps * size;
    });
    return out;
}

void unpackBand(const std::vector<uint8_t>& in, Framebuffer& fb, int y0, int rows, bool withRgb) {
    const std::size_t n = std::size_t(fb.width) * std::size_t(rows), off = std::size_t(fb.width) * std::size_t(y0);
    std::size_t at = 0;
    forEachChannel(fb, withRgb, [&](uint8_t* p, std::size_t comps, std::size_t size) {
        if (at + n * comps * size > in.size()) throw std::runtime_error("band payload shorter than its band");
        std::memcpy(p + off * comps * size, in.data() + at, n * comps * size);
        at += n * comps * size;
    });
    if (at != in.size()) throw std::runtime_error("band payload longer than its band");
}

bool eightBitName(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp";
}

// ------------------------------------------------------------ the two jobs

int runAnimation(mpi::Cluster& c, const Setup& su, const TestFailure& hook, const std::string& isaLine) {
    mpi::installStopReport("frame");
    const int W = su.s.width, H = su.s.height;
    const bool withAov = !su.aov.empty();
    int rendered = 0, skipped = 0, threadsSeen = su.opt.threads;
    double frameSeconds = 0;
    RenderStats total;

    auto work = [&](int item, bool) {
        const int frame = su.range.first + item;
        if (hook.matches("die", c.rank(), frame)) ::raise(SIGKILL);
        const auto t0 = Clock::now();  // the frame's time: the resume check, the render and the write
        mpi::ItemResult r;
        const std::string path = su.outPat.format(frame), aovPath = withAov ? su.aovPat.format(frame) : "";
        std::string why, aovWhy;
        if (imageComplete(path, W, H, &why) && (!withAov || imageComplete(aovPath, W, H, &aovWhy))) {
            r.status = mpi::ItemResult::Skipped;
            r.seconds = since(t0);
            return r;
        }
        // One write each, so the line is not cut by the main thread's output.
        for (const std::string& w : {why, aovWhy})
            if (!w.empty()) std::cerr << ("note: frame " + std::to_string(frame) + " is rendered again: " + w + "\n");
        Framebuffer fb(W, H, withAov, false, su.s.aa);
        r.stats = su.renderTile(orbitAt(su.from, su.to, su.range, frame), su.s, Tile{0, 0, W, H}, fb.target(), su.opt);
        if (hook.matches("write", c.rank(), frame))
            throw std::runtime_error("cannot write '" + path + "': failure injected by SDFMARCH_TEST_FAIL");
        if (withAov) writeAovExr(aovPath, fb);  // the image last: it marks the frame complete
        writeImage(path, fb);
        r.seconds = since(t0);
        return r;
    };
    auto done = [&](int item, int rank, mpi::ItemResult& r) {
        const int frame = su.range.first + item;
        frameSeconds += r.seconds;
        if (r.status == mpi::ItemResult::Skipped) {
            ++skipped;
            std::cout << "frame " << frame << " rank " << rank << " skipped: " << su.outPat.format(frame)
                      << " is complete" << std::endl;
            return;
        }
        ++rendered;
        total.add(r.stats);
        threadsSeen = std::max(threadsSeen, r.stats.threads);
        std::cout << "frame " << frame << " rank " << rank << " " << fmt("%.3f", r.seconds) << " s -> "
                  << su.outPat.format(frame) << std::endl;
    };

    if (c.root())
        std::cout << "frames " << su.range.first << ":" << su.range.last << " of " << su.sceneName << " " << W << "x"
                  << H << " aa" << su.s.aa << " on " << ranksText(c.size(), su.opt.threads) << ", " << isaLine << " -> "
                  << su.out << std::endl;
    const mpi::RunOutcome o = mpi::runDynamic(c, su.range.count(), work, done);
    if (!o.ok) {
        if (c.root()) {
            std::cout.flush();
            std::cerr << "error: rank " << o.failedRank << ", frame " << (su.range.first + o.failedItem) << ": " << o.error
                      << " (frames finished before it are complete; run the same command again to resume)" << std::endl;
        }
        return kExitError;
    }
    if (c.root()) {
        const double wall = o.wallSeconds > 0 ? o.wallSeconds : 1e-9;
        std::cout << "frames " << su.range.first << ":" << su.range.last << ": " << rendered << " rendered, " << skipped
                  << " skipped, on " << ranksText(c.size(), su.opt.threads) << ", " << isaLine << ": " << fmt("%.3f", wall)
                  << " s, " << fmt("%.2f", rendered / wall) << " frames/s, speedup " << fmt("%.2f", frameSeconds / wall)
                  << " over one rank (sum of frame times " << fmt("%.3f", frameSeconds) << " s / wall), steps/px "
                  << fmt("%.2f", total.stepsPerPixel()) << std::endl;
    }
    return kExitOk;
}

int runBands(mpi::Cluster& c, const Setup& su, const FrameArgs& fa, const TestFailure& hook, const std::string& isaLine) {
    mpi::installStopReport("band");
    const int W = su.s.width, H = su.s.height;
    const bool withAov = !su.aov.empty();
    const bool withRgb = withAov || !eightBitName(su.out);
    int rows = fa.bandRows;
    if (rows == 0) {  // about 16 bands a rank, whole render tiles tall
        const int t = std::max(4, su.opt.tileSize);
        rows = std::max(t, (H / (16 * c.size()) + t - 1) / t * t);
    }
    rows = std::min(rows, H);
    const int bands = (H + rows - 1) / rows;
    Framebuffer image;
    if (c.root()) image = Framebuffer(W, H, withAov, false, su.s.aa);
    double bandSeconds = 0, assembly = 0;
    RenderStats total;

    auto work = [&](int band, bool onRoot) {
        if (hook.matches("die", c.rank(), band)) ::raise(SIGKILL);
        mpi::ItemResult r;
        const int y0 = band * rows, y1 = std::min(H, y0 + rows);
        const Tile tile{0, y0, W, y1};
        const auto t0 = Clock::now();
        if (onRoot) {
            r.stats = su.renderTile(su.cam, su.s, tile, image.target(), su.opt);
        } else {
            Framebuffer fb(W, y1 - y0, withAov, false, su.s.aa);
            r.stats = su.renderTile(su.cam, su.s, tile, bandTarget(fb, y0), su.opt);
            r.payload = packBand(fb, withRgb);
        }
        if (hook.matches("write", c.rank(), band))
            throw std::runtime_error("cannot send band " + std::to_string(band) + ": failure injected by SDFMARCH_TEST_FAIL");
        r.seconds = since(t0);
        return r;
    };
    auto done = [&](int band, int, mpi::ItemResult& r) {
        bandSeconds += r.seconds;
        total.add(r.stats);
        if (r.payload.empty()) return;
        const auto t0 = Clock::now();
        const int y0 = band * rows;
        unpackBand(r.payload, image, y0, std::min(H, y0 + rows) - y0, withRgb);
        assembly += since(t0);
    };

    if (c.root())
        std::cout << su.sceneName << " " << W << "x" << H << " aa" << su.s.aa << " in " << bands << " bands of "
                  << rows << " rows on " << ranksText(c.size(), su.opt.threads) << ", " << isaLine << " -> " << su.out
                  << std::endl;
    mpi::RunOutcome o = mpi::runDynamic(c, bands, work, done);
    double writeSeconds = 0;
    if (o.ok && c.root()) {
        const auto t0 = Clock::now();
        try {
            if (withAov) writeAovExr(su.aov, image);
            writeImage(su.out, image);
        } catch (const std::exception& e) {
            o.ok = false;
            o.failedRank = 0;
            o.error = e.what();
        }
        writeSeconds = since(t0);
    }
    const bool ok = c.allOk(o.ok);  // a failed write on rank 0 fails every rank
    if (!c.root()) return ok ? kExitOk : kExitError;
    if (!o.ok) {
        std::cout.flush();
        std::cerr << "error: rank " << o.failedRank;
        if (o.failedItem >= 0) std::cerr << ", band " << o.failedItem << " (rows " << o.failedItem * rows << "-"
                                         << std::min(H, (o.failedItem + 1) * rows) - 1 << ")";
        std::cerr << ": " << o.error << " (no file was written)" << std::endl;
        return kExitError;
    }
    const double wall = o.wallSeconds > 0 ? o.wallSeconds : 1e-9;
    std::string per;
    for (std::size_t r = 0; r < o.itemsPerRank.size(); ++r)
        per += (per.empty() ? "" : ", ") + std::string("rank ") + std::to_string(r) + " " + std::to_string(o.itemsPerRank[r]);
    std::cout << su.sceneName << " " << W << "x" << H << ": " << fmt("%.3f", wall) << " s render (bands: " << per
              << "), speedup " << fmt("%.2f", bandSeconds / wall) << " over one rank (sum of band times "
              << fmt("%.3f", bandSeconds) << " s / wall), gather " << fmt("%.3f", o.receiveSeconds + assembly) << " s ("
              << fmt("%.1f", double(o.payloadBytes) / 1e6) << " MB received in " << fmt("%.3f", o.receiveSeconds)
              << " s, assembly " << fmt("%.3f", assembly) << " s), write " << fmt("%.3f", writeSeconds) << " s, "
              << fmt("%.2f", double(total.pixels) / wall / 1e6) << " Mpx/s, steps/px " << fmt("%.2f", total.stepsPerPixel())
              << std::endl;
    return kExitOk;
}

}  // namespace

// ------------------------------------------------------------ public helpers

FrameRange FrameRange::parse(const std::string& text) {
    const std::size_t colon = text.find(':');
    long a = 0, b = 0;
    if (colon == std::string::npos || !parseInt(text.substr(0, colon), a) || !parseInt(text.substr(colon + 1), b))
        throw std::invalid_argument("--frames '" + text + "': expected A:B, two whole numbers >= 0 (frames A to B, both included)");
    if (a > b) throw std::invalid_argument("--frames '" + text + "': the first frame is after the last");
    if (b - a >= 1000000) throw std::invalid_argument("--frames '" + text + "': at most 1000000 frames");
    FrameRange r;
    r.first = int(a);
    r.last = int(b);
    return r;
}

FramePattern FramePattern::parse(const std::string& text, const std::string& what) {
    FramePattern p;
    int conversions = 0;
    std::string* part = &p.prefix;
    const auto bad = [&](const std::string& why) {
        return std::invalid_argument(what + " '" + text + "': " + why +
                                     "; with --frames it names each frame with one integer conversion such as "
                                     "out_%04d.png (%% for a literal %)");
    };
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] != '%') {
            *part += text[i];
            continue;
        }
        if (i + 1 < text.size() && text[i + 1] == '%') {
            *part += '%';
            ++i;
            continue;
        }
        std::size_t j = i + 1;
        bool zero = false;
        if (j < text.size() && text[j] == '0') zero = true, ++j;
        int width = 0;
        while (j < text.size() && text[j] >= '0' && text[j] <= '9' && width < 100) width = width * 10 + (text[j++] - '0');
        if (j >= text.size() || (text[j] != 'd' && text[j] != 'i' && text[j] != 'u'))
            throw bad("'" + text.substr(i, std::min(text.size(), j + 1) - i) + "' is not an integer conversion");
        if (width > 12) throw bad("frame number width " + std::to_string(width) + " is more than 12");
        if (++conversions > 1) throw bad("more than one integer conversion");
        p.zeroPad = zero;
        p.width = width;
        part = &p.suffix;
        i = j;
    }
    if (conversions == 0) throw bad("no frame number");
    return p;
}

int FramePattern::frameOf(const std::string& path) const {
    if (path.size() <= prefix.size() + suffix.size() || path.compare(0, prefix.size(), prefix) != 0 ||
        path.compare(path.size() - suffix.size(), suffix.size(), suffix) != 0)
        return -1;
    std::string number = path.substr(prefix.size(), path.size() - prefix.size() - suffix.size());
    if (!zeroPad) number.erase(0, std::min(number.size(), number.find_first_not_of(' ')));
    long v = 0;
    if (!parseInt(number, v)) return -1;
    return format(int(v)) == path ? int(v) : -1;
}

std::string FramePattern::format(int frame) const {
    std::string n = std::to_string(frame);
    if (int(n.size()) < width) n.insert(0, std::size_t(width) - n.size(), zeroPad ? '0' : ' ');
    return prefix + n + suffix;
}

Camera orbitAt(const OrbitDefaults& from, const OrbitDefaults& to, const FrameRange& range, int frame) {
    auto lerp = [&](float a, float b) -> float {
        if (frame <= range.first) return a;
        if (frame >= range.last) return b;
        const double t = double(frame - range.first) / double(range.last - range.first);
        return float(double(a) + (double(b) - double(a)) * t);
    };
    return Camera::orbit(from.target, lerp(from.radius, to.radius), lerp(from.yaw, to.yaw), lerp(from.pitch, to.pitch),
                         from.fov);
}

bool imageComplete(const std::string& path, int width, int height, std::string* why) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return false;
    try {
        const LoadedImage im = readImage(path);
        if (im.width == width && im.height == height && im.channels >= 3) return true;
        if (why)
            *why = "'" + path + "' is a " + std::to_string(im.width) + "x" + std::to_string(im.height) + " image of " +
                   std::to_string(im.channels) + " channels, not " + std::to_string(width) + "x" +
                   std::to_string(height) + " colour";
        return false;
    } catch (const std::exception& e) {
        if (why) *why = e.what();
        return false;
    }
}

void FrameArgs::add(CLI::App* app) {
    const std::string g = "Animation and MPI jobs";
    framesOpt = app->add_option("--frames", frames,
                                "render frames A to B (both included) of an orbit sweep from --yaw/--pitch/--radius to "
                                "--yaw-end/--pitch-end/--radius-end; --out (and --aov) is then a pattern with one "
                                "integer conversion, e.g. out_%04d.png. Frames already complete on disk are skipped "
                                "(resume). Under mpirun/srun the frames are shared among the ranks")
                    ->type_name("A:B")
                    ->group(g);
    yawEndOpt = app->add_option("--yaw-end", yawEnd, "orbit yaw at the last frame, degrees (default: the start yaw)")->check(realValidator())->group(g);
    pitchEndOpt = app->add_option("--pitch-end", pitchEnd, "orbit pitch at the last frame, degrees (default: the start pitch)")
                      ->check(realValidator())->group(g);
    radiusEndOpt = app->add_option("--radius-end", radiusEnd, "orbit radius at the last frame (default: the start radius)")
                       ->check(realValidator())->group(g);
    app->add_option("--rank-isa", rankIsa,
                    "MPI jobs: same (every rank uses the ISA rank 0 picked, so bytes do not depend on where a frame "
                    "ran) or own (each rank resolves --isa itself) (default same)")
        ->check(CLI::IsMember({"same", "own"}))
        ->group(g);
    app->add_option("--band-rows", bandRows,
                    "MPI jobs rendering one frame: rows per band handed out to the ranks, 0 = about 16 bands a rank "
                    "(default 0)")
        ->check(integerValidator())
        ->check(CLI::Range(0, 16384))
        ->group(g);
}

bool FrameArgs::wanted() const {
    const bool ends = (yawEndOpt && yawEndOpt->count()) || (pitchEndOpt && pitchEndOpt->count()) ||
                      (radiusEndOpt && radiusEndOpt->count());
    return animation() || ends || mpi::launchedByMpi();  // the end options alone: runFrames says they need --frames
}

int runFrames(const RenderArgs& args, const FrameArgs& fa, const std::string& out, const std::string& aov) {
    mpi::Cluster& c = mpi::Cluster::get();
    const TestFailure hook = testFailure();
    if (!c.mpi()) {
        // One process: errors go straight to main ("error: ...", exit 2).
        Setup su = makeSetup(args, fa, out, aov, true);
        su.opt.isaAuto = false;
        su.opt.isa = su.isa;
        if (hook.matches("load", 0, -1) || hook.matches("load", 0, 0))
            throw std::runtime_error("cannot load the scene: failure injected by SDFMARCH_TEST_FAIL");
        const std::string isaLine = isaText({int(su.isa)}, su.rankIsa);
        const std::string note = args.shadowsNote(), threadsNote = args.threadsNote();
        if (!note.empty()) std::cerr << note << "\n";
        if (!threadsNote.empty()) std::cerr << threadsNote << "\n";
        return su.anim ? runAnimation(c, su, hook, isaLine) : runBands(c, su, fa, hook, isaLine);
    }

    // Every rank sets up; rank 0 reports every rank's failure, then all stop.
    Setup su;
    std::string error;
    try {
        su = makeSetup(args, fa, out, aov, c.root());
    } catch (const std::exception& e) {
        error = e.what();
    }
    const int rootIsa = c.broadcastInt(error.empty() ? int(su.isa) : -1);
    if (error.empty() && rootIsa >= 0) {
        if (su.rankIsa == RankIsa::Same) {
            if (!cpuHasIsa(Isa(rootIsa)))
                error = std::string("rank 0 picked ISA ") + isaName(Isa(rootIsa)) +
                        ", which this rank's CPU cannot run (" + cpuIsaReport() +
                        "); pass --isa with an ISA every rank has, or --rank-isa own";
            else
                su.isa = Isa(rootIsa);
        }
        su.opt.isaAuto = false;
        su.opt.isa = su.isa;
    }
    if (error.empty() && (hook.matches("load", c.rank(), -1) || hook.matches("load", c.rank(), 0)))
        error = "cannot load the scene: failure injected by SDFMARCH_TEST_FAIL";
    const std::vector<std::string> all = c.gatherText(error.empty() ? "ok " + std::to_string(int(su.isa)) : "error " + error);
    int failed = 0;
    std::vector<int> isas;
    if (c.root()) {
        std::cout.flush();
        for (std::size_t r = 0; r < all.size(); ++r) {
            if (all[r].rfind("error ", 0) == 0) {
                std::cerr << "error: rank " << r << ": " << all[r].substr(6) << std::endl;
                ++failed;
            } else {
                isas.push_back(std::atoi(all[r].c_str() + 3));
            }
        }
    }
    if (c.broadcastInt(failed) > 0) {
        c.finish();
        return kExitError;
    }
    const std::string isaLine = c.root() ? isaText(isas, su.rankIsa) : "";
    const std::string note = args.shadowsNote(), threadsNote = args.threadsNote();
    if (c.root() && !note.empty()) std::cerr << note << "\n";
    if (c.root() && !threadsNote.empty()) std::cerr << threadsNote << "\n";
    const int code = su.anim ? runAnimation(c, su, hook, isaLine) : runBands(c, su, fa, hook, isaLine);
    c.finish();
    return code;
}

}  // namespace sdfmarch::cli
