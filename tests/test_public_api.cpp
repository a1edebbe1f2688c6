// The public headers keep the machinery apart: an embedder who writes
// `using namespace sdfmarch` sees no frame context, pixel accumulator or
// thread scratch (they live in sdfmarch::detail, declared under detail/), so
// these global names of the embedder's own stay unambiguous.
#include <gtest/gtest.h>

#include <type_traits>

#include "sdfmarch/sdfmarch.hpp"

struct FrameContext {
    int mine = 1;
};
struct PixelAccum {
    int mine = 2;
};
inline int threadScratch(int x) { return x + 3; }
inline int makeFrameContext() { return 4; }

namespace embedder {
using namespace sdfmarch;
inline int probe() {
    FrameContext f;  // ambiguous (a compile error) if sdfmarch::FrameContext were visible
    PixelAccum a;
    return f.mine + a.mine + threadScratch(0) + makeFrameContext();
}
}  // namespace embedder

TEST(PublicApi, MachineryIsOnlyInDetail) {
    EXPECT_EQ(embedder::probe(), 1 + 2 + 3 + 4);
    // ... and is still there for the packet instantiation of user scenes.
    EXPECT_TRUE((std::is_class_v<sdfmarch::detail::FrameContext>));
    EXPECT_TRUE((std::is_class_v<sdfmarch::detail::PixelAccum>));
}
