// The bound tree's arithmetic (bound_tree.hpp), included into the namespace
// of each unit that runs it: the base unit's builder and each ISA's tape
// kernels (no inline function of one ISA's code may serve another).
// Needs <cmath>, <limits> and bound_tree.hpp.

// Bounds of a primitive at its centre: a ball of this radius holds it (an
// exact distance is then never below |q| - radius, outside or inside), and
// the ellipsoid, which is not exact, is at least (|q| - rmax) * rmin / rmax
// outside its ball (k0 >= |q| / rmax, k0 / k1 >= rmin). The ball: its
// radius, the factor and whether it holds only outside; none for a plane.
SDFMARCH_INLINE ::sdfmarch::detail::PrimBall primBall(int kind, const float* a) {
    const auto len = [](float x, float y, float z) { return std::sqrt(x * x + y * y + z * z); };
    switch (kind) {
        case ::sdfmarch::detail::TSphere: return {a[0], 1.0f, false};
        case ::sdfmarch::detail::TBox:
        case ::sdfmarch::detail::TRoundBox:  // the half size includes the rounding
        case ::sdfmarch::detail::TBoxFrame: return {len(a[0], a[1], a[2]), 1.0f, false};
        case ::sdfmarch::detail::TTorus: return {a[0] + a[1], 1.0f, false};
        case ::sdfmarch::detail::TCylinder: return {len(a[0], a[1], 0.0f), 1.0f, false};
        case ::sdfmarch::detail::TCapsule:
            return {std::fmax(len(a[0], a[1], a[2]), len(a[0] + a[3], a[1] + a[4], a[2] + a[5])) + a[7], 1.0f, false};
        case ::sdfmarch::detail::TCone: return {len(a[0], std::fmax(a[1], a[2]), 0.0f), 1.0f, false};
        case ::sdfmarch::detail::TOctahedron: return {a[0], 1.0f, false};
        case ::sdfmarch::detail::TEllipsoid: {
            const float rmax = std::fmax(a[0], std::fmax(a[1], a[2])), rmin = std::fmin(a[0], std::fmin(a[1], a[2]));
            return {rmax, rmin / rmax, true};
        }
        default: return {std::numeric_limits<float>::infinity(), 0.0f, true};
    }
}

// The floor over the box [lo, hi]: a number no float value of the units
// under f reaches at any point of the box (-inf when nothing is proven).
// The margin: 2^-12 of the sizes the values and points reach, times the
// chain of operations; the lanes' roundings are a few 2^-24 of those each.
SDFMARCH_INLINE double boundFloor(const ::sdfmarch::detail::BoundFloor& f, const float lo[3], const float hi[3]) {
    double near2 = 0.0, far2 = 0.0;
    for (int a = 0; a < 3; ++a) {
        const double gapLo = double(f.lo[a]) - double(hi[a]), gapHi = double(lo[a]) - double(f.hi[a]);
        const double gap = gapLo > 0.0 ? gapLo : (gapHi > 0.0 ? gapHi : 0.0);
        const double span = std::fmax(std::fabs(double(hi[a]) - double(f.lo[a])), std::fabs(double(f.hi[a]) - double(lo[a])));
        near2 += gap * gap;
        far2 += span * span;
    }
    const double near = std::sqrt(near2);
    const double margin = 0x1p-12 * double(f.ops) * (std::sqrt(far2) * double(f.amp) + double(f.size));
    // Within the margin nothing is proven (an ellipsoid's floor holds outside
    // its ball only); also NaN and infinite boxes.
    if (!(near > margin)) return -std::numeric_limits<double>::infinity();
    return near * double(f.factor) - double(f.slack) - margin;
}

