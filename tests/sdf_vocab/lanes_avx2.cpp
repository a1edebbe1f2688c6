// The vocabulary on avx2 packets (built with SDFMARCH_ISA_FLAGS_avx2).
#define VOCAB_LANES_FN evalAvx2
#define VOCAB_LANES_ARCH xsimd::fma3<xsimd::avx2>
#define VOCAB_LANES_POW_FN powAvx2
#include "lanes_impl.inc"
