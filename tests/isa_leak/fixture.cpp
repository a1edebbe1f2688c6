// Known leaks and known non-leaks for the ISA leak checker's self-test
// (tests/test_isa_leak.cmake). Built with the default (baseline x86-64)
// flags; each function gets its instruction set from a target attribute,
// the way a per-ISA translation unit would.
#include <immintrin.h>

// Leaks: ISA code under names that portable code could call.
__attribute__((target("avx512f"))) void plain_wide_sum(float* p) {
    _mm512_storeu_ps(p, _mm512_add_ps(_mm512_loadu_ps(p), _mm512_loadu_ps(p + 16)));
}
__attribute__((target("avx2,fma"))) void plain_fma(float* p) {
    __m256 a = _mm256_loadu_ps(p);
    _mm256_storeu_ps(p, _mm256_fmadd_ps(a, a, a));
}
__attribute__((target("sse4.1"))) void plain_round(float* p) { _mm_storeu_ps(p, _mm_floor_ps(_mm_loadu_ps(p))); }

namespace sdfmarch {
// Wider than its namespace allows: AVX-512 code under the AVX2 name.
inline namespace isa_avx2 {
__attribute__((target("avx512f"))) void too_wide(float* p) { _mm512_storeu_ps(p, _mm512_mul_ps(_mm512_loadu_ps(p), _mm512_loadu_ps(p + 16))); }
}  // namespace isa_avx2
}  // namespace sdfmarch

// Fine: each ISA under its own name, and portable code.
namespace sdfmarch {
inline namespace isa_avx512 {
__attribute__((target("avx512f"))) void fine_wide(float* p) { _mm512_storeu_ps(p, _mm512_add_ps(_mm512_loadu_ps(p), _mm512_loadu_ps(p + 16))); }
}  // namespace isa_avx512
inline namespace isa_avx2 {
__attribute__((target("avx2,fma"))) void fine_fma(float* p) {
    __m256 a = _mm256_loadu_ps(p);
    _mm256_storeu_ps(p, _mm256_fmadd_ps(a, a, a));
}
}  // namespace isa_avx2
inline namespace isa_sse4 {
__attribute__((target("sse4.1"))) void fine_round(float* p) { _mm_storeu_ps(p, _mm_floor_ps(_mm_loadu_ps(p))); }
}  // namespace isa_sse4
}  // namespace sdfmarch
float plain_scalar(const float* p) { return p[0] * p[1] + p[2]; }
