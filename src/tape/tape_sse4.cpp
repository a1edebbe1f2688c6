// Built with the sse4 target flags (see CMakeLists.txt): the tape scene's packet kernels.
#include "tape_isa.inc"
