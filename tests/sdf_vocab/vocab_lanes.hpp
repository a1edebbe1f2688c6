#pragma once
// The vocabulary's outputs (vocab_cases.hpp) at n points (n a multiple of 16),
// on packets of each ISA: out[k * n + i] is output k at point i. Each function
// is in its own unit built with its ISA's flags; call it only on a CPU that
// has the ISA (sdfmarch::cpuHasIsa).
#include <cstddef>

#include "sdfmarch/transform.hpp"

namespace vocab_lanes {
void evalSse4(const sdfmarch::Mat3& inv, const float* x, const float* y, const float* z, std::size_t n, float* out);
void evalAvx2(const sdfmarch::Mat3& inv, const float* x, const float* y, const float* z, std::size_t n, float* out);
void evalAvx512(const sdfmarch::Mat3& inv, const float* x, const float* y, const float* z, std::size_t n, float* out);
// powPositive(x[i], e) on packets (gamma and specular), n a multiple of 16.
void powSse4(const float* x, float e, std::size_t n, float* out);
void powAvx2(const float* x, float e, std::size_t n, float* out);
void powAvx512(const float* x, float e, std::size_t n, float* out);
}  // namespace vocab_lanes
