#pragma once
// A one-sphere scene for tests/consumer/mistakes.
#include <sdfmarch/render.hpp>

namespace mistakes {
struct Ball {
    template <class T>
    sdfmarch::Dist<T> map(const sdfmarch::Vec3<T>& p) const {
        return {sdSphere(p, 1.0f), T(0.0f)};
    }
    template <class T>
    sdfmarch::Vec3<T> albedoAt(const sdfmarch::Vec3<T>&, const T&) const {
        return sdfmarch::Vec3<T>(sdfmarch::Float3{0.5f, 0.5f, 0.5f});
    }
};
}  // namespace mistakes

#ifndef BALL_WITHOUT_DECLARATION
SDFMARCH_PACKET_SCENE(mistakes::Ball)
#endif
