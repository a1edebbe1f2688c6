#pragma once
// A scene the library has never seen: two spheres over the plane, each with its
// own material, and the small one mirrored in x by abs. Its packet kernels are
// compiled by sdfmarch_add_packet_scene.
// Include what the scene uses: render.hpp brings the SDF vocabulary (sdf.hpp) but not
// the materials, and the generated per-ISA units include nothing but this header.
// Written as a new user would, in its own namespace with no using-directive:
// abs(p.x) is unqualified, so for one lane it must find sdfmarch's abs (the
// scalar renderer calls scenes with ScalarLane), not C's int abs(int) that
// truncated the mirror and made the scalar oracle render another scene.
#include <sdfmarch/materials.hpp>
#include <sdfmarch/render.hpp>

namespace consumer {

struct TwoSpheres {
    // Big sphere centred on the camera axis (the centre ray hits it at t = 5), a small one beside it.
    // The spheres are exact distances, so they are parts the packet march may skip where they are
    // far (skippableParts, mapGated: sdfmarch/sdf.hpp); map is the union with every part.
    static constexpr int skippableParts = 2;
    // A fixed field (no state, no clock): the shadow exit may keep its bounds from frame to frame (sdf.hpp).
    uint64_t fieldKey() const { return 1; }
    template <class T, class Gate>
    sdfmarch::Dist<T> mapGated(const sdfmarch::Vec3<T>& p, Gate& gate) const {
        using sdfmarch::Dist;
        using sdfmarch::Float3;
        using sdfmarch::Vec3;
        Dist<T> r{sdPlaneY(p), T(0.0f)};
        r = opU(r, Dist<T>{gate(0, r.d, [&] { return sdSphere(p - Vec3<T>(Float3{0, 1, 0}), 1.0f); }), T(1.0f)});
        const Vec3<T> mirrored(abs(p.x), p.y, p.z);  // small spheres at x = +-1.8
        r = opU(r, Dist<T>{gate(1, r.d, [&] { return sdSphere(mirrored - Vec3<T>(Float3{1.8f, 0.5f, 0.6f}), 0.5f); }),
                           T(2.0f)});
        return r;
    }
    template <class T>
    sdfmarch::Dist<T> map(const sdfmarch::Vec3<T>& p) const {
        sdfmarch::EveryPart every;
        return mapGated(p, every);
    }

    template <class T>
    sdfmarch::Vec3<T> albedoAt(const sdfmarch::Vec3<T>& p, const T& id) const {
        using namespace sdfmarch;
        Vec3<T> a = solidAlbedo(p, Float3{0.45f, 0.08f, 0.05f});
        blendWhere(a, id == T(0.0f), [&] { return checkerAlbedo(p); });
        blendWhere(a, id == T(2.0f), [&] { return stripesAlbedo(p); });
        return a;
    }
};

}  // namespace consumer

SDFMARCH_PACKET_SCENE(consumer::TwoSpheres)
