// Which instruction sets this build has and this CPU can run.
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

#include "sdfmarch/types.hpp"

namespace sdfmarch {

namespace {
bool compiledIn(Isa isa) {
    switch (isa) {
        case Isa::Scalar: return true;
#ifdef SDFMARCH_HAVE_SSE4
        case Isa::SSE4: return true;
#endif
#ifdef SDFMARCH_HAVE_AVX2
        case Isa::AVX2: return true;
#endif
#ifdef SDFMARCH_HAVE_AVX512
        case Isa::AVX512: return true;
#endif
        default: return false;
    }
}

// __builtin_cpu_supports also checks that the OS saves the wide registers.
bool cpuSupports(Isa isa) {
    __builtin_cpu_init();
    switch (isa) {
        case Isa::Scalar: return true;
        case Isa::SSE4: return __builtin_cpu_supports("sse4.2");
        // BMI1/2 (pdep, tzcnt) come with every AVX2 CPU; the AVX2 and AVX-512 units use them.
        case Isa::AVX2:
            return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
                   __builtin_cpu_supports("bmi2");
        case Isa::AVX512:  // its unit is built with the AVX2 unit's flags too
            return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                   __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") && cpuSupports(Isa::AVX2);
    }
    return false;
}

// SDFMARCH_MAX_ISA=sse4 makes this CPU look like one without AVX2, for tests
// and for comparing backends on one machine.
// Unset, empty or "auto" is no cap; any other unknown name is an error (a
// typo would otherwise silently test the wrong backend).
Isa envCap() {
    const char* e = std::getenv("SDFMARCH_MAX_ISA");
    bool isAuto = false;
    Isa cap = Isa::AVX512;
    if (!e || !*e) return Isa::AVX512;
    if (!parseIsa(e, isAuto, cap))
        throw std::invalid_argument(std::string("invalid environment variable SDFMARCH_MAX_ISA = '") + e +
                                    "': allowed scalar, sse4, avx2, avx512 or auto (or unset)");
    return isAuto ? Isa::AVX512 : cap;
}
}  // namespace

const char* isaName(Isa isa) {
    switch (isa) {
        case Isa::Scalar: return "scalar";
        case Isa::SSE4: return "sse4";
        case Isa::AVX2: return "avx2";
        case Isa::AVX512: return "avx512";
    }
    return "?";
}

bool parseIsa(const std::string& name, bool& isAuto, Isa& isa) {
    if (name == "auto") {
        isAuto = true;
        return true;
    }
    for (Isa c : {Isa::Scalar, Isa::SSE4, Isa::AVX2, Isa::AVX512})
        if (name == isaName(c)) {
            isAuto = false;
            isa = c;
            return true;
        }
    return false;
}

const char* packetModeName(PacketMode m) { return m == PacketMode::Plain ? "plain" : "stream"; }
bool parsePacketMode(const std::string& s, PacketMode& m) {
    if (s == "plain") { m = PacketMode::Plain; return true; }
    if (s == "stream") { m = PacketMode::Stream; return true; }
    return false;
}

int isaLanes(Isa isa) {
    switch (isa) {
        case Isa::Scalar: return 1;
        case Isa::SSE4: return 4;
        case Isa::AVX2: return 8;
        case Isa::AVX512: return 16;
    }
    return 1;
}

bool cpuHasIsa(Isa isa) { return compiledIn(isa) && cpuSupports(isa) && int(isa) <= int(envCap()); }

Isa bestIsa() {
    for (Isa c : {Isa::AVX512, Isa::AVX2, Isa::SSE4})
        if (cpuHasIsa(c)) return c;
    return Isa::Scalar;
}

std::string cpuIsaReport() {
    std::ostringstream o;
    o << "cpu:";
    for (Isa c : {Isa::SSE4, Isa::AVX2, Isa::AVX512}) o << " " << isaName(c) << (cpuSupports(c) ? "=yes" : "=no");
    o << "\ncompiled:";
    for (Isa c : {Isa::Scalar, Isa::SSE4, Isa::AVX2, Isa::AVX512})
        if (compiledIn(c)) o << " " << isaName(c);
    if (envCap() != Isa::AVX512) o << "\ncap: SDFMARCH_MAX_ISA=" << isaName(envCap());
    Isa b = bestIsa();
    o << "\nchosen: " << isaName(b) << " (" << isaLanes(b) << " lanes)";
    return o.str();
}

}  // namespace sdfmarch
