#pragma once
// Kernel code (vectors, SDF vocabulary, shading formulas) is compiled once per
// instruction set. Each ISA translation unit defines SDFMARCH_ISA_NS so that
// every inline function it emits gets a distinct mangled name: otherwise the
// linker could keep an AVX-512 copy of, say, Vec3<float>::operator+ and call it
// from the portable scalar path on a CPU without AVX-512.
// The name follows the compiler's target flags, so a translation unit built
// with -mavx512bw gets isa_avx512 without further configuration.
#ifndef SDFMARCH_ISA_NS
#if defined(__AVX512BW__)
#define SDFMARCH_ISA_NS isa_avx512
#elif defined(__AVX2__) && defined(__FMA__)
#define SDFMARCH_ISA_NS isa_avx2
#elif defined(__SSE4_2__)
#define SDFMARCH_ISA_NS isa_sse4
#else
#define SDFMARCH_ISA_NS isa_base
#endif
#endif

#define SDFMARCH_KERNEL_BEGIN \
    namespace sdfmarch {      \
    inline namespace SDFMARCH_ISA_NS {
#define SDFMARCH_KERNEL_END \
    }                       \
    }

// Field functions are called from every stage of a packet loop; inlining them
// keeps the loop's vector state in registers (an out-of-line call spills every
// zmm register, since all are caller-saved). Scenes may use it on map too.
#if defined(__GNUC__)
#define SDFMARCH_INLINE inline __attribute__((always_inline))
#define SDFMARCH_LAMBDA_INLINE __attribute__((always_inline))
#else
#define SDFMARCH_INLINE inline
#define SDFMARCH_LAMBDA_INLINE
#endif
