#pragma once
// Lane operations of one ISA: a mask as bits, bits as a mask, and moving lanes
// without a round trip through memory (expand, compress, branch-free append).
#include <cstdint>
#include <limits>

#include "sdfmarch/detail/packet/packet_arch.hpp"
#include "sdfmarch/lanes.hpp"  // PowPositiveOf

SDFMARCH_KERNEL_BEGIN

// x^e for x >= 0 on a batch (lanes.hpp's powPositive): 2^(e log2 x), with
// x = 2^k m, m in [sqrt(1/2), sqrt(2)), log2 m = f P(f) for f = m - 1 (P of
// degree 8), and 2^y = 2^n 2^r for n = y rounded to an integer, 2^r of
// degree 6 on [-1/2, 1/2] (both fitted for relative error: 2.6e-8, 1.9e-9);
// its accuracy against std::pow is in docs/renderer.md ("Conventions").
// x = 0 or NaN gives 0, x below FLT_MIN is taken as FLT_MIN, and 2^y is kept
// in [2^-126, 2^127] (those results round to the same 8-bit levels).
template <class Arch>
struct PowPositiveOf<xsimd::batch<float, Arch>> {
    using B = xsimd::batch<float, Arch>;
    using I = xsimd::batch<int32_t, Arch>;
    static SDFMARCH_INLINE B log2(const B& x) {
        const I bits = xsimd::bitwise_cast<I>(xsimd::max(x, B(std::numeric_limits<float>::min()))) + I(0x3f800000 - 0x3f3504f3);
        const B k = xsimd::batch_cast<float>((bits >> 23) - I(127));
        const B f = xsimd::bitwise_cast<B>((bits & I(0x007fffff)) + I(0x3f3504f3)) - B(1.0f);
        B p = B(1.260338196e-01f);
        p = xsimd::fma(p, f, B(-2.073772119e-01f));
        p = xsimd::fma(p, f, B(2.156922316e-01f));
        p = xsimd::fma(p, f, B(-2.389278691e-01f));
        p = xsimd::fma(p, f, B(2.879168058e-01f));
        p = xsimd::fma(p, f, B(-3.607044568e-01f));
        p = xsimd::fma(p, f, B(4.809106479e-01f));
        p = xsimd::fma(p, f, B(-7.213473379e-01f));
        p = xsimd::fma(p, f, B(1.442695004e+00f));
        return xsimd::fma(f, p, k);
    }
    static SDFMARCH_INLINE B exp2(const B& y0) {
        const B y = xsimd::min(xsimd::max(y0, B(-126.0f)), B(127.0f));
        const B n = xsimd::nearbyint(y), r = y - n;
        B p = B(1.534697024e-04f);
        p = xsimd::fma(p, r, B(1.339994166e-03f));
        p = xsimd::fma(p, r, B(9.618484661e-03f));
        p = xsimd::fma(p, r, B(5.550328744e-02f));
        p = xsimd::fma(p, r, B(2.402264693e-01f));
        p = xsimd::fma(p, r, B(6.931472058e-01f));
        p = xsimd::fma(p, r, B(1.000000001e+00f));
        return p * xsimd::bitwise_cast<B>((xsimd::batch_cast<int32_t>(n) + I(127)) << 23);
    }
    static SDFMARCH_INLINE B apply(const B& x, const B& e) { return xsimd::select(x > B(0.0f), exp2(log2(x) * e), B(0.0f)); }
};

namespace packet {

// One bit per lane of a mask.
template <class Arch>
inline unsigned laneBits(const xsimd::batch_bool<float, Arch>& m) {
    constexpr std::size_t W = xsimd::batch<float, Arch>::size;
    if constexpr (W == 16) {
        return unsigned(typename xsimd::batch_bool<float, Arch>::register_type(m));
    } else if constexpr (W == 8) {
        return unsigned(_mm256_movemask_ps(typename xsimd::batch_bool<float, Arch>::register_type(m)));
    } else {
        return unsigned(_mm_movemask_ps(typename xsimd::batch_bool<float, Arch>::register_type(m)));
    }
}

// base[idx[l]] for each lane l, inline (xsimd's gather is an out-of-line call,
// which in a loop with several packets in flight spills every live register).
template <class Arch>
SDFMARCH_INLINE xsimd::batch<float, Arch> gatherLanes(const float* base, const xsimd::batch<int32_t, Arch>& idx) {
    using B = xsimd::batch<float, Arch>;
    using IR = typename xsimd::batch<int32_t, Arch>::register_type;
    constexpr std::size_t W = B::size;
    if constexpr (W == 16) {
        return B(_mm512_i32gather_ps(IR(idx), base, 4));
    } else if constexpr (W == 8) {
        return B(_mm256_i32gather_ps(base, IR(idx), 4));
    } else {  // SSE4 has no gather
        const __m128i i = IR(idx);
        return B(_mm_setr_ps(base[_mm_cvtsi128_si32(i)], base[_mm_extract_epi32(i, 1)], base[_mm_extract_epi32(i, 2)],
                             base[_mm_extract_epi32(i, 3)]));
    }
}

// Lane refills without a round trip through memory: AVX-512 has expand
// loads; AVX2 and SSE4 permute a plain load with a table of lane orders.
template <class Arch>
struct LaneOps {
    using B = xsimd::batch<float, Arch>;
    using M = xsimd::batch_bool<float, Arch>;
    static constexpr int W = int(B::size);

    // Lane order tables for masks of W bits (AVX2 and SSE4; AVX-512 has the
    // instructions): expand[m][l] = rank of lane l among the set bits of m,
    // compress[m][k] = the lane of the k-th set bit of m.
    struct Table {
        static constexpr unsigned N = W < 16 ? W : 1;
        alignas(64) int32_t expand[1u << N][N];
        alignas(64) int32_t compress[1u << N][N];
        Table() {
            if constexpr (W < 16)
                for (unsigned m = 0; m < (1u << W); ++m) {
                    int rank = 0;
                    for (int l = 0; l < W; ++l) expand[m][l] = compress[m][l] = 0;
                    for (int l = 0; l < W; ++l)
                        if ((m >> l) & 1u) {
                            compress[m][rank] = l;
                            expand[m][l] = rank++;
                        }
                }
        }
    };
    static const Table& table() {
        static const Table t;
        return t;
    }

    // SSE4 has no variable dword permute: dword indices become a byte shuffle control, 4*i + (0,1,2,3).
    static __m128 permute4(const __m128& v, const int32_t* idx4) {
        const __m128i idx = _mm_load_si128(reinterpret_cast<const __m128i*>(idx4));
        const __m128i bytes = _mm_add_epi8(_mm_shuffle_epi8(_mm_slli_epi32(idx, 2),
                                                            _mm_setr_epi8(0, 0, 0, 0, 4, 4, 4, 4, 8, 8, 8, 8, 12, 12, 12, 12)),
                                           _mm_setr_epi8(0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3));
        return _mm_castsi128_ps(_mm_shuffle_epi8(_mm_castps_si128(v), bytes));
    }

    static M fromBits(unsigned bits) {
        if constexpr (W == 16) {
            return M(typename M::register_type(bits));
        } else if constexpr (W == 8) {
            const __m256i lane = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
            return M(_mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(int(bits)), lane), lane)));
        } else {
            const __m128i lane = _mm_setr_epi32(1, 2, 4, 8);
            return M(_mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(_mm_set1_epi32(int(bits)), lane), lane)));
        }
    }

    // `old` with the lanes of `bits` replaced, in lane order, by src[0], src[1], ...
    // Reads W floats from src (arrays are padded for it).
    static B expand(const B& old, unsigned bits, const float* src) {
        if constexpr (W == 16) {
            // A plain load and the register form: the memory form is microcoded on
            // AMD's cores, and GCC folds the load into it unless the empty asm
            // hides where the register came from.
#if defined(__AVX512F__)  // (clang checks the asm operand even where this branch is discarded)
            __m512 v = _mm512_loadu_ps(src);
            asm("" : "+v"(v));
            return B(_mm512_mask_expand_ps(old, __mmask16(bits), v));
#endif
        } else if constexpr (W == 8) {
            const __m256i idx = _mm256_load_si256(reinterpret_cast<const __m256i*>(table().expand[bits]));
            const __m256 v = _mm256_permutevar8x32_ps(_mm256_loadu_ps(src), idx);
            return B(_mm256_blendv_ps(old, v, typename M::register_type(fromBits(bits))));
        } else {
            const __m128 v = permute4(_mm_loadu_ps(src), table().expand[bits]);
            return B(_mm_blendv_ps(old, v, typename M::register_type(fromBits(bits))));
        }
    }

    // The lanes of `bits` of v, in lane order, in the lowest lanes (the others unspecified).
    static B compress(const B& v, unsigned bits) {
        if constexpr (W == 16) {
            return B(_mm512_maskz_compress_ps(__mmask16(bits), v));  // register form (the store form is microcoded)
        } else if constexpr (W == 8) {
            const __m256i idx = _mm256_load_si256(reinterpret_cast<const __m256i*>(table().compress[bits]));
            return B(_mm256_permutevar8x32_ps(v, idx));
        } else {
            return B(permute4(v, table().compress[bits]));
        }
    }

    // Appends the lanes of `bits` of every v[k], in lane order, to log[k] at
    // `at`, without a branch: a whole vector is stored (logs are padded by W)
    // and the caller advances `at` by the number of lanes. Lanes finish at
    // random, so a branch on them would be mispredicted about every other step.
    template <int K>
    static SDFMARCH_INLINE void append(float* const (&log)[K], int at, unsigned bits, const B (&v)[K]) {
        for (int k = 0; k < K; ++k) compress(v[k], bits).store_unaligned(log[k] + at);
    }

    // The free lanes a refill takes: all of them, or the lowest `left` at the queue's end.
    static unsigned takeLanes(unsigned freeBits, int left) {
        return __builtin_popcount(freeBits) <= left ? freeBits : lowestBits(freeBits, left);
    }

    // The lowest `n` set bits of `bits`.
    static unsigned lowestBits(unsigned bits, int n) {
#if defined(__BMI2__)
        return n >= 32 ? bits : _pdep_u32((1u << n) - 1u, bits);
#else
        unsigned out = 0;
        for (; bits && n > 0; --n, bits &= bits - 1) out |= bits & (0u - bits);
        return out;
#endif
    }
};

}  // namespace packet
SDFMARCH_KERNEL_END
