#pragma once
// The instruction set a packet translation unit is built for, from the
// compiler's target flags: xsimd's architecture tag and the library's Isa.
// Include the packet headers only in a unit compiled for one ISA (see
// SDFMARCH_INSTANTIATE_PACKET and the CMake function sdfmarch_add_packet_scene).
#include <immintrin.h>
#include <xsimd/xsimd.hpp>

#include "sdfmarch/config.hpp"
#include "sdfmarch/types.hpp"

#if defined(__AVX512BW__)
#define SDFMARCH_ARCH xsimd::avx512bw
#define SDFMARCH_ARCH_ISA ::sdfmarch::Isa::AVX512
#elif defined(__AVX2__) && defined(__FMA__)
#define SDFMARCH_ARCH xsimd::fma3<xsimd::avx2>
#define SDFMARCH_ARCH_ISA ::sdfmarch::Isa::AVX2
#elif defined(__SSE4_2__)
#define SDFMARCH_ARCH xsimd::sse4_2
#define SDFMARCH_ARCH_ISA ::sdfmarch::Isa::SSE4
#else
#error "packet_renderer.hpp needs -msse4.2, -mavx2 -mfma or -mavx512bw (see sdfmarch_add_packet_scene)"
#endif
