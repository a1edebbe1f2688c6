// Built with the avx512 target flags (see CMakeLists.txt): the tape scene's packet kernels.
#define SDFMARCH_TAPE_SAMPLE_FN tapeSampleAvx512
#define SDFMARCH_TAPE_ALBEDO_FN tapeAlbedoAvx512
#include "tape_isa.inc"
