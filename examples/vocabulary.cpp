// A sheet of the SDF vocabulary (docs/sdf-vocabulary.md): the twelve primitives
// in a 4 x 3 grid, each with a modifier or material of the vocabulary, on the
// checker plane. Writes docs/vocabulary.png (or the path given).
//   row z = -3: sphere (onion, cut open), box, round box, box frame
//   row z =  0: torus, capped cylinder, capsule, capped cone (rotated by Euler angles)
//   row z = +3: octahedron, ellipsoid, plane (a tilted slab: intersection of two),
//               smooth union / subtraction of a box and spheres, mirrored
#include <sdfmarch/sdfmarch.hpp>

#include <cstdio>
#include <vector>

using namespace sdfmarch;

struct VocabularySheet {
    Mat3 coneTilt = transpose(rotationEulerXYZ(Float3{0, 0, 25}));
    Mat3 octaSpin = transpose(rotationAxisAngle(Float3{0, 1, 0}, 30));

    // The whole sheet at 0.75 of its size: a uniform scale of the vocabulary.
    template <class T>
    SDFMARCH_INLINE Dist<T> map(const Vec3<T>& p) const {
        Dist<T> r = sheet(opScalePoint(p, 0.75f));
        r.d = r.d * T(0.75f);
        return r;
    }

    template <class T>
    SDFMARCH_INLINE Dist<T> sheet(const Vec3<T>& p) const {
        using F3 = Float3;
        // row 1
        T shell = opOnion(sdSphere(opTranslate(p, F3{-4.5f, 0.8f, -3}), 0.75f), 0.06f);
        shell = opSubtraction(shell, sdPlane(opTranslate(p, F3{-4.5f, 0.8f, -3}), F3{-0.6f, -0.2f, -0.77f}, 0.0f));
        T box = sdBox(opTranslate(p, F3{-1.5f, 0.6f, -3}), F3{0.6f, 0.6f, 0.6f});
        T rbox = sdRoundBox(opTranslate(p, F3{1.5f, 0.6f, -3}), F3{0.7f, 0.6f, 0.5f}, 0.2f);
        T frame = sdBoxFrame(opTranslate(p, F3{4.5f, 0.7f, -3}), F3{0.7f, 0.7f, 0.7f}, 0.06f);
        // row 2
        T torus = sdTorusY(opTranslate(p, F3{-4.5f, 0.3f, 0}), 0.6f, 0.3f);
        T cyl = sdCappedCylinderY(opTranslate(p, F3{-1.5f, 0.7f, 0}), 0.7f, 0.5f);
        T caps = sdCapsule(p, F3{1.0f, 0.35f, 0.3f}, F3{2.0f, 1.2f, -0.3f}, 0.35f);
        T cone = sdCappedConeY(opTransform(p, coneTilt, F3{4.5f, 0.8f, 0}), 0.7f, 0.6f, 0.2f);
        // row 3
        T octa = sdOctahedron(opTransform(p, octaSpin, F3{-4.5f, 0.8f, 3}), 0.8f);
        T ell = sdEllipsoid(opTranslate(p, F3{-1.5f, 0.5f, 3}), F3{0.8f, 0.5f, 0.4f});
        const Vec3<T> q = opTranslate(p, F3{1.5f, 0.8f, 3});
        T slab = opIntersection(opIntersection(sdPlane(q, F3{0.8f, 0.0f, 0.6f}, -0.15f), -sdPlane(q, F3{0.8f, 0.0f, 0.6f}, 0.15f)),
                                sdSphere(q, 0.8f));
        const Vec3<T> m = opMirrorX(opTranslate(p, F3{4.5f, 0.6f, 3}));
        T blob = opSmoothSubtraction(smin(sdBox(m, F3{0.5f, 0.5f, 0.5f}), sdSphere(m - Vec3<T>(F3{0.55f, 0.3f, 0}), 0.3f), 0.2f),
                                     sdSphere(m - Vec3<T>(F3{0, 0.6f, 0}), 0.35f), 0.1f);
        Dist<T> r{sdPlaneY(p), T(0.0f)};
        r = opU(r, Dist<T>{opUnion(opUnion(shell, box), opUnion(rbox, frame)), T(1.0f)});
        r = opU(r, Dist<T>{opUnion(opUnion(torus, cyl), opUnion(caps, cone)), T(2.0f)});
        r = opU(r, Dist<T>{opUnion(opUnion(octa, ell), opUnion(slab, blob)), T(3.0f)});
        return r;
    }

    template <class T>
    SDFMARCH_INLINE Vec3<T> albedoAt(const Vec3<T>& p, const T& id) const {
        Vec3<T> a = checkerAlbedo(p, Float3{0.32f, 0.32f, 0.30f}, Float3{0.14f, 0.14f, 0.15f}, 1.0f);
        blendWhere(a, id == T(1.0f), [&] {
            return paletteAlbedo(p, Float3{0.5f, 0.5f, 0.5f}, Float3{0.5f, 0.5f, 0.5f}, Float3{1, 1, 1},
                                 Float3{0.0f, 0.33f, 0.67f}, Float3{0.15f, 0.3f, 0.0f}, 0.4f);
        });
        blendWhere(a, id == T(2.0f), [&] {
            return stripesAlbedo(p, Float3{0.45f, 0.15f, 0.06f}, Float3{0.42f, 0.36f, 0.22f}, 16.0f, Float3{0, 1, 0});
        });
        blendWhere(a, id == T(3.0f), [&] { return solidAlbedo(p, Float3{0.08f, 0.20f, 0.42f}); });
        return a;
    }
};

int main(int argc, char** argv) {
    const char* out = argc > 1 ? argv[1] : "docs/vocabulary.png";
    RenderSettings s;
    s.width = 640, s.height = 300;
    s.fogDensity = 0.0002f;
    std::vector<uint8_t> rgba(std::size_t(s.width) * std::size_t(s.height) * 4);
    RenderTarget target;
    target.rgba8 = rgba.data();
    const Camera cam = Camera::lookAt({0, 5.2f, 7.4f}, {0, 0.2f, 0.2f}, {0, 1, 0}, 45);
    RenderStats st = render(VocabularySheet{}, cam, s, target);
    std::printf("%s: %dx%d, %.1f primary steps per pixel\n", out, s.width, s.height, st.stepsPerPixel());
    writeImage(out, s.width, s.height, rgba.data());
    return 0;
}
