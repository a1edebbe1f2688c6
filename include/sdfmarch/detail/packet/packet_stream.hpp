#pragma once
// The stream: P packets fed from a queue of work items, each packet refilled
// once all its lanes are done (or each lane as soon as its item is done,
// RenderSettings::laneRefill); the primary march and the shadow march run on it.
#include <utility>

#include "sdfmarch/detail/packet/lane_ops.hpp"

SDFMARCH_KERNEL_BEGIN
namespace packet {

template <class Arch>
struct PacketStream {
    using B = xsimd::batch<float, Arch>;
    using M = xsimd::batch_bool<float, Arch>;
    static constexpr int W = int(B::size);
    using L = LaneOps<Arch>;

    // Packets marched side by side: a march step is a chain of dependent
    // operations (t += d), so one packet alone leaves the core waiting on
    // latencies; P independent packets in flight let it overlap them. 4 was
    // the fastest of 2 to 6 in A/B runs (docs/renderer.md 4.5).
    static constexpr int P = 4;

    // Runs f(integral_constant<int, p>) for p = 0..P-1 as straight-line code,
    // so each packet's state has fixed names (registers, not a stack array).
    template <class F, int... I>
    static SDFMARCH_INLINE void forEachPacket(F&& f, std::integer_sequence<int, I...>) {
        (f(std::integral_constant<int, I>{}), ...);
    }
    template <class F>
    static SDFMARCH_INLINE void forPackets(F&& f) {
        forEachPacket(f, std::make_integer_sequence<int, P>{});
    }
    static constexpr unsigned allLanes = (1u << W) - 1u;

    // Feeds P packets from a queue of n items until the queue and the lanes
    // are empty. refill(p, take, fresh, first) loads items first.. into the
    // lanes `take` of packet p (`fresh` is their mask); step(p, active)
    // advances packet p one step and returns the lanes that finished;
    // retire(p, bits) records what the finished lanes `bits` of packet p found.
    // With byLane, a lane that finishes is refilled before the next step;
    // without, a packet is refilled once all its lanes have finished, so it
    // always holds neighbouring items at a like stage of their work (a block
    // of pixels, the hits of a block), whose points lie close together: the
    // bounds of the skipped parts, the shadow exit and the pruned tapes are
    // taken over the packet's points, and a tight packet has tight bounds.
    // Whole-packet refills are faster though fewer lanes are busy, and a
    // threshold between the two (refill once some lanes are free) was slower
    // than either (docs/renderer.md 4.5 has the figures). Finished lanes
    // keep their state (steps only change active lanes), so they are retired
    // just before they are refilled, and the rest at the end: retiring inside
    // the refill's branch costs nothing on the steps where no lane finished
    // (about half of them), where an unconditional retire would.
    template <class Refill, class Step, class Retire>
    static SDFMARCH_INLINE void runStream(int n, bool byLane, Refill&& refill, Step&& step, Retire&& retire) {
        M active[P];
        unsigned free[P], finished[P];
        forPackets([&](auto pc) SDFMARCH_LAMBDA_INLINE {
            active[decltype(pc)::value] = M(false);
            free[decltype(pc)::value] = allLanes;
            finished[decltype(pc)::value] = 0;
        });
        int next = 0;
        for (;;) {
            unsigned busy = 0;
            forPackets([&](auto pc) SDFMARCH_LAMBDA_INLINE {
                constexpr int p = decltype(pc)::value;
                // (refilling on every step without this test is slower)
                if ((byLane ? free[p] != 0u : free[p] == allLanes) && next < n) {
                    retire(pc, finished[p]);
                    finished[p] = 0;
                    const unsigned take = L::takeLanes(free[p], n - next);
                    const M fresh = L::fromBits(take);
                    refill(pc, take, fresh, next);
                    next += __builtin_popcount(take);
                    free[p] &= ~take;
                    active[p] = active[p] || fresh;
                }
                busy |= allLanes & ~free[p];
            });
            if (!busy) break;
            forPackets([&](auto pc) SDFMARCH_LAMBDA_INLINE {
                constexpr int p = decltype(pc)::value;
                if (free[p] == allLanes) return;
                const M done = step(pc, active[p]);
                const unsigned bits = laneBits<Arch>(done);
                free[p] |= bits;
                finished[p] |= bits;
                active[p] = active[p] && !done;
            });
        }
        forPackets([&](auto pc) SDFMARCH_LAMBDA_INLINE { retire(pc, finished[decltype(pc)::value]); });
    }
};

}  // namespace packet
SDFMARCH_KERNEL_END
