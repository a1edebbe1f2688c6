#pragma once
// A scene whose material ids are what a user scene may return: negative ids
// (one of them -1, the id the records give a miss), NaN, and ids outside the
// int32 range. Its packet kernels are compiled per ISA (tests/material_ids.cmake).
#include <cmath>
#include <limits>

#include <sdfmarch/materials.hpp>
#include <sdfmarch/render.hpp>

namespace odd_ids {

struct OddIdScene {
    bool nanIds = false;  // false: negative ids; true: NaN and out-of-range ids

    float groundId() const { return nanIds ? std::numeric_limits<float>::quiet_NaN() : -2.0f; }
    float bigId() const { return nanIds ? 3.0e12f : -1.0f; }
    float smallId() const { return nanIds ? -5.0e11f : -7.5f; }

    template <class T>
    sdfmarch::Dist<T> map(const sdfmarch::Vec3<T>& p) const {
        using namespace sdfmarch;
        Dist<T> r{sdPlaneY(p), T(groundId())};
        r = opU(r, Dist<T>{sdSphere(p - Vec3<T>(Float3{0, 1, 0}), 1.0f), T(bigId())});
        r = opU(r, Dist<T>{sdSphere(p - Vec3<T>(Float3{1.8f, 0.5f, 0.6f}), 0.5f), T(smallId())});
        return r;
    }

    // Each id its own look, so a hit taken for a miss (or the reverse) shows in the colour.
    template <class T>
    sdfmarch::Vec3<T> albedoAt(const sdfmarch::Vec3<T>& p, const T& id) const {
        using namespace sdfmarch;
        Vec3<T> a = solidAlbedo(p, Float3{0.2f, 0.7f, 0.2f});
        // NaN: !(id == id), not id != id: xsimd 8.1 on AVX compares != ordered (false for NaN), SSE unordered.
        blendWhere(a, !(id == id), [&] { return checkerAlbedo(p); });
        blendWhere(a, id == T(-2.0f), [&] { return checkerAlbedo(p); });
        blendWhere(a, id == T(-1.0f), [&] { return solidAlbedo(p, Float3{0.8f, 0.1f, 0.1f}); });
        blendWhere(a, id < T(-5.0f), [&] { return stripesAlbedo(p); });
        blendWhere(a, id > T(1.0e9f), [&] { return solidAlbedo(p, Float3{0.1f, 0.2f, 0.9f}); });
        return a;
    }
};

}  // namespace odd_ids

SDFMARCH_PACKET_SCENE(odd_ids::OddIdScene)
