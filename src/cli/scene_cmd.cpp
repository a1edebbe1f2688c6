#include "scene_cmd.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>

namespace sdfmarch::cli {

SceneChoice SceneChoice::resolve(const RenderArgs& args) {
    SceneChoice c;
    if (!args.sceneFile.empty()) c.file_ = std::make_shared<const LoadedScene>(LoadedScene::fromFile(args.sceneFile));
    else c.id_ = args.sceneId();
    return c;
}

std::string SceneChoice::name() const { return file_ ? file_->name() : std::string(sceneName(id_)); }

OrbitDefaults SceneChoice::orbit() const {
    return file_ ? orbitDefaults(file_->name(), file_->camera()) : builtinOrbit(id_);
}

RenderSettings SceneChoice::settings(const RenderArgs& args) const {
    RenderSettings base = args.settings;
    if (file_) file_->applySettings(base);
    return args.resolveSettings(base);
}

RenderStats SceneChoice::render(const Camera& cam, const RenderSettings& s, const RenderTarget& target,
                                const RenderOptions& opt) const {
    if (file_) return sdfmarch::render(*file_, cam, s, target, opt);
    return renderBuiltin(id_, cam, s, target, opt);
}

CompareReport SceneChoice::compare(const Camera& cam, const RenderSettings& s, const RenderOptions& a,
                                   const RenderOptions& b) const {
    if (file_) return compareBackends(*file_, cam, s, a, b);
    return compareBuiltin(id_, cam, s, a, b);
}

namespace {

std::string num(float v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", double(v));
    return b;
}

struct SceneCheckCmd {
    std::string file;
    bool tape = false;
    int run() {
        const LoadedScene s = LoadedScene::fromFile(file);  // a SceneError exits 2 through main
        const SceneBounds b = s.bounds();
        std::cout << file << ": ok, scene '" << s.name() << "'\n"
                  << "  nodes " << s.nodeCount() << " (" << s.primitiveCount() << " primitives), materials "
                  << s.materialCount() << ", tape length " << s.tapeLength() << " instructions\n"
                  << "  bounds [" << num(b.lo.x) << ", " << num(b.hi.x) << "] x [" << num(b.lo.y) << ", "
                  << num(b.hi.y) << "] x [" << num(b.lo.z) << ", " << num(b.hi.z) << "]"
                  << (b.finite() ? "" : " (unbounded: planes or infinite repetition)") << "\n"
                  << "  camera " << (s.hasCamera() ? "from the file" : "default (none in the file)") << "\n";
        if (tape) std::cout << s.tapeListing();
        return kExitOk;
    }
};

}  // namespace

Command addSceneCommand(CLI::App& root) {
    CLI::App* app = root.add_subcommand("scene", "Work with scene files (docs/scene-format.md).");
    app->require_subcommand(1);
    auto cmd = std::make_shared<SceneCheckCmd>();
    CLI::App* check = app->add_subcommand(
        "check",
        "Load and check a scene file without rendering: print its node count, tape length and bounds, or the "
        "first error (file:line:column, the JSON path and what was expected) and exit 2.");
    check->add_option("file", cmd->file, "the scene file")->required();
    check->add_flag("--tape", cmd->tape, "also print the compiled tape, one instruction a line");
    // The parent command runs its (one) subcommand.
    return {app, [cmd] { return cmd->run(); }};
}

}  // namespace sdfmarch::cli
