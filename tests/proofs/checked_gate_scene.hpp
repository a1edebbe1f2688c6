#pragma once
// The hero with a check on the skipped-parts gate (packet_kernel.hpp,
// PartGate): every time the renderer's gate is asked about a part, the part
// is also evaluated here, and on every active lane the gate's lower bound
// (reach - far) must be at most the part's value, and a skipped part must be
// above the union so far. The counts are for tests/test_proofs.cpp. Its packet
// kernels are compiled per ISA (tests/proofs.cmake).
#include <atomic>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>

#include <sdfmarch/render.hpp>
#include <sdfmarch/scenes.hpp>

namespace gate_check {

// Packet lanes checked, lanes whose bound exceeded the part's value, lanes of
// a skip where the part was not above the union so far.
inline std::atomic<uint64_t> lanesChecked{0}, boundAbovePart{0}, skipNotAbove{0};

template <class G, class = void>
struct HasGateState : std::false_type {};
template <class G>
struct HasGateState<G, std::void_t<decltype(std::declval<G&>().far), decltype(std::declval<G&>().pb.reach[0])>>
    : std::true_type {};

template <class Gate>
struct CheckingGate {
    Gate& gate;
    template <class T, class Part>
    T operator()(int i, const T& soFar, Part&& part) {
        if constexpr (HasGateState<Gate>::value) {
            const T bound = gate.pb.reach[i] - gate.far;  // what the gate tests, before it sets reach anew
            const T v = gate(i, soFar, part);
            const T real = part();
            constexpr std::size_t W = T::size;
            alignas(64) float b[W], r[W], s[W], a[W];
            bound.store_aligned(b);
            real.store_aligned(r);
            soFar.store_aligned(s);
            select(gate.active, T(1.0f), T(0.0f)).store_aligned(a);
            uint64_t lanes = 0, above = 0, skip = 0;
            const bool skipped = all(v == T(std::numeric_limits<float>::infinity()));
            for (std::size_t l = 0; l < W; ++l) {
                if (a[l] == 0.0f) continue;
                ++lanes;
                if (b[l] > r[l]) ++above;
                if (skipped && !(r[l] > s[l])) ++skip;
            }
            lanesChecked += lanes;
            if (above) boundAbovePart += above;
            if (skip) skipNotAbove += skip;
            return v;
        } else {
            return gate(i, soFar, part);
        }
    }
};

struct CheckedHeroScene : sdfmarch::HeroScene {
    template <class T, class Gate>
    sdfmarch::Dist<T> mapGated(const sdfmarch::Vec3<T>& p, Gate& gate) const {
        CheckingGate<Gate> c{gate};
        return HeroScene::mapGated(p, c);
    }
    template <class T, class Gate>
    T distGated(const sdfmarch::Vec3<T>& p, Gate& gate) const {
        CheckingGate<Gate> c{gate};
        return HeroScene::distGated(p, c);
    }
    template <class T>
    sdfmarch::Dist<T> map(const sdfmarch::Vec3<T>& p) const {
        sdfmarch::EveryPart every;
        return mapGated(p, every);
    }
    template <class T>
    T dist(const sdfmarch::Vec3<T>& p) const {
        sdfmarch::EveryPart every;
        return distGated(p, every);
    }
};

}  // namespace gate_check

SDFMARCH_PACKET_SCENE(gate_check::CheckedHeroScene)
