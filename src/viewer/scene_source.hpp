#pragma once
// What the viewer shows: a built-in scene or a scene file. A SceneSource is a
// cheap value (a loaded file is shared and immutable), so each frame request
// carries its own and a reload never changes a frame being rendered.
#include <memory>
#include <string>

#include "sdfmarch/builtin.hpp"
#include "sdfmarch/scene_file.hpp"

namespace sdfmarch::viewer {

class SceneSource {
public:
    static SceneSource builtin(SceneId id);
    // Loads a scene file; throws SceneError (file:line:column: what was expected).
    static SceneSource file(const std::string& path);
    const LoadedScene* loaded() const { return file_.get(); }
    bool isFile() const { return !path_.empty(); }
    const std::string& path() const { return path_; }  // the scene file ("" for a built-in scene)

    std::string name() const;         // "hero", or the file's scene name
    std::string commandArgs() const;  // what `sdfmarch render` needs to draw it: "--scene hero", "--scene-file PATH"
    Camera defaultCamera() const;     // the scene's (or the file's) camera
    // The file's settings over `s` (nothing for a built-in scene).
    void applySettings(RenderSettings& s) const;
    RenderStats render(const Camera& cam, const RenderSettings& s, const RenderTarget& t, const RenderOptions& o) const;

private:
    SceneId id_ = SceneId::Hero;
    std::string path_;
    std::shared_ptr<const LoadedScene> file_;
};

// Watches a file for changes of its contents (scene files are small, so the
// contents are compared, which a coarse modification time could miss).
class FileWatch {
public:
    explicit FileWatch(std::string path = "");
    // True when the contents differ from the last call's (the first call only records them).
    bool changed();

private:
    std::string path_, last_;
    bool first_ = true, existed_ = false;
};

}  // namespace sdfmarch::viewer
