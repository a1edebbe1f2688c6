#pragma once
// The scene type a loaded scene renders as. For T = float (the scalar
// oracle) map, dist and albedoAt walk the node tree (oracle_tree_walk.cpp, plain
// recursion); for packets they run the tape: one dispatch per instruction
// serves every lane. Included by the library's base unit and by the per-ISA
// units (tape_*.cpp), so the kernel code lands in each ISA's own namespace.
#include <immintrin.h>

#include <limits>
#include <type_traits>

#include "scene_file/program.hpp"
#include "tape/bound_tree.hpp"
#include "tape/region_tapes.hpp"
#include "tape/tape_jit.hpp"
#if defined(SDFMARCH_ARCH)  // a per-ISA unit: the packet side of the region tapes
#include "sdfmarch/detail/packet/lane_ops.hpp"
#endif
#include "sdfmarch/materials.hpp"
#include "sdfmarch/sdf.hpp"

// Whether the tape interpreter is inlined into every field call of the
// renderer (see config.hpp) or called out of line. Measured in docs/scene-format.md.
#ifndef SDFMARCH_TAPE_INLINE
#define SDFMARCH_TAPE_INLINE 0
#endif
#if SDFMARCH_TAPE_INLINE
#define SDFMARCH_TAPE_FN SDFMARCH_INLINE
#else
#define SDFMARCH_TAPE_FN __attribute__((noinline, visibility("hidden")))
#endif

SDFMARCH_KERNEL_BEGIN
// The scalar oracle's tree walk (src/scene_file/oracle_tree_walk.cpp, defined once, in the base unit).
namespace oracle {
Dist<float> walkMap(const detail::SceneProgram& prog, const Vec3<float>& p);
float walkDist(const detail::SceneProgram& prog, const Vec3<float>& p);
}  // namespace oracle

namespace tape {

// acc (d, id) = comb(acc, (v, vid)).
template <bool WithId, class T>
SDFMARCH_INLINE void combine(uint8_t comb, T& d, T& id, const T& v, const T& vid, float k) {
    using namespace detail;
    if (!WithId) comb = uint8_t(comb & ~1u);
    switch (comb) {
        case CSet: d = v; break;
        case CSet + 1: d = v; id = vid; break;
        case CUnion: d = min(d, v); break;
        case CUnion + 1: { const auto m = v < d; d = select(m, v, d); id = select(m, vid, id); } break;
        case CInter: d = max(d, v); break;
        case CInter + 1: { const auto m = v > d; d = select(m, v, d); id = select(m, vid, id); } break;
        case CSub: d = opSubtraction(d, v); break;
        case CSub + 1: { const T nv = -v; const auto m = nv > d; d = select(m, nv, d); id = select(m, vid, id); } break;
        case CSUnion: d = smin(d, v, k); break;
        case CSUnion + 1: { id = select(v < d, vid, id); d = smin(d, v, k); } break;
        case CSInter: d = smax(d, v, k); break;
        case CSInter + 1: { id = select(v > d, vid, id); d = smax(d, v, k); } break;
        case CSSub: d = opSmoothSubtraction(d, v, k); break;
        case CSSub + 1: { id = select(-v > d, vid, id); d = opSmoothSubtraction(d, v, k); } break;
        default: break;
    }
}

// The capsule with its constant vector and length folded (the same
// operations as sdCapsule, so the same bits).
template <class T>
SDFMARCH_INLINE T capsule(const Vec3<T>& p, const float* a) {
    const Vec3<T> pa = p - Vec3<T>(Float3{a[0], a[1], a[2]});
    const Vec3<T> ba(Float3{a[3], a[4], a[5]});
    const T h = clamp01(dot(pa, ba) / T(a[6]));
    return length(pa - ba * h) - T(a[7]);
}

template <class T>
SDFMARCH_INLINE T primitive(int kind, const Vec3<T>& q, const float* a) {
    using namespace detail;
    switch (kind) {
        case TPlaneY: return q.y;
        case TPlane: return sdPlane(q, Float3{a[0], a[1], a[2]}, a[3]);
        case TSphere: return sdSphere(q, a[0]);
        case TBox: return sdBox(q, Float3{a[0], a[1], a[2]});
        case TRoundBox: return sdRoundBox(q, Float3{a[0], a[1], a[2]}, a[3]);
        case TBoxFrame: return sdBoxFrame(q, Float3{a[0], a[1], a[2]}, a[3]);
        case TTorus: return sdTorusY(q, a[0], a[1]);
        case TCylinder: return sdCappedCylinderY(q, a[0], a[1]);
        case TCapsule: return capsule(q, a);
        case TCone: return sdCappedConeY(q, a[0], a[1], a[2]);
        case TOctahedron: return sdOctahedron(q, a[0]);
        case TEllipsoid: return sdEllipsoid(q, Float3{a[0], a[1], a[2]});
        default: return T(0.0f);
    }
}

// Bounds of a rotated primitive: the interval map of a box through a rotation
// is the axis-aligned hull of the turned box, up to sqrt(3) times as wide, so
// the formula on it sees points nearer the primitive than any in the box. The
// ball around the primitive's centre (primBall) bounds it from below
// instead, and |q| is the world distance to the centre over the scale.
using detail::PrimBall;
#include "tape/bound_floor.inc"

// The bound v of a rotated primitive (in world units) raised to the ball's:
// the distance from the world box P to the centre t, less the ball's radius
// times the scale (times the factor), less a margin of 2^-16 of the distances
// for the lanes' roundings (of p - t, the map, the formula, the scale: each a
// few floats).
SDFMARCH_INLINE Interval ballFloor(const Interval& v, int kind, const Vec3<Interval>& P, const detail::TapeInstr* in) {
    const PrimBall ball = primBall(kind, in->a);
    if (!(ball.radius < std::numeric_limits<float>::infinity())) return v;
    const Interval* axes[3] = {&P.x, &P.y, &P.z};
    double near2 = 0.0, far2 = 0.0;
    for (int k = 0; k < 3; ++k) {
        const double lo = double(axes[k]->lo) - double(in->t[k]), hi = double(axes[k]->hi) - double(in->t[k]);
        const double n = lo > 0.0 ? lo : (hi < 0.0 ? -hi : 0.0), f = std::fmax(std::fabs(lo), std::fabs(hi));
        near2 += n * n;
        far2 += f * f;
    }
    const double R = double(ball.radius) * double(in->post), margin = 0x1p-16 * (std::sqrt(far2) + R);
    const double outside = std::sqrt(near2) - R;
    if (ball.outsideOnly && !(outside > margin)) return v;
    const float floorValue = interval_detail::downD(outside * double(ball.factor) - margin);
    return intersect(v, Interval(floorValue, std::numeric_limits<float>::infinity()));  // -inf for unbounded boxes
}

// The point a primitive instruction sees: as is, minus an offset, or through an affine map.
template <int V, class T>
SDFMARCH_INLINE Vec3<T> primPoint(const Vec3<T>& P, const detail::TapeInstr* in) {
    if constexpr (V == 0) return P;
    else if constexpr (V == 1) return P - Vec3<T>(Float3{in->t[0], in->t[1], in->t[2]});
    else return opTransform(P, in->m, Float3{in->t[0], in->t[1], in->t[2]});
}

// How a primitive's value joins the accumulator (detail::TapeJoin).
template <bool WithId, int C, class T>
SDFMARCH_INLINE void primJoin(T& D, T& I, const T& v, const detail::TapeInstr* in) {
    using namespace detail;
    if constexpr (C == JSet) {
        D = v;
        if (WithId) I = T(in->id);
    } else if constexpr (C == JUnion) {
        D = min(D, v);
    } else if constexpr (C == JUnionId) {
        if constexpr (WithId) {
            const auto m = v < D;
            D = select(m, v, D);
            I = select(m, T(in->id), I);
        } else {
            D = min(D, v);
        }
    } else {
        combine<WithId>(in->comb, D, I, v, T(in->id), in->k);
    }
}

// The point instructions (one definition for the interpreter and for the
// pruner's boxes, tapePointBox in tape_bounds.cpp).
template <int Op, class T>
SDFMARCH_INLINE void pointOp(Vec3<T>& P, const detail::TapeInstr* in) {
    using namespace detail;
    if constexpr (Op == OpPointTranslate) {
        P = opTranslate(P, Float3{in->t[0], in->t[1], in->t[2]});
    } else if constexpr (Op == OpPointAffine) {
        P = opTransform(P, in->m, Float3{in->t[0], in->t[1], in->t[2]});
    } else if constexpr (Op == OpPointMirror) {
        P = opSymmetry(P, in->mask);
    } else if constexpr (Op == OpPointRep) {
        if (in->mask & 1) P.x = opRep(P.x, in->t[0]);
        if (in->mask & 2) P.y = opRep(P.y, in->t[1]);
        if (in->mask & 4) P.z = opRep(P.z, in->t[2]);
    } else {
        static_assert(Op == OpPointRepLimited, "a point instruction");
        if (in->mask & 1) P.x = opRepLimited(P.x, in->t[0], in->a[0]);
        if (in->mask & 2) P.y = opRepLimited(P.y, in->t[1], in->a[1]);
        if (in->mask & 4) P.z = opRepLimited(P.z, in->t[2], in->a[2]);
    }
}

// Runs a tape on one packet of points; (outD, outI) is the field there.
// Direct-threaded: every handler ends in its own jump to the next
// instruction's handler (a computed goto), so one dispatch is an add, a load
// and an indirect jump, and the branch predictor sees each handler's
// successor apart. A primitive and the way it joins the accumulator are one
// opcode. The accumulator (D, I) and the point P live in registers; the
// stacks are plain arrays that nothing initialises.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"  // labels as values (GCC and clang)
template <bool WithId, class T>
SDFMARCH_TAPE_FN void run(const detail::TapeInstr* code, const Vec3<T>& p0, T& outD, T& outI) {
    using namespace detail;
    static_assert(std::is_trivially_default_constructible<T>::value, "lane type with a trivial default constructor");
    Vec3<T> P = p0;
    T D(0.0f), I(0.0f);
    T sd[kTapeStack], si[kTapeStack], spx[kTapeStack], spy[kTapeStack], spz[kTapeStack];
    const TapeInstr* in = code;
#define SDFMARCH_TAPE_L(K, V, C) &&prim_##K##_##V##_##C
#define SDFMARCH_TAPE_LK(K)                                                                                     \
    SDFMARCH_TAPE_L(K, 0, 0), SDFMARCH_TAPE_L(K, 0, 1), SDFMARCH_TAPE_L(K, 0, 2), SDFMARCH_TAPE_L(K, 0, 3),      \
        SDFMARCH_TAPE_L(K, 1, 0), SDFMARCH_TAPE_L(K, 1, 1), SDFMARCH_TAPE_L(K, 1, 2), SDFMARCH_TAPE_L(K, 1, 3),  \
        SDFMARCH_TAPE_L(K, 2, 0), SDFMARCH_TAPE_L(K, 2, 1), SDFMARCH_TAPE_L(K, 2, 2), SDFMARCH_TAPE_L(K, 2, 3)
    static const void* const handlers[] = {
        SDFMARCH_TAPE_LK(0), SDFMARCH_TAPE_LK(1), SDFMARCH_TAPE_LK(2), SDFMARCH_TAPE_LK(3),
        SDFMARCH_TAPE_LK(4), SDFMARCH_TAPE_LK(5), SDFMARCH_TAPE_LK(6), SDFMARCH_TAPE_LK(7),
        SDFMARCH_TAPE_LK(8), SDFMARCH_TAPE_LK(9), SDFMARCH_TAPE_LK(10), SDFMARCH_TAPE_LK(11),
        &&op_push, &&op_pop, &&op_scale, &&op_round, &&op_onion, &&op_psave, &&op_prestore, &&op_ptranslate,
        &&op_paffine, &&op_pmirror, &&op_prep, &&op_preplimited, &&op_end};
    static_assert(sizeof(handlers) / sizeof(handlers[0]) == OpEnd + 1, "one handler per opcode");
#undef SDFMARCH_TAPE_LK
#undef SDFMARCH_TAPE_L
#define SDFMARCH_TAPE_NEXT() goto* handlers[(++in)->op]
#define SDFMARCH_TAPE_H(K, V, C)                                                   \
    prim_##K##_##V##_##C : {                                                      \
        T v = primitive<T>(K, primPoint<V>(P, in), in->a);                         \
        if constexpr (V == 2) v = v * T(in->post);                                 \
        if constexpr (V == 2 && std::is_same<T, Interval>::value)                  \
            v = ballFloor(v, K, P, in);                                            \
        primJoin<WithId, C>(D, I, v, in);                                          \
        SDFMARCH_TAPE_NEXT();                                                      \
    }
#define SDFMARCH_TAPE_HK(K)                                                                                     \
    SDFMARCH_TAPE_H(K, 0, 0) SDFMARCH_TAPE_H(K, 0, 1) SDFMARCH_TAPE_H(K, 0, 2) SDFMARCH_TAPE_H(K, 0, 3)          \
    SDFMARCH_TAPE_H(K, 1, 0) SDFMARCH_TAPE_H(K, 1, 1) SDFMARCH_TAPE_H(K, 1, 2) SDFMARCH_TAPE_H(K, 1, 3)          \
    SDFMARCH_TAPE_H(K, 2, 0) SDFMARCH_TAPE_H(K, 2, 1) SDFMARCH_TAPE_H(K, 2, 2) SDFMARCH_TAPE_H(K, 2, 3)
    goto* handlers[in->op];
    SDFMARCH_TAPE_HK(0) SDFMARCH_TAPE_HK(1) SDFMARCH_TAPE_HK(2) SDFMARCH_TAPE_HK(3)
    SDFMARCH_TAPE_HK(4) SDFMARCH_TAPE_HK(5) SDFMARCH_TAPE_HK(6) SDFMARCH_TAPE_HK(7)
    SDFMARCH_TAPE_HK(8) SDFMARCH_TAPE_HK(9) SDFMARCH_TAPE_HK(10) SDFMARCH_TAPE_HK(11)
#undef SDFMARCH_TAPE_HK
#undef SDFMARCH_TAPE_H
op_push:
    sd[in->slot] = D;
    if (WithId) si[in->slot] = I;
    SDFMARCH_TAPE_NEXT();
op_pop : {
    T a = sd[in->slot], ai = WithId ? si[in->slot] : T(0.0f);
    combine<WithId>(in->comb, a, ai, D, I, in->k);
    D = a;
    I = ai;
    SDFMARCH_TAPE_NEXT();
}
op_scale:
    D = D * T(in->k);
    SDFMARCH_TAPE_NEXT();
op_round:
    D = opRound(D, in->k);
    SDFMARCH_TAPE_NEXT();
op_onion:
    D = opOnion(D, in->k);
    SDFMARCH_TAPE_NEXT();
op_psave:
    spx[in->slot] = P.x;
    spy[in->slot] = P.y;
    spz[in->slot] = P.z;
    SDFMARCH_TAPE_NEXT();
op_prestore:
    P = Vec3<T>(spx[in->slot], spy[in->slot], spz[in->slot]);
    SDFMARCH_TAPE_NEXT();
op_ptranslate:
    pointOp<OpPointTranslate>(P, in);
    SDFMARCH_TAPE_NEXT();
op_paffine:
    pointOp<OpPointAffine>(P, in);
    SDFMARCH_TAPE_NEXT();
op_pmirror:
    pointOp<OpPointMirror>(P, in);
    SDFMARCH_TAPE_NEXT();
op_prep:
    pointOp<OpPointRep>(P, in);
    SDFMARCH_TAPE_NEXT();
op_preplimited:
    pointOp<OpPointRepLimited>(P, in);
    SDFMARCH_TAPE_NEXT();
#undef SDFMARCH_TAPE_NEXT
op_end:
    outD = D;
    outI = I;
}
#pragma GCC diagnostic pop

template <class T>
SDFMARCH_INLINE Vec3<T> material(const detail::MaterialDef& m, const Vec3<T>& p) {
    using detail::MaterialType;
    switch (m.type) {
        case MaterialType::Solid: return solidAlbedo(p, m.a);
        case MaterialType::Checker: return checkerAlbedo(p, m.a, m.b, m.scale);
        case MaterialType::Stripes: return stripesAlbedo(p, m.a, m.b, m.freq, m.dir);
        case MaterialType::Palette: return paletteAlbedo(p, m.a, m.b, m.c, m.d, m.dir, m.gain);
    }
    return Vec3<T>();
}

}  // namespace tape
SDFMARCH_KERNEL_END

namespace sdfmarch::detail {

// The smallest and largest lane of a packet (x86 shuffles where the unit has them).
template <class T>
SDFMARCH_INLINE void laneMinMax(const T& v, float& lo, float& hi) {
    constexpr std::size_t W = T::size;
#if defined(__AVX512F__)
    if constexpr (W == 16) {
        const __m512 r = v;
        lo = _mm512_reduce_min_ps(r);
        hi = _mm512_reduce_max_ps(r);
        return;
    }
#endif
#if defined(__AVX__)
    if constexpr (W == 8) {
        const __m256 r = v;
        __m128 a = _mm_min_ps(_mm256_castps256_ps128(r), _mm256_extractf128_ps(r, 1));
        __m128 b = _mm_max_ps(_mm256_castps256_ps128(r), _mm256_extractf128_ps(r, 1));
        a = _mm_min_ps(a, _mm_movehl_ps(a, a));
        b = _mm_max_ps(b, _mm_movehl_ps(b, b));
        lo = _mm_cvtss_f32(_mm_min_ss(a, _mm_shuffle_ps(a, a, 1)));
        hi = _mm_cvtss_f32(_mm_max_ss(b, _mm_shuffle_ps(b, b, 1)));
        return;
    }
#endif
    alignas(64) float a[W];
    v.store_aligned(a);
    lo = hi = a[0];
    for (std::size_t l = 1; l < W; ++l) {
        lo = a[l] < lo ? a[l] : lo;
        hi = a[l] > hi ? a[l] : hi;
    }
}

}  // namespace sdfmarch::detail
namespace xsimd {
template <class T, class A>
class batch;
}
namespace sdfmarch::detail {

template <class T>
struct IsFloatBatch : std::false_type {};
template <class A>
struct IsFloatBatch<xsimd::batch<float, A>> : std::true_type {};

#if defined(SDFMARCH_ARCH)
// Calls a compiled tape's body (tape_jit.hpp, kJitVectorRegs) with the point
// in its registers: it clobbers only the vector registers below
// kJitVectorRegs, k1-k7 and the flags, so the caller's packets in flight
// stay in the others. The 128 bytes below the stack pointer (the red zone a
// caller may use) are stepped over before the call pushes its return address.
#define SDFMARCH_JIT_CALL "sub $128, %%rsp\n\tcall *%[f]\n\tadd $128, %%rsp"
template <bool WithId, class T>
SDFMARCH_INLINE void jitCall(const void* f, const Vec3<T>& p, T& d, T& id) {
    constexpr std::size_t W = T::size;
    static_assert(kJitVectorRegs[0] == 8 && kJitVectorRegs[1] == 8 && kJitVectorRegs[2] == 16,
                  "the clobber lists below name the registers of tape_jit.hpp");
#if defined(__AVX512F__)
    if constexpr (W == 16) {
        register __m512 r0 asm("xmm0") = p.x;
        register __m512 r1 asm("xmm1") = p.y;
        register __m512 r2 asm("xmm2") = p.z;
        asm(SDFMARCH_JIT_CALL
            : "+v"(r0), "+v"(r1), "+v"(r2)
            : [f] "r"(f)
            : "xmm3", "xmm4", "xmm5", "xmm6", "xmm7", "xmm8", "xmm9", "xmm10", "xmm11", "xmm12", "xmm13", "xmm14",
              "xmm15", "k1", "k2", "k3", "k4", "k5", "k6", "k7", "cc");
        d = r0;
        if (WithId) id = r1;
        return;
    }
#endif
#if defined(__AVX__)
    if constexpr (W == 8) {
        register __m256 r0 asm("xmm0") = p.x;
        register __m256 r1 asm("xmm1") = p.y;
        register __m256 r2 asm("xmm2") = p.z;
        asm(SDFMARCH_JIT_CALL
            : "+x"(r0), "+x"(r1), "+x"(r2)
            : [f] "r"(f)
            : "xmm3", "xmm4", "xmm5", "xmm6", "xmm7", "cc");
        d = r0;
        if (WithId) id = r1;
        return;
    }
#endif
    if constexpr (W == 4) {
        register __m128 r1 asm("xmm1") = p.x;
        register __m128 r2 asm("xmm2") = p.y;
        register __m128 r3 asm("xmm3") = p.z;
        asm(SDFMARCH_JIT_CALL
            : "+x"(r1), "+x"(r2), "+x"(r3)
            : [f] "r"(f)
            : "xmm0", "xmm4", "xmm5", "xmm6", "xmm7", "cc");
        d = r1;
        if (WithId) id = r2;
    }
}
#undef SDFMARCH_JIT_CALL
#endif

struct TapeScene {
    const SceneProgram* prog = nullptr;
    const TapeInstr* mapCode = nullptr;
    const TapeInstr* distCode = nullptr;
    const MaterialDef* mats = nullptr;
    int matCount = 0;
    const RegionTapes* regions = nullptr;  // packets run the pruned tape of their points' cell (null: the full tape)
    // The full tapes compiled for the packets of jitTarget (their register
    // entries, tape_jit.hpp), or null: the interpreter.
    const void *jitMap = nullptr, *jitDist = nullptr;
    const void* const* jitSegMap = nullptr;  // per segment (SceneProgram::segments)
    const void* const* jitSegDist = nullptr;
    JitTarget jitTarget = JitTarget::Sse4;
    // The root union's children one by one, some of them skippable parts (no
    // pruned tapes only: SceneProgram::segments); 0: none.
    const TapeSegment* segs = nullptr;
    int nsegs = 0;
    bool groundFirst = false;  // segment 0 is the plane y = 0 with material groundId
    float groundId = 0.0f;
    // The packet kernels' gate (sdf.hpp, SkippablePartsOf): up to kTapeParts
    // parts, as many as the scene has (hasSkippableParts).
    static constexpr int skippableParts = kTapeParts;
    bool hasSkippableParts() const { return nsegs > 0; }

    // pruned: use the scene's region tapes, where it has them (RenderSettings::pruneTapes).
    explicit TapeScene(const SceneProgram& p, bool pruned = false)
        : prog(&p), mapCode(p.tape.data()), distCode(p.distTape.data()), mats(p.materials.data()),
          matCount(int(p.materials.size())), regions(pruned ? p.regions.get() : nullptr) {
        if (!regions && !p.segments.empty()) {
            segs = p.segments.data();
            nsegs = int(p.segments.size());
            // A first child that is the plane y = 0 (a ground) costs no call: its value is the point's y.
            const std::vector<TapeInstr>& t0 = segs[0].map;
            if (t0.size() == 2 && t0[0].op == primOpcode(TPlaneY, 0, JSet) && t0[1].op == OpEnd) {
                groundFirst = true;
                groundId = t0[0].id;
            }
        }
    }

    // Packets of the target run the full tapes as machine code (RenderSettings::tapeJit),
    // compiled at the scene's first such render; false (and the interpreter) where they cannot be.
    bool useJit(JitTarget target) {
        if (!prog->jit) return false;
        const JitTapes& j = prog->jit->get(*prog, target);
        jitMap = j.mapBody;
        jitDist = j.distBody;
        jitSegMap = j.segMapBody.empty() ? nullptr : j.segMapBody.data();
        jitSegDist = j.segDistBody.empty() ? nullptr : j.segDistBody.data();
        jitTarget = target;
        return jitMap != nullptr;
    }

#if defined(SDFMARCH_ARCH)
    // The full tape on a packet: compiled when this packet width's code is there.
    template <bool WithId, class T>
    SDFMARCH_INLINE void runFull(const Vec3<T>& p, T& d, T& id) const {
        constexpr JitTarget here = jitTargetOfLanes(T::size);
        const void* f = WithId ? jitMap : jitDist;
        if (f && jitTarget == here) {
            jitCall<WithId>(f, p, d, id);
            return;
        }
        tape::run<WithId>(WithId ? mapCode : distCode, p, d, id);
    }
    // Segment k's tape on a packet (compiled where the full tape is).
    template <bool WithId, class T>
    SDFMARCH_INLINE void runSegment(int k, const Vec3<T>& p, T& d, T& id) const {
        constexpr JitTarget here = jitTargetOfLanes(T::size);
        const void* const* f = WithId ? jitSegMap : jitSegDist;
        if (f && jitTarget == here) {
            jitCall<WithId>(f[k], p, d, id);
            return;
        }
        tape::run<WithId>(WithId ? segs[k].map.data() : segs[k].dist.data(), p, d, id);
    }
#endif

    // The field through the skipped parts' gate: the root union's children
    // folded in order as the full tape folds them (with ids, a nearer value
    // and its id replace the union's; without, their min), a part that the
    // gate skips giving +inf. Packets with segments only.
#if defined(SDFMARCH_ARCH)
    template <bool WithId, class T, class Gate>
    SDFMARCH_INLINE void foldGated(const Vec3<T>& p, Gate& gate, T& d, T& id) const {
        if (groundFirst) {  // (the tape's plane-y: D = P.y, I = its id)
            d = p.y;
            if (WithId) id = T(groundId);
        } else {
            runSegment<WithId>(0, p, d, id);
        }
        for (int k = 1; k < nsegs; ++k) {
            T v, vid(0.0f);
            if (segs[k].part >= 0) {
                v = gate(segs[k].part, d, [&] {
                    T x;
                    runSegment<WithId>(k, p, x, vid);
                    return x;
                });
            } else {
                runSegment<WithId>(k, p, v, vid);
            }
            if constexpr (WithId) {
                const auto m = v < d;
                d = select(m, v, d);
                id = select(m, vid, id);
            } else {
                d = min(d, v);
            }
        }
    }
#endif
    template <class T, class Gate>
    SDFMARCH_INLINE Dist<T> mapGated(const Vec3<T>& p, Gate& gate) const {
#if defined(SDFMARCH_ARCH)
        if constexpr (IsFloatBatch<T>::value) {
            if (nsegs) {
                Dist<T> r;
                foldGated<true>(p, gate, r.d, r.id);
                return r;
            }
        }
#endif
        return map(p);
    }
    template <class T, class Gate>
    SDFMARCH_INLINE T distGated(const Vec3<T>& p, Gate& gate) const {
#if defined(SDFMARCH_ARCH)
        if constexpr (IsFloatBatch<T>::value) {
            if (nsegs) {
                T d, unused;
                foldGated<false>(p, gate, d, unused);
                return d;
            }
        }
#endif
        return dist(p);
    }

#if defined(SDFMARCH_ARCH)
    // A packet on the region tapes: either the tape of the smallest cell that
    // holds all its points (of the outer octree when a lane is outside the
    // first; the full tape when a lane is outside both or NaN), or, when its
    // lanes lie in at most W/2 cells as large as their box, each of those
    // cells' tape for its lanes: whichever runs fewer instructions.
    // Every lane's value comes from a tape valid at its point, so it has the
    // full tape's bits.
    template <bool WithId, class T>
    SDFMARCH_INLINE void runRegions(const Vec3<T>& p, T& d, T& id) const {
        using M = typename T::batch_bool_type;
        using Arch = typename T::arch_type;
        constexpr unsigned W = unsigned(T::size);
        constexpr int kMaxGroups = int(W / 2);   // cells a packet may split into
        constexpr std::size_t kRunCost = 4;      // a tape run's own cost, in instructions
        const T sum = p.x + p.y + p.z;  // NaN in any lane (inf - inf too: then the full tape, safely)
        float lo[3], hi[3];
        laneMinMax(p.x, lo[0], hi[0]);
        laneMinMax(p.y, lo[1], hi[1]);
        laneMinMax(p.z, lo[2], hi[2]);
        const RegionTapes* octree = regions;
        const RegionCell* common = nullptr;
        if (all(sum == sum)) {  // xsimd::all, by argument lookup
            common = octree->findCell(lo, hi);
            if (!common && octree->outer()) {
                octree = octree->outer();
                common = octree->findCell(lo, hi);
            }
        }
        if (!common) {
            runFull<WithId>(p, d, id);
            return;
        }
        const RegionTapes& R = *octree;
        const RegionTape* ct = common->tape;
        // The cells the lanes lie in at the level where the packet's box spans
        // at most two a side (below the common cell, which a box across a
        // coarse boundary makes large), while there are few enough to pay.
        const RegionTape* leaves[kMaxGroups];
        M masks[kMaxGroups];
        float groupKey[kMaxGroups];
        int groups = 0;
        std::size_t groupCost = ~std::size_t(0);
        if (!common->final && ct->tape.size() > 2 * kRunCost) {
            int base[3];
            int span = 0;  // the box's extent in leaves, the largest over the axes
            for (int a = 0; a < 3; ++a) {
                base[a] = int((lo[a] - R.origin(a)) * R.scale());  // findCell()'s own arithmetic
                const int e = int((hi[a] - R.origin(a)) * R.scale()) - base[a];
                span = e > span ? e : span;
            }
            // Groups of the cells of the level 2^up leaves wide, side a side at most.
            auto tryGroups = [&](int up, int side) SDFMARCH_LAMBDA_INLINE {
                const int G = R.maxLevel() - up;
                if (G <= common->level) return false;
                const T inv(1.0f / float(1 << up));  // leaves to cells of level G: exact
                const int b0 = base[0] >> up, b1 = base[1] >> up, b2 = base[2] >> up;
                const T rx = floor((p.x - T(R.origin(0))) * T(R.scale()) * inv) - T(float(b0)),
                        ry = floor((p.y - T(R.origin(1))) * T(R.scale()) * inv) - T(float(b1)),
                        rz = floor((p.z - T(R.origin(2))) * T(R.scale()) * inv) - T(float(b2));
                const T key = (rx * T(float(side)) + ry) * T(float(side)) + rz;  // below side^3: exact
                alignas(64) float keys[W];
                key.store_aligned(keys);
                unsigned todo = (1u << W) - 1u;
                for (groups = 0; todo && groups < kMaxGroups; ++groups) {
                    const unsigned l = unsigned(__builtin_ctz(todo));
                    groupKey[groups] = keys[l];
                    masks[groups] = key == T(keys[l]);
                    todo &= ~packet::laneBits<Arch>(masks[groups]);
                }
                if (todo) return false;
                groupCost = 0;
                for (int g = 0; g < groups; ++g) {
                    const int k = int(groupKey[g]);
                    leaves[g] = R.cellAt(G, b0 + k / (side * side), b1 + (k / side) % side, b2 + k % side)->tape;
                    groupCost += leaves[g]->tape.size() + kRunCost;
                }
                return true;
            };
            // The leaves first, where the box spans a few (the finest tapes),
            // else the cells as large as the box (at most two a side).
            if (!(span <= 3 && tryGroups(0, 4))) {
                const int up = span ? 32 - __builtin_clz(unsigned(span)) : 0;
                if (!tryGroups(up, 2)) groupCost = ~std::size_t(0);
            }
        }
        if (groupCost >= ct->tape.size()) {
            tape::run<WithId>(WithId ? ct->mapCode : ct->distCode, p, d, id);
            return;
        }
        tape::run<WithId>(WithId ? leaves[0]->mapCode : leaves[0]->distCode, p, d, id);
        for (int g = 1; g < groups; ++g) {
            T gd, gi;
            tape::run<WithId>(WithId ? leaves[g]->mapCode : leaves[g]->distCode, p, gd, gi);
            d = select(masks[g], gd, d);
            if (WithId) id = select(masks[g], gi, id);
        }
    }
#endif

    // Packets pick their tape by the cells their points lie in (sdf.hpp, PicksCodeByRegion).
    bool picksCodeByRegion() const { return regions != nullptr; }

    // The same key, the same field (sdf.hpp, fieldKeyOf): the load's serial,
    // and whether the tapes are pruned. The shadow exit keeps rows by this key,
    // and the two bound boxes differently (pruned: on the bound tree, which
    // can be tighter than the full tape's interval run), so a row made by one
    // must not serve the other: a frame's counts would then depend on which
    // thread made a row in an earlier frame.
    uint64_t fieldKey() const { return prog->serial * 2 + (regions ? 1 : 0); }

    // The scalar renderer calls with T = ScalarLane (scalar_lane.hpp): the tree walk.
    template <class T>
    SDFMARCH_INLINE Dist<T> map(const Vec3<T>& p) const {
        if constexpr (std::is_same<T, ScalarLane>::value) {
            const Dist<float> r = oracle::walkMap(*prog, Vec3<float>(p.x.v, p.y.v, p.z.v));
            return {T(r.d), T(r.id)};
        } else {
            Dist<T> r;
#if defined(SDFMARCH_ARCH)
            if constexpr (IsFloatBatch<T>::value) {
                if (regions) runRegions<true>(p, r.d, r.id);
                else runFull<true>(p, r.d, r.id);
                return r;
            }
#endif
            tape::run<true>(mapCode, p, r.d, r.id);
            return r;
        }
    }
    template <class T>
    SDFMARCH_INLINE T dist(const Vec3<T>& p) const {
        if constexpr (std::is_same<T, ScalarLane>::value) {
            return T(oracle::walkDist(*prog, Vec3<float>(p.x.v, p.y.v, p.z.v)));
        } else {
            T d, unused;
#if defined(SDFMARCH_ARCH)
            if constexpr (IsFloatBatch<T>::value) {
                if (regions) runRegions<false>(p, d, unused);
                else runFull<false>(p, d, unused);
                return d;
            }
#endif
            if constexpr (std::is_same<T, Interval>::value) {
                // Bounds over a box (the shadow exit, tile starts): the tape of
                // a cell that holds the box gives the full tape's float values
                // everywhere in it, so its bounds hold for the full field, and
                // they are as tight or tighter (it folds fewer children).
                if (regions) {
                    const float lo[3] = {p.x.lo, p.y.lo, p.z.lo}, hi[3] = {p.x.hi, p.y.hi, p.z.hi};
                    const RegionCell* c = regions->findCell(lo, hi);
                    if (c && c->level >= regions->boundLevel()) {
                        tape::run<false>(c->tape->distCode, p, d, unused);
                        return d;
                    }
                }
            }
            tape::run<false>(distCode, p, d, unused);
            return d;
        }
    }
    // A lower bound of the field over a box, for the shadow exit
    // (shadow_exit.hpp, HasBoundBelow): no float value of the field at a point
    // of the box is below it, and it is at least min(enough, the full tape's
    // interval bound) unless it is -inf, which it may be when a unit's bound
    // falls below giveUp. Pruned scenes walk the bound tree (bound_tree.hpp),
    // nearer nodes first: a node whose floor is at least the least bound so
    // far holds nothing that could lower it, so a box far from everything
    // costs a few node tests, and a box near the field runs the tapes of the
    // units around it only (docs/bounds.md, "The bound tree").
    template <class I>
    float boundBelow(const Vec3<I>& box, float giveUp, float enough) const {
        const BoundTree* tree = regions ? &regions->boundTree() : nullptr;
        if (!tree || tree->alwaysLength > BoundTree::kMaxAlways) return dist(box).lo;  // the box's cell tape, or the full tape
        const BoundTree& bt = *tree;
        const float lo[3] = {box.x.lo, box.y.lo, box.z.lo}, hi[3] = {box.x.hi, box.y.hi, box.z.hi};
        float m = enough;
        auto lower = [&](uint32_t code) SDFMARCH_LAMBDA_INLINE {  // false: below giveUp (or NaN)
            I d, unused;
            tape::run<false>(bt.code.data() + code, box, d, unused);
            if (!(d.lo >= m)) m = d.lo;
            return m >= giveUp;
        };
        constexpr float kNone = -std::numeric_limits<float>::infinity();
        for (uint32_t code : bt.always)
            if (!lower(code)) return kNone;
        if (bt.nodes.empty()) return m;
        struct Pending {
            int node;
            double floor;
        } stack[64];
        int top = 0;
        stack[top++] = {0, tape::boundFloor(bt.nodes[0].f, lo, hi)};
        while (top) {
            const Pending p = stack[--top];
            if (p.floor >= double(m)) continue;
            const BoundTree::Node& n = bt.nodes[std::size_t(p.node)];
            if (n.count >= 0) {
                for (int u = n.first; u < n.first + n.count; ++u) {
                    const BoundTree::Unit& unit = bt.units[std::size_t(u)];
                    if (tape::boundFloor(unit.f, lo, hi) >= double(m)) continue;
                    if (!lower(unit.code)) return kNone;
                }
                continue;
            }
            const Pending a{n.first, tape::boundFloor(bt.nodes[std::size_t(n.first)].f, lo, hi)},
                b{n.second, tape::boundFloor(bt.nodes[std::size_t(n.second)].f, lo, hi)};
            // The nearer (lower floor) on top, so it runs first and lowers m for the other.
            const bool aFirst = a.floor <= b.floor;
            const Pending& later = aFirst ? b : a;
            const Pending& sooner = aFirst ? a : b;
            if (later.floor < double(m)) stack[top++] = later;
            if (sooner.floor < double(m)) stack[top++] = sooner;
        }
        return m;
    }

    // Materials only where some lane wears them.
    template <class T>
    SDFMARCH_INLINE Vec3<T> albedoAt(const Vec3<T>& p, const T& id) const {
        Vec3<T> a;
        for (int i = 0; i < matCount; ++i) {
            const MaterialDef& m = mats[i];
            blendWhere(a, id == T(float(m.id)), [&] { return tape::material(m, p); });
        }
        return a;
    }
};

}  // namespace sdfmarch::detail

#include "sdfmarch/render.hpp"
SDFMARCH_PACKET_SCENE(sdfmarch::detail::TapeScene)

// Field and albedo samples on packets, one pair per ISA unit (tape_isa.inc),
// each in its ISA's namespace (the ISA-leak check names code by namespace).
#define SDFMARCH_TAPE_SAMPLER_DECL(ns)                                                                          \
    namespace sdfmarch {                                                                                        \
    namespace ns {                                                                                              \
    void tapeSample(const detail::SceneProgram&, const float*, const float*, const float*, std::size_t, float*,  \
                    float*, float*, bool, bool);                                                                \
    void tapeAlbedo(const detail::SceneProgram&, const float*, const float*, const float*, const float*,         \
                    std::size_t, float*);                                                                       \
    }                                                                                                           \
    }
SDFMARCH_TAPE_SAMPLER_DECL(isa_sse4)
SDFMARCH_TAPE_SAMPLER_DECL(isa_avx2)
SDFMARCH_TAPE_SAMPLER_DECL(isa_avx512)
#undef SDFMARCH_TAPE_SAMPLER_DECL
