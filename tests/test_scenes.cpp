// Scenes' distance-only path: dist(p) must equal map(p).d, or normals,
// shadows and AO (which use dist) would disagree with the march (which uses map).
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "sdfmarch/builtin.hpp"

using namespace sdfmarch;

namespace {

struct MapOnly {  // a scene without dist: fieldDistance falls back to map(p).d
    template <class T>
    Dist<T> map(const Vec3<T>& p) const {
        return {sdSphere(p, 1.0f), T(0.0f)};
    }
};

static_assert(HasDist<HeroScene, float>::value, "the hero scene has a distance-only path");
static_assert(HasDist<SphereGridScene, float>::value, "the grid scene has a distance-only path");
static_assert(HasDist<RingsScene, float>::value, "the rings scene has a distance-only path");
static_assert(!HasDist<MapOnly, float>::value, "a scene without dist is detected as such");

template <class Scene>
void expectDistEqualsMap(const Scene& scene, const char* name) {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<float> u(-6.0f, 6.0f), up(-0.5f, 4.0f);
    int checked = 0, inside = 0;
    for (int i = 0; i < 20000; ++i) {
        const Vec3<float> p(u(rng), up(rng), u(rng));
        const float viaMap = scene.map(p).d, viaDist = fieldDistance(scene, p);
        ASSERT_EQ(viaMap, viaDist) << name << " at (" << p.x << "," << p.y << "," << p.z << ")";
        inside += viaMap < 0.0f;
        ++checked;
    }
    EXPECT_EQ(checked, 20000);
    EXPECT_GT(inside, 100) << name << ": the points should reach inside objects too";
}

}  // namespace

TEST(SceneDist, EqualsMapDistanceHero) { expectDistEqualsMap(HeroScene{}, "hero"); }
TEST(SceneDist, EqualsMapDistanceGrid) { expectDistEqualsMap(SphereGridScene{}, "grid"); }
TEST(SceneDist, EqualsMapDistanceRings) { expectDistEqualsMap(RingsScene{}, "rings"); }

TEST(SceneDist, FallsBackToMap) {
    const MapOnly s;
    EXPECT_FLOAT_EQ(fieldDistance(s, Vec3<float>(3.0f, 0.0f, 0.0f)), 2.0f);
    EXPECT_FLOAT_EQ(fieldDistance(s, Vec3<float>(0.0f, 0.5f, 0.0f)), -0.5f);
}

// The one list of built-in scenes (SDFMARCH_BUILTIN_SCENES) drives the ids,
// builtinScenes() and withBuiltinScene(): each id reaches its own type, in order.
TEST(BuiltinScenes, OneListDrivesIdsInfoAndDispatch) {
    const std::vector<SceneInfo>& list = builtinScenes();
    ASSERT_EQ(list.size(), 3u);
    const char* names[] = {"hero", "grid", "rings"};
    for (std::size_t i = 0; i < list.size(); ++i) {
        SCOPED_TRACE(names[i]);
        EXPECT_EQ(int(list[i].id), int(i));
        EXPECT_STREQ(list[i].name, names[i]);
        EXPECT_STREQ(withBuiltinScene(list[i].id, [](const auto& s) { return std::decay_t<decltype(s)>::name; }), names[i]);
        SceneId parsed;
        ASSERT_TRUE(parseScene(names[i], parsed));
        EXPECT_EQ(parsed, list[i].id);
        const Camera a = defaultCamera(list[i].id);
        const Camera b = withBuiltinScene(list[i].id, [](const auto& s) { return std::decay_t<decltype(s)>::defaultCamera(); });
        EXPECT_EQ(a.ro.x, b.ro.x);
        EXPECT_EQ(a.ro.y, b.ro.y);
        EXPECT_EQ(a.ro.z, b.ro.z);
    }
    EXPECT_THROW(withBuiltinScene(SceneId(3), [](const auto&) { return 0; }), std::invalid_argument);
}
