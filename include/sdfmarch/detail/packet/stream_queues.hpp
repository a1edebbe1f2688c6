#pragma once
// The stream's queues: the tile's rays and the dense queue of their hits,
// structures of arrays in one block of thread scratch memory.
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "sdfmarch/detail/frame_context.hpp"
#include "sdfmarch/detail/hit_order.hpp"
#include "sdfmarch/detail/packet/lane_ops.hpp"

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

    // The queues' float arrays, each listed once: the structs, allocate() and
    // the scratch size all walk these lists.
#define SDFMARCH_RAY_ARRAYS(X)                                                                                   \
    X(rdx) X(rdy) X(rdz) X(t0) X(item) /* camera ray; item[i] = i */                                              \
    X(t) X(id) X(steps)                /* primary march result: id as the scene gave it */                         \
    X(hit)                             /* 1 for a hit, 0 for a miss (any id is a hit's id) */                     \
    X(cr) X(cg) X(cb)                  /* final colour */                                                         \
    X(logItem) X(logT) X(logId) X(logSteps) X(logHit) /* march results in the order rays finished */
#define SDFMARCH_HIT_ARRAYS(X)                                                                                   \
    X(item) X(rdx) X(rdy) X(rdz) X(t) X(id) X(steps) /* copied from the ray */                                    \
    X(ox) X(oy) X(oz) X(nx) X(ny) X(nz) X(ar) X(ag) X(ab) X(ao) /* surface: shadow origin, normal, albedo, AO */   \
    X(sha) X(shs)                                    /* shadow value and samples */                               \
    X(logItem) X(logSha) X(logShs)                   /* shadow results in the order shadow rays finished */
#define SDFMARCH_QUEUE_FIELD(name) float* name;
#define SDFMARCH_QUEUE_COUNT(name) +1

    // The tile's rays in stream order (pixel blocks, then samples, then lanes,
    // skipping lanes outside the tile), structure of arrays.
    struct Rays {
        int n = 0;
        SDFMARCH_RAY_ARRAYS(SDFMARCH_QUEUE_FIELD)
        int* hitOf;  // index in the hit queue, -1 for a miss (set by indexHits, for records only)
    };
    // Dense queue of hits: what shading needs, copied out of the rays once.
    struct Hits {
        int n = 0;
        int* ray;
        SDFMARCH_HIT_ARRAYS(SDFMARCH_QUEUE_FIELD)
    };

    static std::size_t roundUp(std::size_t v) { return (v + std::size_t(W) - 1) / std::size_t(W) * std::size_t(W); }

    static void allocate(int nRays, Rays& r, Hits& h) {
        const std::size_t n = roundUp(std::size_t(nRays)) + std::size_t(W);  // padded for full loads
        constexpr std::size_t arrays = 0 SDFMARCH_RAY_ARRAYS(SDFMARCH_QUEUE_COUNT) SDFMARCH_HIT_ARRAYS(SDFMARCH_QUEUE_COUNT) + 2;
        float* mem = threadScratch(n * arrays);
        std::size_t k = 0;
#define SDFMARCH_QUEUE_PLACE(name) q.name = mem + n * k++;
        {
            Rays& q = r;
            SDFMARCH_RAY_ARRAYS(SDFMARCH_QUEUE_PLACE)
        }
        {
            Hits& q = h;
            SDFMARCH_HIT_ARRAYS(SDFMARCH_QUEUE_PLACE)
        }
#undef SDFMARCH_QUEUE_PLACE
        r.hitOf = reinterpret_cast<int*>(mem + n * k++);
        h.ray = reinterpret_cast<int*>(mem + n * k++);
    }
    // Results logged in the order rays finish, as (log array, array in queue order).
#define SDFMARCH_MARCH_LOG(X) X(logT, t) X(logId, id) X(logSteps, steps) X(logHit, hit)
#define SDFMARCH_SHADOW_LOG(X) X(logSha, sha) X(logShs, shs)
#define SDFMARCH_LOG_ARRAY(log, name) , q.log
#define SDFMARCH_LOG_VALUE(log, name) , name
#define SDFMARCH_LOG_BACK(log, name) q.name[at] = q.log[i];

    // Appends the lanes of `bits` to the march's log; unlogMarch() puts every
    // logged ray back in stream order (every ray finishes once).
    static SDFMARCH_INLINE void logMarch(Rays& q, int at, unsigned bits, const B& item, const B& t, const B& id,
                                         const B& steps, const B& hit) {
        L::append({q.logItem SDFMARCH_MARCH_LOG(SDFMARCH_LOG_ARRAY)}, at, bits, {item SDFMARCH_MARCH_LOG(SDFMARCH_LOG_VALUE)});
    }
    static void unlogMarch(Rays& q, int logged) {
        for (int i = 0; i < logged; ++i) {
            const int at = int(q.logItem[i]);
            SDFMARCH_MARCH_LOG(SDFMARCH_LOG_BACK)
        }
    }
    // The same for the shadow march over the hit queue (back to queue order).
    static SDFMARCH_INLINE void logShadow(Hits& q, int at, unsigned bits, const B& item, const B& sha, const B& shs) {
        L::append({q.logItem SDFMARCH_SHADOW_LOG(SDFMARCH_LOG_ARRAY)}, at, bits, {item SDFMARCH_SHADOW_LOG(SDFMARCH_LOG_VALUE)});
    }
    static void unlogShadow(Hits& q, int logged) {
        for (int i = 0; i < logged; ++i) {
            const int at = int(q.logItem[i]);
            SDFMARCH_SHADOW_LOG(SDFMARCH_LOG_BACK)
        }
    }
#undef SDFMARCH_LOG_ARRAY
#undef SDFMARCH_LOG_VALUE
#undef SDFMARCH_LOG_BACK
#undef SDFMARCH_MARCH_LOG
#undef SDFMARCH_SHADOW_LOG

    // What a hit copies from its ray (besides its index, item).
#define SDFMARCH_HIT_FROM_RAY(X) X(rdx) X(rdy) X(rdz) X(t) X(id) X(steps)
#define SDFMARCH_HIT_ARRAY(name) , h.name
#define SDFMARCH_RAY_LOAD(name) , B::load_aligned(r.name + k)
#define SDFMARCH_HIT_PAD(name) h.name[k] = h.name[0];
    // Compacts the hits into a dense queue, with their rays.
    static void gatherHits(Rays& r, Hits& h) {
        // A packet of rays at a time, its hits compressed onto the queue's end (in ray order).
        int n = 0;
        const B lanes = laneIndex();
        for (int k = 0; k < r.n; k += W) {
            const unsigned bits = laneBits<Arch>((B::load_aligned(r.hit + k) > B(0.0f)) && (lanes < B(float(r.n - k))));
            L::append({h.item SDFMARCH_HIT_FROM_RAY(SDFMARCH_HIT_ARRAY)}, n, bits,
                      {B::load_aligned(r.item + k) SDFMARCH_HIT_FROM_RAY(SDFMARCH_RAY_LOAD)});
            n += __builtin_popcount(bits);
        }
        h.n = n;
        // h.item held the ray's index; from here on, the hit's own (a packet
        // at a time: the lanes past n are padding, whatever they hold).
        for (int e = 0; e < n; e += W) {
            xsimd::batch_cast<int32_t>(B::load_aligned(h.item + e)).store_unaligned(h.ray + e);
            (B(float(e)) + lanes).store_aligned(h.item + e);
        }
        padHits(h);
    }
    // Pads the last packet with copies of the first hit so full loads stay finite.
    static void padHits(Hits& h) {
        for (int k = h.n; h.n && k < int(roundUp(std::size_t(h.n))); ++k) {
            h.ray[k] = h.ray[0];
            SDFMARCH_HIT_FROM_RAY(SDFMARCH_HIT_PAD)
        }
    }
    // Puts the hit queue in the Morton order of the hits' points
    // (detail::placeOrder), so each packet of hits lies in a small region: a
    // scene that picks its code by region (pruned tapes) then runs short code
    // for normals, AO and the shadow march. Every hit keeps its ray index
    // (h.ray) and its results depend on its own point only, so no bit of the
    // image or of a sample count changes.
    static void sortHitsByPlace(Hits& h, const float ro[3]) {
        const int n = h.n;
        if (n <= W) return;
        float* mem = threadScratch(5 * std::size_t(n) + 16, 4);
        uint32_t* order = reinterpret_cast<uint32_t*>(mem);  // and 3n of placeOrder's scratch
        float* tmp = mem + 4 * std::size_t(n);
        float* pt[3] = {h.ox, h.oy, h.oz};  // the points, in arrays surfaceStream fills later
        const float* rd[3] = {h.rdx, h.rdy, h.rdz};
        for (int a = 0; a < 3; ++a)
            for (int e = 0; e < n; ++e) pt[a][e] = ro[a] + rd[a][e] * h.t[e];
        if (!detail::placeOrder(n, h.ox, h.oy, h.oz, order, order + n)) return;
        auto permute = [&](float* a) {
            for (int i = 0; i < n; ++i) tmp[i] = a[order[i]];
            std::copy(tmp, tmp + n, a);
        };
#define SDFMARCH_HIT_PERMUTE(name) permute(h.name);
        SDFMARCH_HIT_FROM_RAY(SDFMARCH_HIT_PERMUTE)
#undef SDFMARCH_HIT_PERMUTE
        uint32_t* ray = order + n;  // free now
        for (int i = 0; i < n; ++i) ray[i] = uint32_t(h.ray[order[i]]);
        for (int i = 0; i < n; ++i) h.ray[i] = int(ray[i]);
        padHits(h);
    }
    // r.hitOf from the hit queue (only the per-sample records read it).
    static void indexHits(Rays& r, const Hits& h) {
        for (int i = 0; i < r.n; ++i) r.hitOf[i] = -1;
        for (int e = 0; e < h.n; ++e) r.hitOf[h.ray[e]] = e;
    }
#undef SDFMARCH_HIT_FROM_RAY
#undef SDFMARCH_HIT_ARRAY
#undef SDFMARCH_RAY_LOAD
#undef SDFMARCH_HIT_PAD
#undef SDFMARCH_QUEUE_FIELD
#undef SDFMARCH_QUEUE_COUNT
#undef SDFMARCH_RAY_ARRAYS
#undef SDFMARCH_HIT_ARRAYS
};

}  // namespace packet
SDFMARCH_KERNEL_END
