#include "sdfmarch/memory.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "sdfmarch/types.hpp"

namespace sdfmarch {

uint64_t framebufferBytes(int w, int h, bool withAovs, bool withSamples, int aa, bool floatColour) {
    const uint64_t n = uint64_t(w > 0 ? w : 0) * uint64_t(h > 0 ? h : 0);
    uint64_t perPixel = 4;                                      // rgba8
    if (floatColour || withAovs) perPixel += 3 * sizeof(float);  // rgb
    if (withAovs) perPixel += 9 * sizeof(float) + 2 * 4 + StageCount * 4;  // t, normal, albedo, shadow, ao, id, steps, samples
    uint64_t bytes = n * perPixel;
    if (withSamples) bytes += n * uint64_t(aa) * uint64_t(aa) * sizeof(SampleRecord);
    return bytes;
}

uint64_t imageStagingBytes(int w, int h, bool floatFormat, bool aovFile) {
    const uint64_t n = uint64_t(w > 0 ? w : 0) * uint64_t(h > 0 ? h : 0);
    return (floatFormat ? 0 : 3 * n) + (aovFile ? 18 * sizeof(float) * n : 0);
}

uint64_t availableMemoryBytes() {
    uint64_t avail = 0;
    std::ifstream f("/proc/meminfo");
    std::string key;
    uint64_t value = 0;
    while (f >> key >> value) {
        if (key == "MemAvailable:") {
            avail = value * 1024;
            break;
        }
        f.ignore(256, '\n');
    }
    if (avail == 0) {
        const long pages = ::sysconf(_SC_AVPHYS_PAGES), size = ::sysconf(_SC_PAGESIZE);
        if (pages > 0 && size > 0) avail = uint64_t(pages) * uint64_t(size);
    }
    for (int res : {RLIMIT_AS, RLIMIT_DATA}) {
        struct rlimit rl;
        if (::getrlimit(res, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY && (avail == 0 || uint64_t(rl.rlim_cur) < avail))
            avail = uint64_t(rl.rlim_cur);
    }
    return avail;
}

std::string bytesText(uint64_t bytes) {
    char buf[32];
    if (bytes >= 1000000000ull) std::snprintf(buf, sizeof buf, "%.1f GB", double(bytes) / 1e9);
    else if (bytes >= 1000000ull) std::snprintf(buf, sizeof buf, "%.0f MB", double(bytes) / 1e6);
    else std::snprintf(buf, sizeof buf, "%.0f kB", double(bytes) / 1e3);
    return buf;
}

void checkMemoryFits(uint64_t need, const std::string& what, const std::string& detail) {
    const uint64_t avail = availableMemoryBytes();
    if (avail == 0 || need <= avail) return;
    throw std::runtime_error("not enough memory: " + what + " needs about " + bytesText(need) +
                             (detail.empty() ? std::string() : " (" + detail + ")") + ", but " + bytesText(avail) +
                             " are available");
}

}  // namespace sdfmarch
