// Renders the ball once and says which path it took.
#include <cstdio>
#include <vector>

#include "ball.hpp"

int main() {
    sdfmarch::RenderSettings s;
    s.width = 32, s.height = 18;
    std::vector<uint8_t> rgba(std::size_t(s.width) * std::size_t(s.height) * 4);
    sdfmarch::RenderTarget target;
    target.rgba8 = rgba.data();
    const sdfmarch::RenderStats st =
        sdfmarch::render(mistakes::Ball{}, sdfmarch::Camera::lookAt({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 45), s, target);
    std::printf("ball rendered on %s\n", sdfmarch::isaName(st.isa));
    return 0;
}
