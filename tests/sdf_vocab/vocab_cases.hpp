#pragma once
// Every function of the SDF vocabulary (docs/sdf-vocabulary.md) at one point,
// as a flat list of outputs, for any lane type T. The same list is evaluated
// with T = float in test_sdf_vocab.cpp and with xsimd batches in one unit per
// ISA (lanes_*.cpp, built with that ISA's flags), and compared.
// Included by each unit inside an anonymous namespace of its own, after
// sdfmarch/sdf.hpp and sdfmarch/materials.hpp.
namespace vocab_cases {

// How two ISAs' outputs must agree: bit for bit (== , so +0 and -0 agree) for
// anything built from + - * / sqrt floor min max abs select; within `kTrigTol`
// where sin or cos round differently per ISA; the stripes' colours only away
// from the zero crossings of their sine.
enum Kind { Exact = 0, Trig = 1, StripeSign = 2 };
constexpr float kTrigTol = 2e-6f;

// Fixed parameters of the cases (also used by the reference checks).
constexpr float kStripeFreq = 9.0f;
inline sdfmarch::Float3 stripeDir() { return {0.6f, -0.8f, 0.0f}; }

struct Context {
    sdfmarch::Mat3 inv;  // transpose(rotationEulerXYZ(30, -45, 60))
};

template <class T, class Emit>
void forEachOutput(const Context& cx, const sdfmarch::Vec3<T>& p, Emit&& emit) {
    using namespace sdfmarch;
    using F3 = Float3;
    auto e3 = [&](const char* name, const Vec3<T>& v, Kind k) {
        emit(name, 0, v.x, k);
        emit(name, 1, v.y, k);
        emit(name, 2, v.z, k);
    };
    auto e1 = [&](const char* name, const T& v, Kind k) { emit(name, 0, v, k); };
    // primitives
    e1("sdSphere", sdSphere(p, 1.3f), Exact);
    e1("sdPlaneY", sdPlaneY(p), Exact);
    e1("sdBox", sdBox(p, F3{1.0f, 0.5f, 0.75f}), Exact);
    e1("sdRoundBox", sdRoundBox(p, F3{1.0f, 0.5f, 0.75f}, 0.2f), Exact);
    e1("sdBoxFrame", sdBoxFrame(p, F3{1.0f, 0.8f, 0.6f}, 0.1f), Exact);
    e1("sdTorusY", sdTorusY(p, 1.2f, 0.3f), Exact);
    e1("sdCappedCylinderY", sdCappedCylinderY(p, 0.8f, 0.5f), Exact);
    e1("sdCapsule", sdCapsule(p, F3{-0.5f, 0.2f, 0.1f}, F3{0.7f, 1.1f, -0.4f}, 0.3f), Exact);
    e1("sdCappedConeY_narrowing", sdCappedConeY(p, 0.9f, 0.7f, 0.2f), Exact);
    e1("sdCappedConeY_widening", sdCappedConeY(p, 0.6f, 0.1f, 0.8f), Exact);
    e1("sdCappedConeY_point", sdCappedConeY(p, 0.7f, 0.9f, 0.0f), Exact);
    e1("sdOctahedron", sdOctahedron(p, 1.1f), Exact);
    e1("sdPlane", sdPlane(p, F3{0.48f, 0.6f, 0.64f}, 0.3f), Exact);
    e1("sdEllipsoid", sdEllipsoid(p, F3{1.2f, 0.5f, 0.8f}), Exact);
    // combinations
    const T a = sdSphere(p, 1.0f), b = sdBox(p - Vec3<T>(F3{0.6f, 0.3f, 0.0f}), F3{0.5f, 0.6f, 0.7f});
    e1("opUnion", opUnion(a, b), Exact);
    e1("opIntersection", opIntersection(a, b), Exact);
    e1("opSubtraction", opSubtraction(a, b), Exact);
    e1("smin", smin(a, b, 0.4f), Exact);
    e1("smax", smax(a, b, 0.4f), Exact);
    e1("opSmoothSubtraction", opSmoothSubtraction(a, b, 0.4f), Exact);
    Dist<T> u = opU(Dist<T>{a, T(1.0f)}, Dist<T>{b, T(2.0f)});
    e1("opU.d", u.d, Exact);
    e1("opU.id", u.id, Exact);
    // modifiers
    e3("opTranslate", opTranslate(p, F3{0.25f, -1.5f, 2.0f}), Exact);
    e3("opTransform", opTransform(p, cx.inv, F3{0.25f, -1.5f, 2.0f}), Exact);
    e3("opScalePoint", opScalePoint(p, 1.7f), Exact);
    e3("opMirrorX", opMirrorX(p), Exact);
    e3("opMirrorY", opMirrorY(p), Exact);
    e3("opMirrorZ", opMirrorZ(p), Exact);
    e3("opSymmetry5", opSymmetry(p, 5), Exact);
    e3("opSymmetry2", opSymmetry(p, 2), Exact);
    e1("opRound", opRound(sdBox(p, F3{1.0f, 0.5f, 0.75f}), 0.1f), Exact);
    e1("opOnion", opOnion(sdSphere(p, 1.0f), 0.1f), Exact);
    e1("opRep", opRep(p.x, 1.5f), Exact);
    e1("opRepLimited", opRepLimited(p.x, 1.5f, 2.0f), Exact);
    e1("opRepLimited_zero", opRepLimited(p.z, 0.7f, 0.0f), Exact);
    // materials: fixed, with the fixed ones' parameters (must equal the fixed bits), and others
    e3("checkerAlbedo", checkerAlbedo(p), Exact);
    e3("checkerAlbedo_builtin", checkerAlbedo(p, F3{0.30f, 0.30f, 0.30f}, F3{0.12f, 0.12f, 0.12f}, 1.0f), Exact);
    e3("checkerAlbedo_params", checkerAlbedo(p, F3{0.9f, 0.1f, 0.2f}, F3{0.05f, 0.6f, 0.3f}, 2.5f), Exact);
    e3("stripesAlbedo", stripesAlbedo(p), StripeSign);
    e3("stripesAlbedo_builtin",
       stripesAlbedo(p, F3{0.40f, 0.12f, 0.06f}, F3{0.42f, 0.36f, 0.22f}, 14.0f, F3{1.0f, 1.0f, 0.0f}), StripeSign);
    e3("stripesAlbedo_params", stripesAlbedo(p, F3{0.7f, 0.7f, 0.1f}, F3{0.1f, 0.2f, 0.8f}, kStripeFreq, stripeDir()),
       StripeSign);
    e3("paletteAlbedo", paletteAlbedo(p), Trig);
    e3("paletteAlbedo_builtin",
       paletteAlbedo(p, F3{0.5f, 0.5f, 0.5f}, F3{0.5f, 0.5f, 0.5f}, F3{1.0f, 1.0f, 1.0f}, F3{0.0f, 0.33f, 0.67f},
                     F3{0.25f, 0.6f, 0.0f}, 0.35f),
       Trig);
    e3("paletteAlbedo_params",
       paletteAlbedo(p, F3{0.4f, 0.5f, 0.6f}, F3{0.3f, 0.2f, 0.4f}, F3{1.0f, 2.0f, 0.5f}, F3{0.1f, 0.2f, 0.3f},
                     F3{0.0f, 0.3f, 0.9f}, 0.8f),
       Trig);
    e3("solidAlbedo", solidAlbedo(p, F3{0.06f, 0.16f, 0.40f}), Exact);
}

}  // namespace vocab_cases
