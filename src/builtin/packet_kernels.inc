// Included by each per-ISA translation unit: the packet kernels of the
// built-in scenes, compiled with that unit's target flags.
#include "sdfmarch/builtin.hpp"
#include "sdfmarch/detail/packet/packet_renderer.hpp"

#define SDFMARCH_BUILTIN_INSTANTIATE_(Id, Type, description) SDFMARCH_INSTANTIATE_PACKET(Type)
SDFMARCH_BUILTIN_SCENES(SDFMARCH_BUILTIN_INSTANTIATE_)
#undef SDFMARCH_BUILTIN_INSTANTIATE_
