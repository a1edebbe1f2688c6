// Built with the avx2 target flags (see CMakeLists.txt): nothing but instantiations.
#include "packet_kernels.inc"
