#include "sdfmarch/camera.hpp"

#include "number_text.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <sstream>
#include <string>

namespace sdfmarch {

namespace {
constexpr double kPi = 3.14159265358979323846;

bool finite3(const Float3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string num(double v) { return detail::numberText(v); }

// Points and focal lengths are squared in float (ray normalisation, lengths
// in the fields), whose largest value is 3.4e38: 1e18 keeps a sum of three
// squares finite with room to spare.
constexpr float kMaxCoordinate = 1e18f;

std::string num3(const Float3& v) { return num(v.x) + "," + num(v.y) + "," + num(v.z); }

void checkFov(float fov) {
    if (!std::isfinite(fov) || !(fov > 0.0f) || !(fov < 180.0f))
        throw std::invalid_argument("invalid camera: fov = " + num(fov) + " degrees, allowed (0, 180)");
    const double fl = 1.0 / std::tan(double(fov) * kPi / 360.0);
    if (!(fl <= double(kMaxCoordinate))) {
        const double minFov = 2.0 * std::atan(1.0 / double(kMaxCoordinate)) * 180.0 / kPi;
        char range[32], focal[32];
        std::snprintf(range, sizeof range, "%.3g", minFov * (1 + 1e-6));
        std::snprintf(focal, sizeof focal, "%.3g", fl);
        throw std::invalid_argument("invalid camera: fov = " + num(fov) +
                                    " degrees is too narrow: its focal length 1/tan(fov/2) = " + focal +
                                    " exceeds 1e+18, beyond which a ray direction cannot be normalised in float; "
                                    "allowed [" + range + ", 180)");
    }
}

void checkPoint(const Float3& p, const char* what) {
    for (float c : {p.x, p.y, p.z})
        if (!(std::fabs(c) <= kMaxCoordinate))
            throw std::invalid_argument(std::string("invalid camera: ") + what + " " + num3(p) +
                                        " is too far from the origin: every coordinate must be within 1e+18, so "
                                        "that squared distances stay finite in float");
}

Float3 sub(Float3 a, Float3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Float3 crossf(Float3 a, Float3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
float lengthf(Float3 a) { return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }
Float3 scale(Float3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
}  // namespace

Camera Camera::orbit(Float3 target, float radius, float yawDeg, float pitchDeg, float fovDeg) {
    if (!finite3(target) || !std::isfinite(radius) || !std::isfinite(yawDeg) || !std::isfinite(pitchDeg))
        throw std::invalid_argument("invalid camera: every orbit parameter must be a finite number");
    if (!(radius > 0.0f) || !(radius <= kMaxCoordinate))
        throw std::invalid_argument("invalid camera: radius = " + num(radius) +
                                    ", allowed (0, 1e+18] (squared distances must stay finite in float)");
    if (!(std::fabs(pitchDeg) < 90.0f))
        throw std::invalid_argument("invalid camera: pitch = " + num(pitchDeg) +
                                    " degrees, allowed (-90, 90) (at +-90 the view is parallel to world-up)");
    checkFov(fovDeg);
    const float yaw = float(yawDeg * kPi / 180.0), pitch = float(pitchDeg * kPi / 180.0);
    Camera c;
    c.ta = target;
    c.ro = {target.x + radius * std::cos(pitch) * std::sin(yaw), target.y + radius * std::sin(pitch),
            target.z + radius * std::cos(pitch) * std::cos(yaw)};
    c.worldUp = {0, 1, 0};
    c.fov = fovDeg;
    return c;
}

Camera Camera::lookAt(Float3 ro, Float3 ta, Float3 worldUp, float fovDeg) {
    Camera c;
    c.ro = ro;
    c.ta = ta;
    c.worldUp = worldUp;
    c.fov = fovDeg;
    cameraBasis(c);  // validate now, so a bad camera fails where it is made
    return c;
}

CameraBasis cameraBasis(const Camera& cam) {
    if (!finite3(cam.ro) || !finite3(cam.ta) || !finite3(cam.worldUp))
        throw std::invalid_argument("invalid camera: position, target and world-up must be finite");
    checkFov(cam.fov);
    checkPoint(cam.ro, "position");
    checkPoint(cam.ta, "target");
    const double upLen2 = double(cam.worldUp.x) * cam.worldUp.x + double(cam.worldUp.y) * cam.worldUp.y +
                          double(cam.worldUp.z) * cam.worldUp.z;
    if (upLen2 > 0 && !(upLen2 >= 1e-36 && upLen2 <= 1e36))
        throw std::invalid_argument("invalid camera: world-up " + num3(cam.worldUp) +
                                    " has a length outside [1e-18, 1e+18] and cannot be used in float arithmetic");
    Float3 d = sub(cam.ta, cam.ro);
    float len = lengthf(d);
    if (!(len > 0.0f)) throw std::invalid_argument("invalid camera: position equals target (ro == ta)");
    float upLen = lengthf(cam.worldUp);
    if (!(upLen > 0.0f)) throw std::invalid_argument("invalid camera: world-up is the zero vector");
    CameraBasis b;
    b.ro = cam.ro;
    b.forward = scale(d, 1.0f / len);
    Float3 r = crossf(b.forward, cam.worldUp);
    float rl = lengthf(r);
    if (!(rl > 1e-6f * upLen))
        throw std::invalid_argument("invalid camera: view direction is parallel to world-up (no right vector)");
    b.right = scale(r, 1.0f / rl);
    b.up = crossf(b.right, b.forward);
    b.fl = float(1.0 / std::tan(double(cam.fov) * kPi / 360.0));
    return b;
}

}  // namespace sdfmarch
