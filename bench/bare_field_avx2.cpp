// Bare field on 8-lane packets (built with SDFMARCH_ISA_FLAGS_avx2).
#define BENCH_BARE_FN bareFieldAvx2
#define BENCH_MARCH_FN bareMarchAvx2
#define BENCH_BARE_ARCH xsimd::fma3<xsimd::avx2>
#include "bare_field_impl.inc"
