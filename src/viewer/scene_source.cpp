#include "scene_source.hpp"

namespace sdfmarch::viewer {

SceneSource SceneSource::builtin(SceneId id) {
    SceneSource s;
    s.id_ = id;
    return s;
}

std::string SceneSource::name() const { return sceneName(id_); }
std::string SceneSource::commandArgs() const { return std::string("--scene ") + sceneName(id_); }
Camera SceneSource::defaultCamera() const { return sdfmarch::defaultCamera(id_); }

RenderStats SceneSource::render(const Camera& cam, const RenderSettings& s, const RenderTarget& t,
                                const RenderOptions& o) const {
    return renderBuiltin(id_, cam, s, t, o);
}

}  // namespace sdfmarch::viewer
