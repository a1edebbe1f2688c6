#pragma once
// What the viewer shows: a built-in scene or a scene file. A SceneSource is a
// cheap value (a loaded file is shared, immutable), so each frame request
// carries its own and a reload never changes a frame being rendered.
#include <memory>
#include <string>

#include "sdfmarch/builtin.hpp"

namespace sdfmarch::viewer {

class SceneSource {
public:
    static SceneSource builtin(SceneId id);

    bool isFile() const { return false; }
    std::string name() const;           // "hero", or the file's path
    std::string commandArgs() const;    // "--scene hero" (what `sdfmarch render` needs to draw it)
    Camera defaultCamera() const;
    RenderStats render(const Camera& cam, const RenderSettings& s, const RenderTarget& t, const RenderOptions& o) const;

private:
    SceneId id_ = SceneId::Hero;
};

}  // namespace sdfmarch::viewer
