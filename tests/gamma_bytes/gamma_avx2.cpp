// The gamma table against the pow path on avx2 packets (built with SDFMARCH_ISA_FLAGS_avx2).
#define GAMMA_LANES_FN checkAvx2
#include "gamma_impl.inc"
