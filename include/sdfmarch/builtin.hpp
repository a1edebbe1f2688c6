#pragma once
// The library's own scenes, rendered through one non-template entry point
// (their packet kernels are compiled into the library for every ISA).
#include <string>
#include <vector>

#include "sdfmarch/render.hpp"
#include "sdfmarch/scenes.hpp"

SDFMARCH_PACKET_SCENE(sdfmarch::HeroScene)
SDFMARCH_PACKET_SCENE(sdfmarch::SphereGridScene)
SDFMARCH_PACKET_SCENE(sdfmarch::RingsScene)

namespace sdfmarch {

enum class SceneId { Hero, Grid, Rings };

struct SceneInfo {
    SceneId id;
    const char* name;
    const char* description;
};
const std::vector<SceneInfo>& builtinScenes();
bool parseScene(const std::string& name, SceneId& id);
const char* sceneName(SceneId id);
Camera defaultCamera(SceneId id);

RenderStats renderBuiltin(SceneId id, const Camera& camera, const RenderSettings& settings, const RenderTarget& target,
                          const RenderOptions& options = {});
RenderStats renderBuiltinTile(SceneId id, const Camera& camera, const RenderSettings& settings, const Tile& tile,
                              const RenderTarget& target, const RenderOptions& options = {});

}  // namespace sdfmarch
