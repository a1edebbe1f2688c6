// examples/snowman.hpp: a scene of your own. Any type with these two templates is a scene.
#pragma once
#include <sdfmarch/materials.hpp>
#include <sdfmarch/render.hpp>

namespace app {

struct Snowman {
    template <class T>
    sdfmarch::Dist<T> map(const sdfmarch::Vec3<T>& p) const {  // distance and material id
        using sdfmarch::Float3, sdfmarch::Vec3;
        const T body = sdfmarch::smin(sdfmarch::sdSphere(p - Vec3<T>(Float3{0, 0.7f, 0}), 0.7f),
                                      sdfmarch::sdSphere(p - Vec3<T>(Float3{0, 1.6f, 0}), 0.45f), 0.2f);
        return sdfmarch::opU(sdfmarch::Dist<T>{sdfmarch::sdPlaneY(p), T(0.0f)},  // ground, id 0
                             sdfmarch::Dist<T>{body, T(1.0f)});                    // snowman, id 1
    }
    template <class T>
    sdfmarch::Vec3<T> albedoAt(const sdfmarch::Vec3<T>& p, const T& id) const {
        sdfmarch::Vec3<T> a(sdfmarch::Float3{0.8f, 0.8f, 0.85f});
        sdfmarch::blendWhere(a, id == T(0.0f), [&] { return sdfmarch::checkerAlbedo(p); });
        return a;
    }
};

}  // namespace app

// Its packet (SIMD) kernels: CMake's sdfmarch_add_packet_scene compiles them once per ISA.
SDFMARCH_PACKET_SCENE(app::Snowman)
