#pragma once
// Rotations for opTransform (sdf.hpp): plain float code, compiled once in the
// library (not per instruction set), so these are declarations only.
//
// Conventions: right-handed coordinates (x right, y up, z toward the viewer of
// a default scene). A positive angle turns counter-clockwise as seen from the
// tip of the axis looking toward the origin: 90 degrees about +y takes +x to
// -z, about +z takes +x to +y, about +x takes +y to +z.
#include "sdfmarch/types.hpp"

namespace sdfmarch {

// A 3x3 matrix by rows: M * v = (dot(r0, v), dot(r1, v), dot(r2, v)).
struct Mat3 {
    Float3 r0{1, 0, 0}, r1{0, 1, 0}, r2{0, 0, 1};
};

// Rotation by `degrees` about `axis` (any non-zero length; normalised here).
// Whole multiples of 90 degrees about a coordinate axis give exact 0, 1 and -1
// entries. A zero or non-finite axis gives the identity.
Mat3 rotationAxisAngle(Float3 axis, float degrees);
// Rotation about the fixed x axis by degrees.x, then the fixed y axis by
// degrees.y, then the fixed z axis by degrees.z: Rz * Ry * Rx (the same as
// intrinsic rotations z, then y', then x'').
Mat3 rotationEulerXYZ(Float3 degrees);
Mat3 operator*(const Mat3& a, const Mat3& b);
Mat3 transpose(const Mat3& m);
// m * v, in float (the same arithmetic as opTransform's rotation).
Float3 operator*(const Mat3& m, const Float3& v);

}  // namespace sdfmarch
