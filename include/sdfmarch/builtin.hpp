#pragma once
// The library's own scenes, rendered through one non-template entry point
// (their packet kernels are compiled into the library for every ISA).
#include <stdexcept>
#include <string>
#include <vector>

#include "sdfmarch/render.hpp"
#include "sdfmarch/scenes.hpp"

// The built-in scenes, listed once: X(Id, Type, description) a scene. The
// SceneId values, builtinScenes(), withBuiltinScene() (and through it
// defaultCamera, renderBuiltin, compare and the benchmarks incl. the bare
// field), the per-ISA packet units and the packet-scene check all expand this
// list, so a new built-in scene is its type in scenes.hpp (with `name` and
// `defaultCamera()`), its camera in scenes.cpp and a row here.
#define SDFMARCH_BUILTIN_SCENES(X)                                                                                    \
    X(Hero, sdfmarch::HeroScene, "the lesson's hero: ground, smooth-welded blob, torus, capsule")                     \
    X(Grid, sdfmarch::SphereGridScene,                                                                                 \
      "an unbounded grid of spheres over the plane, seen low: long grazing rays toward the horizon")                   \
    X(Rings, sdfmarch::RingsScene, "thin nested torus rings and spokes: near misses that drive primary and shadow steps up")

#define SDFMARCH_BUILTIN_PACKET_SCENE_(Id, Type, description) SDFMARCH_PACKET_SCENE(Type)
SDFMARCH_BUILTIN_SCENES(SDFMARCH_BUILTIN_PACKET_SCENE_)
#undef SDFMARCH_BUILTIN_PACKET_SCENE_

namespace sdfmarch {

#define SDFMARCH_BUILTIN_ID_(Id, Type, description) Id,
enum class SceneId { SDFMARCH_BUILTIN_SCENES(SDFMARCH_BUILTIN_ID_) };
#undef SDFMARCH_BUILTIN_ID_

// f(scene) with the built-in scene `id` (a default-constructed object of its
// type); every call returns the same type. Throws std::invalid_argument for an
// id outside the list.
template <class F>
decltype(auto) withBuiltinScene(SceneId id, F&& f) {
#define SDFMARCH_BUILTIN_CASE_(Id, Type, description) \
    if (id == SceneId::Id) return f(Type{});
    SDFMARCH_BUILTIN_SCENES(SDFMARCH_BUILTIN_CASE_)
#undef SDFMARCH_BUILTIN_CASE_
    throw std::invalid_argument("unknown built-in scene id " + std::to_string(int(id)));
}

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
