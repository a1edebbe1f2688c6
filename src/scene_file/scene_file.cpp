// LoadedScene, its render entry points and the scene builder.
#include "sdfmarch/scene_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "loader.hpp"
#include "settings_by_name.hpp"
#include "sdfmarch/detail/packet/packet_scene_units.hpp"
#include "tape/prune_trace.hpp"
#include "tape/tape_interpreter.hpp"

// The tape scene's packet kernels are the library's own units (tape_*.cpp).
SDFMARCH_PACKET_SCENE_UNITS(sdfmarch::detail::TapeScene)

namespace sdfmarch {

bool SceneBounds::finite() const {
    return std::isfinite(lo.x) && std::isfinite(lo.y) && std::isfinite(lo.z) && std::isfinite(hi.x) &&
           std::isfinite(hi.y) && std::isfinite(hi.z);
}

namespace {
constexpr std::size_t kMaxFileBytes = std::size_t(64) << 20;

std::string stem(const std::string& path) {
    std::size_t s = path.find_last_of('/');
    std::string n = s == std::string::npos ? path : path.substr(s + 1);
    if (n.size() > 5 && n.compare(n.size() - 5, 5, ".json") == 0) n.resize(n.size() - 5);
    return n;
}
}  // namespace

LoadedScene LoadedScene::fromString(const std::string& json, const std::string& sourceName) {
    if (json.size() > kMaxFileBytes)
        throw SceneError(sourceName + ": the file is larger than " + std::to_string(kMaxFileBytes >> 20) + " MB");
    auto p = std::make_shared<detail::SceneProgram>();
    static std::atomic<uint64_t> loads{0};
    p->serial = ++loads;
    detail::loadProgram(json, sourceName, *p);
    if (p->name.empty()) p->name = stem(sourceName);
    try {
        detail::compileTape(*p);
    } catch (const std::length_error& e) {
        throw SceneError(sourceName + ": scene: too large to compile (" + e.what() + ")");
    }
    p->bounds = detail::computeBounds(*p);
    p->regions = detail::RegionTapes::forScene(*p);
    if (!p->regions) detail::compileTapeParts(*p);  // (pruned cells leave out far children already)
    return LoadedScene(std::move(p));
}

namespace {
// What a file that is not a regular file is, for the message refusing it.
const char* fileKind(mode_t m) {
    if (S_ISDIR(m)) return "a directory";
    if (S_ISFIFO(m)) return "a FIFO (named pipe)";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

struct Fd {
    int fd;
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
};
}  // namespace

LoadedScene LoadedScene::fromFile(const std::string& path) {
    // Stat first and open without blocking: a FIFO or a device is refused, never waited on or read.
    struct stat st;
    if (::stat(path.c_str(), &st) != 0)
        throw SceneError(path + ": cannot open the scene file (" + std::strerror(errno) + ")");
    if (!S_ISREG(st.st_mode))
        throw SceneError(path + ": not a scene file: " + fileKind(st.st_mode) + ", not a regular file");
    const Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)};
    if (f.fd < 0) throw SceneError(path + ": cannot open the scene file (" + std::strerror(errno) + ")");
    // The path may have changed between stat and open: check what was opened.
    if (::fstat(f.fd, &st) != 0) throw SceneError(path + ": cannot read the scene file (" + std::strerror(errno) + ")");
    if (!S_ISREG(st.st_mode))
        throw SceneError(path + ": not a scene file: " + fileKind(st.st_mode) + ", not a regular file");
    if (std::uint64_t(st.st_size) > kMaxFileBytes)
        throw SceneError(path + ": the file is larger than " + std::to_string(kMaxFileBytes >> 20) + " MB");
    // Read to the end (the file may have grown since fstat), never past the limit.
    std::string text(std::size_t(st.st_size) + 1, '\0');
    std::size_t got = 0;
    for (;;) {
        if (got == text.size()) {
            if (text.size() > kMaxFileBytes)
                throw SceneError(path + ": the file is larger than " + std::to_string(kMaxFileBytes >> 20) + " MB");
            text.resize(std::min(text.size() * 2, kMaxFileBytes + 1));
        }
        const ssize_t r = ::read(f.fd, &text[got], text.size() - got);
        if (r < 0) {
            if (errno == EINTR) continue;
            throw SceneError(path + ": cannot read the scene file (" + std::strerror(errno) + ")");
        }
        if (r == 0) break;
        got += std::size_t(r);
    }
    text.resize(got);
    return fromString(text, path);
}

const std::string& LoadedScene::name() const { return p_->name; }
const std::string& LoadedScene::source() const { return p_->source; }
bool LoadedScene::hasCamera() const { return p_->hasCamera; }
Camera LoadedScene::camera() const {
    if (!p_) throw std::logic_error("LoadedScene::camera(): the scene was moved from (it holds no scene any more)");
    return p_->hasCamera ? p_->camera : Camera::heroDefault();
}
void LoadedScene::applySettings(RenderSettings& s) const {
    for (const auto& kv : p_->settings) detail::applySettingText(s, kv.first, kv.second);
}
std::size_t LoadedScene::nodeCount() const { return p_->nodes.size(); }
std::size_t LoadedScene::primitiveCount() const { return p_->primitives; }
std::size_t LoadedScene::tapeLength() const { return p_->tape.size(); }
std::size_t LoadedScene::materialCount() const { return p_->materials.size(); }
SceneBounds LoadedScene::bounds() const { return p_->bounds; }
std::string LoadedScene::tapeListing() const { return detail::tapeText(p_->tape); }
uint64_t LoadedScene::fieldKey() const { return p_->serial; }

namespace {
std::vector<detail::TapeInstr> prunedTape(const detail::SceneProgram& g, const Float3& lo, const Float3& hi) {
    if (!(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z))
        throw std::invalid_argument("pruned tape: the box's lo must not exceed its hi on any axis");
    std::vector<detail::TapeInstr> tape, dist;
    detail::compilePrunedTapes(g, lo, hi, tape, dist);
    return tape;
}
}  // namespace

std::size_t LoadedScene::prunedTapeLength(const Float3& lo, const Float3& hi) const {
    return prunedTape(*p_, lo, hi).size();
}
std::string LoadedScene::prunedTapeListing(const Float3& lo, const Float3& hi) const {
    return detail::tapeText(prunedTape(*p_, lo, hi));
}
LoadedScene::PrunedTapeStats LoadedScene::prunedTapeStats() const {
    PrunedTapeStats r;
    if (!p_->regions) return r;
    const detail::RegionTapeStats s = p_->regions->stats();
    r.available = true;
    r.cells = s.cells;
    r.distinct = s.distinct;
    r.instructions = s.instructions;
    r.fullLength = s.fullLength;
    r.outerCells = s.outerCells;
    r.bytes = s.bytes;
    r.maxLevel = s.maxLevel;
    r.deepest = s.deepest;
    return r;
}

namespace {
// The packet width a render's ISA gives its compiled tapes; false for the scalar renderer.
bool jitTargetOf(Isa isa, detail::JitTarget& t) {
    switch (isa) {
        case Isa::SSE4: t = detail::JitTarget::Sse4; return true;
        case Isa::AVX2: t = detail::JitTarget::Avx2; return true;
        case Isa::AVX512: t = detail::JitTarget::Avx512; return true;
        case Isa::Scalar: break;
    }
    return false;
}
// The scene as the render's packets run it: pruned tapes and compiled code as the settings say.
detail::TapeScene tapeSceneFor(const LoadedScene& scene, const RenderSettings& settings, const RenderOptions& options) {
    detail::TapeScene ts(scene.program(), settings.pruneTapes);
    detail::JitTarget t = detail::JitTarget::Sse4;
    if (settings.tapeJit && jitTargetOf(detail::resolveIsa(options, true), t)) ts.useJit(t);
    return ts;
}
}  // namespace

RenderStats render(const LoadedScene& scene, const Camera& camera, const RenderSettings& settings,
                   const RenderTarget& target, const RenderOptions& options) {
    const detail::TapeScene ts = tapeSceneFor(scene, settings, options);
    return render(ts, camera, settings, target, options);
}

RenderStats renderTile(const LoadedScene& scene, const Camera& camera, const RenderSettings& settings, const Tile& tile,
                       const RenderTarget& target, const RenderOptions& options) {
    const detail::TapeScene ts = tapeSceneFor(scene, settings, options);
    return renderTile(ts, camera, settings, tile, target, options);
}

std::string tapeJitReport() {
    std::string yes, no;
    for (Isa isa : {Isa::SSE4, Isa::AVX2, Isa::AVX512}) {
        detail::JitTarget t = detail::JitTarget::Sse4;
        jitTargetOf(isa, t);
        std::string why;
        if (!cpuHasIsa(isa)) why = "not on this CPU";
        else if (!detail::tapeJitWorks(t, &why)) {}
        else {
            yes += std::string(yes.empty() ? "" : ", ") + isaName(isa);
            continue;
        }
        no += std::string(no.empty() ? "" : "; ") + isaName(isa) + ": " + why;
    }
    std::string r = yes.empty() ? "interpreter only" : "compiled for " + yes + " (x86 code made at the first render, xbyak)";
    if (!no.empty()) r += ", interpreter for " + no;
    return r;
}

std::string LoadedScene::tapePath(Isa isa, bool jit) const {
    detail::JitTarget t = detail::JitTarget::Sse4;
    if (!jitTargetOf(isa, t)) return "tree walk (scalar oracle)";
    if (!jit) return "interpreter (tape-jit off)";
    detail::TapeScene ts(*p_);
    if (!ts.useJit(t)) return "interpreter (" + p_->jit->get(*p_, t).why + ")";
    std::string r = std::string("compiled (") + detail::jitTargetName(t) + ")";
    if (p_->regions) r += "; pruned cells: interpreter";  // (with RenderSettings::pruneTapes)
    return r;
}

namespace {
void needIsa(Isa isa) {
    if (!cpuHasIsa(isa))
        throw std::invalid_argument(std::string("ISA ") + isaName(isa) + " is not available on this CPU or in this build");
}
}  // namespace

void sampleField(const LoadedScene& scene, Isa isa, const float* x, const float* y, const float* z, std::size_t n,
                 float* d, float* id, float* dist, bool pruned, bool jit) {
    const detail::SceneProgram& g = scene.program();
    needIsa(isa);
    switch (isa) {
        case Isa::SSE4: return isa_sse4::tapeSample(g, x, y, z, n, d, id, dist, pruned, jit);
        case Isa::AVX2: return isa_avx2::tapeSample(g, x, y, z, n, d, id, dist, pruned, jit);
        case Isa::AVX512: return isa_avx512::tapeSample(g, x, y, z, n, d, id, dist, pruned, jit);
        case Isa::Scalar: break;
    }
    const detail::TapeScene ts(g);
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3<float> p(x[i], y[i], z[i]);
        const Dist<float> r = sceneMap(ts, p);
        d[i] = r.d;
        id[i] = r.id;
        if (dist) dist[i] = fieldDistance(ts, p);
    }
}

void detail::sampleTape(const detail::SceneProgram& prog, const std::vector<detail::TapeInstr>& tape, Isa isa,
                        const float* x, const float* y, const float* z, std::size_t n, float* d, float* id, float* dist) {
    if (tape.empty() || tape.back().op != detail::OpEnd) throw std::invalid_argument("sampleTape: a tape ends in OpEnd");
    needIsa(isa);
    detail::SceneProgram p;  // the tapes and materials alone: what the tape scene reads
    p.tape = tape;
    p.distTape = detail::distanceOnly(tape);
    p.materials = prog.materials;
    switch (isa) {
        case Isa::SSE4: return isa_sse4::tapeSample(p, x, y, z, n, d, id, dist, false, false);
        case Isa::AVX2: return isa_avx2::tapeSample(p, x, y, z, n, d, id, dist, false, false);
        case Isa::AVX512: return isa_avx512::tapeSample(p, x, y, z, n, d, id, dist, false, false);
        case Isa::Scalar: break;
    }
    throw std::invalid_argument("sampleTape: a packet ISA");
}

void sampleAlbedo(const LoadedScene& scene, Isa isa, const float* x, const float* y, const float* z, const float* id,
                  std::size_t n, float* rgb) {
    const detail::SceneProgram& g = scene.program();
    needIsa(isa);
    switch (isa) {
        case Isa::SSE4: return isa_sse4::tapeAlbedo(g, x, y, z, id, n, rgb);
        case Isa::AVX2: return isa_avx2::tapeAlbedo(g, x, y, z, id, n, rgb);
        case Isa::AVX512: return isa_avx512::tapeAlbedo(g, x, y, z, id, n, rgb);
        case Isa::Scalar: break;
    }
    const detail::TapeScene ts(g);
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3<float> a = sceneAlbedo(ts, Vec3<float>(x[i], y[i], z[i]), id[i]);
        rgb[i * 3] = a.x;
        rgb[i * 3 + 1] = a.y;
        rgb[i * 3 + 2] = a.z;
    }
}

// ---------------------------------------------------------------- builder

using ojson = nlohmann::ordered_json;

struct SceneNode::Impl {
    ojson j;
};

struct SceneBuilder::Data {
    std::string name;
    ojson materials = ojson::object();
    ojson camera;
    ojson settings = ojson::object();
};

namespace {
SceneNode make(ojson j) {
    SceneNode n;
    auto impl = std::make_shared<SceneNode::Impl>();
    impl->j = std::move(j);
    n.impl = impl;
    return n;
}
// Numbers are written so that they read back as the same float.
double exact(float v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", double(v));
    return std::strtod(b, nullptr);
}
ojson vec(Float3 v) { return ojson::array({exact(v.x), exact(v.y), exact(v.z)}); }
ojson prim(const char* type) { return ojson{{"type", type}}; }
const ojson& body(const SceneNode& n) {
    static const ojson empty;
    return n.impl ? n.impl->j : empty;
}
ojson kids(const std::vector<SceneNode>& cs) {
    ojson a = ojson::array();
    for (const SceneNode& c : cs) a.push_back(body(c));
    return a;
}
SceneNode combo(const char* type, const std::vector<SceneNode>& cs, float k = 0, bool smooth = false) {
    ojson j = prim(type);
    if (smooth) j["k"] = exact(k);
    j["children"] = kids(cs);
    return make(std::move(j));
}
SceneNode modifier(const char* type, const char* key, ojson value, const SceneNode& child) {
    ojson j = prim(type);
    j[key] = std::move(value);
    j["child"] = body(child);
    return make(std::move(j));
}
}  // namespace

SceneNode::SceneNode() = default;
SceneNode SceneNode::withMaterial(const std::string& name) const {
    ojson j = body(*this);
    j["material"] = name;
    return make(std::move(j));
}

SceneBuilder::SceneBuilder() : d_(std::make_shared<Data>()) {}

SceneNode SceneBuilder::sphere(float r) { ojson j = prim("sphere"); j["radius"] = exact(r); return make(j); }
SceneNode SceneBuilder::box(Float3 h) { ojson j = prim("box"); j["half-size"] = vec(h); return make(j); }
SceneNode SceneBuilder::roundBox(Float3 h, float r) {
    ojson j = prim("round-box"); j["half-size"] = vec(h); j["radius"] = exact(r); return make(j);
}
SceneNode SceneBuilder::boxFrame(Float3 h, float e) {
    ojson j = prim("box-frame"); j["half-size"] = vec(h); j["edge"] = exact(e); return make(j);
}
SceneNode SceneBuilder::torus(float R, float r) {
    ojson j = prim("torus"); j["major-radius"] = exact(R); j["minor-radius"] = exact(r); return make(j);
}
SceneNode SceneBuilder::cylinder(float h, float r) {
    ojson j = prim("cylinder"); j["half-height"] = exact(h); j["radius"] = exact(r); return make(j);
}
SceneNode SceneBuilder::capsule(Float3 a, Float3 b, float r) {
    ojson j = prim("capsule"); j["a"] = vec(a); j["b"] = vec(b); j["radius"] = exact(r); return make(j);
}
SceneNode SceneBuilder::cone(float h, float r1, float r2) {
    ojson j = prim("cone"); j["half-height"] = exact(h); j["radius-bottom"] = exact(r1); j["radius-top"] = exact(r2);
    return make(j);
}
SceneNode SceneBuilder::octahedron(float s) { ojson j = prim("octahedron"); j["size"] = exact(s); return make(j); }
SceneNode SceneBuilder::plane(Float3 n, float h) {
    ojson j = prim("plane"); j["normal"] = vec(n); j["offset"] = exact(h); return make(j);
}
SceneNode SceneBuilder::ellipsoid(Float3 r) { ojson j = prim("ellipsoid"); j["radii"] = vec(r); return make(j); }
SceneNode SceneBuilder::unionOf(const std::vector<SceneNode>& c) { return combo("union", c); }
SceneNode SceneBuilder::intersectionOf(const std::vector<SceneNode>& c) { return combo("intersection", c); }
SceneNode SceneBuilder::subtraction(const std::vector<SceneNode>& c) { return combo("subtraction", c); }
SceneNode SceneBuilder::smoothUnion(float k, const std::vector<SceneNode>& c) { return combo("smooth-union", c, k, true); }
SceneNode SceneBuilder::smoothIntersection(float k, const std::vector<SceneNode>& c) {
    return combo("smooth-intersection", c, k, true);
}
SceneNode SceneBuilder::smoothSubtraction(float k, const std::vector<SceneNode>& c) {
    return combo("smooth-subtraction", c, k, true);
}
SceneNode SceneBuilder::translate(Float3 o, const SceneNode& c) { return modifier("translate", "offset", vec(o), c); }
SceneNode SceneBuilder::rotate(Float3 axis, float degrees, const SceneNode& c) {
    ojson j = prim("rotate");
    j["axis"] = vec(axis);
    j["degrees"] = exact(degrees);
    j["child"] = body(c);
    return make(j);
}
SceneNode SceneBuilder::rotateEuler(Float3 d, const SceneNode& c) { return modifier("rotate", "euler", vec(d), c); }
SceneNode SceneBuilder::scale(float f, const SceneNode& c) { return modifier("scale", "factor", exact(f), c); }
SceneNode SceneBuilder::mirror(const std::string& axes, const SceneNode& c) { return modifier("mirror", "axes", axes, c); }
SceneNode SceneBuilder::round(float r, const SceneNode& c) { return modifier("round", "radius", exact(r), c); }
SceneNode SceneBuilder::onion(float t, const SceneNode& c) { return modifier("onion", "thickness", exact(t), c); }
SceneNode SceneBuilder::repeat(Float3 p, const SceneNode& c) { return modifier("repeat", "period", vec(p), c); }
SceneNode SceneBuilder::repeatLimited(Float3 p, Float3 n, const SceneNode& c) {
    ojson j = prim("repeat");
    j["period"] = vec(p);
    j["count"] = vec(n);
    j["child"] = body(c);
    return make(j);
}

namespace {
void withId(ojson& m, int id) {
    if (id >= 0) m["id"] = id;
}
}  // namespace

void SceneBuilder::solid(const std::string& name, Float3 c, int id) {
    ojson m{{"type", "solid"}, {"color", vec(c)}};
    withId(m, id);
    d_->materials[name] = m;
}
void SceneBuilder::checker(const std::string& name, Float3 a, Float3 b, float scale, int id) {
    ojson m{{"type", "checker"}, {"a", vec(a)}, {"b", vec(b)}, {"scale", exact(scale)}};
    withId(m, id);
    d_->materials[name] = m;
}
void SceneBuilder::stripes(const std::string& name, Float3 a, Float3 b, float freq, Float3 dir, int id) {
    ojson m{{"type", "stripes"}, {"a", vec(a)}, {"b", vec(b)}, {"frequency", exact(freq)}, {"direction", vec(dir)}};
    withId(m, id);
    d_->materials[name] = m;
}
void SceneBuilder::palette(const std::string& name, Float3 a, Float3 b, Float3 c, Float3 d, Float3 dir, float gain,
                           int id) {
    ojson m{{"type", "palette"}, {"a", vec(a)}, {"b", vec(b)}, {"c", vec(c)}, {"d", vec(d)}, {"direction", vec(dir)},
            {"gain", exact(gain)}};
    withId(m, id);
    d_->materials[name] = m;
}
void SceneBuilder::setName(const std::string& name) { d_->name = name; }
void SceneBuilder::setCamera(const Camera& c) {
    d_->camera = ojson{{"eye", vec(c.ro)}, {"target", vec(c.ta)}, {"up", vec(c.worldUp)}, {"fov", exact(c.fov)}};
}
void SceneBuilder::setting(const std::string& name, const std::string& value) {
    const detail::SettingKind k = detail::settingKind(name);
    if (k == detail::SettingKind::Number) {
        char* end = nullptr;
        const double v = std::strtod(value.c_str(), &end);
        if (value.empty() || *end != '\0') throw SceneError("<builder>: settings." + name + ": expected a number, got '" + value + "'");
        d_->settings[name] = v;
    } else {
        d_->settings[name] = value;
    }
}

std::string SceneBuilder::toJson(const SceneNode& root) const {
    ojson doc;
    doc["sdfmarch"] = 1;
    if (!d_->name.empty()) doc["name"] = d_->name;
    if (!d_->camera.is_null()) doc["camera"] = d_->camera;
    if (!d_->settings.empty()) doc["settings"] = d_->settings;
    if (!d_->materials.empty()) doc["materials"] = d_->materials;
    doc["scene"] = body(root);
    return doc.dump(2) + "\n";
}

LoadedScene SceneBuilder::build(const SceneNode& root) const {
    return LoadedScene::fromString(toJson(root), d_->name.empty() ? "<builder>" : "<builder " + d_->name + ">");
}

}  // namespace sdfmarch
