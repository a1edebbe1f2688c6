#pragma once
// The packet renderer: W rays marched together in xsimd batches, with an
// `active` mask that only ever narrows. Two ways to feed the lanes:
//   plain  - a packet is a block of neighbouring pixels (2x2, 4x2, 4x4) and
//            marches until its slowest ray is done;
//   stream - the tile's rays are queued; a packet takes the next W rays once
//            its lanes are done (or each lane the next ray at once, with
//            RenderSettings::laneRefill), hits are compacted into dense
//            queues for shading, and the shadow march is fed the same way.
// Include this header only in a translation unit compiled for one ISA (see
// SDFMARCH_INSTANTIATE_PACKET and the CMake function sdfmarch_add_packet_scene).
//
// The pieces, one idea each: packet_arch.hpp (the unit's ISA), lane_ops.hpp
// (lane bit tricks per ISA), packet_kernel.hpp (march, shadow and surface
// steps), plain_packets.hpp, stream_queues.hpp (the stream's rays and hits),
// packet_stream.hpp (feeding P packets from a queue), packet_pixels.hpp (block
// stores), stream_packets.hpp. This header adds the entry point and the
// instantiation macro.
#include "sdfmarch/detail/packet/plain_packets.hpp"
#include "sdfmarch/detail/packet/stream_packets.hpp"
#include "sdfmarch/render.hpp"

namespace sdfmarch {
namespace detail {
template <class Scene, Isa I>
void packetTile(const Scene& scene, const FrameContext& ctx, const Tile& tile, const RenderTarget& target,
                RenderStats& stats) {
    static_assert(I == SDFMARCH_ARCH_ISA, "a packet kernel is instantiated only for its own translation unit's ISA");
    if (ctx.packets == PacketMode::Plain) {
        packet::PlainPackets<Scene, SDFMARCH_ARCH> r{{scene, ctx, stats}};
        r.renderTile(tile, target);
    } else {
        packet::StreamPackets<Scene, SDFMARCH_ARCH> r{{scene, ctx, stats}};
        r.renderTile(tile, target);
    }
}
}  // namespace detail
}  // namespace sdfmarch

// Explicit instantiation of the packet kernel of `Scene` for this translation unit's ISA.
#define SDFMARCH_INSTANTIATE_PACKET(Scene)                                                          \
    template void sdfmarch::detail::packetTile<Scene, SDFMARCH_ARCH_ISA>(                           \
        const Scene&, const sdfmarch::detail::FrameContext&, const sdfmarch::Tile&, const sdfmarch::RenderTarget&, \
        sdfmarch::RenderStats&);
