// Built with the avx512 target flags (see CMakeLists.txt): nothing but instantiations.
#include "packet_kernels.inc"
