// Built with the sse4 target flags (see CMakeLists.txt): the tape scene's packet kernels.
#define SDFMARCH_TAPE_SAMPLE_FN tapeSampleSse4
#define SDFMARCH_TAPE_ALBEDO_FN tapeAlbedoSse4
#include "tape_isa.inc"
