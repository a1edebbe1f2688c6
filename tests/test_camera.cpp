// Cameras (docs/renderer.md section 1): the orbit formula, the frame, the focal
// length, the screen mapping, and the errors on degenerate input.
// Expected figures come from fdn::refBasis (double precision, written from
// the contract here); float results are held to 2e-6 (a few ulps of unit
// vectors) unless a comment says otherwise.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "foundation_support.hpp"
#include "sdfmarch/builtin.hpp"
#include "sdfmarch/camera.hpp"
#include "sdfmarch/detail/shading/shading.hpp"

using namespace sdfmarch;
using fdn::D3;

namespace {
constexpr double kTol = 2e-6;
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

void expectNear3(const Float3& got, const D3& want, double tol, const char* what) {
    EXPECT_NEAR(got.x, want.x, tol) << what;
    EXPECT_NEAR(got.y, want.y, tol) << what;
    EXPECT_NEAR(got.z, want.z, tol) << what;
}

// Runs f, which must throw std::invalid_argument whose message contains `word`.
template <class F>
void expectInvalid(F&& f, const std::string& word, const std::string& what) {
    try {
        f();
        ADD_FAILURE() << what << ": no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(word), std::string::npos)
            << what << ": message '" << e.what() << "' does not name '" << word << "'";
    } catch (const std::exception& e) {
        ADD_FAILURE() << what << ": wrong exception type: " << e.what();
    }
}

void checkOrthonormalRightHanded(const CameraBasis& b) {
    D3 f = fdn::d3(b.forward), r = fdn::d3(b.right), u = fdn::d3(b.up);
    EXPECT_NEAR(fdn::len(f), 1.0, kTol);
    EXPECT_NEAR(fdn::len(r), 1.0, kTol);
    EXPECT_NEAR(fdn::len(u), 1.0, kTol);
    EXPECT_NEAR(fdn::dot(f, r), 0.0, kTol);
    EXPECT_NEAR(fdn::dot(f, u), 0.0, kTol);
    EXPECT_NEAR(fdn::dot(r, u), 0.0, kTol);
    // right x up = -forward: (right, up, -forward) is a right-handed frame
    D3 c = fdn::cross(r, u);
    EXPECT_NEAR(c.x, -f.x, 4 * kTol);
    EXPECT_NEAR(c.y, -f.y, 4 * kTol);
    EXPECT_NEAR(c.z, -f.z, 4 * kTol);
}
}  // namespace

TEST(Camera, OrbitPositionFormula) {
    struct Case {
        Float3 ta;
        float r, yaw, pitch;
    } cases[] = {{{0, 0.8f, 0}, 7, 35, 18}, {{1, 2, 3}, 2.5f, -120, -40}, {{0, 0, 0}, 10, 0, 0},
                 {{-3, 0.5f, 2}, 0.25f, 270, 89}, {{0, 0, 0}, 100, 45, -89.5f}};
    for (const Case& c : cases) {
        Camera cam = Camera::orbit(c.ta, c.r, c.yaw, c.pitch, 45);
        D3 want = fdn::orbitPosition(fdn::d3(c.ta), c.r, c.yaw, c.pitch);
        expectNear3(cam.ro, want, 2e-6 * (1 + c.r), "orbit ro");
        expectNear3(cam.ta, fdn::d3(c.ta), 0, "orbit ta");
        EXPECT_EQ(cam.worldUp.y, 1.0f);
        EXPECT_EQ(cam.fov, 45.0f);
        // the position is r away from the target
        EXPECT_NEAR(fdn::len(fdn::d3(cam.ro) - fdn::d3(c.ta)), c.r, 2e-6 * (1 + c.r));
    }
    // yaw 0, pitch 0 puts the camera on +z of the target
    Camera c0 = Camera::orbit({1, 2, 3}, 4, 0, 0, 60);
    expectNear3(c0.ro, D3{1, 2, 7}, 1e-6, "yaw 0");
    // yaw 90 on +x, pitch 90 - tiny nearly straight above
    Camera c90 = Camera::orbit({0, 0, 0}, 2, 90, 0, 60);
    expectNear3(c90.ro, D3{2, 0, 0}, 1e-6, "yaw 90");
    Camera c30 = Camera::orbit({0, 0, 0}, 2, 0, 30, 60);
    expectNear3(c30.ro, D3{0, 1, std::sqrt(3.0)}, 1e-6, "pitch 30");
}

TEST(Camera, HeroDefaultIsTheContractCamera) {
    for (const Camera& c : {Camera::heroDefault(), defaultCamera(SceneId::Hero), HeroScene::defaultCamera()}) {
        expectNear3(c.ta, D3{0, 0.8, 0}, 1e-7, "hero ta");
        expectNear3(c.ro, fdn::orbitPosition({0, 0.8, 0}, 7, 35, 18), 2e-5, "hero ro");
        EXPECT_EQ(c.fov, 45.0f);
    }
}

TEST(Camera, BasisIsOrthonormalRightHandedAndLooksAtTarget) {
    const Camera cams[] = {Camera::heroDefault(), Camera::orbit({1, 2, 3}, 2.5f, -120, -40, 30),
                           Camera::orbit({0, 0, 0}, 5, 200, 80, 100),
                           Camera::lookAt({3, 4, 5}, {-1, 0.5f, 2}, {0, 1, 0}, 60),
                           Camera::lookAt({0, 5, 0}, {0, 0, 0}, {0, 0, -1}, 45),   // straight down, z-up world
                           Camera::lookAt({1, 1, 1}, {2, 3, 4}, {0.3f, 2, -0.1f}, 20)};
    for (const Camera& cam : cams) {
        CameraBasis b = cameraBasis(cam);
        checkOrthonormalRightHanded(b);
        fdn::RefBasis ref = fdn::refBasis(fdn::d3(cam.ro), fdn::d3(cam.ta), fdn::d3(cam.worldUp), cam.fov);
        expectNear3(b.forward, ref.f, kTol, "forward");
        expectNear3(b.right, ref.r, kTol, "right");
        expectNear3(b.up, ref.u, 4 * kTol, "up");
        expectNear3(b.ro, fdn::d3(cam.ro), 0, "ro");
        // right is horizontal in the world-up sense, up leans toward world-up
        EXPECT_NEAR(fdn::dot(fdn::d3(b.right), fdn::d3(cam.worldUp)), 0.0, 4 * kTol * fdn::len(fdn::d3(cam.worldUp)));
        EXPECT_GT(fdn::dot(fdn::d3(b.up), fdn::d3(cam.worldUp)), 0.0);
    }
    // yaw 0, pitch 0: forward -z, right +x, up +y exactly
    CameraBasis b = cameraBasis(Camera::orbit({0, 0, 0}, 3, 0, 0, 90));
    expectNear3(b.forward, D3{0, 0, -1}, 1e-7, "forward -z");
    expectNear3(b.right, D3{1, 0, 0}, 1e-7, "right +x");
    expectNear3(b.up, D3{0, 1, 0}, 1e-7, "up +y");
    // yaw 90: camera on +x looking at -x; right is -z
    b = cameraBasis(Camera::orbit({0, 0, 0}, 3, 90, 0, 90));
    expectNear3(b.forward, D3{-1, 0, 0}, 1e-6, "forward -x");
    expectNear3(b.right, D3{0, 0, -1}, 1e-6, "right -z");
}

TEST(Camera, FocalLengthIsCotangentOfHalfFov) {
    const float fovs[] = {1, 20, 45, 60, 90, 120, 170, 179.5f};
    for (float fov : fovs) {
        CameraBasis b = cameraBasis(Camera::orbit({0, 0, 0}, 3, 10, 10, fov));
        const double want = 1.0 / std::tan(double(fov) * fdn::kPi / 360.0);
        EXPECT_NEAR(b.fl, want, 1e-6 * want) << "fov " << fov;
    }
    EXPECT_NEAR(cameraBasis(Camera::orbit({0, 0, 0}, 3, 0, 0, 90)).fl, 1.0, 1e-6);
    EXPECT_NEAR(cameraBasis(Camera::heroDefault()).fl, 1.0 + std::sqrt(2.0), 1e-6);  // cot(22.5 deg)
}

TEST(Camera, CentreRayPassesThroughTarget) {
    for (const Camera& cam : {Camera::heroDefault(), Camera::orbit({1, -2, 3}, 12, 300, -60, 70),
                              Camera::lookAt({2, 2, 2}, {-1, 0, 4}, {0, 1, 0}, 50)}) {
        CameraBasis b = cameraBasis(cam);
        Vec3<float> rd = camRay(b, 0.0f, 0.0f);
        D3 d{rd.x, rd.y, rd.z}, ro = fdn::d3(cam.ro), ta = fdn::d3(cam.ta);
        const double dist = fdn::len(ta - ro);
        // distance of the target from the centre ray, relative to how far away it is
        D3 closest = ro + d * fdn::dot(ta - ro, d);
        EXPECT_LT(fdn::len(closest - ta), 2e-6 * dist);
        EXPECT_NEAR(fdn::len(d), 1.0, kTol);
    }
    // The centre pixel of an even-sized image at offset (0.5, 0.5) sits between four
    // pixels; pixel (W/2, H/2) at offset (0, 0) is the exact centre: u = v = 0.
    float u = 1, v = 1;
    screenUV(32.0f, 18.0f, 0.0f, 0.0f, 64, 36, u, v);
    EXPECT_EQ(u, 0.0f);
    EXPECT_EQ(v, 0.0f);
}

TEST(Camera, ScreenMapping) {
    float u, v;
    // u = (2*(x+ox) - W)/H, v = (H - 2*(y+oy))/H
    screenUV(10.0f, 20.0f, 0.5f, 0.5f, 64, 36, u, v);
    EXPECT_NEAR(u, (21.0 - 64.0) / 36.0, 1e-6);
    EXPECT_NEAR(v, (36.0 - 41.0) / 36.0, 1e-6);
    // row 0 is the top: v = +1 at the top edge, -1 at the bottom edge; u = +-W/H at the sides
    screenUV(0.0f, 0.0f, 0.0f, 0.0f, 64, 36, u, v);
    EXPECT_NEAR(u, -64.0 / 36.0, 1e-6);
    EXPECT_NEAR(v, 1.0, 1e-6);
    screenUV(63.0f, 35.0f, 1.0f, 1.0f, 64, 36, u, v);
    EXPECT_NEAR(u, 64.0 / 36.0, 1e-6);
    EXPECT_NEAR(v, -1.0, 1e-6);
}

// The top and bottom edges of the screen (v = +-1) are fov/2 above and below the
// view axis; the left and right edges are atan(aspect / fl) to the side.
TEST(Camera, EdgeAndCornerRayAngles) {
    for (float fov : {30.0f, 45.0f, 90.0f, 150.0f}) {
        CameraBasis b = cameraBasis(Camera::orbit({0, 0.5f, 0}, 5, 25, 15, fov));
        const D3 f = fdn::d3(b.forward), r = fdn::d3(b.right), up = fdn::d3(b.up);
        const int W = 64, H = 36;
        const double half = double(fov) * fdn::kPi / 360.0;
        float u, v;
        // top-left corner of the image, bottom-right corner
        for (int corner = 0; corner < 2; ++corner) {
            if (corner == 0) screenUV(0.0f, 0.0f, 0.0f, 0.0f, W, H, u, v);
            else screenUV(float(W - 1), float(H - 1), 1.0f, 1.0f, W, H, u, v);
            Vec3<float> rf = camRay(b, u, v);
            D3 d{rf.x, rf.y, rf.z};
            const double vert = std::atan2(fdn::dot(d, up), fdn::dot(d, f));
            const double horiz = std::atan2(fdn::dot(d, r), fdn::dot(d, f));
            EXPECT_NEAR(std::fabs(vert), half, 2e-6) << "fov " << fov;
            EXPECT_NEAR(std::fabs(horiz), std::atan(double(W) / H / b.fl), 2e-6) << "fov " << fov;
            EXPECT_GT(corner == 0 ? vert : -vert, 0.0);   // top corner above the axis
            EXPECT_LT(corner == 0 ? horiz : -horiz, 0.0); // left corner to the left
        }
        // the ray at the top edge's middle is exactly fov/2 from the axis
        Vec3<float> top = camRay(b, 0.0f, 1.0f);
        EXPECT_NEAR(fdn::angleBetween({top.x, top.y, top.z}, f), half, 2e-6);
    }
}

TEST(CameraErrors, PositionEqualsTarget) {
    expectInvalid([] { Camera::lookAt({1, 2, 3}, {1, 2, 3}, {0, 1, 0}, 45); }, "ro == ta", "lookAt ro == ta");
    Camera c;
    c.ro = c.ta = {0, 0.8f, 0};
    expectInvalid([&] { cameraBasis(c); }, "ro == ta", "cameraBasis ro == ta");
}

TEST(CameraErrors, ForwardParallelToWorldUp) {
    expectInvalid([] { Camera::lookAt({0, 5, 0}, {0, 0, 0}, {0, 1, 0}, 45); }, "parallel", "looking straight down");
    expectInvalid([] { Camera::lookAt({0, -5, 0}, {0, 0, 0}, {0, 1, 0}, 45); }, "parallel", "looking straight up");
    expectInvalid([] { Camera::lookAt({1, 1, 1}, {3, 3, 3}, {1, 1, 1}, 45); }, "parallel", "along a tilted world-up");
    expectInvalid([] { Camera::lookAt({1, 1, 1}, {3, 3, 3}, {0, 0, 0}, 45); }, "world-up", "zero world-up");
    // pitch +-90 in orbit form
    expectInvalid([] { Camera::orbit({0, 0, 0}, 5, 0, 90, 45); }, "pitch", "pitch 90");
    expectInvalid([] { Camera::orbit({0, 0, 0}, 5, 0, -90, 45); }, "pitch", "pitch -90");
    expectInvalid([] { Camera::orbit({0, 0, 0}, 5, 0, 135, 45); }, "pitch", "pitch 135");
    // just inside the limit still gives a proper frame
    checkOrthonormalRightHanded(cameraBasis(Camera::orbit({0, 0, 0}, 5, 0, 89.9f, 45)));
}

TEST(CameraErrors, FieldOfView) {
    for (float fov : {0.0f, 180.0f, -10.0f, 200.0f, kNaN, kInf}) {
        const std::string what = "fov " + std::to_string(fov);
        expectInvalid([&] { Camera::orbit({0, 0, 0}, 5, 0, 10, fov); }, "fov", "orbit " + what);
        expectInvalid([&] { Camera::lookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, fov); }, "fov", "lookAt " + what);
        Camera c = Camera::heroDefault();
        c.fov = fov;
        expectInvalid([&] { cameraBasis(c); }, "fov", "cameraBasis " + what);
    }
}

TEST(CameraErrors, Radius) {
    expectInvalid([] { Camera::orbit({0, 0, 0}, 0, 0, 10, 45); }, "radius", "r = 0");
    expectInvalid([] { Camera::orbit({0, 0, 0}, -1, 0, 10, 45); }, "radius", "r = -1");
}

TEST(CameraErrors, NonFiniteNumbers) {
    expectInvalid([] { Camera::orbit({kNaN, 0, 0}, 5, 0, 10, 45); }, "finite", "NaN target");
    expectInvalid([] { Camera::orbit({0, 0, 0}, kInf, 0, 10, 45); }, "finite", "inf radius");
    expectInvalid([] { Camera::orbit({0, 0, 0}, kNaN, 0, 10, 45); }, "finite", "NaN radius");
    expectInvalid([] { Camera::orbit({0, 0, 0}, 5, kNaN, 10, 45); }, "finite", "NaN yaw");
    expectInvalid([] { Camera::orbit({0, 0, 0}, 5, 0, -kInf, 45); }, "finite", "-inf pitch");
    expectInvalid([] { Camera::lookAt({kInf, 0, 0}, {0, 0, 0}, {0, 1, 0}, 45); }, "finite", "inf ro");
    expectInvalid([] { Camera::lookAt({0, 0, 5}, {0, kNaN, 0}, {0, 1, 0}, 45); }, "finite", "NaN ta");
    expectInvalid([] { Camera::lookAt({0, 0, 5}, {0, 0, 0}, {0, kInf, 0}, 45); }, "finite", "inf world-up");
}

// A degenerate camera stops a render before any pixel is written.
TEST(CameraErrors, RenderRefusesDegenerateCamera) {
    RenderSettings s;
    s.width = 8;
    s.height = 4;
    Framebuffer fb(8, 4);
    Camera c;
    c.ro = {0, 5, 0};
    c.ta = {0, 0, 0};  // straight down with world-up y
    expectInvalid([&] { renderBuiltin(SceneId::Hero, c, s, fb.target(), fdn::scalarOptions()); }, "parallel",
                  "renderBuiltin");
    for (uint8_t byte : fb.rgba8) ASSERT_EQ(byte, 0);
}
