// sdfmarch._image: image files from Python through the library's sdfmarch::image
// (OpenImageIO). Apart from sdfmarch._core so that `import sdfmarch` does not
// load OpenImageIO's some 260 shared libraries; `import sdfmarch.image` does.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <string>

#include "sdfmarch/image.hpp"

namespace py = pybind11;
using namespace sdfmarch;

namespace {

using U8 = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>;
using F32 = py::array_t<float, py::array::c_style | py::array::forcecast>;
using I32 = py::array_t<int32_t, py::array::c_style | py::array::forcecast>;
using U32 = py::array_t<uint32_t, py::array::c_style | py::array::forcecast>;

// Copies `a` (shape (h, w) or (h, w, c)) into `dst`, checking the shape.
template <class A, class V>
void copyInto(const A& a, V& dst, int h, int w, int c, const char* what) {
    const bool ok = a.ndim() == (c == 1 ? 2 : 3) && a.shape(0) == h && a.shape(1) == w && (c == 1 || a.shape(2) == c);
    if (!ok)
        throw py::value_error(std::string(what) + ": expected shape (" + std::to_string(h) + ", " + std::to_string(w) +
                              (c == 1 ? "" : ", " + std::to_string(c)) + ")");
    dst.assign(a.data(), a.data() + std::size_t(h) * std::size_t(w) * std::size_t(c));
}

// A Framebuffer from a Render (rgba, rgb and, with aovs, every channel).
Framebuffer framebufferOf(const py::object& r, bool aovs) {
    U8 rgba = r.attr("rgba").cast<U8>();
    if (rgba.ndim() != 3) throw py::value_error("rgba: expected shape (height, width, 4)");
    const int h = int(rgba.shape(0)), w = int(rgba.shape(1));
    py::object dict = r.attr("aovs");
    if (aovs && dict.is_none()) throw py::value_error("write_aov_exr: render with aovs=True");
    Framebuffer fb(w, h, aovs);
    copyInto(rgba, fb.rgba8, h, w, 4, "rgba");
    copyInto(r.attr("rgb").cast<F32>(), fb.rgb, h, w, 3, "rgb");
    if (aovs) {
        py::dict d = dict.cast<py::dict>();
        copyInto(d["t"].cast<F32>(), fb.t, h, w, 1, "t");
        copyInto(d["normal"].cast<F32>(), fb.normal, h, w, 3, "normal");
        copyInto(d["albedo"].cast<F32>(), fb.albedo, h, w, 3, "albedo");
        copyInto(d["shadow"].cast<F32>(), fb.shadow, h, w, 1, "shadow");
        copyInto(d["ao"].cast<F32>(), fb.ao, h, w, 1, "ao");
        copyInto(d["id"].cast<I32>(), fb.id, h, w, 1, "id");
        copyInto(d["steps"].cast<U32>(), fb.steps, h, w, 1, "steps");
        for (int k = 0; k < StageCount; ++k) {
            const std::string key = std::string("samples_") + stageName(k);
            copyInto(d[key.c_str()].cast<U32>(), fb.samples[k], h, w, 1, key.c_str());
        }
    }
    return fb;
}

}  // namespace

PYBIND11_MODULE(_image, m) {
    m.doc() = "Image files through sdfmarch::image (OpenImageIO)";
    m.def(
        "write_render",
        [](const std::string& path, const py::object& r) {
            Framebuffer fb = framebufferOf(r, false);
            py::gil_scoped_release nogil;
            writeImage(path, fb);
        },
        py::arg("path"), py::arg("render"));
    m.def(
        "write_rgba",
        [](const std::string& path, const U8& a) {
            if (a.ndim() != 3 || (a.shape(2) != 4 && a.shape(2) != 3))
                throw py::value_error("write_image: expected a uint8 array of shape (height, width, 3 or 4)");
            const int h = int(a.shape(0)), w = int(a.shape(1)), c = int(a.shape(2));
            std::vector<uint8_t> rgba(std::size_t(w) * h * 4, 255);
            for (std::size_t i = 0; i < std::size_t(w) * h; ++i) std::memcpy(&rgba[i * 4], a.data() + i * c, std::size_t(c));
            py::gil_scoped_release nogil;
            writeImage(path, w, h, rgba.data());
        },
        py::arg("path"), py::arg("array"));
    m.def(
        "write_aov_exr",
        [](const std::string& path, const py::object& r) {
            Framebuffer fb = framebufferOf(r, true);
            py::gil_scoped_release nogil;
            writeAovExr(path, fb);
        },
        py::arg("path"), py::arg("render"));
    m.def(
        "read_image",
        [](const std::string& path) {
            LoadedImage img;
            {
                py::gil_scoped_release nogil;
                img = readImage(path);
            }
            py::array_t<float> a({py::ssize_t(img.height), py::ssize_t(img.width), py::ssize_t(img.channels)});
            std::memcpy(a.mutable_data(), img.pixels.data(), img.pixels.size() * sizeof(float));
            return py::make_tuple(a, img.channelNames);
        },
        py::arg("path"));
}
