// The vocabulary on avx512 packets (built with SDFMARCH_ISA_FLAGS_avx512).
#define VOCAB_LANES_FN evalAvx512
#define VOCAB_LANES_ARCH xsimd::avx512bw
#define VOCAB_LANES_POW_FN powAvx512
#include "lanes_impl.inc"
