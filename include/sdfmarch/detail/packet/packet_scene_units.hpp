#pragma once
// Included only by the portable unit that sdfmarch_add_packet_scene generates
// beside a scene's per-ISA units (and by the library's own, for the built-in
// scenes). It makes each half of a packet scene's declaration require the
// other:
// - SDFMARCH_PACKET_SCENE(Scene) without the CMake function: render.hpp calls
//   sdfmarch_add_packet_scene_missing_for<Scene>(), which only this unit
//   instantiates, so the link fails naming it;
// - the CMake function without SDFMARCH_PACKET_SCENE(Scene) in the header:
//   the static_assert below fails the build (otherwise every render of the
//   scene would silently take the scalar path).
#include "sdfmarch/render.hpp"

template <class Scene>
bool sdfmarch::detail::sdfmarch_add_packet_scene_missing_for() {
    return false;
}

#define SDFMARCH_PACKET_SCENE_UNITS(Scene)                                                                  \
    static_assert(sdfmarch::HasPacketKernels<Scene>::value,                                                 \
                  "sdfmarch_add_packet_scene(TYPE " #Scene "): the scene's header lacks "                  \
                  "SDFMARCH_PACKET_SCENE(" #Scene "), so every render of it would take the scalar path"); \
    template bool sdfmarch::detail::sdfmarch_add_packet_scene_missing_for<Scene>();
