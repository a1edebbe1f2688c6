#pragma once
// The image library's entry points as one table, for programs that open
// libsdfmarch_image on first use (dlopen) instead of linking it: OpenImageIO
// and the some 260 shared libraries it pulls in then load only when a file is
// read or written (the CLI's --help, info, scenes and compare never do).
#include <cstddef>
#include <cstdint>
#include <cstdio>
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

// The temp file a write of `base` (a file name without its directory) goes
// through is tempPrefix(base) + six characters of mkstemp's [A-Za-z0-9],
// beside the target. A name too long for the file name limit with the 20
// characters added keeps its first bytes and gets a hash of the whole name,
// so the temp name fits wherever the name itself does and stays the name's own.
constexpr std::size_t kNameMax = 255;  // NAME_MAX of Linux file systems
constexpr const char* kTempMark = ".sdfmarch-tmp-";
constexpr std::size_t kTempMarkSize = 14;
constexpr std::size_t kTempRandom = 6;
inline std::string tempPrefix(const std::string& base) {
    if (base.size() + kTempMarkSize + kTempRandom <= kNameMax) return base + kTempMark;
    std::uint32_t h = 2166136261u;  // FNV-1a
    for (unsigned char c : base) h = (h ^ c) * 16777619u;
    char hex[10];
    std::snprintf(hex, sizeof hex, "~%08x", unsigned(h));
    return base.substr(0, kNameMax - kTempMarkSize - kTempRandom - 9) + hex + kTempMark;
}
// True when `name` is `prefix` (a tempPrefix) and six characters of mkstemp's.
inline bool isTempWithPrefix(const std::string& name, const std::string& prefix) {
    if (name.size() != prefix.size() + kTempRandom || name.compare(0, prefix.size(), prefix) != 0) return false;
    for (std::size_t i = prefix.size(); i < name.size(); ++i) {
        const char c = name[i];
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))) return false;
    }
    return true;
}
// True when `name` is a temp file of a write of `base`.
inline bool isTempOf(const std::string& name, const std::string& base) { return isTempWithPrefix(name, tempPrefix(base)); }

}  // namespace sdfmarch::detail

extern "C" const sdfmarch::detail::ImageApi* sdfmarch_image_api_v1();
