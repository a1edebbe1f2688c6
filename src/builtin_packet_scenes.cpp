// The built-in scenes' half of the packet-scene check (packet_scene_units.hpp):
// their per-ISA kernels are the library's own units (packet_kernels.inc).
#include "sdfmarch/builtin.hpp"
#include "sdfmarch/detail/packet_scene_units.hpp"

SDFMARCH_PACKET_SCENE_UNITS(sdfmarch::HeroScene)
SDFMARCH_PACKET_SCENE_UNITS(sdfmarch::SphereGridScene)
SDFMARCH_PACKET_SCENE_UNITS(sdfmarch::RingsScene)
