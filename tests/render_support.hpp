#pragma once
// Shared by the suites that compare renders byte for byte (skipped parts,
// shadow exit, pruned tapes, tile start, threads): buffer equality, the packet
// ISAs this CPU runs, and options that pin an ISA.
#include <cstring>
#include <vector>

#include "sdfmarch/sdfmarch.hpp"

namespace rnd {

// The same size and the same bytes (floats compared as bits: -0 and NaN count).
template <class T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Every packet ISA this CPU runs, narrowest first.
inline std::vector<sdfmarch::Isa> packetIsas() {
    std::vector<sdfmarch::Isa> v;
    for (sdfmarch::Isa isa : {sdfmarch::Isa::SSE4, sdfmarch::Isa::AVX2, sdfmarch::Isa::AVX512})
        if (sdfmarch::cpuHasIsa(isa)) v.push_back(isa);
    return v;
}

// Options that run exactly `isa` (no auto pick) on `threads` threads and tiles of `tileSize`.
inline sdfmarch::RenderOptions options(sdfmarch::Isa isa, int threads = 1, int tileSize = 32) {
    sdfmarch::RenderOptions o;
    o.isaAuto = false;
    o.isa = isa;
    o.threads = threads;
    o.tileSize = tileSize;
    return o;
}

}  // namespace rnd
