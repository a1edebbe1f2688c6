#pragma once
// One scene-file node of every primitive kind but the plane, each about 0.3 to
// 0.4 across its largest half-extent, centred at the origin (the scene format,
// docs/scene-format.md). Shared by the tests that build scenes of them.
namespace test_scenes {
inline const char* const kPrimitiveNodes[] = {
    R"({"type": "sphere", "radius": 0.35})",
    R"({"type": "box", "half-size": [0.3, 0.25, 0.3]})",
    R"({"type": "round-box", "half-size": [0.3, 0.2, 0.25], "radius": 0.05})",
    R"({"type": "box-frame", "half-size": [0.3, 0.3, 0.3], "edge": 0.04})",
    R"({"type": "torus", "major-radius": 0.3, "minor-radius": 0.08})",
    R"({"type": "cylinder", "half-height": 0.3, "radius": 0.2})",
    R"({"type": "capsule", "a": [0, -0.2, 0], "b": [0.1, 0.25, 0], "radius": 0.1})",
    R"({"type": "cone", "half-height": 0.3, "radius-bottom": 0.3, "radius-top": 0.05})",
    R"({"type": "octahedron", "size": 0.4})",
    R"({"type": "ellipsoid", "radii": [0.35, 0.2, 0.3]})"};
constexpr int kPrimitiveKinds = int(sizeof(kPrimitiveNodes) / sizeof(kPrimitiveNodes[0]));
}  // namespace test_scenes
