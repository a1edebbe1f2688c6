// The gamma table against the pow path on sse4 packets (built with SDFMARCH_ISA_FLAGS_sse4).
#define GAMMA_LANES_FN checkSse4
#include "gamma_impl.inc"
