#pragma once
// The gamma stage's 8-bit result without its pow, bit for bit: where only the
// bytes of a colour are kept (StreamPackets::writeColours at aa 1), the byte
// the pow path would store, byteLanes(powPositive(max(c, 0), 1 / gamma)), is a
// non-decreasing function of the linear colour c. The smallest float giving
// each byte k = 1..255 (its threshold t_k) is found with that very pow, by
// binary search over float bits, once per thread, ISA and gamma value; a
// colour's byte is then the number of thresholds at or below it. The
// thresholds sit in buckets of 2^shift float bits that each hold at most one
// (no two lie closer), so one table read per channel gives the byte at the
// bucket's start and the threshold's offset within it. docs/renderer.md,
// section 8.6, has the rule and how it is checked.
//
// The table is made only when it provably matches the pow around every
// threshold (each of the 2 * kCheck floats nearest each threshold is checked
// against the pow at build time); a gamma whose bytes jump (two thresholds on
// one float), whose thresholds are too close for a table of kMaxEntries, or
// that fails the check keeps the pow path. Memory: threadScratch slot 3 (no
// std containers in kernel units).
#include <cstdint>
#include <cstring>

#include "sdfmarch/detail/frame_context.hpp"
#include "sdfmarch/detail/packet/lane_ops.hpp"
#include "sdfmarch/detail/packet/packet_pixels.hpp"

SDFMARCH_KERNEL_BEGIN
namespace packet {

// One address per ISA unit's architecture: the table of one ISA's pow is not another's.
template <class Arch>
struct GammaBytesTag {
    static inline const char tag = 0;
};

template <class Arch>
struct GammaBytes {
    using B = xsimd::batch<float, Arch>;
    using I = xsimd::batch<int32_t, Arch>;
    static constexpr int W = int(B::size);
    static constexpr int kMaxEntries = 1 << 14;
    static constexpr int kCheck = 256;  // floats checked on each side of every threshold
    static constexpr int kInfBits = 0x7f800000;

    struct Header {
        const void* tag;  // the ISA unit's architecture (GammaBytesTag)
        uint32_t eBits;   // the exponent 1 / gamma, as bits
        int32_t state;    // 0: not made, 1: table ready, 2: this gamma keeps the pow
        int32_t lo;       // bits of the float just below t_1 (bucket 0 starts there)
        int32_t topBits;  // bits of t_255: colours are clamped to it
        int32_t shift;    // a bucket is 2^shift float bits
        int32_t count;    // entries
    };
    static constexpr std::size_t kHeaderFloats = 16;
    static_assert(sizeof(Header) <= kHeaderFloats * sizeof(float), "the header fits its floats");

    const Header* h = nullptr;
    const int32_t* entries = nullptr;  // (byte at the bucket's start) << 24 | offset of its threshold (2^shift: none)

    bool ready() const { return h && h->state == 1; }

    // The pow path's byte of each lane: applyGamma's formula (shading.hpp) and
    // the 8-bit rule (BlockStore::byteLanes), the same operations.
    static SDFMARCH_INLINE B powBytes(const B& c, const B& e) {
        return BlockStore<Arch, 1, 1>::byteLanes(powPositive(max(c, B(0.0f)), e));
    }

    // The table's byte of each lane (lanes of whole numbers 0..255, int32).
    SDFMARCH_INLINE I bytes(const B& c) const {
        B m = xsimd::select(c > B(0.0f), c, B(0.0f));  // NaN, -0 and below: 0
        m = xsimd::min(m, xsimd::bitwise_cast<B>(I(h->topBits)));
        const I d = xsimd::max(xsimd::bitwise_cast<I>(m) - I(h->lo), I(0));
        const I e = gatherInts(d >> h->shift);
        // 1 where the offset reaches the entry's threshold (both below 2^24, so
        // the difference's sign says it). No select on int lanes here: xsimd
        // 8.1's AVX-512 one does not compile without optimisation (a consumer's
        // debug build of a packet scene).
        const I over = (((d & I((1 << h->shift) - 1)) - (e & I(0x00ffffff))) >> 31) + I(1);
        return ((e >> 24) & I(0xff)) + over;
    }
    // One lane's byte, the same rule (for pixels of blocks cut by a tile's edge).
    uint8_t byte(float c) const {
        float m = c > 0.0f ? c : 0.0f;
        float top;
        std::memcpy(&top, &h->topBits, sizeof top);
        m = m < top ? m : top;
        int32_t b;
        std::memcpy(&b, &m, sizeof b);
        const int32_t d = b - h->lo > 0 ? b - h->lo : 0;
        const int32_t e = entries[d >> h->shift];
        return uint8_t(((e >> 24) & 0xff) + ((d & ((1 << h->shift) - 1)) >= (e & 0x00ffffff) ? 1 : 0));
    }

    SDFMARCH_INLINE I gatherInts(const I& idx) const {
        return xsimd::bitwise_cast<I>(gatherLanes<Arch>(reinterpret_cast<const float*>(entries), idx));
    }

    // This thread's table for exponent e = 1 / gamma (made on first use, kept
    // while the exponent and the ISA unit stay the same).
    static GammaBytes forExponent(float e) {
        float* mem = detail::threadScratch(kHeaderFloats + std::size_t(kMaxEntries), 3);
        Header* hd = reinterpret_cast<Header*>(mem);
        GammaBytes g;
        g.h = hd;
        g.entries = reinterpret_cast<const int32_t*>(mem + kHeaderFloats);
        uint32_t eBits;
        std::memcpy(&eBits, &e, sizeof eBits);
        if (hd->state == 0 || hd->tag != &GammaBytesTag<Arch>::tag || hd->eBits != eBits) {
            hd->tag = &GammaBytesTag<Arch>::tag;
            hd->eBits = eBits;
            hd->state = make(e, *hd, reinterpret_cast<int32_t*>(mem + kHeaderFloats)) ? 1 : 2;
        }
        return g;
    }

  private:
    static B fromBits(const I& b) { return xsimd::bitwise_cast<B>(b); }

    // t[k-1] = the smallest float bits whose pow byte is at least k (k = 1..255),
    // lane-parallel binary searches over [0, +inf]. False when +inf falls short of some k.
    static bool thresholds(float e, int32_t (&t)[255]) {
        const B eb(e);
        alignas(64) int32_t lanes[W];
        for (int l = 0; l < W; ++l) lanes[l] = l;
        const I laneIdx = I::load_aligned(lanes);
        for (int k0 = 1; k0 <= 255; k0 += W) {
            const B k = xsimd::batch_cast<float>(xsimd::min(laneIdx + I(k0), I(255)));  // (lanes past 255 repeat it)
            // lo: byte < k (0 has byte 0), hi: byte >= k
            I lo(0), hi(kInfBits);
            if (!xsimd::all(powBytes(fromBits(hi), eb) >= k)) return false;
            for (int it = 0; it < 31; ++it) {
                const I mid = lo + ((hi - lo) >> 1);
                // (the bits blended as float lanes: see `over` above)
                const auto ge = powBytes(fromBits(mid), eb) >= k;
                hi = xsimd::bitwise_cast<I>(xsimd::select(ge, xsimd::bitwise_cast<B>(mid), xsimd::bitwise_cast<B>(hi)));
                lo = xsimd::bitwise_cast<I>(xsimd::select(ge, xsimd::bitwise_cast<B>(lo), xsimd::bitwise_cast<B>(mid)));
            }
            alignas(64) int32_t v[W];
            hi.store_aligned(v);
            for (int l = 0; l < W && k0 + l <= 255; ++l) t[k0 + l - 1] = v[l];
        }
        return true;
    }

    static bool make(float e, Header& hd, int32_t* entries) {
        int32_t t[255];
        if (!thresholds(e, t)) return false;
        // In order, no two on one float (a byte skipped); the closest two set the bucket size.
        int32_t gap = kInfBits;
        for (int k = 1; k < 255; ++k) {
            if (t[k] <= t[k - 1]) return false;
            if (t[k] - t[k - 1] < gap) gap = t[k] - t[k - 1];
        }
        int shift = 0;
        while (shift < 22 && (int64_t(1) << (shift + 1)) <= int64_t(gap)) ++shift;
        const int32_t lo = t[0] - 1;
        const int64_t count = (int64_t(t[254] - lo) >> shift) + 1;
        if (count > kMaxEntries) return false;
        hd.lo = lo;
        hd.topBits = t[254];
        hd.shift = shift;
        hd.count = int32_t(count);
        const int64_t size = int64_t(1) << shift;
        int below = 0;  // thresholds at or below the bucket's start
        for (int64_t j = 0; j < count; ++j) {
            const int64_t start = int64_t(lo) + (j << shift);
            while (below < 255 && int64_t(t[below]) <= start) ++below;
            int64_t off = size;
            if (below < 255 && int64_t(t[below]) < start + size) off = int64_t(t[below]) - start;
            entries[j] = int32_t((uint32_t(below) << 24) | uint32_t(off));
        }
        // The check: every float within kCheck of each threshold, the table against the pow.
        GammaBytes g;
        g.h = &hd;
        g.entries = entries;
        const B eb(e);
        alignas(64) int32_t lanes[W];
        for (int l = 0; l < W; ++l) lanes[l] = l;
        const I laneIdx = I::load_aligned(lanes);
        for (int k = 0; k < 255; ++k) {
            for (int32_t b = t[k] - kCheck; b < t[k] + kCheck; b += W) {
                I bits = laneIdx + I(b);
                bits = xsimd::min(xsimd::max(bits, I(0)), I(kInfBits));
                const B c = fromBits(bits);
                const I want = xsimd::batch_cast<int32_t>(powBytes(c, eb));
                if (!xsimd::all(g.bytes(c) == want)) return false;
            }
        }
        return true;
    }
};

}  // namespace packet
SDFMARCH_KERNEL_END
