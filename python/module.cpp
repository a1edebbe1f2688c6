// sdfmarch._core: the Python module (pybind11). Scenes (built-in or scene
// files), cameras, settings by name, renders into NumPy arrays with every AOV,
// statistics, the equivalence figures and the CPU's ISAs. Renders release the
// GIL and run on the library's threads. Image files are apart (sdfmarch.image,
// which loads OpenImageIO only when imported).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "sdfmarch/scene_file.hpp"
#include "sdfmarch/builtin.hpp"
#include "sdfmarch/compare.hpp"
#include "sdfmarch/render.hpp"
#include "sdfmarch/settings.hpp"

namespace py = pybind11;
using namespace sdfmarch;

namespace sdfpy {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string typeName(const py::handle& h) { return py::str(py::type::handle_of(h).attr("__name__")).cast<std::string>(); }

// Setting name -> Python keyword spelling: shadow-k -> shadow_k.
std::string pyName(std::string n) {
    std::replace(n.begin(), n.end(), '-', '_');
    return n;
}

// Settings by name are the library's (settings.hpp), so every message is the
// CLI's, with the setting names in the keywords' spelling (shadow_k, not
// shadow-k): each whole-word setting name in `msg` is rewritten.
std::string pySpelling(std::string msg) {
    auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'; };
    for (const SettingName& sn : settingNames()) {
        const std::string& n = sn.name;
        if (n.find('-') == std::string::npos) continue;
        for (std::size_t at = msg.find(n); at != std::string::npos; at = msg.find(n, at + n.size())) {
            const bool before = at == 0 || !word(msg[at - 1]);
            const bool after = at + n.size() == msg.size() || !word(msg[at + n.size()]);
            if (before && after) msg.replace(at, n.size(), pyName(n));
        }
    }
    return msg;
}

// Runs f(), raising the library's std::invalid_argument as ValueError in the keywords' spelling.
template <class F>
auto pySettingErrors(F&& f) -> decltype(f()) {
    try {
        return f();
    } catch (const std::invalid_argument& e) {
        throw py::value_error(pySpelling(e.what()));
    }
}

bool knownSetting(const std::string& name) {
    for (const SettingName& n : settingNames())
        if (n.name == name) return true;
    return false;
}

[[noreturn]] void unknownSetting(const std::string& given) {
    std::string names;
    for (const SettingName& n : settingNames()) names += (names.empty() ? "" : ", ") + pyName(n.name);
    throw py::value_error("unknown setting '" + given + "': expected one of " + names);
}

// Python keyword spelling -> setting name: shadow_k -> shadow-k.
std::string settingName(std::string n) {
    std::replace(n.begin(), n.end(), '_', '-');
    return n;
}

// Sets the setting the user called `given` (shadow_k or shadow-k).
void setSetting(RenderSettings& s, const std::string& given, const std::string& value) {
    const std::string name = settingName(given);
    if (!knownSetting(name)) unknownSetting(given);
    pySettingErrors([&] { applySetting(s, name, value); });
}

// ---------------------------------------------------------------- values <-> setting text

// The text the CLI would be given for a Python value: str as is, int in
// decimal, float as Python's repr (shortest round trip), a sequence as its
// items joined by commas ("x,y,z", or a stage list).
std::string valueText(const py::handle& v, const std::string& cliName) {
    const std::string name = pyName(cliName);
    if (py::isinstance<py::bool_>(v))
        throw py::type_error("setting " + name + ": expected a number, a string or a sequence, got a bool");
    if (py::isinstance<py::str>(v)) return v.cast<std::string>();
    const py::object o = py::reinterpret_borrow<py::object>(v);
    const bool isFloat = py::isinstance<py::float_>(v), isInt = py::isinstance<py::int_>(v);
    if (!isFloat && !isInt && py::hasattr(v, "__iter__") && py::len_hint(v) != 0) {  // "x,y,z", a stage list, an array
        std::string out;
        for (const py::handle& item : v) {
            if (!py::isinstance<py::str>(item) && py::isinstance<py::sequence>(item))
                throw py::type_error("setting " + name + ": expected a flat sequence");
            out += (out.empty() ? "" : ",") + valueText(item, cliName);
        }
        return out;
    }
    if (isInt || (!isFloat && py::hasattr(v, "__index__")))
        return py::str(py::int_(o)).cast<std::string>();     // ints, numpy integers
    if (isFloat || py::hasattr(v, "__float__"))
        return py::repr(py::float_(o)).cast<std::string>();  // floats, numpy floats
    throw py::type_error("setting " + name + ": expected a number, a string or a sequence, got " + typeName(v));
}

const SettingField* findField(const std::string& name) {
    for (const SettingField& f : settingFields())
        if (name == f.name) return &f;
    return nullptr;
}

// Every setting name, in the order several are applied together (the CLI's:
// the numeric table first, then the enumerations, stages before shadows).
const std::vector<std::string>& allNames() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> v;
        for (const SettingName& n : settingNames()) v.push_back(n.name);
        return v;
    }();
    return names;
}

// A float setting as the Python float of its shortest decimal (0.1f -> 0.1, not
// 0.10000000149): the value reads back through valueText to the same float.
py::float_ shortFloat(float v) {
    char b[48];
    for (int p = 6; p <= 9; ++p) {
        std::snprintf(b, sizeof b, "%.*g", p, double(v));
        if (std::strtof(b, nullptr) == v || std::isnan(v)) break;
    }
    return py::float_(std::strtod(b, nullptr));
}

py::object settingValue(const RenderSettings& s, const std::string& name) {
    if (const SettingField* f = findField(name)) {
        if (f->kind == SettingField::Int) return py::int_(s.*(f->intField));
        if (f->kind == SettingField::Float) return shortFloat(s.*(f->floatField));
        const Float3 v = s.*(f->vecField);
        return py::make_tuple(shortFloat(v.x), shortFloat(v.y), shortFloat(v.z));
    }
    if (!knownSetting(name)) unknownSetting(pyName(name));
    return py::str(settingText(s, name));  // an enumeration
}

// Applies a dict of settings in the canonical order (so the result does not
// depend on the order of keywords, exactly like the CLI's options).
void applyAll(RenderSettings& s, const py::dict& kw) {
    std::vector<std::pair<std::string, py::handle>> items;
    for (const auto& kv : kw) {
        const std::string given = kv.first.cast<std::string>();
        if (!knownSetting(settingName(given))) unknownSetting(given);
        items.emplace_back(settingName(given), kv.second);
    }
    const std::vector<std::string>& order = allNames();
    auto rank = [&](const std::string& n) {
        return std::size_t(std::find(order.begin(), order.end(), n) - order.begin());
    };
    std::stable_sort(items.begin(), items.end(), [&](const auto& a, const auto& b) { return rank(a.first) < rank(b.first); });
    RenderSettings t = s;
    for (const auto& [name, value] : items) setSetting(t, name, valueText(value, name));
    s = t;
}

// ---------------------------------------------------------------- scenes

struct PyScene {
    bool builtin = true;
    SceneId id = SceneId::Hero;
    std::shared_ptr<LoadedScene> loaded;
    std::string name() const {
        if (!builtin) return loaded->name();
        return sceneName(id);
    }
    Camera camera() const {
        if (!builtin) return loaded->camera();
        return defaultCamera(id);
    }
    RenderSettings settings() const {
        RenderSettings s;
        if (!builtin) loaded->applySettings(s);
        return s;
    }
    template <class F>
    auto visit(F&& f) const {
        if (!builtin) return f(*loaded);
        switch (id) {
            case SceneId::Grid: return f(SphereGridScene{});
            case SceneId::Rings: return f(RingsScene{});
            case SceneId::Hero: break;
        }
        return f(HeroScene{});
    }
};

PyScene builtinScene(const std::string& name) {
    PyScene s;
    if (!parseScene(name, s.id)) {
        std::string names;
        for (const SceneInfo& i : builtinScenes()) names += (names.empty() ? "" : ", ") + std::string(i.name);
        throw py::value_error("unknown scene '" + name + "': expected one of " + names + " (see sdfmarch.scenes())");
    }
    return s;
}

PyScene sceneArg(const py::handle& h) {
    if (py::isinstance<py::str>(h)) return builtinScene(h.cast<std::string>());
    if (!py::isinstance<PyScene>(h))
        throw py::type_error("scene: expected a sdfmarch.Scene or a built-in scene name, got " + typeName(h));
    return h.cast<PyScene>();
}

Camera cameraArg(const py::object& o, const PyScene& scene) {
    if (o.is_none()) return scene.camera();
    if (!py::isinstance<Camera>(o))
        throw py::type_error("camera: expected a sdfmarch.Camera or None, got " + typeName(o));
    return o.cast<Camera>();
}

RenderSettings settingsArg(const py::object& o, const PyScene& scene) {
    if (o.is_none()) return scene.settings();
    if (!py::isinstance<RenderSettings>(o))
        throw py::type_error("settings: expected a sdfmarch.Settings or None, got " + typeName(o));
    return o.cast<RenderSettings>();
}

// A number argument (radius, yaw, ...): TypeError naming it when it is not one.
float floatArg(const py::object& o, const char* what) {
    if (py::isinstance<py::bool_>(o) || py::isinstance<py::str>(o) || !py::hasattr(o, "__float__"))
        throw py::type_error(std::string(what) + ": expected a number, got " + typeName(o));
    return float(py::float_(o).cast<double>());
}

// A file name: str, or os.PathLike (pathlib.Path), or bytes.
std::string pathArg(const py::object& o, const char* what) {
    if (!py::isinstance<py::str>(o) && !py::isinstance<py::bytes>(o) && !py::hasattr(o, "__fspath__"))
        throw py::type_error(std::string(what) + ": expected a str or an os.PathLike, got " + typeName(o));
    return py::module_::import("os").attr("fsdecode")(o).cast<std::string>();
}

// Runs work() (a render honouring `cancel`) on a thread of its own while the
// calling thread waits with the GIL released and checks for signals every
// 10 ms: a signal whose handler raises (Ctrl-C: KeyboardInterrupt) sets the
// flag, the render stops after the tiles in flight, and that exception is
// raised here. A render thread is needed because Python runs signal handlers
// only on the main thread, which must therefore stay free to run them.
template <class F>
auto interruptible(std::atomic<bool>& cancel, F&& work) -> decltype(work()) {
    using R = decltype(work());
    std::optional<R> result;
    std::exception_ptr failure;
    bool interrupted = false;
    {
        py::gil_scoped_release nogil;
        std::mutex m;
        std::condition_variable cv;
        bool done = false;
        std::thread t([&] {
            try {
                result.emplace(work());
            } catch (...) {
                failure = std::current_exception();
            }
            std::lock_guard<std::mutex> lock(m);
            done = true;
            cv.notify_all();
        });
        std::unique_lock<std::mutex> lock(m);
        while (!cv.wait_for(lock, std::chrono::milliseconds(10), [&] { return done; })) {
            if (interrupted) continue;
            lock.unlock();
            {
                py::gil_scoped_acquire gil;
                interrupted = PyErr_CheckSignals() != 0;  // the handler's exception stays set
            }
            if (interrupted) cancel.store(true);
            lock.lock();
        }
        lock.unlock();
        t.join();
    }
    if (interrupted) throw py::error_already_set();
    if (failure) std::rethrow_exception(failure);
    return std::move(*result);
}

// ---------------------------------------------------------------- cameras

Float3 vec3Arg(const py::handle& v, const std::string& what) {
    if (py::isinstance<py::str>(v)) return parseFloat3(v.cast<std::string>(), what);
    std::vector<float> c;
    try {
        for (const py::handle& x : v) c.push_back(x.cast<float>());
    } catch (const py::cast_error&) {
        c.clear();
        c.resize(4);
    }
    if (c.size() != 3)
        throw py::value_error(what + ": expected three numbers x,y,z, got " + py::repr(v).cast<std::string>());
    return {c[0], c[1], c[2]};
}

// The orbit numbers of a camera, as the CLI recovers them from a scene's
// default camera (src/cli/options.cpp, orbitDefaults: rounded to 1e-4), so an
// orbit with some numbers given matches the CLI's `--yaw ...` byte for byte.
struct Orbit {
    Float3 target;
    float radius, yaw, pitch, fov;
};
double round4(double v) {
    double r = std::round(v * 1e4) / 1e4;
    return r == 0.0 ? 0.0 : r;
}
Orbit orbitOf(const Camera& cam) {
    const double dx = double(cam.ro.x) - cam.ta.x, dy = double(cam.ro.y) - cam.ta.y, dz = double(cam.ro.z) - cam.ta.z;
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
    return {cam.ta, float(round4(r)), float(round4(std::atan2(dx, dz) * 180.0 / kPi)),
            float(round4(std::asin(std::clamp(dy / r, -1.0, 1.0)) * 180.0 / kPi)), float(round4(cam.fov))};
}

Camera checked(const Camera& c) {
    cameraBasis(c);  // std::invalid_argument on a degenerate camera -> ValueError, the library's text
    return c;
}

// ---------------------------------------------------------------- options

RenderOptions makeOptions(const std::string& isa, int threads, int tile, const std::string& packets,
                          const char* isaWhat = "isa") {
    RenderOptions o;
    if (!parseIsa(isa, o.isaAuto, o.isa))
        throw py::value_error("unknown ISA '" + isa + "': expected auto, scalar, sse4, avx2 or avx512");
    if (!o.isaAuto && !cpuHasIsa(o.isa))
        throw py::value_error(std::string(isaWhat) + " " + isa +
                              ": not available on this CPU or in this build (see sdfmarch.info())");
    if (!parsePacketMode(packets, o.packets))
        throw py::value_error("unknown packet mode '" + packets + "': expected stream or plain");
    o.threads = threads;
    o.tileSize = tile;
    return o;
}

// ---------------------------------------------------------------- statistics

struct PyStats {
    RenderStats st;
    std::string scene;
    int width = 0, height = 0, aa = 1;

    py::dict perStage(double (RenderStats::*f)(int) const) const {
        py::dict d;
        for (int k = 0; k < StageCount; ++k) d[stageName(k)] = (st.*f)(k);
        return d;
    }
    // The CLI's summary line of `sdfmarch render`.
    std::string summary() const {
        auto fmt = [](const char* f, double v) {
            char b[64];
            std::snprintf(b, sizeof b, f, v);
            return std::string(b);
        };
        const double secs = st.seconds > 0 ? st.seconds : 1e-9;
        std::string line = scene + " " + std::to_string(width) + "x" + std::to_string(height) + " aa" +
                           std::to_string(aa) + " " + isaName(st.isa) + "x" + std::to_string(st.lanes) + " " +
                           std::to_string(st.threads) + (st.threads == 1 ? " thread" : " threads") + ": " +
                           fmt("%.3f", st.seconds) + " s, " + fmt("%.2f", double(st.pixels) / secs / 1e6) +
                           " Mpx/s, steps/px " + fmt("%.2f", st.stepsPerPixel()) + ", samples/px";
        for (int k = 0; k < StageCount; ++k) line += std::string(" ") + stageName(k) + " " + fmt("%.2f", st.samplesPerPixel(k));
        return line;
    }
};

// ---------------------------------------------------------------- render

struct PyRender {
    py::array rgba, rgb;
    py::object aovs = py::none();
    PyStats stats;
    RenderSettings settings;
    Camera camera;
    PyScene scene;
};

template <class T>
py::array_t<T> image(int h, int w, int c) {
    if (c == 1) return py::array_t<T>({py::ssize_t(h), py::ssize_t(w)});
    return py::array_t<T>({py::ssize_t(h), py::ssize_t(w), py::ssize_t(c)});
}

struct Job {
    PyScene scene;
    Camera cam;
    RenderSettings s;
    RenderOptions opt;
};

Job makeJob(const py::handle& sceneObj, const py::object& camera, const py::object& settings, const py::dict& kw) {
    Job j;
    j.scene = sceneArg(sceneObj);
    j.s = settingsArg(settings, j.scene);
    applyAll(j.s, kw);
    pySettingErrors([&] { j.s.validate(); });
    j.cam = checked(cameraArg(camera, j.scene));
    return j;
}

PyRender renderPy(const py::handle& sceneObj, const py::object& camera, const py::object& settings, bool aovs,
                  const std::string& isa, int threads, int tile, const std::string& packets, const py::kwargs& kw) {
    Job j = makeJob(sceneObj, camera, settings, kw);
    j.opt = makeOptions(isa, threads, tile, packets);
    const int W = j.s.width, H = j.s.height;
    PyRender r;
    auto rgba = image<uint8_t>(H, W, 4);
    auto rgb = image<float>(H, W, 3);
    RenderTarget target;
    target.rgba8 = rgba.mutable_data();
    target.rgb = rgb.mutable_data();
    if (aovs) {
        py::dict d;
        auto t = image<float>(H, W, 1), n = image<float>(H, W, 3), al = image<float>(H, W, 3);
        auto sh = image<float>(H, W, 1), ao = image<float>(H, W, 1);
        auto id = image<int32_t>(H, W, 1);
        auto steps = image<uint32_t>(H, W, 1);
        target.aov.t = t.mutable_data();
        target.aov.normal = n.mutable_data();
        target.aov.albedo = al.mutable_data();
        target.aov.shadow = sh.mutable_data();
        target.aov.ao = ao.mutable_data();
        target.aov.id = id.mutable_data();
        target.aov.steps = steps.mutable_data();
        d["t"] = t, d["normal"] = n, d["id"] = id, d["albedo"] = al, d["shadow"] = sh, d["ao"] = ao, d["steps"] = steps;
        for (int k = 0; k < StageCount; ++k) {
            auto a = image<uint32_t>(H, W, 1);
            target.aov.samples[k] = a.mutable_data();
            d[("samples_" + std::string(stageName(k))).c_str()] = a;
        }
        r.aovs = d;
    }
    std::atomic<bool> cancel{false};
    j.opt.cancel = &cancel;
    r.stats.st = interruptible(cancel, [&] {
        return j.scene.visit([&](const auto& sc) { return render(sc, j.cam, j.s, target, j.opt); });
    });
    r.rgba = rgba;
    r.rgb = rgb;
    r.stats.scene = j.scene.name();
    r.stats.width = W, r.stats.height = H, r.stats.aa = j.s.aa;
    r.settings = j.s;
    r.camera = j.cam;
    r.scene = j.scene;
    return r;
}

py::dict comparePy(const py::handle& sceneObj, const py::object& camera, const py::object& settings,
                   const std::string& isaA, const std::string& isaB, int threads, int tile, const std::string& packets,
                   const py::kwargs& kw) {
    Job j = makeJob(sceneObj, camera, settings, kw);
    auto pinned = [&](const std::string& isa, const char* what) {
        RenderOptions o = makeOptions(isa, threads, tile, packets, what);
        if (o.isaAuto) o.isaAuto = false, o.isa = bestIsa();
        return o;
    };
    RenderOptions a = pinned(isaA, "isa_a"), b = pinned(isaB, "isa_b");
    std::atomic<bool> cancel{false};
    a.cancel = b.cancel = &cancel;
    const CompareReport rep = interruptible(cancel, [&] {
        return j.scene.visit([&](const auto& sc) { return compareBackends(sc, j.cam, j.s, a, b); });
    });
    py::dict d;
    d["isa_a"] = isaName(a.isa), d["isa_b"] = isaName(b.isa);
    d["samples"] = rep.samples, d["hit_id_mismatch"] = rep.hitIdMismatch, d["step_mismatch"] = rep.stepMismatch;
    d["allowed_hit_id_mismatch"] = rep.allowedHitIdMismatch(), d["allowed_step_mismatch"] = rep.allowedStepMismatch();
    d["hit_id_agreement"] = rep.hitIdAgreement(), d["step_agreement"] = rep.stepAgreement();
    d["pixels"] = rep.pixels, d["pixels_agreeing"] = rep.pixelsAgreeing;
    d["max_diff"] = rep.maxDiff, d["max_at"] = py::make_tuple(rep.maxX, rep.maxY, rep.maxChannel);
    d["mean_diff"] = rep.meanDiff, d["within_budget"] = rep.withinBudget(), d["text"] = rep.text();
    return d;
}

py::dict infoPy() {
    py::dict d;
    py::dict cpu;
    py::list avail;
    for (Isa i : {Isa::Scalar, Isa::SSE4, Isa::AVX2, Isa::AVX512})
        if (cpuHasIsa(i)) avail.append(isaName(i));
    const Isa best = bestIsa();
    d["available"] = avail;
    d["best"] = isaName(best);
    d["lanes"] = isaLanes(best);
    d["report"] = cpuIsaReport();
    d["scene_files"] = true;
    return d;
}

}  // namespace
}  // namespace sdfpy

PYBIND11_MODULE(_core, m) {
    using namespace sdfpy;
    m.doc() = "sdfmarch: render signed-distance-field scenes on the CPU into NumPy arrays";

    // ------------------------------------------------------------ Settings
    py::class_<RenderSettings> S(m, "Settings",
                                 "Every render setting, by the CLI's names (shadow-k or shadow_k), checked like the "
                                 "CLI: Settings(width=640, view='normals', light_dir=(1, 2, 0.5)).");
    S.def(py::init([](const py::kwargs& kw) {
              RenderSettings s;
              applyAll(s, kw);
              return s;
          }))
        .def("set",
             [](RenderSettings& s, const std::string& name, const py::handle& v) {
                 const std::string n = settingName(name);
                 setSetting(s, n, valueText(v, n));
             },
             py::arg("name"), py::arg("value"), "Sets one setting (ValueError with the CLI's message on a bad value).")
        .def("get", [](const RenderSettings& s, const std::string& name) { return settingValue(s, settingName(name)); })
        .def("__getitem__", [](const RenderSettings& s, const std::string& name) { return settingValue(s, settingName(name)); })
        .def("__setitem__",
             [](RenderSettings& s, const std::string& name, const py::handle& v) {
                 const std::string n = settingName(name);
                 setSetting(s, n, valueText(v, n));
             })
        .def("update", [](RenderSettings& s, const py::kwargs& kw) { applyAll(s, kw); })
        .def("validate", [](const RenderSettings& s) { pySettingErrors([&] { s.validate(); }); },
             "Checks the relations between settings (tmax > tmin, ...): ValueError with the CLI's message.")
        .def("copy", [](const RenderSettings& s) { return s; })
        .def("to_dict",
             [](const RenderSettings& s) {
                 py::dict d;
                 for (const std::string& n : allNames()) d[n.c_str()] = settingValue(s, n);
                 return d;
             })
        .def_static("names", [] { return allNames(); }, "Every setting name, in the order they are applied.")
        .def("__eq__",
             [](const RenderSettings& a, const RenderSettings& b) {
                 for (const std::string& n : allNames())
                     if (!settingValue(a, n).equal(settingValue(b, n))) return false;
                 return true;
             })
        .def("__repr__", [](const RenderSettings& s) {
            std::string out = "sdfmarch.Settings(";
            RenderSettings d;
            bool first = true;
            for (const std::string& n : allNames()) {
                py::object v = settingValue(s, n);
                if (v.equal(settingValue(d, n))) continue;
                std::string key = n;
                std::replace(key.begin(), key.end(), '-', '_');
                out += (first ? "" : ", ") + key + "=" + py::repr(v).cast<std::string>();
                first = false;
            }
            return out + ")";
        });
    for (const std::string& n : allNames()) {
        std::string attr = n;
        std::replace(attr.begin(), attr.end(), '-', '_');
        S.def_property(
            attr.c_str(), [n](const RenderSettings& s) { return settingValue(s, n); },
            [n](RenderSettings& s, const py::handle& v) { setSetting(s, n, valueText(v, n)); });
    }

    // ------------------------------------------------------------ Camera
    py::class_<Camera>(m, "Camera", "A pinhole camera (orbit or look-at); degenerate cameras raise ValueError.")
        .def_static(
            "orbit",
            [](const py::object& target, float radius, float yaw, float pitch, float fov) {
                return checked(Camera::orbit(vec3Arg(target, "target"), radius, yaw, pitch, fov));
            },
            py::arg("target") = py::make_tuple(0, 0, 0), py::arg("radius"), py::arg("yaw"), py::arg("pitch"),
            py::arg("fov") = 45.0f,
            "ro = target + radius * (cos(pitch) sin(yaw), sin(pitch), cos(pitch) cos(yaw)); degrees.")
        .def_static(
            "look_at",
            [](const py::object& from, const py::object& target, const py::object& up, float fov) {
                return checked(Camera::lookAt(vec3Arg(from, "look_from"), vec3Arg(target, "target"),
                                              vec3Arg(up, "up"), fov));
            },
            py::arg("look_from"), py::arg("target"), py::arg("up") = py::make_tuple(0, 1, 0), py::arg("fov") = 45.0f)
        .def_property_readonly("position", [](const Camera& c) { return py::make_tuple(c.ro.x, c.ro.y, c.ro.z); })
        .def_property_readonly("target", [](const Camera& c) { return py::make_tuple(c.ta.x, c.ta.y, c.ta.z); })
        .def_property_readonly("up", [](const Camera& c) { return py::make_tuple(c.worldUp.x, c.worldUp.y, c.worldUp.z); })
        .def_property_readonly("fov", [](const Camera& c) { return c.fov; })
        .def("__eq__",
             [](const Camera& a, const Camera& b) {
                 auto eq = [](Float3 p, Float3 q) { return p.x == q.x && p.y == q.y && p.z == q.z; };
                 return eq(a.ro, b.ro) && eq(a.ta, b.ta) && eq(a.worldUp, b.worldUp) && a.fov == b.fov;
             })
        .def("__repr__", [](const Camera& c) {
            char b[256];
            std::snprintf(b, sizeof b, "sdfmarch.Camera.look_at((%g, %g, %g), (%g, %g, %g), up=(%g, %g, %g), fov=%g)",
                          c.ro.x, c.ro.y, c.ro.z, c.ta.x, c.ta.y, c.ta.z, c.worldUp.x, c.worldUp.y, c.worldUp.z, c.fov);
            return std::string(b);
        });

    // ------------------------------------------------------------ Scene
    py::class_<PyScene>(m, "Scene", "A scene to render: a built-in one or a scene file (JSON).")
        .def_static("builtin", &builtinScene, py::arg("name"), "One of sdfmarch.scenes(): hero, grid, rings.")
        .def_static(
            "from_file",
            [](const py::object& path) {
                PyScene s;
                s.builtin = false;
                s.loaded = std::make_shared<LoadedScene>(LoadedScene::fromFile(pathArg(path, "path")));
                return s;
            },
            py::arg("path"), "Loads a scene file (a str or an os.PathLike such as pathlib.Path; docs/scene-format.md); ValueError with file:line:column on a bad one.")
        .def_static(
            "from_json",
            [](const std::string& json, const std::string& name) {
                PyScene s;
                s.builtin = false;
                s.loaded = std::make_shared<LoadedScene>(LoadedScene::fromString(json, name));
                return s;
            },
            py::arg("json"), py::arg("name") = "<string>")
        .def_static(
            "from_dict",
            [](const py::dict& d, const std::string& name) {
                const std::string json = py::module_::import("json").attr("dumps")(d).cast<std::string>();
                PyScene s;
                s.builtin = false;
                s.loaded = std::make_shared<LoadedScene>(LoadedScene::fromString(json, name));
                return s;
            },
            py::arg("scene"), py::arg("name") = "<dict>", "A dict of the scene-file format (json.dumps'd and loaded).")
        .def_property_readonly("name", &PyScene::name)
        .def_property_readonly("is_builtin", [](const PyScene& s) { return s.builtin; })
        .def_property_readonly("camera", &PyScene::camera, "The scene's default camera.")
        .def(
            "settings",
            [](const PyScene& sc, const py::kwargs& kw) {
                RenderSettings s = sc.settings();
                applyAll(s, kw);
                return s;
            },
            "The defaults with the scene's own settings applied, then these keywords.")
        .def(
            "orbit",
            [](const PyScene& sc, const py::object& target, py::object radius, py::object yaw, py::object pitch,
               py::object fov) {
                const Orbit o = orbitOf(sc.camera());
                if (target.is_none() && radius.is_none() && yaw.is_none() && pitch.is_none() && fov.is_none())
                    return checked(sc.camera());
                return checked(Camera::orbit(target.is_none() ? o.target : vec3Arg(target, "target"),
                                             radius.is_none() ? o.radius : floatArg(radius, "radius"),
                                             yaw.is_none() ? o.yaw : floatArg(yaw, "yaw"),
                                             pitch.is_none() ? o.pitch : floatArg(pitch, "pitch"),
                                             fov.is_none() ? o.fov : floatArg(fov, "fov")));
            },
            py::kw_only(), py::arg("target") = py::none(), py::arg("radius") = py::none(), py::arg("yaw") = py::none(),
            py::arg("pitch") = py::none(), py::arg("fov") = py::none(),
            "An orbit camera around the scene's default target, each number not given taken from the default "
            "camera (like the CLI's --yaw/--pitch/--radius/--fov/--target).")
        .def("__repr__", [](const PyScene& s) {
            return std::string("sdfmarch.Scene(") + (s.builtin ? "builtin " : "file ") + "'" + s.name() + "')";
        });

    // ------------------------------------------------------------ Stats and results
    py::class_<PyStats>(m, "Stats", "What a render spent: steps and field samples per stage, lanes, time.")
        .def_property_readonly("isa", [](const PyStats& s) { return isaName(s.st.isa); })
        .def_property_readonly("lanes", [](const PyStats& s) { return s.st.lanes; })
        .def_property_readonly("threads", [](const PyStats& s) { return s.st.threads; })
        .def_property_readonly("seconds", [](const PyStats& s) { return s.st.seconds; })
        .def_property_readonly("pixels", [](const PyStats& s) { return s.st.pixels; })
        .def_property_readonly("ray_samples", [](const PyStats& s) { return s.st.raySamples; })
        .def_property_readonly("primary_steps", [](const PyStats& s) { return s.st.primarySteps; })
        .def_property_readonly("steps_per_pixel", [](const PyStats& s) { return s.st.stepsPerPixel(); })
        .def_property_readonly("parts_evaluated", [](const PyStats& s) { return s.st.partsEvaluated; },
                               "primary march, normals and AO: packet evaluations of the scene's skippable parts (skip_parts)")
        .def_property_readonly("parts_skipped", [](const PyStats& s) { return s.st.partsSkipped; },
                               "primary march, normals and AO: packet evaluations of parts the gate left out (skip_parts)")
        .def_property_readonly("samples",
                               [](const PyStats& s) {
                                   py::dict d;
                                   for (int k = 0; k < StageCount; ++k) d[stageName(k)] = s.st.stage[k].samples;
                                   return d;
                               })
        .def_property_readonly("lane_slots",
                               [](const PyStats& s) {
                                   py::dict d;
                                   for (int k = 0; k < StageCount; ++k) d[stageName(k)] = s.st.stage[k].laneSlots;
                                   return d;
                               })
        .def_property_readonly("samples_per_pixel", [](const PyStats& s) { return s.perStage(&RenderStats::samplesPerPixel); })
        .def_property_readonly("lane_utilisation", [](const PyStats& s) { return s.perStage(&RenderStats::laneUtilisation); })
        .def_property_readonly("summary", &PyStats::summary, "The CLI's summary line.")
        .def("__repr__", &PyStats::summary);

    py::class_<PyRender>(m, "Render", "A rendered frame: arrays (height, width, channels), AOVs, statistics.")
        .def_readonly("rgba", &PyRender::rgba, "uint8 (h, w, 4): the 8-bit image, alpha 255 (the CLI's PNG)")
        .def_readonly("rgb", &PyRender::rgb, "float32 (h, w, 3): linear colour before 8-bit rounding (the CLI's EXR)")
        .def_readonly("aovs", &PyRender::aovs,
                      "None, or a dict of per-pixel channels: t, normal, id, albedo, shadow, ao, steps, "
                      "samples_primary, samples_normal, samples_shadow, samples_ao")
        .def_readonly("stats", &PyRender::stats)
        .def_readonly("settings", &PyRender::settings)
        .def_readonly("camera", &PyRender::camera)
        .def_readonly("scene", &PyRender::scene)
        .def("__repr__", [](const PyRender& r) { return "<sdfmarch.Render " + r.stats.summary() + ">"; });

    // ------------------------------------------------------------ functions
    m.def("render", &renderPy, py::arg("scene") = "hero", py::arg("camera") = py::none(),
          py::arg("settings") = py::none(), py::kw_only(), py::arg("aovs") = false, py::arg("isa") = "auto",
          py::arg("threads") = 0, py::arg("tile") = 32, py::arg("packets") = "stream",
          "render(scene='hero', camera=None, settings=None, *, aovs=False, isa='auto', threads=0, tile=32, "
          "packets='stream', **settings) -> Render.\n\n"
          "scene: a Scene or a built-in name; camera: the scene's default when None; settings: the scene's "
          "(scene.settings()) when None; keywords set more settings by name (shadow_k=16). Releases the GIL.");
    m.def("compare", &comparePy, py::arg("scene") = "hero", py::arg("camera") = py::none(),
          py::arg("settings") = py::none(), py::kw_only(), py::arg("isa_a") = "auto", py::arg("isa_b") = "scalar",
          py::arg("threads") = 0, py::arg("tile") = 32, py::arg("packets") = "stream",
          "The equivalence figures of two backends on one frame (like `sdfmarch compare`) as a dict.");
    m.def("info", &infoPy, "The ISAs this CPU and build can run, the one 'auto' picks and its lanes.");
    m.def("scenes", [] {
        py::list l;
        for (const SceneInfo& s : builtinScenes()) l.append(py::make_tuple(s.name, s.description));
        return l;
    }, "The built-in scenes as (name, description).");
    m.attr("STAGES") = py::make_tuple("primary", "normal", "shadow", "ao");
}
