// Bare field, one point at a time (built with the default flags, like the scalar renderer).
#define BENCH_BARE_FN bareFieldScalar
#define BENCH_MARCH_FN bareMarchScalar
#include "bare_field_impl.inc"
