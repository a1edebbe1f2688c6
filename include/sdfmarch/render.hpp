#pragma once
// Rendering a scene: the entry points for programs that embed sdfmarch.
//
//   MyScene scene;                                   // map(p) and albedoAt(p, id) templates
//   sdfmarch::RenderSettings s; s.width = 640; s.height = 360;
//   std::vector<uint8_t> rgba(640 * 360 * 4);
//   sdfmarch::RenderTarget target; target.rgba8 = rgba.data();
//   sdfmarch::RenderStats st = sdfmarch::render(scene, camera, s, target);
//
// Scalar rendering works for any scene. Packet (SIMD) rendering needs the
// scene's kernels compiled per ISA: declare SDFMARCH_PACKET_SCENE(MyScene) in
// the scene's header and add them with the CMake function
// sdfmarch_add_packet_scene(target HEADER my_scene.hpp TYPE MyScene). Either
// without the other is a build error: the generated units static_assert the
// declaration, and the declaration links to a symbol only they define.
#include <functional>
#include <type_traits>

#include "sdfmarch/detail/frame_context.hpp"
#include "sdfmarch/materials.hpp"  // scenes use the material functions too
#include "sdfmarch/detail/scalar/scalar_renderer.hpp"

namespace sdfmarch {

// True for scenes whose packet kernels were compiled (SDFMARCH_PACKET_SCENE).
template <class Scene>
struct HasPacketKernels : std::false_type {};

namespace detail {
// Defined by SDFMARCH_INSTANTIATE_PACKET in a translation unit built for ISA I.
template <class Scene, Isa I>
void packetTile(const Scene& scene, const FrameContext& ctx, const Tile& tile, const RenderTarget& target,
                RenderStats& stats);

// Defined in detail/packet_scene_units.hpp and instantiated only in the unit that
// sdfmarch_add_packet_scene generates beside the per-ISA ones: a scene declared
// with SDFMARCH_PACKET_SCENE but never given to that function fails to link,
// with an undefined reference that names the fix.
template <class Scene>
bool sdfmarch_add_packet_scene_missing_for();

using TileFn = std::function<void(const Tile&, RenderStats&)>;

// The ISA a render will use: the option's, or the best the CPU has. Throws
// std::invalid_argument when it cannot run here or the scene has no packet kernels.
Isa resolveIsa(const RenderOptions& opt, bool scenePacketKernels);

// Splits the frame into tiles and runs them (in parallel unless threads == 1).
RenderStats runFrame(const FrameContext& ctx, const RenderOptions& opt, Isa isa, const Tile& region, const TileFn& fn);

void checkTarget(const FrameContext& ctx, const RenderTarget& target);
void checkTile(const FrameContext& ctx, const Tile& tile);

template <class Scene>
TileFn tileFunction(const Scene& scene, const FrameContext& ctx, const RenderTarget& target, Isa isa) {
    if constexpr (HasPacketKernels<Scene>::value) {
        if (sdfmarch_add_packet_scene_missing_for<Scene>()) isa = Isa::Scalar;
        switch (isa) {
            case Isa::SSE4: return [&](const Tile& t, RenderStats& st) { packetTile<Scene, Isa::SSE4>(scene, ctx, t, target, st); };
            case Isa::AVX2: return [&](const Tile& t, RenderStats& st) { packetTile<Scene, Isa::AVX2>(scene, ctx, t, target, st); };
            case Isa::AVX512: return [&](const Tile& t, RenderStats& st) { packetTile<Scene, Isa::AVX512>(scene, ctx, t, target, st); };
            case Isa::Scalar: break;
        }
    }
    return [&](const Tile& t, RenderStats& st) { scalar::renderTile(scene, ctx, t, target, st); };
}
}  // namespace detail

// Renders the whole image into the caller's buffers.
template <class Scene>
RenderStats render(const Scene& scene, const Camera& camera, const RenderSettings& settings,
                   const RenderTarget& target, const RenderOptions& options = {}) {
    detail::FrameContext ctx = detail::makeFrameContext(camera, settings);
    ctx.packets = options.packets;
    detail::checkTarget(ctx, target);
    const Isa isa = detail::resolveIsa(options, HasPacketKernels<Scene>::value);
    return detail::runFrame(ctx, options, isa, Tile{0, 0, settings.width, settings.height},
                            detail::tileFunction(scene, ctx, target, isa));
}

// Renders one rectangle of the image (the caller's own tiling or threads):
// only pixels inside `tile` are written; the rest of the buffers is untouched.
template <class Scene>
RenderStats renderTile(const Scene& scene, const Camera& camera, const RenderSettings& settings, const Tile& tile,
                       const RenderTarget& target, const RenderOptions& options = {}) {
    detail::FrameContext ctx = detail::makeFrameContext(camera, settings);
    ctx.packets = options.packets;
    detail::checkTarget(ctx, target);
    detail::checkTile(ctx, tile);
    const Isa isa = detail::resolveIsa(options, HasPacketKernels<Scene>::value);
    return detail::runFrame(ctx, options, isa, tile, detail::tileFunction(scene, ctx, target, isa));
}

}  // namespace sdfmarch

// Declares that packet kernels of `Scene` (a fully qualified name) exist: the
// one line a scene's header adds beside sdfmarch_add_packet_scene in CMake.
#define SDFMARCH_PACKET_SCENE(Scene) \
    template <>                      \
    struct sdfmarch::HasPacketKernels<Scene> : std::true_type {};
