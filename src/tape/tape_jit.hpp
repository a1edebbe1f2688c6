#pragma once
// Tapes compiled to x86 machine code (tape_jit.cpp). The same instructions as
// the interpreter (tape_interpreter.hpp) in the same order, so the same bits
// on every lane: the compiler traces the interpreter's own templates with a
// lane type that records operations, then allocates registers and emits SSE4,
// AVX2 or AVX-512 code with xbyak. No dispatch, no stacks: pushed values and
// saved points stay in registers. Where code cannot be made (a tape too long,
// memory that cannot be made executable) the interpreter runs instead.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace sdfmarch::detail {

struct TapeInstr;
struct SceneProgram;

// The x86 lane width a compiled tape is for (the render's ISA).
enum class JitTarget : uint8_t { Sse4 = 0, Avx2 = 1, Avx512 = 2 };
constexpr int kJitTargets = 3;
const char* jitTargetName(JitTarget t);
// The lanes of a target's packets, and the target of packets of that many lanes.
constexpr int jitLanes(JitTarget t) { return t == JitTarget::Avx512 ? 16 : t == JitTarget::Avx2 ? 8 : 4; }
constexpr JitTarget jitTargetOfLanes(std::size_t lanes) {
    return lanes == 16 ? JitTarget::Avx512 : lanes == 8 ? JitTarget::Avx2 : JitTarget::Sse4;
}

// A compiled tape through the C calling convention: reads the packet's points
// at p (x, y, z rows of W floats) and writes W distances to d and, for a map
// tape, W material ids to id.
using JitTapeFn = void (*)(const float* p, float* d, float* id);

// The vector registers a compiled tape's body uses: 0 .. n-1 for the target
// (SSE4, AVX2, AVX-512). The body is called from the packet kernels with the
// point in registers 0-2 (SSE4: 1-3), returning the distance in the first of
// them and the id in the second, and clobbering only these, k1-k7 and the
// flags (tape_interpreter.hpp, jitCall): the caller keeps its own state
// in the registers above n across the call, where a C call would spill them.
constexpr int kJitVectorRegs[3] = {8, 8, 16};

// One tape's machine code (owns its executable memory).
class JitCode {
public:
    virtual ~JitCode() = default;
    JitTapeFn fn = nullptr;
    const void* body = nullptr;  // the register entry (kJitVectorRegs)
    std::size_t bytes = 0;
    int spillSlots = 0;  // values that went to the stack (registers ran out)
};

// Tapes longer than this stay on the interpreter (code size and compile time).
constexpr std::size_t kJitMaxTape = 4096;

// Compiles a map tape (WithId) or a distance tape for a target; null with the
// reason in `why` when it cannot (never throws).
std::unique_ptr<JitCode> compileTapeJit(const TapeInstr* code, bool withId, JitTarget target, std::string* why);

// A scene's compiled full tapes, per target, made on first use (thread safe).
struct JitTapes {
    const void *mapBody = nullptr, *distBody = nullptr;  // their register entries
    // The register entries of the skipped-parts segments' tapes (SceneProgram::segments), when there are any.
    std::vector<const void*> segMapBody, segDistBody;
    std::string why;  // when not compiled: the reason
};
class TapeJitCache {
public:
    // prog's tape, distTape and segments for the target (compiled at the first call).
    const JitTapes& get(const SceneProgram& prog, JitTarget target);

private:
    std::once_flag once_[kJitTargets];
    JitTapes tapes_[kJitTargets];
    std::vector<std::unique_ptr<JitCode>> code_[kJitTargets];
};

// Whether this machine runs compiled tapes for the target (a probe compile
// and run); the reason when not.
bool tapeJitWorks(JitTarget target, std::string* why);

}  // namespace sdfmarch::detail
