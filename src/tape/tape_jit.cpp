// Tapes compiled to machine code (tape_jit.hpp). Three steps:
//  1. trace: the interpreter's own templates (tape::primitive, primJoin,
//     pointOp, combine and the SDF vocabulary under them) run once on Lane, a
//     lane type whose operations append nodes to a graph instead of
//     computing, so the graph holds the interpreter's operations in its order;
//  2. allocate: values take registers in program order (the point arrives in
//     registers); when none is free the value used farthest ahead goes to a
//     stack slot (a constant is read from the pool again instead);
//  3. emit: each node becomes the instruction xsimd uses for it on the target
//     (docs/scene-format.md, "Compiled tapes", names where they differ by
//     ISA), so every lane gets the interpreter's bits.
#include "tape/tape_jit.hpp"

#include <xbyak/xbyak.h>
#include <xbyak/xbyak_util.h>

#include <cstring>
#include <unordered_map>

#include "scene_file/program.hpp"
#include "tape/tape_interpreter.hpp"

namespace sdfmarch::tapejit {

// ------------------------------------------------------------ the graph

enum class Op : uint8_t {
    Input, Const,  // a point coordinate (imm: 0..2), a 32-bit pattern
    Add, Sub, Mul, Div, Min, Max, And, Xor,
    Sqrt, Floor,
    CmpLT, CmpLE, CmpGT, CmpGE, CmpEQ, CmpNEQ,  // values to a mask
    MAnd, MOr, MNot,
    Select,  // (mask, if true, if false)
};
inline bool isMaskOp(Op o) { return o >= Op::CmpLT && o <= Op::MNot; }

struct Node {
    Op op;
    int a = -1, b = -1, c = -1;
    uint32_t imm = 0;
};

struct Graph {
    detail::JitTarget target;
    std::vector<Node> nodes;
    std::unordered_map<uint64_t, std::vector<int>> cse;  // same operation, same operands: one node

    int add(Op op, int a, int b = -1, int c = -1, uint32_t imm = 0) {
        // Exact identities (as a C++ compiler folds them): x - (+0), x + (-0), x * 1 and x / 1 are x,
        // bit for bit (a signalling NaN aside, which no render makes).
        if (b >= 0 && nodes[std::size_t(b)].op == Op::Const) {
            const uint32_t k = nodes[std::size_t(b)].imm;
            if ((op == Op::Sub && k == 0x00000000u) || (op == Op::Add && k == 0x80000000u) ||
                ((op == Op::Mul || op == Op::Div) && k == 0x3F800000u))
                return a;
        }
        const uint64_t key = (uint64_t(op) << 56) ^ (uint64_t(uint32_t(a)) * 0x9E3779B97F4A7C15ull) ^
                             (uint64_t(uint32_t(b)) << 20) ^ (uint64_t(uint32_t(c)) << 40) ^ imm;
        auto& bucket = cse[key];
        for (int n : bucket) {
            const Node& x = nodes[std::size_t(n)];
            if (x.op == op && x.a == a && x.b == b && x.c == c && x.imm == imm) return n;
        }
        nodes.push_back(Node{op, a, b, c, imm});
        bucket.push_back(int(nodes.size() - 1));
        return int(nodes.size() - 1);
    }
    int constBits(uint32_t bits) { return add(Op::Const, -1, -1, -1, bits); }
    int constFloat(float f) {
        uint32_t bits;
        std::memcpy(&bits, &f, 4);
        return constBits(bits);
    }
};
thread_local Graph* current = nullptr;

// The lane type of the trace. Construction from a float is a constant.
struct Lane {
    int v = -1;
    Lane() = default;
    Lane(float f) : v(current->constFloat(f)) {}  // NOLINT: implicit, like a batch's broadcast
    static Lane of(int n) {
        Lane l;
        l.v = n;
        return l;
    }
    Lane& operator+=(const Lane& o);
    Lane& operator-=(const Lane& o);
    Lane& operator*=(const Lane& o);
    Lane& operator/=(const Lane& o);
};
struct LaneMask {
    int v = -1;
    static LaneMask of(int n) {
        LaneMask m;
        m.v = n;
        return m;
    }
};

inline Lane bin(Op op, const Lane& a, const Lane& b) { return Lane::of(current->add(op, a.v, b.v)); }
inline LaneMask cmp(Op op, const Lane& a, const Lane& b) { return LaneMask::of(current->add(op, a.v, b.v)); }
inline Lane operator+(const Lane& a, const Lane& b) { return bin(Op::Add, a, b); }
inline Lane operator-(const Lane& a, const Lane& b) { return bin(Op::Sub, a, b); }
inline Lane operator*(const Lane& a, const Lane& b) { return bin(Op::Mul, a, b); }
inline Lane operator/(const Lane& a, const Lane& b) { return bin(Op::Div, a, b); }
inline Lane& Lane::operator+=(const Lane& o) { return *this = *this + o; }
inline Lane& Lane::operator-=(const Lane& o) { return *this = *this - o; }
inline Lane& Lane::operator*=(const Lane& o) { return *this = *this * o; }
inline Lane& Lane::operator/=(const Lane& o) { return *this = *this / o; }
// xsimd's negation: the sign bit flipped (SSE, AVX), 0 - x (AVX-512: its
// generic neg, which turns -0 into +0).
inline Lane operator-(const Lane& a) {
    if (current->target == detail::JitTarget::Avx512) return Lane::of(current->add(Op::Sub, current->constFloat(0.0f), a.v));
    return Lane::of(current->add(Op::Xor, a.v, current->constBits(0x80000000u)));
}
inline Lane abs(const Lane& a) { return Lane::of(current->add(Op::And, a.v, current->constBits(0x7FFFFFFFu))); }
inline Lane sqrt(const Lane& a) { return Lane::of(current->add(Op::Sqrt, a.v)); }
inline Lane floor(const Lane& a) { return Lane::of(current->add(Op::Floor, a.v)); }
inline Lane min(const Lane& a, const Lane& b) { return bin(Op::Min, a, b); }
inline Lane max(const Lane& a, const Lane& b) { return bin(Op::Max, a, b); }
inline LaneMask operator<(const Lane& a, const Lane& b) { return cmp(Op::CmpLT, a, b); }
inline LaneMask operator<=(const Lane& a, const Lane& b) { return cmp(Op::CmpLE, a, b); }
inline LaneMask operator>(const Lane& a, const Lane& b) { return cmp(Op::CmpGT, a, b); }
inline LaneMask operator>=(const Lane& a, const Lane& b) { return cmp(Op::CmpGE, a, b); }
inline LaneMask operator==(const Lane& a, const Lane& b) { return cmp(Op::CmpEQ, a, b); }
inline LaneMask operator!=(const Lane& a, const Lane& b) { return cmp(Op::CmpNEQ, a, b); }
inline LaneMask operator&&(const LaneMask& a, const LaneMask& b) { return LaneMask::of(current->add(Op::MAnd, a.v, b.v)); }
inline LaneMask operator||(const LaneMask& a, const LaneMask& b) { return LaneMask::of(current->add(Op::MOr, a.v, b.v)); }
// xsimd's mask negation: knot on AVX-512, a xor with all ones elsewhere.
inline LaneMask operator!(const LaneMask& a) {
    if (current->target == detail::JitTarget::Avx512) return LaneMask::of(current->add(Op::MNot, a.v));
    return LaneMask::of(current->add(Op::Xor, a.v, current->constBits(0xFFFFFFFFu)));
}
inline Lane select(const LaneMask& m, const Lane& a, const Lane& b) { return Lane::of(current->add(Op::Select, m.v, a.v, b.v)); }

// The interpreter's loop (tape::run) on Lane: the handlers' bodies, in order.
template <bool WithId>
void trace(const detail::TapeInstr* code, int& outD, int& outI) {
    using namespace detail;
    using T = Lane;
    Vec3<T> P(T::of(current->add(Op::Input, -1, -1, -1, 0)), T::of(current->add(Op::Input, -1, -1, -1, 1)),
              T::of(current->add(Op::Input, -1, -1, -1, 2)));
    T D(0.0f), I(0.0f);
    T sd[kTapeStack], si[kTapeStack], spx[kTapeStack], spy[kTapeStack], spz[kTapeStack];
    for (const TapeInstr* in = code;; ++in) {
        const int op = in->op;
        if (op <= OpPrimLast) {
            const int K = opcodePrim(op), V = opcodeVariant(op), C = opcodeJoin(op);
            const Vec3<T> q = V == 0 ? tape::primPoint<0>(P, in) : V == 1 ? tape::primPoint<1>(P, in) : tape::primPoint<2>(P, in);
            T v = tape::primitive<T>(K, q, in->a);
            if (V == 2) v = v * T(in->post);
            switch (C) {
                case JSet: tape::primJoin<WithId, JSet>(D, I, v, in); break;
                case JUnion: tape::primJoin<WithId, JUnion>(D, I, v, in); break;
                case JUnionId: tape::primJoin<WithId, JUnionId>(D, I, v, in); break;
                default: tape::primJoin<WithId, JOther>(D, I, v, in); break;
            }
            continue;
        }
        switch (op) {
            case OpPush:
                sd[in->slot] = D;
                if (WithId) si[in->slot] = I;
                break;
            case OpPop: {
                T a = sd[in->slot], ai = WithId ? si[in->slot] : T(0.0f);
                tape::combine<WithId>(in->comb, a, ai, D, I, in->k);
                D = a;
                I = ai;
                break;
            }
            case OpScaleD: D = D * T(in->k); break;
            case OpRoundD: D = opRound(D, in->k); break;
            case OpOnionD: D = opOnion(D, in->k); break;
            case OpPointSave:
                spx[in->slot] = P.x;
                spy[in->slot] = P.y;
                spz[in->slot] = P.z;
                break;
            case OpPointRestore: P = Vec3<T>(spx[in->slot], spy[in->slot], spz[in->slot]); break;
            case OpPointTranslate: tape::pointOp<OpPointTranslate>(P, in); break;
            case OpPointAffine: tape::pointOp<OpPointAffine>(P, in); break;
            case OpPointMirror: tape::pointOp<OpPointMirror>(P, in); break;
            case OpPointRep: tape::pointOp<OpPointRep>(P, in); break;
            case OpPointRepLimited: tape::pointOp<OpPointRepLimited>(P, in); break;
            case OpEnd:
                outD = D.v;
                outI = WithId ? I.v : -1;
                return;
            default: throw std::logic_error("tape jit: unknown opcode " + std::to_string(op));
        }
    }
}

// ------------------------------------------------------------ registers and code

using namespace Xbyak;
using detail::JitTarget;

class Emitter : public CodeGenerator {
public:
    // spillSlots: the frame's slots (-1: a first pass that only counts them).
    Emitter(const Graph& g, int outD, int outI, JitTarget target, int spillSlots, std::size_t maxBytes)
        : CodeGenerator(maxBytes, DontSetProtectRWE), g_(g), target_(target), spillSlots_(spillSlots) {
        W_ = detail::jitLanes(target);
        VB_ = W_ * 4;
        emit(outD, outI);
    }
    int slotsUsed() const { return slots_; }
    std::size_t memEntryOffset = 0;  // the C entry's offset from the body's

private:
    const Graph& g_;
    JitTarget target_;
    int spillSlots_;
    int W_ = 4, VB_ = 16;
    int slots_ = 0;
    std::vector<int> freeSlots_;  // slots of values with no use left
    Label pool_;  // the constants, after the code
    // per node
    std::vector<int> reg_, slot_, poolOff_;
    std::vector<std::vector<int>> uses_;
    std::vector<std::size_t> cursor_;
    // per register (vector registers 0..31, masks 32 + k)
    int holder_[40];
    bool avx() const { return target_ != JitTarget::Sse4; }
    bool sse() const { return target_ == JitTarget::Sse4; }
    int base() const { return sse() ? 1 : 0; }  // the inputs' and results' first register
    bool kmasks() const { return target_ == JitTarget::Avx512; }
    bool isMaskValue(int v) const { return kmasks() && isMaskOp(g_.nodes[std::size_t(v)].op); }

    Xmm vreg(int r) const {
        if (target_ == JitTarget::Avx512) return Zmm(r);
        if (target_ == JitTarget::Avx2) return Ymm(r);
        return Xmm(r);
    }
    Opmask kreg(int r) const { return Opmask(r - 32); }

    // Where a value lives in memory: an input row, a constant of the pool, a spill slot.
    Address home(int v) {
        const Node& n = g_.nodes[std::size_t(v)];
        if (n.op == Op::Const) {  // AVX-512: one float, broadcast (the EVEX {1to16})
            if (kmasks()) return ptr_b[rip + pool_ + poolOff_[std::size_t(v)]];
            return ptr[rip + pool_ + poolOff_[std::size_t(v)]];
        }
        return ptr[rsp + slot_[std::size_t(v)] * 64];
    }
    bool inMemory(int v) const {
        const Node& n = g_.nodes[std::size_t(v)];
        return n.op == Op::Const || slot_[std::size_t(v)] >= 0;
    }
    std::size_t nextUse(int v) const {
        const auto& u = uses_[std::size_t(v)];
        return cursor_[std::size_t(v)] < u.size() ? std::size_t(u[cursor_[std::size_t(v)]]) : ~std::size_t(0);
    }

    void loadReg(int r, int v) {
        if (r >= 32) {
            kmovw(kreg(r), word[rsp + slot_[std::size_t(v)] * 64]);
        } else if (kmasks() && g_.nodes[std::size_t(v)].op == Op::Const) {
            vbroadcastss(vreg(r), dword[rip + pool_ + poolOff_[std::size_t(v)]]);
        } else if (avx()) {
            vmovups(vreg(r), home(v));
        } else {
            movups(vreg(r), home(v));
        }
    }
    void spill(int v) {
        if (inMemory(v)) return;
        if (!freeSlots_.empty()) {  // a dead value's slot
            slot_[std::size_t(v)] = freeSlots_.back();
            freeSlots_.pop_back();
        } else {
            slot_[std::size_t(v)] = slots_++;
        }
        const int r = reg_[std::size_t(v)];
        if (r >= 32) kmovw(word[rsp + slot_[std::size_t(v)] * 64], kreg(r));
        else if (avx()) vmovups(home(v), vreg(r));
        else movups(home(v), vreg(r));
    }
    // A free register of the value's class (evicting the value used farthest ahead), not one of `pinned`.
    int allocReg(bool mask, const int* pinned, int npinned) {
        int lo, hi;
        if (mask) { lo = 33; hi = 40; }  // k1..k7
        else { lo = sse() ? 1 : 0; hi = detail::kJitVectorRegs[int(target_)]; }  // SSE's xmm0: blendvps's mask
        auto isPinned = [&](int r) {
            for (int i = 0; i < npinned; ++i)
                if (pinned[i] == r) return true;
            return false;
        };
        for (int r = lo; r < hi; ++r)
            if (holder_[r] < 0 && !isPinned(r)) return r;
        int best = -1;
        std::size_t bestUse = 0;
        for (int r = lo; r < hi; ++r) {
            if (isPinned(r)) continue;
            const std::size_t u = nextUse(holder_[r]);
            if (best < 0 || u > bestUse) { best = r; bestUse = u; }
        }
        if (best < 0) throw std::runtime_error("tape jit: out of registers");
        const int v = holder_[best];
        spill(v);
        reg_[std::size_t(v)] = -1;
        holder_[best] = -1;
        return best;
    }
    int inReg(int v, const int* pinned, int npinned) {
        if (reg_[std::size_t(v)] >= 0) return reg_[std::size_t(v)];
        const int r = allocReg(isMaskValue(v), pinned, npinned);
        loadReg(r, v);
        reg_[std::size_t(v)] = r;
        holder_[r] = v;
        return r;
    }
    // The operand of v: its register, or its memory when it has none.
    template <class F>
    void withSrc(int v, F&& f) {
        if (reg_[std::size_t(v)] >= 0) f(static_cast<const Operand&>(vreg(reg_[std::size_t(v)])));
        else f(static_cast<const Operand&>(home(v)));
    }

    void emit(int outD, int outI);
    void emitNode(int n);
};

void Emitter::emit(int outD, int outI) {
    const std::size_t N = g_.nodes.size();
    reg_.assign(N, -1);
    slot_.assign(N, -1);
    poolOff_.assign(N, -1);
    uses_.assign(N, {});
    cursor_.assign(N, 0);
    for (int& h : holder_) h = -1;
    // Live nodes (reachable from the outputs) and their uses, in order.
    std::vector<char> live(N, 0);
    live[std::size_t(outD)] = 1;
    if (outI >= 0) live[std::size_t(outI)] = 1;
    for (std::size_t i = N; i-- > 0;) {
        if (!live[i]) continue;
        const Node& n = g_.nodes[i];
        for (int o : {n.a, n.b, n.c})
            if (o >= 0) live[std::size_t(o)] = 1;
    }
    for (std::size_t i = 0; i < N; ++i) {
        if (!live[i]) continue;
        const Node& n = g_.nodes[i];
        for (int o : {n.a, n.b, n.c})
            if (o >= 0 && (uses_[std::size_t(o)].empty() || uses_[std::size_t(o)].back() != int(i)))
                uses_[std::size_t(o)].push_back(int(i));
    }
    uses_[std::size_t(outD)].push_back(int(N));  // the stores at the end
    if (outI >= 0 && outI != outD) uses_[std::size_t(outI)].push_back(int(N));
    // The constant pool: one full vector a constant, after the code.
    int pool = 0;
    for (std::size_t i = 0; i < N; ++i)
        if (live[i] && g_.nodes[i].op == Op::Const) {
            poolOff_[i] = pool;
            pool += kmasks() ? 4 : VB_;
        }
    Label memEntry;
    // The body: point in registers base..base+2, results in base (distance)
    // and base + 1 (id); a frame only for spill slots (64-byte aligned).
    endbr64();
    if (spillSlots_ > 0) {
        push(rbp);
        mov(rbp, rsp);
        sub(rsp, spillSlots_ * 64);
        and_(rsp, -64);
    }
    for (std::size_t i = 0; i < N; ++i) {
        const Node& nd = g_.nodes[i];
        if (nd.op != Op::Input || !live[i]) continue;
        reg_[i] = base() + int(nd.imm);
        holder_[base() + int(nd.imm)] = int(i);
    }
    for (std::size_t i = 0; i < N; ++i)
        if (live[i]) emitNode(int(i));
    const int none[1] = {-1};
    const int rd = inReg(outD, none, 0);
    const int B0 = base(), B1 = base() + 1;
    auto move = [&](int to, int from) {
        if (to == from) return;
        if (avx()) vmovaps(vreg(to), vreg(from));
        else movaps(vreg(to), vreg(from));
    };
    if (outI < 0) {
        move(B0, rd);
    } else {
        const int ri = outI == outD ? rd : inReg(outI, &rd, 1);
        const int scratch = sse() ? 0 : B0 + 2;
        if (rd == B1 && ri == B0) {  // swapped
            move(scratch, rd);
            move(B1, ri);
            move(B0, scratch);
        } else if (ri == B0) {  // (then rd is not B1)
            move(B1, ri);
            move(B0, rd);
        } else {
            move(B0, rd);
            move(B1, ri == rd ? B0 : ri);
        }
    }
    if (spillSlots_ > 0) {
        mov(rsp, rbp);
        pop(rbp);
    }
    ret();
    // The C entry (JitCode::fn): the point's rows at rdi, the results to rsi and rdx.
    align(16);
    L(memEntry);
    endbr64();
    for (int k = 0; k < 3; ++k) {
        if (avx()) vmovups(vreg(B0 + k), ptr[rdi + k * VB_]);
        else movups(vreg(B0 + k), ptr[rdi + k * VB_]);
    }
    call(getCode());
    if (avx()) vmovups(ptr[rsi], vreg(B0));
    else movups(ptr[rsi], vreg(B0));
    if (outI >= 0) {
        if (avx()) vmovups(ptr[rdx], vreg(B1));
        else movups(ptr[rdx], vreg(B1));
    }
    ret();
    align(64);
    L(pool_);
    for (std::size_t i = 0; i < N; ++i)
        if (poolOff_[i] >= 0)
            for (int l = 0; l < (kmasks() ? 1 : W_); ++l) dd(g_.nodes[i].imm);
    memEntryOffset = std::size_t(memEntry.getAddress() - getCode());
    if (spillSlots_ >= 0 && slots_ > spillSlots_) throw std::logic_error("tape jit: spill slots differ between passes");
}

void Emitter::emitNode(int n) {
    const Node& node = g_.nodes[std::size_t(n)];
    if (node.op == Op::Input || node.op == Op::Const) return;
    const Op op = node.op;
    int pinned[3] = {-1, -1, -1};
    int np = 0;
    auto pin = [&](int r) { pinned[np++] = r; };
    // Operands that must be in registers first; the rest may be read from memory.
    int ra = -1, rb = -1, rc = -1;
    const bool sse = !avx();
    switch (op) {
        case Op::Sqrt: case Op::Floor:
            break;  // the source may be memory
        case Op::MNot:
            ra = inReg(node.a, pinned, np); pin(ra);
            break;
        case Op::MAnd: case Op::MOr:
            ra = inReg(node.a, pinned, np); pin(ra);
            rb = inReg(node.b, pinned, np); pin(rb);
            break;
        case Op::Select:  // (mask a, true b, false c)
            ra = inReg(node.a, pinned, np); pin(ra);
            rc = inReg(node.c, pinned, np); pin(rc);
            break;
        case Op::CmpGT: case Op::CmpGE:
            if (sse) { rb = inReg(node.b, pinned, np); pin(rb); }  // b < a, b <= a
            else { ra = inReg(node.a, pinned, np); pin(ra); }
            break;
        default:
            ra = inReg(node.a, pinned, np); pin(ra);
            break;
    }
    // The operands' uses at n are past; a register whose value has no later use is free after this node.
    auto passUse = [&](int v) {
        if (v < 0) return;
        auto& c = cursor_[std::size_t(v)];
        const auto& u = uses_[std::size_t(v)];
        while (c < u.size() && u[c] <= n) ++c;
    };
    passUse(node.a); passUse(node.b); passUse(node.c);
    auto dying = [&](int v) { return v >= 0 && reg_[std::size_t(v)] >= 0 && nextUse(v) == ~std::size_t(0); };
    // The result's register: for SSE the destructive operand's when it dies (else a fresh one).
    const bool resultMask = kmasks() && isMaskOp(op);
    int dst = -1;
    int destructive = -1;  // SSE: the operand the instruction overwrites
    if (sse) {
        destructive = (op == Op::CmpGT || op == Op::CmpGE) ? node.b : op == Op::Select ? node.c : node.a;
        if (op == Op::Sqrt || op == Op::Floor) destructive = -1;
        if (destructive >= 0 && dying(destructive)) dst = reg_[std::size_t(destructive)];
    } else {
        for (int v : {node.a, node.b, node.c})
            if (dst < 0 && dying(v) && (reg_[std::size_t(v)] >= 32) == resultMask) dst = reg_[std::size_t(v)];
    }
    // Operands read from memory: b (or a for SSE's swapped compares) when not in a register.
    if (dst < 0) {
        // keep every register operand pinned while choosing the result's
        int p2[3];
        int n2 = 0;
        for (int v : {node.a, node.b, node.c})
            if (v >= 0 && reg_[std::size_t(v)] >= 0) p2[n2++] = reg_[std::size_t(v)];
        dst = allocReg(resultMask, p2, n2);
    }
    // Dying operands keep their registers until the instruction is out (one may be dst).
    int dead[3];
    int ndead = 0;
    for (int v : {node.a, node.b, node.c})
        if (dying(v)) {
            bool seen = false;
            for (int i = 0; i < ndead; ++i) seen = seen || dead[i] == v;
            if (!seen) dead[ndead++] = v;
        }
    const Xmm d = vreg(dst < 32 ? dst : 0);
    auto regOrMem = [&](int v, auto&& f) { withSrc(v, f); };
    // Operand a as a register (it was put in one above, or reused as dst).
    const Xmm A = vreg(ra >= 0 && ra < 32 ? ra : 0);
    // SSE: dst = copy of the destructive operand, then the two-operand instruction.
    auto sseCopy = [&](int v, int r) {
        if (r == dst) return;
        if (r >= 0) movaps(d, vreg(r));
        else movups(d, home(v));
    };
    auto twoOp = [&](auto&& ins) {  // dst = a op b
        if (sse) {
            sseCopy(node.a, ra);
            regOrMem(node.b, [&](const Operand& o) { ins(d, d, o); });
        } else {
            regOrMem(node.b, [&](const Operand& o) { ins(d, A, o); });
        }
    };
    auto cmpPred = [&](uint8_t ssePred, uint8_t avxPred, bool swapped) {
        if (kmasks()) {
            regOrMem(node.b, [&](const Operand& o) { vcmpps(kreg(dst), Zmm(ra), o, avxPred); });
        } else if (sse) {
            if (swapped) {  // a > b as b < a
                sseCopy(node.b, rb);
                regOrMem(node.a, [&](const Operand& o) { cmpps(d, o, ssePred); });
            } else {
                sseCopy(node.a, ra);
                regOrMem(node.b, [&](const Operand& o) { cmpps(d, o, ssePred); });
            }
        } else {
            regOrMem(node.b, [&](const Operand& o) { vcmpps(d, A, o, avxPred); });
        }
    };
    switch (op) {
        case Op::Add: twoOp([&](const Xmm& x, const Xmm& y, const Operand& o) { if (sse) addps(x, o); else vaddps(x, y, o); }); break;
        case Op::Sub: twoOp([&](const Xmm& x, const Xmm& y, const Operand& o) { if (sse) subps(x, o); else vsubps(x, y, o); }); break;
        case Op::Mul: twoOp([&](const Xmm& x, const Xmm& y, const Operand& o) { if (sse) mulps(x, o); else vmulps(x, y, o); }); break;
        case Op::Div: twoOp([&](const Xmm& x, const Xmm& y, const Operand& o) { if (sse) divps(x, o); else vdivps(x, y, o); }); break;
        case Op::Min: twoOp([&](const Xmm& x, const Xmm& y, const Operand& o) { if (sse) minps(x, o); else vminps(x, y, o); }); break;
        case Op::Max: twoOp([&](const Xmm& x, const Xmm& y, const Operand& o) { if (sse) maxps(x, o); else vmaxps(x, y, o); }); break;
        case Op::And:
            twoOp([&](const Xmm& x, const Xmm& y, const Operand& o) {
                if (sse) andps(x, o);
                else if (kmasks()) vpandd(x, y, o);
                else vandps(x, y, o);
            });
            break;
        case Op::Xor:
            twoOp([&](const Xmm& x, const Xmm& y, const Operand& o) {
                if (sse) xorps(x, o);
                else if (kmasks()) vpxord(x, y, o);
                else vxorps(x, y, o);
            });
            break;
        case Op::Sqrt:
            regOrMem(node.a, [&](const Operand& o) { if (sse) sqrtps(d, o); else vsqrtps(d, o); });
            break;
        case Op::Floor:
            regOrMem(node.a, [&](const Operand& o) {
                if (sse) roundps(d, o, 0x09);
                else if (kmasks()) vrndscaleps(d, o, 0x01);
                else vroundps(d, o, 0x09);
            });
            break;
        // The predicates of xsimd's comparisons (SSE's cmpps has no greater-than: b < a).
        case Op::CmpLT: cmpPred(1, 17, false); break;
        case Op::CmpLE: cmpPred(2, 18, false); break;
        case Op::CmpGT: cmpPred(1, 30, true); break;
        case Op::CmpGE: cmpPred(2, 29, true); break;
        case Op::CmpEQ: cmpPred(0, 0, false); break;
        case Op::CmpNEQ: cmpPred(4, 12, false); break;
        case Op::MAnd:
            if (kmasks()) kandw(kreg(dst), kreg(ra), kreg(rb));
            else twoOp([&](const Xmm& x, const Xmm& y, const Operand& o) { if (sse) andps(x, o); else vandps(x, y, o); });
            break;
        case Op::MOr:
            if (kmasks()) korw(kreg(dst), kreg(ra), kreg(rb));
            else twoOp([&](const Xmm& x, const Xmm& y, const Operand& o) { if (sse) orps(x, o); else vorps(x, y, o); });
            break;
        case Op::MNot:
            knotw(kreg(dst), kreg(ra));  // AVX-512 only (elsewhere a Xor)
            break;
        case Op::Select:  // a ? b : c
            if (kmasks()) {
                regOrMem(node.b, [&](const Operand& o) { vblendmps(d | kreg(ra), Zmm(rc), o); });
            } else if (sse) {
                movaps(xmm0, vreg(ra));
                sseCopy(node.c, rc);
                regOrMem(node.b, [&](const Operand& o) { blendvps(d, o); });
            } else {
                regOrMem(node.b, [&](const Operand& o) { vblendvps(d, vreg(rc), o, vreg(ra)); });
            }
            break;
        default: throw std::logic_error("tape jit: unknown node");
    }
    for (int i = 0; i < ndead; ++i) {
        const int v = dead[i];
        holder_[reg_[std::size_t(v)]] = -1;
        reg_[std::size_t(v)] = -1;
    }
    // Operands with no use left give their stack slots back (read from memory or not).
    for (int v : {node.a, node.b, node.c}) {
        if (v < 0 || nextUse(v) != ~std::size_t(0)) continue;
        const Node& o = g_.nodes[std::size_t(v)];
        if (o.op != Op::Const && slot_[std::size_t(v)] >= 0) {
            freeSlots_.push_back(slot_[std::size_t(v)]);
            slot_[std::size_t(v)] = -1;
        }
    }
    reg_[std::size_t(n)] = dst;
    holder_[dst] = n;
    if (uses_[std::size_t(n)].empty()) {  // never read (a live node always is, but be safe)
        holder_[dst] = -1;
        reg_[std::size_t(n)] = -1;
    }
}

struct Code final : detail::JitCode {
    std::unique_ptr<Emitter> gen;
};

}  // namespace sdfmarch::tapejit

namespace sdfmarch::detail {

const char* jitTargetName(JitTarget t) {
    switch (t) {
        case JitTarget::Sse4: return "sse4";
        case JitTarget::Avx2: return "avx2";
        case JitTarget::Avx512: return "avx512";
    }
    return "?";
}

std::unique_ptr<JitCode> compileTapeJit(const TapeInstr* code, bool withId, JitTarget target, std::string* why) {
    auto fail = [&](const std::string& w) -> std::unique_ptr<JitCode> {
        if (why) *why = w;
        return nullptr;
    };
    std::size_t length = 0;
    while (code[length].op != OpEnd) {
        if (++length > kJitMaxTape)
            return fail("tape longer than " + std::to_string(kJitMaxTape) + " instructions");
    }
    try {
        tapejit::Graph g;
        g.target = target;
        tapejit::Graph* saved = tapejit::current;
        tapejit::current = &g;
        int outD = -1, outI = -1;
        try {
            if (withId) tapejit::trace<true>(code, outD, outI);
            else tapejit::trace<false>(code, outD, outI);
        } catch (...) {
            tapejit::current = saved;
            throw;
        }
        tapejit::current = saved;
        const std::size_t W = std::size_t(jitLanes(target));
        // Each node: at most a spill, three loads, a copy and the operation; then the pool.
        const std::size_t maxBytes = (g.nodes.size() * 112 + g.nodes.size() * W * 4 + 8192 + 4095) & ~std::size_t(4095);
        int slots;
        std::size_t bytes;
        {
            tapejit::Emitter counting(g, outD, outI, target, -1, maxBytes);
            slots = counting.slotsUsed();
            bytes = counting.getSize();
        }
        if (slots > 1024) return fail("more than 1024 values spilled");
        auto c = std::make_unique<tapejit::Code>();
        // (the second pass adds at most the frame's few instructions: its buffer is the code's pages)
        c->gen = std::make_unique<tapejit::Emitter>(g, outD, outI, target, slots, (bytes + 256 + 4095) & ~std::size_t(4095));
        if (!c->gen->setProtectModeRE(false)) return fail("executable memory refused (mprotect)");
        c->body = c->gen->getCode();
        c->fn = reinterpret_cast<JitTapeFn>(c->gen->getCode() + c->gen->memEntryOffset);
        c->bytes = c->gen->getSize();
        c->spillSlots = slots;
        return c;
    } catch (const Xbyak::Error& e) {
        return fail(std::string("code generation failed: ") + e.what());
    } catch (const std::exception& e) {
        return fail(std::string("code generation failed: ") + e.what());
    }
}

const JitTapes& TapeJitCache::get(const SceneProgram& prog, JitTarget target) {
    const int t = int(target);
    std::call_once(once_[t], [&] {
        JitTapes& r = tapes_[t];
        std::string why;
        if (!tapeJitWorks(target, &why)) {
            r.why = why;
            return;
        }
        std::vector<std::unique_ptr<JitCode>>& code = code_[t];
        auto add = [&](const std::vector<TapeInstr>& tape, bool withId) -> const void* {
            code.push_back(compileTapeJit(tape.data(), withId, target, &why));
            return code.back() ? code.back()->body : nullptr;
        };
        r.mapBody = add(prog.tape, true);
        r.distBody = add(prog.distTape, false);
        for (const TapeSegment& sg : prog.segments) {
            r.segMapBody.push_back(add(sg.map, true));
            r.segDistBody.push_back(add(sg.dist, false));
        }
        bool all = r.mapBody && r.distBody;
        for (std::size_t k = 0; k < r.segMapBody.size(); ++k) all = all && r.segMapBody[k] && r.segDistBody[k];
        if (!all) {  // all or nothing: one path for the whole scene
            r = JitTapes{};
            r.why = why;
            code.clear();
        }
    });
    return tapes_[t];
}

bool tapeJitWorks(JitTarget target, std::string* why) {
    static std::once_flag once[kJitTargets];
    static bool works[kJitTargets];
    static std::string reasons[kJitTargets];
    const int t = int(target);
    std::call_once(once[t], [&] {
        const Xbyak::util::Cpu cpu;
        using C = Xbyak::util::Cpu;
        const bool has = target == JitTarget::Sse4 ? cpu.has(C::tSSE41)
                       : target == JitTarget::Avx2 ? cpu.has(C::tAVX2)
                                                   : cpu.has(C::tAVX512F) && cpu.has(C::tAVX512DQ);
        if (!has) {
            reasons[t] = std::string("this CPU has no ") + jitTargetName(target);
            return;
        }
        // A probe: a sphere of radius 1 at the point (3, 4, 0) must give 4.
        std::vector<TapeInstr> tape(2);
        tape[0].op = primOpcode(TSphere, 0, JSet);
        tape[0].a[0] = 1.0f;
        tape[0].id = 7.0f;
        tape[1].op = OpEnd;
        std::string w;
        const auto code = compileTapeJit(tape.data(), true, target, &w);
        if (!code) {
            reasons[t] = w;
            return;
        }
        alignas(64) float p[3 * 16], d[16], id[16];
        const int W = jitLanes(target);
        for (int l = 0; l < W; ++l) {
            p[l] = 3.0f;
            p[W + l] = 4.0f;
            p[2 * W + l] = 0.0f;
        }
        code->fn(p, d, id);
        works[t] = d[0] == 4.0f && id[0] == 7.0f && d[W - 1] == 4.0f;
        if (!works[t]) reasons[t] = "the probe tape gave a wrong value";
    });
    if (!works[t] && why) *why = reasons[t];
    return works[t];
}

}  // namespace sdfmarch::detail
