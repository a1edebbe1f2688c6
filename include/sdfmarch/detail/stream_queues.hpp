#pragma once
// The stream's queues: the tile's rays and the dense queue of their hits,
// structures of arrays in one block of thread scratch memory.
#include <cstddef>
#include <cstdint>

#include "sdfmarch/detail/frame.hpp"
#include "sdfmarch/detail/lane_ops.hpp"

SDFMARCH_KERNEL_BEGIN
namespace packet {
using detail::threadScratch;

template <class Arch>
struct StreamQueues {
    using B = xsimd::batch<float, Arch>;
    static constexpr int W = int(B::size);
    using L = LaneOps<Arch>;

    static B laneIndex() {
        alignas(64) float v[W];
        for (int l = 0; l < W; ++l) v[l] = float(l);
        return B::load_aligned(v);
    }

    // The tile's rays in stream order (pixel blocks, then samples, then lanes,
    // skipping lanes outside the tile), structure of arrays.
    struct Rays {
        int n = 0;
        float *rdx, *rdy, *rdz, *t0, *item;   // camera ray; item[i] = i
        float *t, *id, *steps;                 // primary march result: id as the scene gave it
        float* hit;                            // 1 for a hit, 0 for a miss (any id is a hit's id)
        float *cr, *cg, *cb;                   // final colour
        float *logItem, *logT, *logId, *logSteps, *logHit;  // march results in the order rays finished
        int* hitOf;                            // index in the hit queue, -1 for a miss
    };
    // Dense queue of hits: what shading needs, copied out of the rays once.
    struct Hits {
        int n = 0;
        int* ray;
        float *item, *rdx, *rdy, *rdz, *t, *id, *steps, *ox, *oy, *oz, *nx, *ny, *nz, *ar, *ag, *ab, *ao, *sha, *shs;
        float *logItem, *logSha, *logShs;  // shadow results in the order shadow rays finished
    };

    static std::size_t roundUp(std::size_t v) { return (v + std::size_t(W) - 1) / std::size_t(W) * std::size_t(W); }

    static void allocate(int nRays, Rays& r, Hits& h) {
        const std::size_t n = roundUp(std::size_t(nRays)) + std::size_t(W);  // padded for full loads
        float** rayPtrs[] = {&r.rdx, &r.rdy, &r.rdz, &r.t0, &r.item, &r.t, &r.id, &r.steps, &r.hit, &r.cr, &r.cg, &r.cb,
                             &r.logItem, &r.logT, &r.logId, &r.logSteps, &r.logHit};
        float** hitPtrs[] = {&h.item, &h.rdx, &h.rdy, &h.rdz, &h.t, &h.id, &h.steps, &h.ox, &h.oy, &h.oz,
                             &h.nx, &h.ny, &h.nz, &h.ar, &h.ag, &h.ab, &h.ao, &h.sha, &h.shs,
                             &h.logItem, &h.logSha, &h.logShs};
        const std::size_t arrays = sizeof(rayPtrs) / sizeof(rayPtrs[0]) + sizeof(hitPtrs) / sizeof(hitPtrs[0]) + 2;
        float* mem = threadScratch(n * arrays);
        std::size_t k = 0;
        for (float** p : rayPtrs) *p = mem + n * k++;
        for (float** p : hitPtrs) *p = mem + n * k++;
        r.hitOf = reinterpret_cast<int*>(mem + n * k++);
        h.ray = reinterpret_cast<int*>(mem + n * k++);
    }

    // Compacts the hits into a dense queue, with their rays.
    static void gatherHits(Rays& r, Hits& h) {
        // A packet of rays at a time, its hits compressed onto the queue's end (in ray order).
        int n = 0;
        const B lanes = laneIndex();
        for (int k = 0; k < r.n; k += W) {
            const B id = B::load_aligned(r.id + k);
            const unsigned bits = laneBits<Arch>((B::load_aligned(r.hit + k) > B(0.0f)) && (lanes < B(float(r.n - k))));
            L::append({h.item, h.rdx, h.rdy, h.rdz, h.t, h.id, h.steps}, n, bits,
                      {B::load_aligned(r.item + k), B::load_aligned(r.rdx + k), B::load_aligned(r.rdy + k),
                       B::load_aligned(r.rdz + k), B::load_aligned(r.t + k), id, B::load_aligned(r.steps + k)});
            n += __builtin_popcount(bits);
        }
        h.n = n;
        for (int i = 0; i < r.n; ++i) r.hitOf[i] = -1;
        for (int e = 0; e < n; ++e) {  // h.item held the ray's index; from here on, the hit's own
            h.ray[e] = int(h.item[e]);
            r.hitOf[h.ray[e]] = e;
            h.item[e] = float(e);
        }
        // Pad the last packet with copies of the first hit so full loads stay finite.
        for (int k = n; n && k < int(roundUp(std::size_t(n))); ++k) {
            h.ray[k] = h.ray[0];
            h.rdx[k] = h.rdx[0]; h.rdy[k] = h.rdy[0]; h.rdz[k] = h.rdz[0];
            h.t[k] = h.t[0]; h.id[k] = h.id[0]; h.steps[k] = h.steps[0];
        }
    }
};

}  // namespace packet
SDFMARCH_KERNEL_END
