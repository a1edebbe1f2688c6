#pragma once
// What a render's buffers and files need in memory, and what the machine can
// give, so a frame too large for the machine is refused before any work
// instead of failing (or being killed) after it.
#include <cstdint>
#include <string>

namespace sdfmarch {

// Bytes a Framebuffer(w, h, withAovs, withSamples, aa, floatColour) holds:
// 4 a pixel of 8-bit colour, 12 of float colour, 60 of per-pixel channels,
// sizeof(SampleRecord) a sample of records.
uint64_t framebufferBytes(int w, int h, bool withAovs, bool withSamples, int aa, bool floatColour);

// Bytes the image writers stage besides the framebuffer: an 8-bit file's RGB
// copy (3 a pixel; none for a float format), an AOV file's 18 float
// channels (72 a pixel).
uint64_t imageStagingBytes(int w, int h, bool floatFormat, bool aovFile);

// Memory the process can still have: MemAvailable of /proc/meminfo (or
// sysconf's available pages), lowered by RLIMIT_AS and RLIMIT_DATA; 0 when
// unknown.
uint64_t availableMemoryBytes();

// "40.5 GB" (10^9 bytes), "812 MB".
std::string bytesText(uint64_t bytes);

// Throws std::runtime_error when `need` bytes exceed availableMemoryBytes():
// "not enough memory: <what> needs about <need> (<detail>), but <avail> are available".
void checkMemoryFits(uint64_t need, const std::string& what, const std::string& detail = "");

}  // namespace sdfmarch
