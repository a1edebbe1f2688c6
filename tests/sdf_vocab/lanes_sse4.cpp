// The vocabulary on sse4 packets (built with SDFMARCH_ISA_FLAGS_sse4).
#define VOCAB_LANES_FN evalSse4
#define VOCAB_LANES_ARCH xsimd::sse4_2
#define VOCAB_LANES_POW_FN powSse4
#include "lanes_impl.inc"
