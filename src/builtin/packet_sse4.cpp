// Built with the sse4 target flags (see CMakeLists.txt): nothing but instantiations.
#include "packet_kernels.inc"
