// Scene code that xsimd batches reject, compiled with -DLANE=... and -DTRAP=n
// by check.sh: every trap must fail for ScalarLane (the scalar renderer's lane,
// so a plain build of a scene fails where its per-ISA units would) and for a
// batch; TRAP=0 is the control that both accept.
#include <cmath>

#include "sdfmarch/materials.hpp"
#include "sdfmarch/sdf.hpp"
#ifdef LANE_IS_BATCH
#include <xsimd/xsimd.hpp>
using Lane = xsimd::batch<float, xsimd::sse2>;
#else
using Lane = sdfmarch::ScalarLane;
#endif

namespace user {  // a scene's own namespace
template <class T>
T field(const sdfmarch::Vec3<T>& p) {
#if TRAP == 0  // accepted: a float beside a vector on either side, lanes compared with a float on the right
    const sdfmarch::Vec3<T> q = vselect(abs(p.x) < 1.0f, p * 0.5f, p);
    sdfmarch::Vec3<T> v = 2.0f * (q - 1.0f) / 3.0f + 0.5f;
    return select(p.x < 0.0f, min(length(v), T(1.0f)), sqrt(abs(p.y)));
#elif TRAP == 1  // a branch on a lane
    if (p.x < 0.0f) return p.y;
    return p.z;
#elif TRAP == 2  // std:: math on a lane
    return std::sqrt(p.x);
#elif TRAP == 3  // a lane and a float in a math function
    return min(p.x, 0.5f);
#elif TRAP == 4  // a lane as a float
    float f = p.x;
    return T(f);
#elif TRAP == 5  // a float on the left of a comparison
    return select(0.5f < p.x, p.x, p.y);
#elif TRAP == 6  // a mask as a condition
    return p.x < 1.0f ? p.y : p.z;
#endif
}
}  // namespace user

template Lane user::field<Lane>(const sdfmarch::Vec3<Lane>&);
