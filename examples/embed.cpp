// Embedding sdfmarch: your own scene, rendered into your own RGBA buffer.
#include <sdfmarch/sdfmarch.hpp>

#include <cstdio>
#include <vector>

using namespace sdfmarch;

struct Snowman {  // any type with these two templates is a scene
    template <class T> Dist<T> map(const Vec3<T>& p) const {
        T body = smin(sdSphere(p - Vec3<T>(Float3{0, 0.7f, 0}), 0.7f), sdSphere(p - Vec3<T>(Float3{0, 1.6f, 0}), 0.45f), 0.2f);
        return opU(Dist<T>{sdPlaneY(p), T(0.0f)}, Dist<T>{body, T(1.0f)});  // ground id 0, snowman id 1
    }
    template <class T> Vec3<T> albedoAt(const Vec3<T>& p, const T& id) const {
        Vec3<T> a(Float3{0.8f, 0.8f, 0.85f});
        blendWhere(a, id == T(0.0f), [&] { return checkerAlbedo(p); });
        return a;
    }
};

int main() {
    RenderSettings s;
    s.width = 320, s.height = 180;
    std::vector<uint8_t> rgba(std::size_t(s.width) * std::size_t(s.height) * 4);
    RenderTarget target;
    target.rgba8 = rgba.data();
    RenderStats st = render(Snowman{}, Camera::orbit({0, 0.9f, 0}, 5, 30, 15, 45), s, target);
    std::printf("%dx%d, %s, %.1f primary steps per pixel\n", s.width, s.height, isaName(st.isa), st.stepsPerPixel());
    writeImage("embed.png", s.width, s.height, rgba.data());  // PNG from the buffer (library sdfmarch::image)
    return 0;
}
