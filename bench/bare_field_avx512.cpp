// Bare field on 16-lane packets (built with SDFMARCH_ISA_FLAGS_avx512).
#define BENCH_BARE_FN bareFieldAvx512
#define BENCH_MARCH_FN bareMarchAvx512
#define BENCH_BARE_ARCH xsimd::avx512bw
#include "bare_field_impl.inc"
