// fieldBounds(LoadedScene, ...): the tape run on intervals (docs/bounds.md).
// A unit of its own: the interval instantiation of the tape interpreter is one
// huge function of computed gotos, which sanitizer builds leave uninstrumented
// like the per-ISA units (under ASan it took over 7 minutes to compile).
#include <stdexcept>

#include "sdfmarch/bounds.hpp"
#include "sdfmarch/scene_file.hpp"
#include "tape/tape_interpreter.hpp"

namespace sdfmarch {

namespace detail {

TapeRange tapeRange(const TapeInstr* code, const Float3& lo, const Float3& hi) {
    Interval d, unused;
    tape::run<false>(code, boxPoint(lo, hi), d, unused);
    return {d.lo, d.hi};
}

void tapePointBox(const TapeInstr& in, Float3& lo, Float3& hi) {
    Vec3<Interval> P = boxPoint(lo, hi);
    switch (in.op) {
        case OpPointTranslate: tape::pointOp<OpPointTranslate>(P, &in); break;
        case OpPointAffine: tape::pointOp<OpPointAffine>(P, &in); break;
        case OpPointMirror: tape::pointOp<OpPointMirror>(P, &in); break;
        case OpPointRep: tape::pointOp<OpPointRep>(P, &in); break;
        case OpPointRepLimited: tape::pointOp<OpPointRepLimited>(P, &in); break;
        default: throw std::logic_error("tapePointBox: not a point instruction");
    }
    lo = {P.x.lo, P.y.lo, P.z.lo};
    hi = {P.x.hi, P.y.hi, P.z.hi};
}

float boundTreeBelow(const SceneProgram& prog, const Float3& lo, const Float3& hi, float giveUp, float enough) {
    const TapeScene ts(prog, true);
    return ts.boundBelow(boxPoint(lo, hi), giveUp, enough);
}

}  // namespace detail

FieldRange fieldBounds(const LoadedScene& scene, const Float3& lo, const Float3& hi) {
    if (!(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z))
        throw std::invalid_argument("fieldBounds: the box's lo must not exceed its hi on any axis");
    const detail::TapeScene ts(scene.program());
    const Interval b = fieldDistance(ts, boxPoint(lo, hi));
    return {b.lo, b.hi};
}

}  // namespace sdfmarch
