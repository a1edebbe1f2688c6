#pragma once
// Pinhole cameras (docs/renderer.md section 1): orbit form and look-at form.
#include "sdfmarch/types.hpp"

namespace sdfmarch {

struct Camera {
    Float3 ro{0, 0, 7};
    Float3 ta{0, 0.8f, 0};
    Float3 worldUp{0, 1, 0};
    float fov = 45;   // vertical, degrees, in (0, 180)

    // ro = ta + r * (cos(pitch) sin(yaw), sin(pitch), cos(pitch) cos(yaw)).
    // Throws std::invalid_argument on r <= 0, |pitch| >= 90, a bad fov or a non-finite number.
    static Camera orbit(Float3 target, float radius, float yawDeg, float pitchDeg, float fovDeg);
    static Camera lookAt(Float3 ro, Float3 ta, Float3 worldUp, float fovDeg);
    static Camera heroDefault() { return orbit({0, 0.8f, 0}, 7, 35, 18, 45); }
};

// The camera frame: forward toward the target, right = forward x world-up, up completing the triad.
struct CameraBasis {
    Float3 ro, forward, right, up;
    float fl = 1;     // 1 / tan(fov / 2)
};

// Throws std::invalid_argument on ro == ta, forward parallel to world-up,
// fov outside (0, 180) or any non-finite number.
CameraBasis cameraBasis(const Camera& cam);

}  // namespace sdfmarch
