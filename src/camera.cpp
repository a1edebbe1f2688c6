#include "sdfmarch/camera.hpp"

#include <cmath>
#include <stdexcept>
#include <sstream>
#include <string>

namespace sdfmarch {

namespace {
constexpr double kPi = 3.14159265358979323846;

bool finite3(const Float3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string num(float v) {
    std::ostringstream o;
    o << v;
    return o.str();
}

void checkFov(float fov) {
    if (!std::isfinite(fov) || !(fov > 0.0f) || !(fov < 180.0f))
        throw std::invalid_argument("invalid camera: fov = " + num(fov) + " degrees, allowed (0, 180)");
}

Float3 sub(Float3 a, Float3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Float3 crossf(Float3 a, Float3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
float lengthf(Float3 a) { return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }
Float3 scale(Float3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
}  // namespace

Camera Camera::orbit(Float3 target, float radius, float yawDeg, float pitchDeg, float fovDeg) {
    if (!finite3(target) || !std::isfinite(radius) || !std::isfinite(yawDeg) || !std::isfinite(pitchDeg))
        throw std::invalid_argument("invalid camera: every orbit parameter must be a finite number");
    if (!(radius > 0.0f))
        throw std::invalid_argument("invalid camera: radius = " + num(radius) + ", allowed > 0");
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
