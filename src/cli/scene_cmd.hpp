#pragma once
// Scene files on the command line: what a command renders (a built-in scene
// or --scene-file), and `sdfmarch scene check FILE`.
#include <memory>
#include <string>

#include "commands.hpp"
#include "options.hpp"
#include "sdfmarch/compare.hpp"
#include "sdfmarch/scene_file.hpp"

namespace sdfmarch::cli {

class SceneChoice {
public:
    // The built-in scene of --scene, or the file of --scene-file (loaded and
    // checked now: a SceneError names the file, line and column).
    static SceneChoice resolve(const RenderArgs& args);
    std::string name() const;
    // The default camera: the file's (or the default orbit) or the built-in scene's.
    OrbitDefaults orbit() const;
    // The command's defaults, then the file's settings, then the options given; validated.
    RenderSettings settings(const RenderArgs& args) const;
    RenderStats render(const Camera& cam, const RenderSettings& s, const RenderTarget& target,
                       const RenderOptions& opt) const;
    CompareReport compare(const Camera& cam, const RenderSettings& s, const RenderOptions& a,
                          const RenderOptions& b) const;
    const LoadedScene* file() const { return file_.get(); }

private:
    SceneId id_ = SceneId::Hero;
    std::shared_ptr<const LoadedScene> file_;
};

Command addSceneCommand(CLI::App& root);

}  // namespace sdfmarch::cli
