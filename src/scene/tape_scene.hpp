#pragma once
// The scene type a loaded scene renders as. For T = float (the scalar
// oracle) map, dist and albedoAt walk the node tree (tree_walk.cpp, plain
// recursion); for packets they run the tape: one dispatch per instruction
// serves every lane. Included by the library's base unit and by the per-ISA
// units (tape_*.cpp), so the kernel code lands in each ISA's own namespace.
#include <type_traits>

#include "program.hpp"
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
#define SDFMARCH_TAPE_FN __attribute__((noinline))
#endif

SDFMARCH_KERNEL_BEGIN
namespace tape {

// The tree walk (defined once, in the base unit).
Dist<float> walkMap(const detail::SceneProgram& prog, const Vec3<float>& p);
float walkDist(const detail::SceneProgram& prog, const Vec3<float>& p);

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

// Runs a tape on one packet of points; (d, id) is the field there.
template <bool WithId, class T>
SDFMARCH_TAPE_FN void run(const detail::TapeInstr* code, const Vec3<T>& p0, T& D, T& I) {
    using namespace detail;
    Vec3<T> P = p0;
    T sd[kTapeStack], si[kTapeStack];
    Vec3<T> sp[kTapeStack];
    D = T(0.0f);
    I = T(0.0f);
    for (const TapeInstr* in = code;; ++in) {
        T v;
        switch (in->op) {
#define SDFMARCH_TAPE_PRIM(K)                                                                       \
    case K * 3 + 0: v = primitive<T>(K, P, in->a); break;                                          \
    case K * 3 + 1: v = primitive<T>(K, P - Vec3<T>(Float3{in->t[0], in->t[1], in->t[2]}), in->a); break; \
    case K * 3 + 2:                                                                                 \
        v = primitive<T>(K, opTransform(P, in->m, Float3{in->t[0], in->t[1], in->t[2]}), in->a) * T(in->post); \
        break;
            SDFMARCH_TAPE_PRIM(TPlaneY)
            SDFMARCH_TAPE_PRIM(TPlane)
            SDFMARCH_TAPE_PRIM(TSphere)
            SDFMARCH_TAPE_PRIM(TBox)
            SDFMARCH_TAPE_PRIM(TRoundBox)
            SDFMARCH_TAPE_PRIM(TBoxFrame)
            SDFMARCH_TAPE_PRIM(TTorus)
            SDFMARCH_TAPE_PRIM(TCylinder)
            SDFMARCH_TAPE_PRIM(TCapsule)
            SDFMARCH_TAPE_PRIM(TCone)
            SDFMARCH_TAPE_PRIM(TOctahedron)
            SDFMARCH_TAPE_PRIM(TEllipsoid)
#undef SDFMARCH_TAPE_PRIM
            case OpPush:
                sd[in->slot] = D;
                if (WithId) si[in->slot] = I;
                continue;
            case OpPop: {
                T a = sd[in->slot], ai = WithId ? si[in->slot] : T(0.0f);
                combine<WithId>(in->comb, a, ai, D, I, in->k);
                D = a;
                I = ai;
                continue;
            }
            case OpScaleD: D = D * T(in->k); continue;
            case OpRoundD: D = opRound(D, in->k); continue;
            case OpOnionD: D = opOnion(D, in->k); continue;
            case OpPointSave: sp[in->slot] = P; continue;
            case OpPointRestore: P = sp[in->slot]; continue;
            case OpPointTranslate: P = opTranslate(P, Float3{in->t[0], in->t[1], in->t[2]}); continue;
            case OpPointAffine: P = opTransform(P, in->m, Float3{in->t[0], in->t[1], in->t[2]}); continue;
            case OpPointMirror: P = opSymmetry(P, in->mask); continue;
            case OpPointRep:
                if (in->mask & 1) P.x = opRep(P.x, in->t[0]);
                if (in->mask & 2) P.y = opRep(P.y, in->t[1]);
                if (in->mask & 4) P.z = opRep(P.z, in->t[2]);
                continue;
            case OpPointRepLimited:
                if (in->mask & 1) P.x = opRepLimited(P.x, in->t[0], in->a[0]);
                if (in->mask & 2) P.y = opRepLimited(P.y, in->t[1], in->a[1]);
                if (in->mask & 4) P.z = opRepLimited(P.z, in->t[2], in->a[2]);
                continue;
            default: return;  // OpEnd
        }
        combine<WithId>(in->comb, D, I, v, T(in->id), in->k);
    }
}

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

struct TapeScene {
    const SceneProgram* prog = nullptr;
    const TapeInstr* mapCode = nullptr;
    const TapeInstr* distCode = nullptr;
    const MaterialDef* mats = nullptr;
    int matCount = 0;

    explicit TapeScene(const SceneProgram& p)
        : prog(&p), mapCode(p.tape.data()), distCode(p.distTape.data()), mats(p.materials.data()),
          matCount(int(p.materials.size())) {}

    template <class T>
    SDFMARCH_INLINE Dist<T> map(const Vec3<T>& p) const {
        if constexpr (std::is_same<T, float>::value) {
            return tape::walkMap(*prog, p);
        } else {
            Dist<T> r;
            tape::run<true>(mapCode, p, r.d, r.id);
            return r;
        }
    }
    template <class T>
    SDFMARCH_INLINE T dist(const Vec3<T>& p) const {
        if constexpr (std::is_same<T, float>::value) {
            return tape::walkDist(*prog, p);
        } else {
            T d, unused;
            tape::run<false>(distCode, p, d, unused);
            return d;
        }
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

namespace sdfmarch::detail {
// Field and albedo samples on packets, one function per ISA unit (tape_isa.inc).
using TapeSampleFn = void (*)(const SceneProgram&, const float*, const float*, const float*, std::size_t, float*, float*,
                              float*);
using TapeAlbedoFn = void (*)(const SceneProgram&, const float*, const float*, const float*, const float*, std::size_t,
                              float*);
void tapeSampleSse4(const SceneProgram&, const float*, const float*, const float*, std::size_t, float*, float*, float*);
void tapeSampleAvx2(const SceneProgram&, const float*, const float*, const float*, std::size_t, float*, float*, float*);
void tapeSampleAvx512(const SceneProgram&, const float*, const float*, const float*, std::size_t, float*, float*, float*);
void tapeAlbedoSse4(const SceneProgram&, const float*, const float*, const float*, const float*, std::size_t, float*);
void tapeAlbedoAvx2(const SceneProgram&, const float*, const float*, const float*, const float*, std::size_t, float*);
void tapeAlbedoAvx512(const SceneProgram&, const float*, const float*, const float*, const float*, std::size_t, float*);
}  // namespace sdfmarch::detail
