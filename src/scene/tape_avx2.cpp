// Built with the avx2 target flags (see CMakeLists.txt): the tape scene's packet kernels.
#define SDFMARCH_TAPE_SAMPLE_FN tapeSampleAvx2
#define SDFMARCH_TAPE_ALBEDO_FN tapeAlbedoAvx2
#include "tape_isa.inc"
