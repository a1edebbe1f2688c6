// The CLI's image files: libsdfmarch_image is opened on first use (dlopen),
// not linked, so commands that write no file never load OpenImageIO and its
// some 260 shared libraries (0.3-0.5 s at every start). These definitions
// stand in for the ones of sdfmarch/image.hpp the CLI calls and forward to
// the library's table (src/image/image_api.hpp).
#include <dlfcn.h>

#include <mutex>
#include <stdexcept>
#include <string>

#include "../image/image_api.hpp"
#include "sdfmarch/types.hpp"

namespace sdfmarch {

namespace {

constexpr const char* kLibrary = SDFMARCH_IMAGE_SONAME;  // libsdfmarch_image.so.<SOVERSION> (CMakeLists.txt)

const detail::ImageApi& api() {
    static const detail::ImageApi* table = nullptr;
    static std::once_flag once;
    static std::string failure;
    std::call_once(once, [] {
        // The executable's RUNPATH ($ORIGIN/../lib when installed, the build
        // tree otherwise) first; then beside libsdfmarch, where it is installed.
        void* h = ::dlopen(kLibrary, RTLD_NOW | RTLD_LOCAL);
        std::string why = h ? "" : ::dlerror();
        if (!h) {
            Dl_info info;
            if (::dladdr(reinterpret_cast<void*>(&bestIsa), &info) && info.dli_fname) {
                std::string dir = info.dli_fname;
                const auto slash = dir.find_last_of('/');
                dir = slash == std::string::npos ? "." : dir.substr(0, slash);
                h = ::dlopen((dir + "/" + kLibrary).c_str(), RTLD_NOW | RTLD_LOCAL);
                if (!h) why += "; " + std::string(::dlerror());
            }
        }
        if (!h) {
            failure = std::string("cannot load the image library ") + kLibrary + ": " + why;
            return;
        }
        using Getter = const detail::ImageApi* (*)();
        auto get = reinterpret_cast<Getter>(::dlsym(h, detail::kImageApiSymbol));
        const detail::ImageApi* t = get ? get() : nullptr;
        if (!t || t->version != detail::kImageApiVersion) {
            failure = std::string(kLibrary) + " has no " + detail::kImageApiSymbol + " table of version " +
                      std::to_string(detail::kImageApiVersion) + " (a mismatched install?)";
            return;
        }
        table = t;
    });
    if (!table) throw std::runtime_error(failure);
    return *table;
}

}  // namespace

void writeImage(const std::string& path, const Framebuffer& fb) { api().writeImage(path, fb); }
void writeImage(const std::string& path, int width, int height, const uint8_t* rgba8, std::size_t stride) {
    api().writeRgba8(path, width, height, rgba8, stride);
}
void writeAovExr(const std::string& path, const Framebuffer& fb) { api().writeAovExr(path, fb); }
void writeImageAndAov(const std::string& path, const std::string& aovPath, const Framebuffer& fb) {
    api().writeImageAndAov(path, aovPath, fb);
}
bool formatHoldsFloat(const std::string& path) { return api().formatHoldsFloat(path); }
void checkWritableFormat(const std::string& path) { api().checkWritableFormat(path); }
LoadedImage readImage(const std::string& path) { return api().readImage(path); }

}  // namespace sdfmarch
