// The hero image (320x180, scalar oracle, default settings) held to figures
// worked out without the renderer: every pixel's ray is rebuilt here from the
// camera formulas (double precision), and classified with analytic spheres:
//
//  - outer spheres contain each object, grown by kMargin = 0.05 (a march may stop
//    where the field is below surfEps*t <= 0.02, and float rays differ from these
//    by ~1e-6 rad): a ray that enters none cannot hit that object;
//  - inner spheres lie inside each object: a ray that enters one (above y = 0.05,
//    clear of the ground contact) before entering any other object's outer sphere
//    must hit that object, no later than the inner entry.
//
// Object geometry (docs/renderer.md section 3.1):
//  blob    = smin(sphere (0,1,0) r 1, round box (1.15,0.65,0.55) half 0.55 r 0.1, k 0.3):
//            within k/4 = 0.075 of the union; contains the unit sphere and the box's
//            inscribed sphere (r 0.55); bounded by r 1.075 and by the box's circumscribed
//            sphere (0.55*sqrt(3) + 0.075) intersected with the box grown by 0.075.
//  torus   = (-2.1,0.3,0.9), R 0.75, r 0.3: 72 spheres centred on its core circle
//            (spacing d = 0.0654) bound it with r 0.3 + d/2, and contain it with r 0.28.
//  capsule = (2.2,0.35,-1.6)-(1.4,1.6,-2.3), r 0.35: 17 spheres along the segment
//            (spacing d = 0.1026) bound it with r 0.35 + d/2, and contain it with r 0.33.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>
#include <limits>
#include <vector>

#include "foundation_support.hpp"
#include "sdfmarch/builtin.hpp"

using namespace sdfmarch;
using fdn::D3;

namespace {
constexpr int W = 320, H = 180;
constexpr double kMargin = 0.05;

struct Sphere {
    D3 c;
    double r;
};
struct Object {
    int id;
    std::vector<Sphere> outer, inner;
};

std::vector<Object> heroObjects() {
    std::vector<Object> objs(3);
    objs[0].id = 1;
    objs[0].outer = {{{0, 1, 0}, 1.075 + kMargin}, {{1.15, 0.65, 0.55}, 0.55 * std::sqrt(3.0) + 0.075 + kMargin}};
    objs[0].inner = {{{0, 1, 0}, 0.98}, {{1.15, 0.65, 0.55}, 0.53}};
    objs[1].id = 2;
    const D3 tc{-2.1, 0.3, 0.9};
    const double dt = 2 * 0.75 * std::sin(fdn::kPi / 72);  // chord between neighbouring centres
    for (int i = 0; i < 72; ++i) {
        const double a = 2 * fdn::kPi * i / 72;
        const D3 c = tc + D3{0.75 * std::cos(a), 0, 0.75 * std::sin(a)};
        objs[1].outer.push_back({c, 0.3 + dt / 2 + kMargin});
        objs[1].inner.push_back({c, 0.28});
    }
    objs[2].id = 3;
    const D3 a{2.2, 0.35, -1.6}, b{1.4, 1.6, -2.3};
    const double dc = fdn::len(b - a) / 16;
    for (int i = 0; i <= 16; ++i) {
        objs[2].outer.push_back({a + (b - a) * (i / 16.0), 0.35 + dc / 2 + kMargin});
        objs[2].inner.push_back({a + (b - a) * (i / 16.0), 0.33});
    }
    return objs;
}

// Earliest entry (t > 0) of the ray into any of the spheres; +inf when none.
double firstEntry(const std::vector<Sphere>& spheres, D3 ro, D3 rd) {
    double best = std::numeric_limits<double>::infinity();
    for (const Sphere& s : spheres) {
        const double t = fdn::sphereEntry(ro, rd, s.c, s.r);
        if (t >= 0 && t < best) best = t;
    }
    return best;
}

// Entry of the ray into the axis-aligned box c +- h (slab method); +inf when none.
double boxEntry(D3 ro, D3 rd, D3 c, D3 h) {
    double t0 = 0, t1 = std::numeric_limits<double>::infinity();
    const double o[3] = {ro.x - c.x, ro.y - c.y, ro.z - c.z}, d[3] = {rd.x, rd.y, rd.z}, e[3] = {h.x, h.y, h.z};
    for (int k = 0; k < 3; ++k) {
        if (std::fabs(d[k]) < 1e-300) {
            if (std::fabs(o[k]) > e[k]) return std::numeric_limits<double>::infinity();
            continue;
        }
        double a = (-e[k] - o[k]) / d[k], b = (e[k] - o[k]) / d[k];
        if (a > b) std::swap(a, b);
        t0 = std::fmax(t0, a);
        t1 = std::fmin(t1, b);
        if (t0 > t1) return std::numeric_limits<double>::infinity();
    }
    return t0;
}

// Earliest possible hit of object k: its outer spheres; for the blob's box part
// also the sharp box grown by 0.075 + kMargin (both bound it, so the ray cannot
// reach it before entering both).
double outerEntry(const std::vector<Object>& objs, int k, D3 ro, D3 rd) {
    if (k != 0) return firstEntry(objs[std::size_t(k)].outer, ro, rd);
    const Sphere& s = objs[0].outer[0];
    const Sphere& bs = objs[0].outer[1];
    double ts = fdn::sphereEntry(ro, rd, s.c, s.r);
    ts = ts < 0 ? std::numeric_limits<double>::infinity() : ts;
    double tb = fdn::sphereEntry(ro, rd, bs.c, bs.r);
    tb = tb < 0 ? std::numeric_limits<double>::infinity() : tb;
    const double g = 0.55 + 0.075 + kMargin;
    tb = std::fmax(tb, boxEntry(ro, rd, bs.c, D3{g, g, g}));
    return std::fmin(ts, tb);
}

// True when from o toward lig every point o + t*lig, t in [tlo, thi], keeps a
// clearance of at least t/8 from the sphere (so k*h/t >= 1 with k = 8):
// |w + t*l|^2 - (r + t/8)^2 = (63/64)t^2 + (2 w.l - r/4)t + |w|^2 - r^2 >= 0.
bool softShadowClear(D3 o, D3 lig, const Sphere& s, double tlo, double thi) {
    const D3 w = o - s.c;
    const double A = 63.0 / 64, B = 2 * fdn::dot(w, lig) - s.r / 4, C = fdn::dot(w, w) - s.r * s.r;
    double t = -B / (2 * A);
    t = std::fmin(std::fmax(t, tlo), thi);
    return A * t * t + B * t + C > 0 && A * tlo * tlo + B * tlo + C > 0 && A * thi * thi + B * thi + C > 0;
}

D3 checker(D3 p) {
    const double c = std::floor(p.x) + std::floor(p.z);
    const double parity = c - 2 * std::floor(c / 2);
    return parity == 0 ? D3{0.30, 0.30, 0.30} : D3{0.12, 0.12, 0.12};
}

// The contract's lit hit colour with every stage on (docs/renderer.md section 8.2), in double.
D3 beautyHit(D3 alb, D3 n, D3 rd, double t, double sha, double ao) {
    const D3 lig = fdn::norm(D3{0.55, 0.70, -0.45}), sun{1.30, 1.00, 0.70}, sky{0.40, 0.60, 1.15};
    const double dif = fdn::clamp01(fdn::dot(n, lig));
    D3 lin = sun * (2.2 * dif * sha) + sky * (0.6 * (0.5 + 0.5 * n.y) * ao);
    D3 col = fdn::mul(alb, lin);
    const D3 hal = fdn::norm(lig - rd);
    col = col + sun * (0.6 * std::pow(fdn::clamp01(fdn::dot(n, hal)), 32) * dif * sha);
    col = fdn::mixv(col, D3{0.70, 0.70, 0.90}, 1 - std::exp(-0.0005 * t * t * t));
    return fdn::gammaV(col, 2.2);
}
D3 skyColour(D3 rd) { return fdn::gammaV(D3{0.7, 0.7, 0.9} - D3{1, 1, 1} * (0.3 * std::fmax(rd.y, 0.0)), 2.2); }

struct Figures {
    int pixels = W * H;
    int sky = 0, horizonMiss = 0, ground = 0, openGround = 0, undecided = 0;
    int definite[4] = {0, 0, 0, 0};  // by id; [0] unused
    int possible[4] = {0, 0, 0, 0};  // rays that enter the object's outer spheres before the ground
    int renderedId[5] = {0, 0, 0, 0, 0};  // -1..3 -> 0..4
    double skyMeanGot[3] = {0, 0, 0}, skyMeanWant[3] = {0, 0, 0};
    double worstSky = 0, worstGround = 0, worstGroundT = 0;
};
}  // namespace

class HeroImage : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        RenderSettings s;
        s.width = W;
        s.height = H;
        fb = new Framebuffer(W, H, true);
        RenderOptions opt;
        opt.isaAuto = false;
        opt.isa = Isa::Scalar;
        renderBuiltin(SceneId::Hero, Camera::heroDefault(), s, fb->target(), opt);
    }
    static void TearDownTestSuite() {
        delete fb;
        fb = nullptr;
    }
    static Framebuffer* fb;
};
Framebuffer* HeroImage::fb = nullptr;

TEST_F(HeroImage, PixelsAgreeWithAnalyticClassification) {
    const Framebuffer& f = *fb;
    const D3 ta{0, 0.8, 0};
    const D3 ro = fdn::orbitPosition(ta, 7, 35, 18);
    const fdn::RefBasis b = fdn::refBasis(ro, ta, {0, 1, 0}, 45);
    const D3 lig = fdn::norm(D3{0.55, 0.70, -0.45});
    const std::vector<Object> objs = heroObjects();
    Figures fig;
    int mismatchesShown = 0;
    auto report = [&](int x, int y, const char* what) {
        if (mismatchesShown++ < 10) ADD_FAILURE() << "pixel (" << x << "," << y << "): " << what;
    };

    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const std::size_t i = std::size_t(y) * W + std::size_t(x);
            const D3 rd = fdn::refRay(b, x, y, 0.5, 0.5, W, H);
            const int id = f.id[i];
            const float t = f.t[i];
            fig.renderedId[id + 1]++;
            const double tPlane = rd.y < 0 ? -ro.y / rd.y : std::numeric_limits<double>::infinity();
            const double tEnd = std::fmin(tPlane, 40.0);  // beyond either nothing can be hit
            double outer[3], inner[3];
            for (int k = 0; k < 3; ++k) {
                outer[k] = outerEntry(objs, k, ro, rd);
                inner[k] = firstEntry(objs[std::size_t(k)].inner, ro, rd);
                if (outer[k] < tEnd) fig.possible[k + 1]++;
            }
            const bool noObject = outer[0] >= tEnd && outer[1] >= tEnd && outer[2] >= tEnd;

            // 1. rays that can hit nothing: up into the sky, or onto the ground past 41
            if (noObject && (rd.y > 0 || tPlane > 41)) {
                (rd.y > 0 ? fig.sky : fig.horizonMiss)++;
                if (id != -1 || !std::isinf(t)) report(x, y, "expected a miss");
                const D3 want = skyColour(rd);
                const double got[3] = {f.rgb[i * 3], f.rgb[i * 3 + 1], f.rgb[i * 3 + 2]}, w[3] = {want.x, want.y, want.z};
                for (int k = 0; k < 3; ++k) {
                    fig.worstSky = std::fmax(fig.worstSky, std::fabs(got[k] - w[k]));
                    fig.skyMeanGot[k] += got[k];
                    fig.skyMeanWant[k] += w[k];
                }
                continue;
            }
            // 2. rays that reach the ground (well before tmax) clear of every object
            if (noObject && tPlane < 38) {
                ++fig.ground;
                // stopped once y < surfEps*t: short of the plane by at most surfEps*t/|rd.y|
                const double slack = 0.0005 * tPlane / -rd.y;
                fig.worstGroundT = std::fmax(fig.worstGroundT, std::fabs(t - tPlane) / slack);
                if (id != 0 || !(t <= tPlane + 1e-4 && t >= tPlane - slack - 1e-4)) {
                    report(x, y, "expected a ground hit at t = -ro.y/rd.y");
                    continue;
                }
                // Open ground: no object within 0.15 of the hit (normal, AO samples
                // reach 0.13) and the shadow ray keeps k*h/t >= 1 from every object:
                // shadow = ao = 1 and the colour is the contract formula.
                const D3 p = ro + rd * double(t);
                const D3 o = p + D3{0, 0.02, 0};
                bool open = true;
                for (const Object& ob : objs)
                    for (const Sphere& s : ob.outer)
                        open = open && fdn::len(p - s.c) > s.r + 0.15 && softShadowClear(o, lig, s, 0.02, 20.5);
                const double fx = p.x - std::floor(p.x), fz = p.z - std::floor(p.z);
                open = open && fx > 0.002 && fx < 0.998 && fz > 0.002 && fz < 0.998;  // clear of checker edges
                if (!open) continue;
                ++fig.openGround;
                if (f.shadow[i] != 1.0f || f.ao[i] != 1.0f) report(x, y, "open ground should be lit, ao 1");
                const D3 want = beautyHit(checker(p), D3{0, 1, 0}, rd, t, 1, 1);
                const double got[3] = {f.rgb[i * 3], f.rgb[i * 3 + 1], f.rgb[i * 3 + 2]}, w[3] = {want.x, want.y, want.z};
                for (int k = 0; k < 3; ++k) fig.worstGround = std::fmax(fig.worstGround, std::fabs(got[k] - w[k]));
                continue;
            }
            // 3. rays that surely hit one object first
            bool decided = false;
            for (int k = 0; k < 3; ++k) {
                const double tin = inner[k];
                if (!(tin < tEnd)) continue;
                const D3 entry = ro + rd * tin;
                bool first = entry.y > 0.05;
                for (int j = 0; j < 3; ++j)
                    if (j != k) first = first && outer[j] > tin;
                if (!first) continue;
                decided = true;
                fig.definite[k + 1]++;
                if (id != objs[std::size_t(k)].id) report(x, y, "expected an object id");
                else if (!(t <= tin + 1e-3 && t >= outer[k] - 1e-3)) report(x, y, "object hit t outside its spheres");
            }
            if (!decided) ++fig.undecided;
        }

    // sky: every pixel to the formula, and the mean colour
    ASSERT_GT(fig.sky, 0);
    const int nSky = fig.sky + fig.horizonMiss;
    for (int k = 0; k < 3; ++k) {
        fig.skyMeanGot[k] /= nSky;
        fig.skyMeanWant[k] /= nSky;
        EXPECT_NEAR(fig.skyMeanGot[k], fig.skyMeanWant[k], 1e-5) << "sky mean channel " << k;
    }
    EXPECT_LT(fig.worstSky, 1e-5);    // float against double evaluation of pow
    EXPECT_LT(fig.worstGround, 5e-5);  // float against double: pow, exp, normalisation
    EXPECT_LE(fig.worstGroundT, 1.001);  // grazing rays stop just inside the bound (the last stride shrinks the gap by 1 - |rd.y|)

    // object coverage: between the sure hits and the possible ones, per object and in total
    int definiteAll = 0, possibleAny = 0, renderedObjects = 0;
    for (int k = 1; k <= 3; ++k) {
        const int rendered = fig.renderedId[k + 1];
        EXPECT_GE(rendered, fig.definite[k]) << "id " << k;
        EXPECT_LE(rendered, fig.possible[k]) << "id " << k;
        EXPECT_GT(fig.definite[k], 0) << "id " << k << " should be visible";
        definiteAll += fig.definite[k];
        possibleAny += fig.possible[k];
        renderedObjects += rendered;
    }
    const double lo = double(definiteAll) / fig.pixels, hi = double(possibleAny) / fig.pixels,
                 got = double(renderedObjects) / fig.pixels;
    EXPECT_GE(got, lo);
    EXPECT_LE(got, hi);
    // misses are exactly the sky and horizon pixels plus undecided ones
    EXPECT_GE(fig.renderedId[0], nSky);
    EXPECT_LE(fig.renderedId[0], nSky + fig.undecided);

    // enough of the frame was decided for the figures to mean something
    EXPECT_GT(fig.sky, W * 10);
    EXPECT_GT(fig.ground, W * H / 4);
    EXPECT_GT(fig.openGround, W * H / 8);
    EXPECT_LT(fig.undecided, W * H / 10);

    std::printf("hero %dx%d: sky %d (+%d past the far limit), ground %d (open %d), undecided %d\n", W, H, fig.sky,
                fig.horizonMiss, fig.ground, fig.openGround, fig.undecided);
    std::printf("  objects: rendered %d, fraction %.4f within [%.4f, %.4f]\n", renderedObjects, got, lo, hi);
    for (int k = 1; k <= 3; ++k)
        std::printf("  id %d: rendered %d within [%d, %d]\n", k, fig.renderedId[k + 1], fig.definite[k], fig.possible[k]);
    std::printf("  sky mean rgb %.5f %.5f %.5f (formula %.5f %.5f %.5f), worst pixel %.2g\n", fig.skyMeanGot[0],
                fig.skyMeanGot[1], fig.skyMeanGot[2], fig.skyMeanWant[0], fig.skyMeanWant[1], fig.skyMeanWant[2],
                fig.worstSky);
    std::printf("  open ground worst colour error %.2g; ground t error up to %.2f of its bound\n", fig.worstGround,
                fig.worstGroundT);
}

// The 8-bit image is the contract's rounding of the float one, alpha 255, and the
// per-pixel channels are consistent: misses have t = inf and no normal, hits a
// unit normal, finite t in (tmin, tmax], shadow and ao in [0, 1].
TEST_F(HeroImage, BuffersAreConsistent) {
    const Framebuffer& f = *fb;
    int hits = 0;
    for (std::size_t i = 0; i < std::size_t(W * H); ++i) {
        for (int k = 0; k < 3; ++k)
            ASSERT_EQ(int(f.rgba8[i * 4 + std::size_t(k)]), fdn::byteOf(f.rgb[i * 3 + std::size_t(k)])) << i;
        ASSERT_EQ(f.rgba8[i * 4 + 3], 255);
        if (f.id[i] < 0) {
            ASSERT_TRUE(std::isinf(f.t[i]));
            ASSERT_EQ(f.normal[i * 3] * f.normal[i * 3] + f.normal[i * 3 + 1] * f.normal[i * 3 + 1], 0.0f);
            continue;
        }
        ++hits;
        ASSERT_LE(f.id[i], 3);
        ASSERT_GT(f.t[i], 0.1f);
        ASSERT_LE(f.t[i], 40.0f);
        const double nl = std::sqrt(double(f.normal[i * 3]) * f.normal[i * 3] + double(f.normal[i * 3 + 1]) * f.normal[i * 3 + 1] +
                                    double(f.normal[i * 3 + 2]) * f.normal[i * 3 + 2]);
        ASSERT_NEAR(nl, 1.0, 1e-5);
        ASSERT_GE(f.shadow[i], 0.0f);
        ASSERT_LE(f.shadow[i], 1.0f);
        ASSERT_GE(f.ao[i], 0.0f);
        ASSERT_LE(f.ao[i], 1.0f);
    }
    EXPECT_GT(hits, W * H / 2);
}
