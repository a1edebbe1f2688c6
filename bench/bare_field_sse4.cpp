// Bare field on 4-lane packets (built with SDFMARCH_ISA_FLAGS_sse4).
#define BENCH_BARE_FN bareFieldSse4
#define BENCH_MARCH_FN bareMarchSse4
#define BENCH_BARE_ARCH xsimd::sse4_2
#include "bare_field_impl.inc"
