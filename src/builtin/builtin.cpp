#include "sdfmarch/builtin.hpp"

#include <type_traits>

namespace sdfmarch {

const std::vector<SceneInfo>& builtinScenes() {
#define SDFMARCH_BUILTIN_INFO_(Id, Type, description) {SceneId::Id, Type::name, description},
    static const std::vector<SceneInfo> scenes = {SDFMARCH_BUILTIN_SCENES(SDFMARCH_BUILTIN_INFO_)};
#undef SDFMARCH_BUILTIN_INFO_
    return scenes;
}

bool parseScene(const std::string& name, SceneId& id) {
    for (const SceneInfo& s : builtinScenes())
        if (name == s.name) {
            id = s.id;
            return true;
        }
    return false;
}

const char* sceneName(SceneId id) {
    for (const SceneInfo& s : builtinScenes())
        if (s.id == id) return s.name;
    return "?";
}

Camera defaultCamera(SceneId id) {
    return withBuiltinScene(id, [](const auto& scene) { return std::decay_t<decltype(scene)>::defaultCamera(); });
}

RenderStats renderBuiltin(SceneId id, const Camera& camera, const RenderSettings& settings, const RenderTarget& target,
                          const RenderOptions& options) {
    return withBuiltinScene(id, [&](const auto& scene) { return render(scene, camera, settings, target, options); });
}

RenderStats renderBuiltinTile(SceneId id, const Camera& camera, const RenderSettings& settings, const Tile& tile,
                              const RenderTarget& target, const RenderOptions& options) {
    return withBuiltinScene(id, [&](const auto& scene) { return renderTile(scene, camera, settings, tile, target, options); });
}

}  // namespace sdfmarch
