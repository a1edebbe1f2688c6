#pragma once
// The image library's entry points as one table, for programs that open
// libsdfmarch_image on first use (dlopen) instead of linking it: OpenImageIO
// and the some 260 shared libraries it pulls in then load only when a file is
// read or written (the CLI's --help, info, scenes and compare never do).
#include <cstddef>
#include <cstdint>
#include <string>

#include "sdfmarch/image.hpp"

namespace sdfmarch::detail {

struct ImageApi {
    int version;  // kImageApiVersion
    void (*writeImage)(const std::string&, const Framebuffer&);
    void (*writeRgba8)(const std::string&, int, int, const uint8_t*, std::size_t);
    void (*writeAovExr)(const std::string&, const Framebuffer&);
    void (*writeImageAndAov)(const std::string&, const std::string&, const Framebuffer&);
    bool (*formatHoldsFloat)(const std::string&);
    void (*checkWritableFormat)(const std::string&);
    LoadedImage (*readImage)(const std::string&);
};
constexpr int kImageApiVersion = 1;
constexpr const char* kImageApiSymbol = "sdfmarch_image_api_v1";

}  // namespace sdfmarch::detail

extern "C" const sdfmarch::detail::ImageApi* sdfmarch_image_api_v1();
