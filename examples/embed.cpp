// examples/embed.cpp: renders the scene of snowman.hpp into your own RGBA buffer.
#include <sdfmarch/sdfmarch.hpp>

#include <cstdio>
#include <vector>

#include "snowman.hpp"

int main() {
    sdfmarch::RenderSettings s;
    s.width = 320, s.height = 180;
    std::vector<uint8_t> rgba(std::size_t(s.width) * std::size_t(s.height) * 4);
    sdfmarch::RenderTarget target;
    target.rgba8 = rgba.data();
    const sdfmarch::Camera cam = sdfmarch::Camera::orbit({0, 0.9f, 0}, 5, 30, 15, 45);  // target, radius, yaw, pitch, fov
    const sdfmarch::RenderStats st = sdfmarch::render(app::Snowman{}, cam, s, target);
    std::printf("%dx%d, %s, %.1f primary steps per pixel\n", s.width, s.height, sdfmarch::isaName(st.isa),
                st.stepsPerPixel());
    sdfmarch::writeImage("embed.png", s.width, s.height, rgba.data());  // PNG (library sdfmarch::image)
    return 0;
}
