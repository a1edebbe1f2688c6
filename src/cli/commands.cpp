#include "commands.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <cstring>

#include "frames.hpp"
#include "options.hpp"
#include "scene_cmd.hpp"
#include "sdfmarch/builtin.hpp"
#include "sdfmarch/compare.hpp"
#include "sdfmarch/image.hpp"
#include "sdfmarch/memory.hpp"
#include "sdfmarch/render.hpp"
#include "sdfmarch/scenes.hpp"
#include "sheet.hpp"
#include "view.hpp"

namespace sdfmarch::cli {

namespace {


// ---------------------------------------------------------------- progress

// A progress bar on stderr, drawn only when stderr is a terminal. Tiles finish
// on worker threads in any order, so it keeps the largest count seen and
// redraws at most every 100 ms.
class Progress {
public:
    explicit Progress(bool on) : on_(on) {}
    std::function<void(int, int)> callback() {
        if (!on_) return {};
        return [this](int done, int total) { update(done, total); };
    }
    void finish() {
        std::lock_guard<std::mutex> lock(m_);
        if (drawn_) std::fprintf(stderr, "\r%*s\r", kLineWidth, "");
        std::fflush(stderr);
    }

private:
    static constexpr int kBar = 40, kLineWidth = 72;
    void update(int done, int total) {
        std::lock_guard<std::mutex> lock(m_);
        if (done <= best_ || total <= 0) return;
        best_ = done;
        const auto now = std::chrono::steady_clock::now();
        if (drawn_ && done < total && now - last_ < std::chrono::milliseconds(100)) return;
        last_ = now;
        drawn_ = true;
        const int filled = int(long(kBar) * done / total);
        std::string bar(std::size_t(filled), '#');
        bar.append(std::size_t(kBar - filled), '.');
        std::fprintf(stderr, "\r[%s] %3d%% %d/%d tiles", bar.c_str(), int(100L * done / total), done, total);
        std::fflush(stderr);
    }
    bool on_;
    std::mutex m_;
    int best_ = 0;
    bool drawn_ = false;
    std::chrono::steady_clock::time_point last_{};
};

bool wantProgress(const RenderSettings& s, bool disabled) {
    const double samples = double(s.width) * s.height * s.aa * s.aa;
    return !disabled && ::isatty(STDERR_FILENO) && samples >= double(1 << 20);
}

// ---------------------------------------------------------------- output

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

std::string backendText(const RenderStats& st) {
    return std::string(isaName(st.isa)) + "x" + std::to_string(st.lanes) + " " + std::to_string(st.threads) +
           (st.threads == 1 ? " thread" : " threads");
}

// hero 1280x720 aa1 avx512x16 2 threads: 0.123 s, 7.49 Mpx/s, steps/px 20.01, samples/px primary 20.01 normal 3.90 ...
std::string summaryLine(const std::string& name, const RenderSettings& s, const RenderStats& st) {
    const double secs = st.seconds > 0 ? st.seconds : 1e-9;
    std::string line = name + " " + std::to_string(s.width) + "x" + std::to_string(s.height) + " aa" +
                       std::to_string(s.aa) + " " + backendText(st) + ": " + fmt("%.3f", st.seconds) + " s, " +
                       fmt("%.2f", double(st.pixels) / secs / 1e6) + " Mpx/s, steps/px " +
                       fmt("%.2f", st.stepsPerPixel()) + ", samples/px";
    for (int k = 0; k < StageCount; ++k) line += std::string(" ") + stageName(k) + " " + fmt("%.2f", st.samplesPerPixel(k));
    return line;
}

std::string lanesText(Isa isa) {
    const int n = isaLanes(isa);
    return std::to_string(n) + (n == 1 ? " lane" : " lanes");
}

bool samePath(const std::string& a, const std::string& b) {
    namespace fs = std::filesystem;
    std::error_code ec1, ec2;
    const fs::path pa = fs::weakly_canonical(fs::absolute(a), ec1), pb = fs::weakly_canonical(fs::absolute(b), ec2);
    return !ec1 && !ec2 && pa == pb;
}

const char* kExitText =
    "Exit status: 0 success; 1 compare found the backends outside the equivalence budget (info: the asked-for ISA "
    "cannot run here); 2 bad arguments, invalid settings, unwritable output or any other error.";

// ---------------------------------------------------------------- render

struct RenderCmd {
    RenderArgs args;
    FrameArgs frames;  // --frames and MPI jobs: frames.cpp
    std::string out, aov;
    bool noProgress = false;

    int run() {
        if (frames.wanted()) return runFrames(args, frames, out, aov);
        const SceneChoice scene = SceneChoice::resolve(args);
        const RenderSettings s = scene.settings(args);
        const Camera cam = args.resolveCamera(scene.orbit());
        RenderOptions opt = args.resolveOptions();
        checkOutputPath(out, "--out");
        if (!aov.empty()) {
            checkAovPath(aov, "--aov");
            if (samePath(out, aov)) throw std::invalid_argument("--out and --aov name the same file '" + out + "'");
        }
        const std::string note = args.shadowsNote(), threadsNote = args.threadsNote();
        if (!note.empty()) std::cerr << note << "\n";
        if (!threadsNote.empty()) std::cerr << threadsNote << "\n";

        // An 8-bit file needs no float colour (12 of 16 bytes a pixel without AOVs).
        const bool floatFormat = formatHoldsFloat(out), floatColour = !aov.empty() || floatFormat;
        // Refuse before rendering what cannot fit (with overcommit, the kernel
        // would rather kill the process part way than fail an allocation).
        const uint64_t fbBytes = framebufferBytes(s.width, s.height, !aov.empty(), false, s.aa, floatColour);
        const uint64_t fileBytes = imageStagingBytes(s.width, s.height, floatFormat, !aov.empty());
        checkMemoryFits(fbBytes + fileBytes,
                        "a " + std::to_string(s.width) + "x" + std::to_string(s.height) + " render" +
                            (aov.empty() ? "" : " with --aov"),
                        "framebuffer " + bytesText(fbBytes) + ", file encoding " + bytesText(fileBytes));
        Framebuffer fb(s.width, s.height, !aov.empty(), false, s.aa, floatColour);
        Progress progress(wantProgress(s, noProgress));
        opt.progress = progress.callback();
        const RenderStats st = scene.render(cam, s, fb.target(), opt);
        progress.finish();
        // Both files are written before either replaces an old one.
        if (aov.empty()) writeImage(out, fb);
        else writeImageAndAov(out, aov, fb);
        std::string line = summaryLine(scene.name(), s, st);
        // A scene file: how its packets ran the tape (compiled code or the interpreter).
        if (scene.file() && st.isa != Isa::Scalar) line += ", tape " + scene.file()->tapePath(st.isa, s.tapeJit);
        std::cout << line << std::endl;
        return kExitOk;
    }
};

Command addRender(CLI::App& root) {
    auto cmd = std::make_shared<RenderCmd>();
    CLI::App* app = root.add_subcommand(
        "render",
        "Render a built-in scene (or a scene file, --scene-file) to an image file and print one summary line (time, throughput, field samples "
        "per pixel per stage). Everything is checked before rendering starts.");
    app->add_option("--out,-o", cmd->out, "output image; the format follows the extension (.png 8-bit, .exr float, ...)")
        ->required()
        ->group("Output");
    app->add_option("--aov", cmd->aov,
                    "also write every per-pixel channel (colour, Z, normal, albedo, ao, shadow, steps, id, samples per "
                    "stage) to this OpenEXR file (.exr)")
        ->group("Output");
    app->add_flag("--no-progress", cmd->noProgress, "never draw the progress bar (drawn on a terminal for large renders)")
        ->group("Output");
    cmd->args.add(app, kSceneOpt | kLookOpt | kNormalsOpt | kCameraOpt | kIsaOpt | kRunOpt | kSettingsOpt,
                  builtinOrbits());
    cmd->frames.add(app);
    app->footer(kExitText);
    return {app, [cmd] { return cmd->run(); }};
}

// ---------------------------------------------------------------- stages

struct StagesCmd {
    RenderArgs args;
    std::string out;

    struct Cell {
        const char* label;
        View view;
        Stages stages;
    };

    // The lesson's progression: each cell turns one more stage on.
    static std::vector<Cell> cells() {
        std::vector<Cell> c;
        Stages s = Stages::none();
        c.push_back({"silhouette", View::Beauty, s});
        c.push_back({"normals", View::Normals, s});
        s.materials = true;
        s.diffuse = true;
        c.push_back({"+ diffuse", View::Beauty, s});
        s.specular = true;
        c.push_back({"+ specular", View::Beauty, s});
        s.shadows = ShadowMode::Hard;
        c.push_back({"+ hard shadows", View::Beauty, s});
        s.shadows = ShadowMode::Soft;
        c.push_back({"+ soft shadows", View::Beauty, s});
        s.ao = true;
        c.push_back({"+ AO", View::Beauty, s});
        s.fog = true;
        c.push_back({"+ fog", View::Beauty, s});
        s.gamma = true;
        c.push_back({"+ gamma", View::Beauty, s});
        return c;
    }

    int run() {
        const SceneChoice scene = SceneChoice::resolve(args);
        const RenderSettings base = scene.settings(args);
        const Camera cam = args.resolveCamera(scene.orbit());
        const RenderOptions opt = args.resolveOptions();
        checkOutputPath(out, "--out");
        const std::vector<Cell> list = cells();
        std::vector<std::string> labels;
        for (const Cell& c : list) labels.push_back(c.label);
        SheetLayout L;
        const SheetFigures fig = renderSheet(out, L, 3, base.width, base.height, base.aa, labels, [&](int i, Framebuffer& cell) {
            RenderSettings s = base;
            s.view = list[std::size_t(i)].view;
            s.stages = list[std::size_t(i)].stages;
            return scene.render(cam, s, cell.target(), opt);
        });
        const RenderStats& total = fig.total;
        const double seconds = fig.seconds;
        std::cout << "stages " << scene.name() << " " << list.size() << " cells " << base.width << "x" << base.height
                  << " aa" << base.aa << " " << backendText(total) << ": " << fmt("%.3f", seconds) << " s, sheet "
                  << L.width() << "x" << L.height() << " -> " << out << std::endl;
        return kExitOk;
    }
};

Command addStages(CLI::App& root) {
    auto cmd = std::make_shared<StagesCmd>();
    cmd->args.settings.width = 320;
    cmd->args.settings.height = 180;
    CLI::App* app = root.add_subcommand(
        "stages",
        "Render the lesson's progression as one labelled 3x3 contact sheet: silhouette (every stage off), normals "
        "(normals view), + diffuse, + specular, + hard shadows, + soft shadows, + AO, + fog, + gamma (everything). "
        "Each cell adds one stage to the one before; materials are on from '+ diffuse' onwards (the silhouette is "
        "white on black, and a lit image shows its albedos). --width/--height give the size of one cell; the sheet "
        "is 3W+16 by 3(H+20)+16 pixels: 4-pixel gutters and a 20-pixel label strip above each cell.");
    app->add_option("--out,-o", cmd->out, "output image (contact sheet); the format follows the extension")
        ->required()
        ->group("Output");
    cmd->args.add(app, kSceneOpt | kNormalsOpt | kCameraOpt | kIsaOpt | kRunOpt | kSettingsOpt, builtinOrbits());
    app->footer(kExitText);
    return {app, [cmd] { return cmd->run(); }};
}

// ---------------------------------------------------------------- materials

enum class MaterialKind { Checker, Stripes, Palette };

// A material ball: a unit sphere resting on the ground plane, both wearing
// the one material, so each panel shows how that function of position reads
// on a curved and on a flat surface. Scalar renderer only (no packet kernels).
struct MaterialBallScene {
    MaterialKind kind = MaterialKind::Checker;

    template <class T>
    Dist<T> map(const Vec3<T>& p) const {
        Dist<T> r{sdPlaneY(p), T(0.0f)};
        return opU(r, Dist<T>{sdSphere(p - Vec3<T>(Float3{0, 1, 0}), 1.0f), T(1.0f)});
    }

    template <class T>
    Vec3<T> albedoAt(const Vec3<T>& p, const T&) const {
        switch (kind) {
            case MaterialKind::Checker: return checkerAlbedo(p);
            case MaterialKind::Stripes: return stripesAlbedo(p);
            case MaterialKind::Palette: break;
        }
        return paletteAlbedo(p);
    }
};

struct MaterialsCmd {
    RenderArgs args;
    std::string out;

    static OrbitDefaults camera() { return orbitDefaults("material ball", Camera::orbit({0, 0.75f, 0}, 4.6f, 30, 20, 45)); }

    int run() {
        const RenderSettings s = args.resolveSettings();
        const Camera cam = args.resolveCamera(camera());
        const RenderOptions opt = args.resolveOptions();
        checkOutputPath(out, "--out");
        const struct {
            const char* label;
            MaterialKind kind;
        } panels[] = {{"checker", MaterialKind::Checker}, {"stripes", MaterialKind::Stripes}, {"palette", MaterialKind::Palette}};
        SheetLayout L;
        const SheetFigures fig = renderSheet(out, L, 3, s.width, s.height, s.aa, {panels[0].label, panels[1].label, panels[2].label},
                                             [&](int i, Framebuffer& cell) {
                                                 MaterialBallScene scene;
                                                 scene.kind = panels[i].kind;
                                                 return render(scene, cam, s, cell.target(), opt);
                                             });
        const RenderStats& total = fig.total;
        const double seconds = fig.seconds;
        std::cout << "materials 3 panels " << s.width << "x" << s.height << " aa" << s.aa << " " << backendText(total)
                  << ": " << fmt("%.3f", seconds) << " s, sheet " << L.width() << "x" << L.height() << " -> " << out
                  << std::endl;
        return kExitOk;
    }
};

Command addMaterials(CLI::App& root) {
    auto cmd = std::make_shared<MaterialsCmd>();
    cmd->args.settings.width = 320;
    cmd->args.settings.height = 240;
    CLI::App* app = root.add_subcommand(
        "materials",
        "Render the three position-based materials (checker, stripes, palette) side by side, each on a unit sphere "
        "resting on the ground plane that both wear that one material, as labelled panels of one image. This scene "
        "is defined in the command itself and renders through the scalar renderer. --width/--height give one panel; "
        "the image is 3W+16 by H+28 pixels.");
    app->add_option("--out,-o", cmd->out, "output image; the format follows the extension")->required()->group("Output");
    cmd->args.add(app, kLookOpt | kNormalsOpt | kCameraOpt | kRunOpt | kSettingsOpt, {MaterialsCmd::camera()});
    app->footer(kExitText);
    return {app, [cmd] { return cmd->run(); }};
}

// ---------------------------------------------------------------- info

struct InfoCmd {
    std::string isa;
    int run() {
        std::cout << cpuIsaReport() << "\n";
        const Isa best = bestIsa();
        std::cout << "lanes: " << isaLanes(best) << " (" << isaName(best) << ")\n";
        std::cout << "scene-file tapes: " << tapeJitReport() << "\n";
        if (isa.empty()) return kExitOk;
        bool isAuto = false;
        Isa want = Isa::Scalar;
        parseIsa(isa, isAuto, want);
        if (isAuto) want = best;
        const bool ok = cpuHasIsa(want);
        std::cout << "requested: " << isaName(want) << " (" << lanesText(want) << ") "
                  << (ok ? "available" : "NOT available on this CPU or in this build") << "\n";
        return ok ? kExitOk : kExitOverBudget;
    }
};

Command addInfo(CLI::App& root) {
    auto cmd = std::make_shared<InfoCmd>();
    CLI::App* app = root.add_subcommand(
        "info", "Print what the CPU supports, which backends are compiled in, the ISA 'auto' chooses and its lanes.");
    app->add_option("--isa", cmd->isa, "also say whether this ISA can run here (exit 1 when it cannot)")
        ->check(isaValidator());
    app->footer(kExitText);
    return {app, [cmd] { return cmd->run(); }};
}

// ---------------------------------------------------------------- compare

struct CompareCmd {
    RenderArgs args;
    std::string isaA = "auto", isaB = "scalar";

    static RenderOptions withIsa(RenderOptions o, const std::string& name, const char* what) {
        if (!parseIsa(name, o.isaAuto, o.isa)) throw std::invalid_argument(std::string(what) + ": unknown ISA '" + name + "'");
        if (o.isaAuto) {
            o.isaAuto = false;
            o.isa = bestIsa();
        }
        if (!cpuHasIsa(o.isa))
            throw std::invalid_argument(std::string(what) + " " + name +
                                        ": not available on this CPU or in this build (see `sdfmarch info`)");
        return o;
    }

    int run() {
        const SceneChoice scene = SceneChoice::resolve(args);
        const RenderSettings s = scene.settings(args);
        const Camera cam = args.resolveCamera(scene.orbit());
        const RenderOptions base = args.resolveOptions();
        const RenderOptions a = withIsa(base, isaA, "--isa-a"), b = withIsa(base, isaB, "--isa-b");
        const CompareReport r = scene.compare(cam, s, a, b);
        std::cout << scene.name() << " " << s.width << "x" << s.height << " aa" << s.aa << " view "
                  << viewName(s.view) << " stages " << stagesText(s.stages) << ": " << isaName(a.isa) << " ("
                  << lanesText(a.isa) << ") vs " << isaName(b.isa) << " (" << lanesText(b.isa) << ")\n"
                  << r.text() << std::endl;
        return r.withinBudget() ? kExitOk : kExitOverBudget;
    }
};

Command addCompare(CLI::App& root) {
    auto cmd = std::make_shared<CompareCmd>();
    CLI::App* app = root.add_subcommand(
        "compare",
        "Render one frame with two backends and report the equivalence figures of the contract's budget: hit and "
        "material-id agreement, exact step-count agreement, largest and mean 8-bit colour difference. Exit 0 when "
        "within budget, 1 when not. Takes the render options except --out, --aov and --isa.");
    app->add_option("--isa-a", cmd->isaA, "first backend: auto, scalar, sse4, avx2 or avx512 (default auto)")
        ->check(isaValidator())
        ->group("Backends");
    app->add_option("--isa-b", cmd->isaB, "second backend (default scalar, the oracle)")
        ->check(isaValidator())
        ->group("Backends");
    cmd->args.add(app, kSceneOpt | kLookOpt | kNormalsOpt | kCameraOpt | kRunOpt | kSettingsOpt, builtinOrbits());
    app->footer(kExitText);
    return {app, [cmd] { return cmd->run(); }};
}

// ---------------------------------------------------------------- scenes

Command addScenes(CLI::App& root) {
    CLI::App* app = root.add_subcommand("scenes", "List the built-in scenes, their descriptions and default cameras.");
    app->footer(kExitText);
    return {app, [] {
                for (const SceneInfo& s : builtinScenes()) {
                    const OrbitDefaults d = builtinOrbit(s.id);
                    std::cout << s.name << std::string(s.name ? 8 - std::min<std::size_t>(7, std::strlen(s.name)) : 1, ' ')
                              << s.description << "\n        default camera: yaw " << numberText(d.yaw) << ", pitch "
                              << numberText(d.pitch) << ", radius " << numberText(d.radius) << ", fov "
                              << numberText(d.fov) << ", target " << vec3Text(d.target) << "\n";
                }
                return int(kExitOk);
            }};
}

}  // namespace

std::vector<Command> addCommands(CLI::App& root) {
    root.footer(kExitText);
    return {addRender(root), addStages(root), addMaterials(root), addInfo(root), addCompare(root), addScenes(root),
            addSceneCommand(root), addView(root)};
}

}  // namespace sdfmarch::cli
