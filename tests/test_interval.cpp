// Bounds of the field over boxes (interval.hpp, bounds.hpp): the Interval lane
// type's operations, and at many random points inside random boxes every
// distance the lanes compute (float, and the packets of every ISA the CPU runs)
// lies inside the box's bound, for every function of the SDF vocabulary and
// every built-in scene; plus the bound's tightness on tiny boxes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "sdfmarch/bounds.hpp"
#include "sdfmarch/types.hpp"
#include "sdfmarch/materials.hpp"
#include "sdfmarch/scenes.hpp"
#include "sdfmarch/scene_file.hpp"
#include "primitive_nodes.hpp"
#include "vocab_lanes.hpp"

namespace {
#include "vocab_cases.hpp"
}  // namespace

using namespace sdfmarch;

namespace {

Interval I(float a, float b) { return Interval(a, b); }

TEST(Interval, ArithmeticEnclosesEveryPointResult) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-5.0f, 5.0f);
    for (int n = 0; n < 2000; ++n) {
        float a0 = u(rng), a1 = u(rng), b0 = u(rng), b1 = u(rng);
        if (a1 < a0) std::swap(a0, a1);
        if (b1 < b0) std::swap(b0, b1);
        const Interval a(a0, a1), b(b0, b1);
        const Interval sum = a + b, dif = a - b, pro = a * b, quo = a / b, sq = a * a, rt = sqrt(abs(a));
        for (int k = 0; k < 20; ++k) {
            const float x = std::fmin(a1, a0 + (a1 - a0) * float(k) / 19.0f), y = std::fmax(b0, b1 - (b1 - b0) * float(k % 7) / 6.0f);
            ASSERT_TRUE(sum.contains(x + y));
            ASSERT_TRUE(dif.contains(x - y));
            ASSERT_TRUE(pro.contains(x * y));
            ASSERT_TRUE(quo.contains(x / y) || std::isinf(x / y)) << x << "/" << y;
            ASSERT_TRUE(sq.contains(x * x));
            ASSERT_TRUE(rt.contains(std::sqrt(std::fabs(x))));
            ASSERT_TRUE(sin(a).contains(std::sin(x))) << a0 << " " << a1 << " " << x;
            ASSERT_TRUE(cos(a).contains(std::cos(x)));
            ASSERT_TRUE(exp(a).contains(std::exp(x)));
            ASSERT_TRUE(floor(a).contains(std::floor(x)));
            ASSERT_TRUE(fma(x, y, 0.5f) >= (pro + Interval(0.5f)).lo && fma(x, y, 0.5f) <= (pro + Interval(0.5f)).hi);
        }
    }
}

TEST(Interval, OutwardRoundingAndExactOperations) {
    // 0.1 + 0.2 rounds; the bound holds the real sum and the float sum, and is one float wide on each side
    const Interval s = Interval(0.1f) + Interval(0.2f);
    EXPECT_TRUE(s.contains(0.1f + 0.2f));
    EXPECT_EQ(s.lo, std::nextafter(0.1f + 0.2f, -1.0f));
    EXPECT_EQ(s.hi, std::nextafter(0.1f + 0.2f, 1.0f));
    // exact operations are not widened
    EXPECT_EQ(abs(I(-3, 2)).lo, 0.0f);
    EXPECT_EQ(abs(I(-3, 2)).hi, 3.0f);
    EXPECT_EQ(abs(I(-3, -2)).lo, 2.0f);
    EXPECT_EQ(min(I(1, 4), I(2, 3)).lo, 1.0f);
    EXPECT_EQ(min(I(1, 4), I(2, 3)).hi, 3.0f);
    EXPECT_EQ(max(I(1, 4), I(2, 3)).lo, 2.0f);
    EXPECT_EQ(floor(I(-0.5f, 1.5f)).lo, -1.0f);
    EXPECT_EQ(floor(I(-0.5f, 1.5f)).hi, 1.0f);
    // x * x of one value is a square (never negative); of two values it is a product
    const Interval x(-1, 2);
    EXPECT_EQ((x * x).lo, 0.0f);
    EXPECT_LT((x * Interval(-1, 2)).lo, -1.9f);
    EXPECT_EQ(sqrt(I(-1, 4)).lo, 0.0f);
    // the divisor may be zero: the whole line
    EXPECT_TRUE(std::isinf((I(1, 2) / I(-1, 1)).lo));
    // sin/cos crests and troughs
    EXPECT_EQ(sin(I(1.0f, 2.0f)).hi, 1.0f);
    EXPECT_EQ(cos(I(3.0f, 3.3f)).lo, -1.0f);
    EXPECT_LT(sin(I(0.1f, 0.2f)).hi, 0.21f);
}

// Random interval ends for the bit-for-bit checks of sdf.hpp's SSE overloads:
// kind 0 plain values, 1 the special ones (signed zeros, infinities,
// denormals, the float range's ends), 2 values of any exponent.
struct RandomEnds {
    std::mt19937 rng;
    std::uniform_real_distribution<float> u{-3.0f, 3.0f}, e{-30.0f, 30.0f};
    explicit RandomEnds(unsigned seed) : rng(seed) {}
    float pick(int kind) {
        const float inf = std::numeric_limits<float>::infinity();
        const float specials[] = {0.0f, -0.0f, inf, -inf, 1e-40f, -1e-40f, 1e-38f, 3e38f, -3e38f, 1.0f, -1.0f};
        if (kind == 0) return u(rng);
        if (kind == 1) return specials[rng() % (sizeof specials / sizeof specials[0])];
        return std::ldexp(u(rng), int(e(rng)));
    }
    // A box's side (a point one time in four); never an empty or all-infinite one.
    Interval box(int kind) {
        float lo = pick(kind), hi = rng() % 4 == 0 ? lo : pick(kind);
        if (hi < lo) std::swap(lo, hi);
        if (lo == std::numeric_limits<float>::infinity()) lo = 3e38f;
        if (hi == -std::numeric_limits<float>::infinity()) hi = -3e38f;
        return Interval(lo, hi);
    }
};
bool sameBits(const Interval& a, const Interval& b) {
    return std::memcmp(&a.lo, &b.lo, 4) == 0 && std::memcmp(&a.hi, &b.hi, 4) == 0;
}

// opTransform on intervals has its own SSE code (sdf.hpp); its ends must be
// the generic template's, through Interval's operators, bit for bit: the
// shadow exit's bounds and the pruned tapes' decisions are made of them.
TEST(Interval, TransformOfABoxGivesTheOperatorsBitsExactly) {
    RandomEnds r(29);
    for (int n = 0; n < 200000; ++n) {
        const int kind = n % 3;
        Mat3 m;
        float* c[9] = {&m.r0.x, &m.r0.y, &m.r0.z, &m.r1.x, &m.r1.y, &m.r1.z, &m.r2.x, &m.r2.y, &m.r2.z};
        for (float* v : c) *v = (r.rng() % 4 == 0) ? 0.0f : r.pick(kind == 2 ? 0 : kind);
        if (n % 5 == 0) m = rotationEulerXYZ(Float3{r.u(r.rng) * 60, r.u(r.rng) * 60, r.u(r.rng) * 60});
        const Vec3<Interval> p{r.box(kind), r.box(kind), r.box(kind)};
        const Float3 t{r.pick(kind == 1 ? 0 : kind), r.pick(0), r.pick(kind == 1 ? 0 : kind)};
        const Vec3<Interval> fast = opTransform(p, m, t);
        const Vec3<Interval> ref = opTransform<Interval>(p, m, t);
        const Interval* f3[3] = {&fast.x, &fast.y, &fast.z};
        const Interval* r3[3] = {&ref.x, &ref.y, &ref.z};
        for (int a = 0; a < 3; ++a)
            ASSERT_TRUE(sameBits(*f3[a], *r3[a])) << "case " << n << " axis " << a << ": [" << f3[a]->lo << ", "
                                                   << f3[a]->hi << "] against [" << r3[a]->lo << ", " << r3[a]->hi << "]";
    }
}

// The same for dot and length on intervals (sdf.hpp's SSE overloads against the templates).
TEST(Interval, DotOfTwoBoxesGivesTheOperatorsBitsExactly) {
    RandomEnds r(31);
    for (int n = 0; n < 200000; ++n) {
        const int kind = n % 3;
        const Vec3<Interval> a{r.box(kind), r.box(kind), r.box(kind)}, b{r.box(kind), r.box(kind), r.box(kind)};
        const Interval fast = dot(a, b), ref = dot<Interval>(a, b);
        ASSERT_TRUE(sameBits(fast, ref)) << "case " << n << ": [" << fast.lo << ", " << fast.hi << "] against ["
                                         << ref.lo << ", " << ref.hi << "]";
        ASSERT_TRUE(sameBits(dot(a, a), dot<Interval>(a, a))) << "case " << n << " (a square)";
        ASSERT_TRUE(sameBits(length(a), sqrt(dot<Interval>(a, a)))) << "case " << n << " (a length)";
    }
}

TEST(Interval, ComparisonsAreTriStateAndSelectTakesTheHull) {
    EXPECT_TRUE(all(I(0, 1) < I(2, 3)));
    EXPECT_TRUE(none(I(2, 3) < I(0, 1)));
    const IntervalMask u = I(0, 2) < I(1, 3);
    EXPECT_TRUE(any(u));
    EXPECT_FALSE(all(u));
    EXPECT_FALSE(u.decided());
    EXPECT_TRUE(none(I(1, 1) < I(1, 1)));
    EXPECT_TRUE(all(I(1, 1) <= I(1, 1)));
    EXPECT_TRUE(all(I(1, 1) == I(1, 1)));
    EXPECT_TRUE(none(I(0, 1) == I(2, 3)));
    EXPECT_FALSE((I(0, 1) == I(1, 3)).decided());
    // logic
    EXPECT_TRUE(all(IntervalMask(true) && IntervalMask(true)));
    EXPECT_TRUE(none(IntervalMask(false) && u));
    EXPECT_TRUE(all(IntervalMask(true) || u));
    EXPECT_FALSE((u || IntervalMask(false)).decided());
    EXPECT_TRUE(all(!IntervalMask(false)));
    // select
    const Interval a(5, 6), b(-1, 0);
    EXPECT_EQ(select(IntervalMask(true), a, b).lo, 5.0f);
    EXPECT_EQ(select(IntervalMask(false), a, b).hi, 0.0f);
    const Interval h = select(u, a, b);
    EXPECT_EQ(h.lo, -1.0f);
    EXPECT_EQ(h.hi, 6.0f);
}

// A random box: centre in [-3, 3]^3 (y in [-0.5, 3]), half size from 1e-3 to about 1.5.
struct Box {
    Float3 lo, hi;
};
Box randomBox(std::mt19937& rng) {
    std::uniform_real_distribution<float> c(-3.0f, 3.0f), cy(-0.5f, 3.0f), e(-3.0f, 0.2f);
    const Float3 m{c(rng), cy(rng), c(rng)};
    const Float3 h{std::pow(10.0f, e(rng)), std::pow(10.0f, e(rng)), std::pow(10.0f, e(rng))};
    return {{m.x - h.x, m.y - h.y, m.z - h.z}, {m.x + h.x, m.y + h.y, m.z + h.z}};
}
// Points inside: the corners, then uniform ones.
std::vector<Float3> pointsIn(const Box& b, std::mt19937& rng, int n) {
    std::vector<Float3> pts;
    for (int k = 0; k < 8; ++k) pts.push_back({k & 1 ? b.hi.x : b.lo.x, k & 2 ? b.hi.y : b.lo.y, k & 4 ? b.hi.z : b.lo.z});
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    while (int(pts.size()) < n) {
        Float3 p{b.lo.x + (b.hi.x - b.lo.x) * u(rng), b.lo.y + (b.hi.y - b.lo.y) * u(rng), b.lo.z + (b.hi.z - b.lo.z) * u(rng)};
        p = {std::fmin(std::fmax(p.x, b.lo.x), b.hi.x), std::fmin(std::fmax(p.y, b.lo.y), b.hi.y),
             std::fmin(std::fmax(p.z, b.lo.z), b.hi.z)};
        pts.push_back(p);
    }
    return pts;
}

using EvalFn = void (*)(const Mat3&, const float*, const float*, const float*, std::size_t, float*);

TEST(Bounds, EveryVocabularyFunctionOnFloatAndEveryIsa) {
    const vocab_cases::Context cx{transpose(rotationEulerXYZ(Float3{30, -45, 60}))};
    std::vector<std::string> names;
    vocab_cases::forEachOutput(cx, Vec3<float>(0.1f, 0.2f, 0.3f),
                               [&](const char* name, int c, float, vocab_cases::Kind) { names.push_back(std::string(name) + "." + std::to_string(c)); });
    const std::size_t K = names.size();
    std::vector<std::pair<Isa, EvalFn>> isas;
    if (cpuHasIsa(Isa::SSE4)) isas.push_back({Isa::SSE4, vocab_lanes::evalSse4});
    if (cpuHasIsa(Isa::AVX2)) isas.push_back({Isa::AVX2, vocab_lanes::evalAvx2});
    if (cpuHasIsa(Isa::AVX512)) isas.push_back({Isa::AVX512, vocab_lanes::evalAvx512});
    std::mt19937 rng(2026);
    const int kBoxes = 400, kPoints = 48;  // kPoints: a multiple of 16
    std::size_t checked = 0;
    std::vector<int> undecided(K, 0);
    for (int bi = 0; bi < kBoxes; ++bi) {
        const Box b = randomBox(rng);
        std::vector<Interval> bound;
        vocab_cases::forEachOutput(cx, boxPoint(b.lo, b.hi), [&](const char*, int, const Interval& v, vocab_cases::Kind) { bound.push_back(v); });
        ASSERT_EQ(bound.size(), K);
        const std::vector<Float3> pts = pointsIn(b, rng, kPoints);
        std::vector<float> x, y, z;
        for (const Float3& p : pts) { x.push_back(p.x); y.push_back(p.y); z.push_back(p.z); }
        for (int i = 0; i < kPoints; ++i) {
            std::size_t k = 0;
            vocab_cases::forEachOutput(cx, Vec3<float>(x[i], y[i], z[i]), [&](const char*, int, float v, vocab_cases::Kind) {
                if (!std::isnan(v)) {
                    ASSERT_TRUE(bound[k].contains(v)) << names[k] << " float at (" << x[i] << "," << y[i] << "," << z[i]
                                                      << ") = " << v << " outside [" << bound[k].lo << ", " << bound[k].hi
                                                      << "] of box (" << b.lo.x << "," << b.lo.y << "," << b.lo.z << ")-(" << b.hi.x
                                                      << "," << b.hi.y << "," << b.hi.z << ")";
                    ++checked;
                }
                ++k;
            });
        }
        for (const auto& isa : isas) {
            std::vector<float> out(K * kPoints);
            isa.second(cx.inv, x.data(), y.data(), z.data(), std::size_t(kPoints), out.data());
            for (std::size_t k = 0; k < K; ++k)
                for (int i = 0; i < kPoints; ++i) {
                    const float v = out[k * kPoints + i];
                    if (std::isnan(v)) continue;
                    ASSERT_TRUE(bound[k].contains(v)) << names[k] << " " << isaName(isa.first) << " at (" << x[i] << "," << y[i]
                                                      << "," << z[i] << ") = " << v << " outside [" << bound[k].lo << ", "
                                                      << bound[k].hi << "]";
                    ++checked;
                }
        }
    }
    std::cout << "[ figures  ] " << K << " outputs, " << kBoxes << " boxes, " << checked << " values inside their bound ("
              << isas.size() << " ISAs)\n";
}

// map(p).d at one point (the scalar renderer's float).
template <class Scene>
float sceneMapDistance(const Scene& scene, const Vec3<float>& p) {
    return scene.map(p).d;
}

template <class Scene>
void checkScene(const Scene& scene, uint32_t seed) {
    std::mt19937 rng(seed);
    int proven = 0;
    for (int bi = 0; bi < 600; ++bi) {
        const Box b = randomBox(rng);
        const Interval bd = fieldBounds(scene, b.lo, b.hi);
        const Interval bm = scene.map(boxPoint(b.lo, b.hi)).d;
        ASSERT_LE(bd.lo, bd.hi);
        for (const Float3& p : pointsIn(b, rng, 40)) {
            const Vec3<float> q(p.x, p.y, p.z);
            const float d = fieldDistance(scene, q), m = sceneMapDistance(scene, q);
            ASSERT_TRUE(bd.contains(d)) << Scene::name << " dist at (" << p.x << "," << p.y << "," << p.z << ") = " << d
                                        << " outside [" << bd.lo << ", " << bd.hi << "]";
            ASSERT_TRUE(bm.contains(m)) << Scene::name << " map at (" << p.x << "," << p.y << "," << p.z << ")";
        }
        if (bd.lo > 0.0f) ++proven;
    }
    EXPECT_GT(proven, 100) << Scene::name << ": boxes the bound proves empty of surface";
    // tightness: on a box 2e-4 wide the bound is within a few thousandths of the point value
    for (int k = 0; k < 200; ++k) {
        const Box b0 = randomBox(rng);
        const Float3 c{(b0.lo.x + b0.hi.x) / 2, (b0.lo.y + b0.hi.y) / 2, (b0.lo.z + b0.hi.z) / 2};
        const float r = 1e-4f;
        const Interval bd = fieldBounds(scene, Float3{c.x - r, c.y - r, c.z - r}, Float3{c.x + r, c.y + r, c.z + r});
        const float d = fieldDistance(scene, Vec3<float>(c.x, c.y, c.z));
        ASSERT_TRUE(bd.contains(d));
        ASSERT_LT(bd.width(), 5e-3f) << Scene::name << " at (" << c.x << "," << c.y << "," << c.z << "): [" << bd.lo << ", " << bd.hi
                                      << "], point " << d;
        // a point is its own bound, to a float or two
        const Interval pt = fieldBounds(scene, c, c);
        ASSERT_TRUE(pt.contains(d));
        ASSERT_LE(pt.width(), 1e-5f + 1e-5f * std::fabs(d));
    }
}

}  // namespace

TEST(Bounds, HeroScene) { checkScene(HeroScene{}, 1); }
TEST(Bounds, GridScene) { checkScene(SphereGridScene{}, 2); }
TEST(Bounds, RingsScene) { checkScene(RingsScene{}, 3); }

TEST(Bounds, SkyAboveTheHeroIsProvenEmpty) {
    const Interval b = fieldBounds(HeroScene{}, Float3{-1, 4, -1}, Float3{1, 6, 1});
    EXPECT_GT(b.lo, 1.8f);  // the objects end below y = 2 (the blob's smooth union: k/4 = 0.075 lower)
    EXPECT_LT(b.hi, 6.5f);
    const Interval g = fieldBounds(HeroScene{}, Float3{-1, -0.1f, -1}, Float3{1, 0.1f, 1});
    EXPECT_LT(g.lo, 0.0f);  // the box crosses the ground
}

// Far from a small primitive, a box's bound stays close to the nearest
// distance in it where the formula compares or divides a value with itself:
// the octahedron's branches (the hull of permuted components bounded its edge
// distance by 0 everywhere) and the ellipsoid's quotient k0 (k0 - 1) / k1
// (under a third of the distance). Boxes 0.5 to 2 wide at distances 2 to 12,
// in every direction, against the least of 512 points' values; and every
// point's value inside the bound.
TEST(Bounds, FarBoxesStayCloseForTheOctahedronAndTheEllipsoid) {
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), dist(2.0f, 12.0f), size(0.25f, 1.0f), unit(0.0f, 1.0f);
    const Float3 radii{0.35f, 0.2f, 0.3f};
    float worstOcta = 1e9f, worstEllipsoid = 1e9f;
    for (int k = 0; k < 300; ++k) {
        Float3 dir{u(rng), u(rng), u(rng)};
        const float n = std::sqrt(dir.x * dir.x + dir.y * dir.y + dir.z * dir.z);
        if (n < 0.1f) continue;
        const float D = dist(rng), h = size(rng);
        const Float3 c{dir.x / n * D, dir.y / n * D, dir.z / n * D};
        const Vec3<Interval> box(Interval(c.x - h, c.x + h), Interval(c.y - h, c.y + h), Interval(c.z - h, c.z + h));
        const Interval bo = sdOctahedron(box, 0.4f), be = sdEllipsoid(box, radii);
        float mo = 1e9f, me = 1e9f;
        for (int i = 0; i < 512; ++i) {
            const Vec3<float> q(c.x - h + 2 * h * unit(rng), c.y - h + 2 * h * unit(rng), c.z - h + 2 * h * unit(rng));
            const float vo = sdOctahedron(q, 0.4f), ve = sdEllipsoid(q, radii);
            ASSERT_TRUE(bo.contains(vo)) << "octahedron " << vo << " outside [" << bo.lo << ", " << bo.hi << "]";
            ASSERT_TRUE(be.contains(ve)) << "ellipsoid " << ve << " outside [" << be.lo << ", " << be.hi << "]";
            mo = std::fmin(mo, vo), me = std::fmin(me, ve);
        }
        worstOcta = std::fmin(worstOcta, bo.lo / mo);
        worstEllipsoid = std::fmin(worstEllipsoid, be.lo / me);
    }
    std::cout << "[ figures  ] far boxes: lower bound / least sampled value at worst: octahedron " << worstOcta
              << ", ellipsoid " << worstEllipsoid << "\n";
    EXPECT_GT(worstOcta, 0.4f);
    EXPECT_GT(worstEllipsoid, 0.4f);
}

// A scene file's rotated primitives: the interval map of a box through a
// rotation is the hull of the turned box, whose nearest point may lie far
// nearer the primitive than any point of the box; the tape raises such a
// bound to the distance from the box to a ball holding the primitive. Every
// rotated (and scaled) primitive kind, boxes 0.1 to 2 wide from inside the
// ball out to 6 units away: every backend's value at 24 points inside the
// bound, and boxes 2 wide 3.5 to 6 units away (clear of the primitive) bounded below by at least a
// third of the least sampled value.
TEST(Bounds, RotatedPrimitivesOfSceneFiles) {
    std::vector<Isa> isas{Isa::Scalar};
    for (Isa i : {Isa::SSE4, Isa::AVX2, Isa::AVX512})
        if (cpuHasIsa(i)) isas.push_back(i);
    std::mt19937 rng(23);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), unit(0.0f, 1.0f);
    float worst = 1e9f;
    for (const char* prim : test_scenes::kPrimitiveNodes)
        for (const char* scale : {"1", "1.7"}) {
            const std::string text = std::string(R"({"sdfmarch": 1, "name": "turned", "scene": {"type": "translate", "offset": [0.4, 0.9, -0.3], "child": {"type": "rotate", "euler": [31, 47, -12], "child": {"type": "scale", "factor": )") +
                                     scale + R"(, "child": )" + prim + "}}}}";
            const LoadedScene scene = LoadedScene::fromString(text, "turned");
            for (int bi = 0; bi < 120; ++bi) {
                const bool far = bi % 2 == 0;
                Float3 dir{u(rng), u(rng), u(rng)};
                const float n = std::sqrt(dir.x * dir.x + dir.y * dir.y + dir.z * dir.z) + 1e-6f;
                const float D = far ? 3.5f + 2.5f * unit(rng) : 1.5f * unit(rng), h = far ? 1.0f : 0.05f + 0.45f * unit(rng);
                const Float3 c{0.4f + dir.x / n * D, 0.9f + dir.y / n * D, -0.3f + dir.z / n * D};
                const FieldRange r = fieldBounds(scene, {c.x - h, c.y - h, c.z - h}, {c.x + h, c.y + h, c.z + h});
                std::vector<float> x, y, z;
                for (int k = 0; k < 24; ++k)
                    x.push_back(c.x - h + 2 * h * unit(rng)), y.push_back(c.y - h + 2 * h * unit(rng)),
                        z.push_back(c.z - h + 2 * h * unit(rng));
                std::vector<float> d(x.size()), id(x.size()), dist(x.size());
                float least = 1e9f;
                for (Isa isa : isas) {
                    sampleField(scene, isa, x.data(), y.data(), z.data(), x.size(), d.data(), id.data(), dist.data());
                    for (std::size_t k = 0; k < x.size(); ++k) {
                        ASSERT_TRUE(d[k] >= r.lower && d[k] <= r.upper && dist[k] >= r.lower && dist[k] <= r.upper)
                            << prim << " scale " << scale << " " << isaName(isa) << " at (" << x[k] << "," << y[k] << ","
                            << z[k] << ") = " << d[k] << " outside [" << r.lower << ", " << r.upper << "]";
                        least = std::fmin(least, d[k]);
                    }
                }
                if (far) worst = std::fmin(worst, r.lower / least);
            }
        }
    std::cout << "[ figures  ] rotated primitives, far boxes: lower bound / least sampled value at worst " << worst << "\n";
    EXPECT_GT(worst, 0.33f);
}

// Scene files: the tape run on intervals (fieldBounds(LoadedScene, ...)) bounds
// what every backend computes, the tree walk of the scalar oracle and the
// packets' tapes (map and distance-only), for each scene of scenes/.
TEST(Bounds, SceneFilesOnEveryBackend) {
    const std::string dir = std::string(SDFMARCH_SOURCE_DIR) + "/scenes/";
    std::vector<Isa> isas{Isa::Scalar};
    for (Isa i : {Isa::SSE4, Isa::AVX2, Isa::AVX512})
        if (cpuHasIsa(i)) isas.push_back(i);
    std::size_t checked = 0;
    for (const char* file : {"hero.json", "grid.json", "rings.json", "snowman.json", "field.json"}) {
        const LoadedScene scene = LoadedScene::fromFile(dir + file);
        std::mt19937 rng(7);
        int proven = 0;
        for (int bi = 0; bi < 200; ++bi) {
            const Box b = randomBox(rng);
            const FieldRange r = fieldBounds(scene, b.lo, b.hi);
            ASSERT_LE(r.lower, r.upper);
            const std::vector<Float3> pts = pointsIn(b, rng, 24);
            std::vector<float> x, y, z;
            for (const Float3& p : pts) x.push_back(p.x), y.push_back(p.y), z.push_back(p.z);
            std::vector<float> d(pts.size()), id(pts.size()), dist(pts.size());
            for (Isa isa : isas) {
                sampleField(scene, isa, x.data(), y.data(), z.data(), pts.size(), d.data(), id.data(), dist.data());
                for (std::size_t k = 0; k < pts.size(); ++k) {
                    ASSERT_TRUE(d[k] >= r.lower && d[k] <= r.upper)
                        << file << " " << isaName(isa) << " map at (" << x[k] << "," << y[k] << "," << z[k] << ") = " << d[k]
                        << " outside [" << r.lower << ", " << r.upper << "]";
                    ASSERT_TRUE(dist[k] >= r.lower && dist[k] <= r.upper) << file << " " << isaName(isa) << " dist";
                    checked += 2;
                }
            }
            proven += r.lower > 0.0f;
        }
        EXPECT_GT(proven, 10) << file << ": boxes the bound proves empty of surface";
        // a point is its own bound, to a float or two
        const FieldRange pt = fieldBounds(scene, {0.3f, 0.7f, -0.2f}, {0.3f, 0.7f, -0.2f});
        float px = 0.3f, py = 0.7f, pz = -0.2f, pd, pid, pdist;
        sampleField(scene, Isa::Scalar, &px, &py, &pz, 1, &pd, &pid, &pdist);
        EXPECT_LE(pt.upper - pt.lower, 1e-5f + 1e-5f * std::fabs(pd)) << file;
    }
    EXPECT_THROW(fieldBounds(LoadedScene::fromFile(dir + "hero.json"), {1, 0, 0}, {0, 1, 1}), std::invalid_argument);
    std::cout << "[ figures  ] scene files: " << checked << " values inside their bound (" << isas.size() << " backends)\n";
}
