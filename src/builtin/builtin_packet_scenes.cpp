// The built-in scenes' half of the packet-scene check (packet_scene_units.hpp):
// their per-ISA kernels are the library's own units (packet_kernels.inc).
#include "sdfmarch/builtin.hpp"
#include "sdfmarch/detail/packet/packet_scene_units.hpp"

#define SDFMARCH_BUILTIN_UNITS_(Id, Type, description) SDFMARCH_PACKET_SCENE_UNITS(Type)
SDFMARCH_BUILTIN_SCENES(SDFMARCH_BUILTIN_UNITS_)
#undef SDFMARCH_BUILTIN_UNITS_
