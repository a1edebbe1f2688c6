#pragma once
// The library's scenes. A scene is any type with
//   template <class T> Dist<T> map(const Vec3<T>& p) const;          // distance, material id
//   template <class T> Vec3<T> albedoAt(const Vec3<T>& p, const T& id) const;
// and optionally, for the stages that need no material (normals, shadows, AO),
//   template <class T> T dist(const Vec3<T>& p) const;               // must equal map(p).d
// instantiated for T = ScalarLane (scalar_lane.hpp) by the scalar renderer and for xsimd batches by
// the packet renderer (see SDFMARCH_PACKET_SCENE in render.hpp).
#include "sdfmarch/camera.hpp"
#include "sdfmarch/materials.hpp"
#include "sdfmarch/sdf.hpp"

namespace sdfmarch {

// docs/renderer.md section 3.1: ground, blob (sphere smoothly welded to a rounded box), torus, capsule.
struct HeroScene {
    static constexpr const char* name = "hero";
    static Camera defaultCamera();  // out of line: no ISA-specific copy of it can exist
    // One fixed field (no state): bounds of it may be kept from frame to frame (sdf.hpp, fieldKeyOf).
    uint64_t fieldKey() const { return 1; }

    // The objects after the ground, in id order: exact distances (the blob a
    // smooth union of two, which keeps it 1-Lipschitz), so each is a part a
    // packet may skip where it is far (sdf.hpp).
    static constexpr int skippableParts = 3;
    template <class T>
    SDFMARCH_INLINE T blob(const Vec3<T>& p) const {
        return smin(sdSphere(p - Vec3<T>(Float3{0, 1, 0}), 1.0f),
                    sdRoundBox(p - Vec3<T>(Float3{1.15f, 0.65f, 0.55f}), Float3{0.55f, 0.55f, 0.55f}, 0.1f), 0.3f);
    }
    template <class T>
    SDFMARCH_INLINE T torus(const Vec3<T>& p) const {
        return sdTorusY(p - Vec3<T>(Float3{-2.1f, 0.3f, 0.9f}), 0.75f, 0.3f);
    }
    template <class T>
    SDFMARCH_INLINE T capsule(const Vec3<T>& p) const {
        return sdCapsule(p, Float3{2.2f, 0.35f, -1.6f}, Float3{1.4f, 1.6f, -2.3f}, 0.35f);
    }
    template <class T, class Gate>
    SDFMARCH_INLINE Dist<T> mapGated(const Vec3<T>& p, Gate& gate) const {
        Dist<T> r{sdPlaneY(p), T(0.0f)};
        r = opU(r, Dist<T>{gate(0, r.d, [&] { return blob(p); }), T(1.0f)});
        r = opU(r, Dist<T>{gate(1, r.d, [&] { return torus(p); }), T(2.0f)});
        r = opU(r, Dist<T>{gate(2, r.d, [&] { return capsule(p); }), T(3.0f)});
        return r;
    }
    // The distance alone (equal to map(p).d: the union's min without the ids).
    template <class T, class Gate>
    SDFMARCH_INLINE T distGated(const Vec3<T>& p, Gate& gate) const {
        T d = sdPlaneY(p);
        d = min(d, gate(0, d, [&] { return blob(p); }));
        d = min(d, gate(1, d, [&] { return torus(p); }));
        return min(d, gate(2, d, [&] { return capsule(p); }));
    }
    template <class T>
    SDFMARCH_INLINE Dist<T> map(const Vec3<T>& p) const {
        EveryPart every;
        return mapGated(p, every);
    }
    template <class T>
    SDFMARCH_INLINE T dist(const Vec3<T>& p) const {
        EveryPart every;
        return distGated(p, every);
    }

    template <class T>
    SDFMARCH_INLINE Vec3<T> albedoAt(const Vec3<T>& p, const T& id) const {
        Vec3<T> a = solidAlbedo(p, Float3{0.06f, 0.16f, 0.40f});
        blendWhere(a, id == T(0.0f), [&] { return checkerAlbedo(p); });
        blendWhere(a, id == T(1.0f), [&] { return paletteAlbedo(p); });
        blendWhere(a, id == T(2.0f), [&] { return stripesAlbedo(p); });
        return a;
    }
};

// Long grazing rays over a wide repeated field: an unbounded grid of spheres
// (domain repetition, 2 x 2 cells) standing on the checker plane, seen from
// low down so most rays skim the ground toward the horizon.
struct SphereGridScene {
    static constexpr const char* name = "grid";
    static Camera defaultCamera();
    // One fixed field (no state): bounds of it may be kept from frame to frame (sdf.hpp, fieldKeyOf).
    uint64_t fieldKey() const { return 1; }

    template <class T>
    SDFMARCH_INLINE T spheres(const Vec3<T>& p) const {
        return sdSphere(Vec3<T>(opRep(p.x, 2.0f), p.y - T(0.5f), opRep(p.z, 2.0f)), 0.45f);
    }
    template <class T>
    SDFMARCH_INLINE Dist<T> map(const Vec3<T>& p) const {
        return opU(Dist<T>{sdPlaneY(p), T(0.0f)}, Dist<T>{spheres(p), T(1.0f)});
    }
    template <class T>
    SDFMARCH_INLINE T dist(const Vec3<T>& p) const {
        return min(sdPlaneY(p), spheres(p));
    }

    template <class T>
    SDFMARCH_INLINE Vec3<T> albedoAt(const Vec3<T>& p, const T& id) const {
        Vec3<T> a = checkerAlbedo(p);
        blendWhere(a, id == T(1.0f), [&] { return paletteAlbedo(p); });
        return a;
    }
};

// Thin features and near misses: five thin nested torus rings stacked in a
// cone, threaded by thin capsule spokes, over the plane. Rays and shadow rays
// graze the rings, which drives primary and shadow step counts up.
struct RingsScene {
    static constexpr const char* name = "rings";
    static Camera defaultCamera();
    // One fixed field (no state): bounds of it may be kept from frame to frame (sdf.hpp, fieldKeyOf).
    uint64_t fieldKey() const { return 1; }

    template <class T>
    SDFMARCH_INLINE T rings(const Vec3<T>& p) const {
        T d = sdTorusY(p - Vec3<T>(Float3{0, 0.25f, 0}), 2.0f, 0.05f);
        for (int i = 1; i < 5; ++i) {
            float fi = float(i);
            d = min(d, sdTorusY(p - Vec3<T>(Float3{0, 0.25f + 0.4f * fi, 0}), 2.0f - 0.38f * fi, 0.05f));
        }
        return d;
    }
    template <class T>
    SDFMARCH_INLINE T spokes(const Vec3<T>& p) const {
        T d = sdCapsule(p, Float3{2.0f, 0.25f, 0}, Float3{0.48f, 1.85f, 0}, 0.03f);
        d = min(d, sdCapsule(p, Float3{-1.0f, 0.25f, 1.732f}, Float3{-0.24f, 1.85f, 0.416f}, 0.03f));
        return min(d, sdCapsule(p, Float3{-1.0f, 0.25f, -1.732f}, Float3{-0.24f, 1.85f, -0.416f}, 0.03f));
    }
    // The rings and the spokes, each a union of exact distances, are parts a
    // packet may skip (sdf.hpp). (The grid has none: its spheres are near
    // every ray that skims the ground, and the bookkeeping cost 3% there.)
    static constexpr int skippableParts = 2;
    template <class T, class Gate>
    SDFMARCH_INLINE Dist<T> mapGated(const Vec3<T>& p, Gate& gate) const {
        Dist<T> r{sdPlaneY(p), T(0.0f)};
        r = opU(r, Dist<T>{gate(0, r.d, [&] { return rings(p); }), T(2.0f)});
        r = opU(r, Dist<T>{gate(1, r.d, [&] { return spokes(p); }), T(3.0f)});
        return r;
    }
    template <class T, class Gate>
    SDFMARCH_INLINE T distGated(const Vec3<T>& p, Gate& gate) const {
        T d = sdPlaneY(p);
        d = min(d, gate(0, d, [&] { return rings(p); }));
        return min(d, gate(1, d, [&] { return spokes(p); }));
    }
    template <class T>
    SDFMARCH_INLINE Dist<T> map(const Vec3<T>& p) const {
        EveryPart every;
        return mapGated(p, every);
    }
    template <class T>
    SDFMARCH_INLINE T dist(const Vec3<T>& p) const {
        EveryPart every;
        return distGated(p, every);
    }

    template <class T>
    SDFMARCH_INLINE Vec3<T> albedoAt(const Vec3<T>& p, const T& id) const {
        Vec3<T> a = solidAlbedo(p, Float3{0.06f, 0.16f, 0.40f});
        blendWhere(a, id == T(0.0f), [&] { return checkerAlbedo(p); });
        blendWhere(a, id == T(2.0f), [&] { return stripesAlbedo(p); });
        return a;
    }
};

}  // namespace sdfmarch
