// fieldBounds(LoadedScene, ...): the tape run on intervals (docs/bounds.md).
// A unit of its own: the interval instantiation of the tape interpreter is one
// huge function of computed gotos, which sanitizer builds leave uninstrumented
// like the per-ISA units (under ASan it took over 7 minutes to compile).
#include <stdexcept>

#include "sdfmarch/bounds.hpp"
#include "sdfmarch/scene_file.hpp"
#include "tape_scene.hpp"

namespace sdfmarch {

FieldRange fieldBounds(const LoadedScene& scene, const Float3& lo, const Float3& hi) {
    if (!(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z))
        throw std::invalid_argument("fieldBounds: the box's lo must not exceed its hi on any axis");
    const detail::TapeScene ts(scene.program());
    const Interval b = fieldDistance(ts, boxPoint(lo, hi));
    return {b.lo, b.hi};
}

}  // namespace sdfmarch
