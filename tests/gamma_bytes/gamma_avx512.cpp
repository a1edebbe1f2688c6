// The gamma table against the pow path on avx512 packets (built with SDFMARCH_ISA_FLAGS_avx512).
#define GAMMA_LANES_FN checkAvx512
#include "gamma_impl.inc"
