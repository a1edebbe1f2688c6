#include "sdfmarch/builtin.hpp"

namespace sdfmarch {

const std::vector<SceneInfo>& builtinScenes() {
    static const std::vector<SceneInfo> scenes = {
        {SceneId::Hero, HeroScene::name, "the lesson's hero: ground, smooth-welded blob, torus, capsule"},
        {SceneId::Grid, SphereGridScene::name,
         "an unbounded grid of spheres over the plane, seen low: long grazing rays toward the horizon"},
        {SceneId::Rings, RingsScene::name,
         "thin nested torus rings and spokes: near misses that drive primary and shadow steps up"},
    };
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
    switch (id) {
        case SceneId::Hero: return HeroScene::defaultCamera();
        case SceneId::Grid: return SphereGridScene::defaultCamera();
        case SceneId::Rings: return RingsScene::defaultCamera();
    }
    return HeroScene::defaultCamera();
}

namespace {
template <class F>
RenderStats withScene(SceneId id, F&& f) {
    switch (id) {
        case SceneId::Hero: return f(HeroScene{});
        case SceneId::Grid: return f(SphereGridScene{});
        case SceneId::Rings: return f(RingsScene{});
    }
    return f(HeroScene{});
}
}  // namespace

RenderStats renderBuiltin(SceneId id, const Camera& camera, const RenderSettings& settings, const RenderTarget& target,
                          const RenderOptions& options) {
    return withScene(id, [&](const auto& scene) { return render(scene, camera, settings, target, options); });
}

RenderStats renderBuiltinTile(SceneId id, const Camera& camera, const RenderSettings& settings, const Tile& tile,
                              const RenderTarget& target, const RenderOptions& options) {
    return withScene(id, [&](const auto& scene) { return renderTile(scene, camera, settings, tile, target, options); });
}

}  // namespace sdfmarch
