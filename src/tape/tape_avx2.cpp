// Built with the avx2 target flags (see CMakeLists.txt): the tape scene's packet kernels.
#include "tape_isa.inc"
