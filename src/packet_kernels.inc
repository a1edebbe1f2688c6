// Included by each per-ISA translation unit: the packet kernels of the
// built-in scenes, compiled with that unit's target flags.
#include "sdfmarch/builtin.hpp"
#include "sdfmarch/detail/packet_renderer.hpp"

SDFMARCH_INSTANTIATE_PACKET(sdfmarch::HeroScene)
SDFMARCH_INSTANTIATE_PACKET(sdfmarch::SphereGridScene)
SDFMARCH_INSTANTIATE_PACKET(sdfmarch::RingsScene)
