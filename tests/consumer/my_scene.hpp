#pragma once
// A scene the library has never seen: two spheres over the plane, each with its
// own material. Its packet kernels are compiled by sdfmarch_add_packet_scene.
// Include what the scene uses: render.hpp brings the SDF vocabulary (sdf.hpp) but not
// the materials, and the generated per-ISA units include nothing but this header.
#include <sdfmarch/materials.hpp>
#include <sdfmarch/render.hpp>

namespace consumer {

struct TwoSpheres {
    // Big sphere centred on the camera axis (the centre ray hits it at t = 5), a small one beside it.
    template <class T>
    sdfmarch::Dist<T> map(const sdfmarch::Vec3<T>& p) const {
        using namespace sdfmarch;
        Dist<T> r{sdPlaneY(p), T(0.0f)};
        r = opU(r, Dist<T>{sdSphere(p - Vec3<T>(Float3{0, 1, 0}), 1.0f), T(1.0f)});
        r = opU(r, Dist<T>{sdSphere(p - Vec3<T>(Float3{1.8f, 0.5f, 0.6f}), 0.5f), T(2.0f)});
        return r;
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
