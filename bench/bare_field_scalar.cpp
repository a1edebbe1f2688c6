// Bare field, one point at a time (built with the default flags, like the scalar renderer).
#define BENCH_BARE_FN bareFieldScalar
#include "bare_field_impl.inc"
