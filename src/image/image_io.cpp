#include "sdfmarch/image.hpp"

#include "image_api.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

namespace sdfmarch {

namespace OIIO = OIIO_NAMESPACE;

namespace {

std::string errnoText(int e) { return std::string(std::strerror(e)) + " (errno " + std::to_string(e) + ")"; }

// geterror() clears the message it returns: read it once.
std::string globalError() { return OIIO::geterror(); }

std::unique_ptr<OIIO::ImageOutput> createOutput(const std::string& path) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) {
        const std::string why = globalError();
        throw std::runtime_error("cannot write '" + path + "': unknown or unsupported image format" +
                                 (why.empty() ? std::string() : " (" + why + ")"));
    }
    return out;
}

constexpr int kPngCompressionLevel = 1;

bool holdsFloat(OIIO::ImageOutput& out) {
    const std::string fmt = out.format_name();
    return fmt == "openexr" || fmt == "hdr" || fmt == "tiff" || fmt == "fits" || fmt == "pfm";
}

// ------------------------------------------------------------ temp files and signals
//
// A finished image is written to a temp file created exclusively (mkstemp) in
// the target's directory, flushed to disk, then renamed over the target. While
// temp files exist, SIGINT, SIGTERM and SIGHUP unlink them first where the
// signal would end the process: its default disposition, or a handler
// installed with SA_RESETHAND (a one-shot handler that ends the process, as
// the CLI's stop report for --frames and MPI jobs is). The paths sit in static
// buffers the handler reads without allocating; then the previous disposition
// is restored and the signal raised again, so such a handler still runs. An
// ignored signal stays ignored, and a program's own lasting handler (Python's
// SIGINT) stays its own. SIGXFSZ is ignored while writing, where it was at its
// default (ending the process): a file-size limit then fails the write with
// EFBIG, reported like a full disk, and the temp file is removed.

constexpr int kTempSlots = 4;
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
char gTempPath[kTempSlots][PATH_MAX];
volatile sig_atomic_t gTempUsed[kTempSlots];
struct sigaction gOldAction[3], gOldXfsz;
bool gInstalled[3], gXfszIgnored = false;
int gHandlerDepth = 0;  // guarded by gSignalMutex
std::mutex gSignalMutex;

std::atomic<int> gCreating{0}, gDeferredSignal{0};  // lock-free: safe in a handler
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");

extern "C" void cleanupTempsAndReraise(int sig) {
    gDeferredSignal.store(sig);
    if (gCreating.load()) return;  // the creating thread finishes the job (TempFile)
    for (int i = 0; i < kTempSlots; ++i)
        if (gTempUsed[i]) ::unlink(gTempPath[i]);
    for (int k = 0; k < 3; ++k)
        if (kSignals[k] == sig) ::sigaction(sig, &gOldAction[k], nullptr);
    ::raise(sig);  // delivered when this handler returns, to the restored disposition
}

// True when the disposition `a` ends the process on the signal: the default,
// or a one-shot handler (SA_RESETHAND).
bool endsTheProcess(const struct sigaction& a) {
    if (a.sa_flags & SA_RESETHAND) return (a.sa_flags & SA_SIGINFO) || a.sa_handler != SIG_IGN;
    return !(a.sa_flags & SA_SIGINFO) && a.sa_handler == SIG_DFL;
}

// Keeps the cleanup handler installed while at least one guard lives.
class SignalGuard {
public:
    SignalGuard() {
        std::lock_guard<std::mutex> lock(gSignalMutex);
        if (gHandlerDepth++ > 0) return;
        struct sigaction sa;
        std::memset(&sa, 0, sizeof sa);
        sa.sa_handler = cleanupTempsAndReraise;
        sigfillset(&sa.sa_mask);
        for (int k = 0; k < 3; ++k) {
            gInstalled[k] = ::sigaction(kSignals[k], nullptr, &gOldAction[k]) == 0 && endsTheProcess(gOldAction[k]) &&
                            ::sigaction(kSignals[k], &sa, nullptr) == 0;
        }
        struct sigaction ign;
        std::memset(&ign, 0, sizeof ign);
        ign.sa_handler = SIG_IGN;
        gXfszIgnored = ::sigaction(SIGXFSZ, nullptr, &gOldXfsz) == 0 && !(gOldXfsz.sa_flags & SA_SIGINFO) &&
                       gOldXfsz.sa_handler == SIG_DFL && ::sigaction(SIGXFSZ, &ign, nullptr) == 0;
    }
    ~SignalGuard() {
        std::lock_guard<std::mutex> lock(gSignalMutex);
        if (--gHandlerDepth > 0) return;
        for (int k = 0; k < 3; ++k)
            if (gInstalled[k]) ::sigaction(kSignals[k], &gOldAction[k], nullptr);
        if (gXfszIgnored) ::sigaction(SIGXFSZ, &gOldXfsz, nullptr);
    }
    SignalGuard(const SignalGuard&) = delete;
    SignalGuard& operator=(const SignalGuard&) = delete;
};

int claimSlot(const std::string& path) {
    std::lock_guard<std::mutex> lock(gSignalMutex);
    for (int i = 0; i < kTempSlots; ++i)
        if (!gTempUsed[i]) {
            std::memcpy(gTempPath[i], path.c_str(), path.size() + 1);
            gTempUsed[i] = 1;
            return i;
        }
    return -1;  // more than kTempSlots files at once: no signal cleanup for this one
}
void releaseSlot(int i) {
    if (i < 0) return;
    std::lock_guard<std::mutex> lock(gSignalMutex);
    gTempUsed[i] = 0;
}

mode_t processUmask() {
    std::ifstream f("/proc/self/status");
    std::string key;
    while (f >> key) {
        if (key == "Umask:") {
            std::string v;
            f >> v;
            return mode_t(std::strtoul(v.c_str(), nullptr, 8));
        }
        f.ignore(4096, '\n');
    }
    return 022;
}

std::string dirOf(const std::string& path) {
    const auto slash = path.find_last_of('/');
    if (slash == std::string::npos) return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

// An exclusively created temp file beside `path`; unlinked unless commit() ran.
class TempFile {
public:
    explicit TempFile(const std::string& path) : path_(path) {
        const auto slash = path.find_last_of('/');
        const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
        std::string tmpl = dirOf(path) + "/" + detail::tempPrefix(base) + "XXXXXX";
        if (tmpl.size() >= PATH_MAX) throw std::runtime_error("cannot write '" + path + "': the path is too long");
        // A signal that comes (on any thread) while the file is created but
        // not yet recorded is deferred to here, so no temp file is missed.
        gCreating.fetch_add(1);
        fd_ = ::mkstemp(&tmpl[0]);
        const int e = errno;
        if (fd_ >= 0) slot_ = claimSlot(tmpl);
        gCreating.fetch_sub(1);
        if (const int sig = gDeferredSignal.load()) cleanupTempsAndReraise(sig);
        if (fd_ < 0)
            throw std::runtime_error("cannot write '" + path + "': cannot create a temp file in '" + dirOf(path) +
                                     "': " + errnoText(e));
        tmp_ = tmpl;
    }
    ~TempFile() {
        if (fd_ >= 0) ::close(fd_);
        if (!committed_) ::unlink(tmp_.c_str());
        releaseSlot(slot_);
    }
    TempFile(const TempFile&) = delete;
    TempFile& operator=(const TempFile&) = delete;

    int fd() const { return fd_; }
    const std::string& target() const { return path_; }
    [[noreturn]] void fail(const std::string& what) const {
        throw std::runtime_error("cannot write '" + path_ + "': " + what);
    }

    // Permissions as a new file would get them (or the replaced regular
    // file's read and write bits: never execute, setuid, setgid or sticky;
    // a symlink is replaced, not followed, so its target's mode is not
    // copied), then the data flushed to disk and the descriptor closed, each checked.
    void finish() {
        struct stat st;
        const mode_t mode = ::lstat(path_.c_str(), &st) == 0 && S_ISREG(st.st_mode) ? (st.st_mode & 0666)
                                                                                     : (0666 & ~processUmask());
        if (::fchmod(fd_, mode) != 0) fail("cannot set the permissions of the temp file: " + errnoText(errno));
        if (::fsync(fd_) != 0) fail("flush to disk failed: " + errnoText(errno));
        const int fd = fd_;
        fd_ = -1;
        if (::close(fd) != 0) fail("close failed: " + errnoText(errno));
    }
    void commit() {
        if (::rename(tmp_.c_str(), path_.c_str()) != 0)
            fail("rename of the finished temp file '" + tmp_ + "' failed: " + errnoText(errno));
        committed_ = true;
        // The rename itself reaches the disk with the directory.
        const int dfd = ::open(dirOf(path_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (dfd >= 0) {
            ::fsync(dfd);  // best effort: the file is complete and in place either way
            ::close(dfd);
        }
    }

private:
    std::string path_, tmp_;
    int fd_ = -1;
    int slot_ = -1;
    bool committed_ = false;
};

// ------------------------------------------------------------ checked writes

// OpenImageIO's writers do not all check what their stream reports; this
// proxy does the writes itself with pwrite(2) and keeps the first error.
class FdOutput final : public OIIO::Filesystem::IOProxy {
public:
    explicit FdOutput(int fd) : IOProxy("", IOProxy::Write), fd_(fd) {}
    const char* proxytype() const override { return "sdfmarch-fd"; }
    size_t write(const void* buf, size_t n) override {
        const size_t done = pwrite(buf, n, m_pos);
        m_pos += int64_t(done);
        return done;
    }
    size_t pwrite(const void* buf, size_t n, int64_t offset) override {
        const char* p = static_cast<const char*>(buf);
        size_t done = 0;
        while (done < n) {
            const ssize_t w = ::pwrite(fd_, p + done, n - done, off_t(offset) + off_t(done));
            if (w < 0 && errno == EINTR) continue;
            if (w <= 0) {
                if (!errno_) errno_ = w < 0 ? errno : ENOSPC;
                break;
            }
            done += size_t(w);
        }
        const int64_t end = offset + int64_t(done);
        if (end > size_) size_ = end;
        return done;
    }
    size_t read(void* buf, size_t n) override {
        const size_t got = pread(buf, n, m_pos);
        m_pos += int64_t(got);
        return got;
    }
    size_t pread(void* buf, size_t n, int64_t offset) override {
        const ssize_t r = ::pread(fd_, buf, n, off_t(offset));
        return r < 0 ? 0 : size_t(r);
    }
    size_t size() const override { return size_t(size_); }
    int error() const { return errno_; }

private:
    int fd_;
    int64_t size_ = 0;
    int errno_ = 0;
};

// Copies `n` bytes to `fd` with checked writes; returns 0 or the errno.
int writeAll(int fd, const char* p, size_t n) {
    while (n > 0) {
        const ssize_t w = ::write(fd, p, n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) return w < 0 ? errno : ENOSPC;
        p += w;
        n -= size_t(w);
    }
    return 0;
}

// Encodes one image into `tmp`: through FdOutput where the format takes an
// I/O proxy; otherwise into an anonymous memory file OpenImageIO opens by
// name, whose bytes are then copied with checked writes.
void encode(TempFile& tmp, OIIO::ImageOutput& out, const OIIO::ImageSpec& spec, OIIO::TypeDesc type, const void* data) {
    auto oiioFail = [&](const char* what) {
        const std::string e = out.geterror();  // read once: it clears itself
        tmp.fail(e.empty() ? std::string(what) : std::string(what) + ": " + e);
    };
    if (out.supports("ioproxy")) {
        FdOutput proxy(tmp.fd());
        if (!out.set_ioproxy(&proxy)) oiioFail("the writer refused its output stream");
        const bool opened = out.open(tmp.target(), spec);
        if (!opened) {
            if (proxy.error()) tmp.fail("write failed: " + errnoText(proxy.error()));
            oiioFail("cannot open for writing");
        }
        const bool wrote = out.write_image(type, data);
        const bool closed = out.close();
        if (proxy.error()) tmp.fail("write failed: " + errnoText(proxy.error()));
        if (!wrote) oiioFail("write failed");
        if (!closed) oiioFail("close failed");
        return;
    }
    const int mfd = ::memfd_create("sdfmarch-image", MFD_CLOEXEC);
    if (mfd < 0) tmp.fail("cannot create a memory file for the encoder: " + errnoText(errno));
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{mfd};
    const std::string name = "/proc/self/fd/" + std::to_string(mfd);
    if (!out.open(name, spec)) oiioFail("cannot open for writing");
    const bool wrote = out.write_image(type, data);
    if (!out.close() || !wrote) oiioFail(wrote ? "close failed" : "write failed");
    struct stat st;
    if (::fstat(mfd, &st) != 0) tmp.fail("cannot read back the encoded image: " + errnoText(errno));
    std::vector<char> bytes(size_t(st.st_size));
    size_t got = 0;
    while (got < bytes.size()) {
        const ssize_t r = ::pread(mfd, bytes.data() + got, bytes.size() - got, off_t(got));
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) tmp.fail("cannot read back the encoded image");
        got += size_t(r);
    }
    if (const int e = writeAll(tmp.fd(), bytes.data(), bytes.size())) tmp.fail("write failed: " + errnoText(e));
}

// One file to write: its writer, spec and pixels (owned here when converted).
struct Pending {
    std::string path;
    std::unique_ptr<OIIO::ImageOutput> out;
    OIIO::ImageSpec spec;
    OIIO::TypeDesc type;
    const void* data = nullptr;
    std::vector<uint8_t> bytes;
    std::vector<float> floats;
};

// Writes every file to its temp, then renames them all: a failure anywhere
// before the renames leaves every old file in place.
void writeAllWhole(std::vector<Pending>& files) {
    SignalGuard guard;
    std::vector<std::unique_ptr<TempFile>> temps;
    for (Pending& f : files) {
        temps.push_back(std::make_unique<TempFile>(f.path));
        encode(*temps.back(), *f.out, f.spec, f.type, f.data);
        temps.back()->finish();
    }
    for (auto& t : temps) t->commit();
}

Pending rgba8File(const std::string& path, int width, int height, const uint8_t* rgba8, std::size_t stride,
                  std::unique_ptr<OIIO::ImageOutput> out = nullptr) {
    if (width < 1 || height < 1 || !rgba8)
        throw std::invalid_argument("writeImage: an image needs a buffer and a size of at least 1x1");
    const std::size_t rowBytes = stride ? stride : std::size_t(width) * 4;
    if (rowBytes < std::size_t(width) * 4)
        throw std::invalid_argument("writeImage: stride " + std::to_string(stride) + " is below width * 4");
    Pending f;
    f.path = path;
    f.out = out ? std::move(out) : createOutput(path);
    f.bytes.resize(std::size_t(width) * std::size_t(height) * 3);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            for (int k = 0; k < 3; ++k)
                f.bytes[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3 + std::size_t(k)] =
                    rgba8[std::size_t(y) * rowBytes + std::size_t(x) * 4 + std::size_t(k)];
    f.spec = OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::UINT8);
    // zlib's fastest level: at 1280x720 it encodes in 27 ms of CPU against
    // 61 ms at the default 6, for a file 1.4x larger (251 against 177 kB);
    // the frame renders in about 40 ms (docs/outputs.md).
    f.spec.attribute("png:compressionLevel", kPngCompressionLevel);
    f.type = OIIO::TypeDesc::UINT8;
    f.data = f.bytes.data();
    return f;
}

Pending colourFile(const std::string& path, const Framebuffer& fb) {
    auto out = createOutput(path);
    if (!holdsFloat(*out)) return rgba8File(path, fb.width, fb.height, fb.rgba8.data(), 0, std::move(out));
    // 8-bit formats get the contract's rounding from the RGBA buffer; float formats the linear colour.
    if (fb.rgb.size() != std::size_t(fb.width) * std::size_t(fb.height) * 3)
        throw std::invalid_argument("writeImage: '" + path +
                                    "' holds float colour, but the framebuffer has none (made without floatColour)");
    Pending f;
    f.path = path;
    f.out = std::move(out);
    f.spec = OIIO::ImageSpec(fb.width, fb.height, 3, OIIO::TypeDesc::FLOAT);
    f.type = OIIO::TypeDesc::FLOAT;
    f.data = fb.rgb.data();
    return f;
}

Pending aovFile(const std::string& path, const Framebuffer& fb) {
    if (!fb.hasAovs()) throw std::invalid_argument("writeAovExr: the framebuffer has no per-pixel channels");
    if (fb.rgb.empty()) throw std::invalid_argument("writeAovExr: the framebuffer has no float colour");
    Pending f;
    f.path = path;
    f.out = createOutput(path);
    if (std::string(f.out->format_name()) != "openexr")
        throw std::runtime_error("cannot write '" + path + "': AOV files are OpenEXR (.exr)");
    const std::vector<std::string> names = {"R", "G", "B", "Z", "N.x", "N.y", "N.z", "albedo.R", "albedo.G", "albedo.B",
                                            "ao", "shadow", "steps", "id", "samples.primary", "samples.normal",
                                            "samples.shadow", "samples.ao"};
    const int nc = int(names.size());
    const std::size_t n = std::size_t(fb.width) * std::size_t(fb.height);
    f.floats.resize(n * std::size_t(nc));
    for (std::size_t i = 0; i < n; ++i) {
        float* p = &f.floats[i * std::size_t(nc)];
        float v[] = {fb.rgb[i * 3], fb.rgb[i * 3 + 1], fb.rgb[i * 3 + 2], fb.t[i], fb.normal[i * 3], fb.normal[i * 3 + 1],
                     fb.normal[i * 3 + 2], fb.albedo[i * 3], fb.albedo[i * 3 + 1], fb.albedo[i * 3 + 2], fb.ao[i],
                     fb.shadow[i], float(fb.steps[i]), float(fb.id[i]), float(fb.samples[StagePrimary][i]),
                     float(fb.samples[StageNormal][i]), float(fb.samples[StageShadow][i]), float(fb.samples[StageAO][i])};
        for (int k = 0; k < nc; ++k) p[k] = v[k];
    }
    f.spec = OIIO::ImageSpec(fb.width, fb.height, nc, OIIO::TypeDesc::FLOAT);
    f.spec.channelnames = names;
    f.spec.z_channel = 3;
    f.type = OIIO::TypeDesc::FLOAT;
    f.data = f.floats.data();
    return f;
}

void writePending(std::vector<Pending>&& files) {
    try {
        writeAllWhole(files);
    } catch (const std::bad_alloc&) {
        throw std::runtime_error("cannot write '" + files.front().path + "': out of memory while encoding");
    }
}
}  // namespace

void checkWritableFormat(const std::string& path) { createOutput(path); }

bool formatHoldsFloat(const std::string& path) { return holdsFloat(*createOutput(path)); }

void writeImage(const std::string& path, const Framebuffer& fb) {
    std::vector<Pending> files;
    files.push_back(colourFile(path, fb));
    writePending(std::move(files));
}

void writeImage(const std::string& path, int width, int height, const uint8_t* rgba8, std::size_t stride) {
    std::vector<Pending> files;
    files.push_back(rgba8File(path, width, height, rgba8, stride));
    writePending(std::move(files));
}

void writeAovExr(const std::string& path, const Framebuffer& fb) {
    std::vector<Pending> files;
    files.push_back(aovFile(path, fb));
    writePending(std::move(files));
}

void writeImageAndAov(const std::string& path, const std::string& aovPath, const Framebuffer& fb) {
    std::vector<Pending> files;
    files.push_back(colourFile(path, fb));
    files.push_back(aovFile(aovPath, fb));
    writePending(std::move(files));
}

int LoadedImage::channelIndex(const std::string& name) const {
    for (std::size_t i = 0; i < channelNames.size(); ++i)
        if (channelNames[i] == name) return int(i);
    return -1;
}

namespace {
uint32_t crc32Of(const unsigned char* p, std::size_t n, uint32_t crc = 0) {
    static const auto table = [] {
        std::vector<uint32_t> t(256);
        for (uint32_t i = 0; i < 256; ++i) {
            uint32_t c = i;
            for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[i] = c;
        }
        return t;
    }();
    crc = ~crc;
    for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
    return ~crc;
}

// libpng reports a damaged file by printing "libpng error: ..." to stderr
// itself before OpenImageIO sees the failure. A PNG file is therefore walked
// chunk by chunk first (lengths, CRCs, an IEND at the end), and a damaged one
// is refused here with what is wrong, before libpng reads it.
void checkPngChunks(const std::string& path, std::ifstream& f) {
    auto bad = [&](const std::string& why) { throw std::runtime_error("cannot read '" + path + "': " + why); };
    std::vector<unsigned char> data;
    long long at = 8;
    for (int chunk = 0;; ++chunk) {
        unsigned char head[8];
        if (!f.read(reinterpret_cast<char*>(head), 8))
            bad("the PNG file is truncated (it ends at byte " + std::to_string(at) + ", before its IEND chunk)");
        const uint32_t len = uint32_t(head[0]) << 24 | uint32_t(head[1]) << 16 | uint32_t(head[2]) << 8 | head[3];
        const std::string type(reinterpret_cast<const char*>(head + 4), 4);
        if (len > 0x7FFFFFFFu) bad("the PNG file is damaged (chunk " + std::to_string(chunk) + " has a length of " +
                                   std::to_string(len) + " bytes)");
        data.resize(std::size_t(len) + 4);
        std::memcpy(data.data(), head + 4, 4);
        unsigned char crc[4];
        if (!f.read(reinterpret_cast<char*>(data.data() + 4), std::streamsize(len)) ||
            !f.read(reinterpret_cast<char*>(crc), 4))
            bad("the PNG file is truncated (it ends inside its " + type + " chunk at byte " + std::to_string(at) + ")");
        const uint32_t want = uint32_t(crc[0]) << 24 | uint32_t(crc[1]) << 16 | uint32_t(crc[2]) << 8 | crc[3];
        if (crc32Of(data.data(), data.size()) != want)
            bad("the PNG file is damaged (the CRC of its " + type + " chunk at byte " + std::to_string(at) +
                " does not match)");
        at += 12 + (long long)len;
        if (type == "IEND") return;
    }
}
}  // namespace

LoadedImage readImage(const std::string& path) {
    {
        std::ifstream f(path, std::ios::binary);
        static const unsigned char kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
        unsigned char sig[8];
        f.read(reinterpret_cast<char*>(sig), 8);
        const std::size_t got = f ? 8 : std::size_t(f.gcount());
        if (got > 0 && std::memcmp(sig, kSig, got) == 0) {
            if (got < 8) throw std::runtime_error("cannot read '" + path + "': the PNG file is truncated (" +
                                                  std::to_string(got) + " bytes)");
            checkPngChunks(path, f);
        }
    }
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        const std::string why = globalError();
        throw std::runtime_error("cannot read '" + path + "': " + (why.empty() ? "cannot open" : why));
    }
    const OIIO::ImageSpec& spec = in->spec();
    LoadedImage img;
    img.width = spec.width;
    img.height = spec.height;
    img.channels = spec.nchannels;
    img.channelNames = spec.channelnames;
    img.pixels.resize(std::size_t(img.width) * std::size_t(img.height) * std::size_t(img.channels));
    if (!in->read_image(0, 0, 0, -1, OIIO::TypeDesc::FLOAT, img.pixels.data())) {
        const std::string why = in->geterror();
        throw std::runtime_error("cannot read '" + path + "': " + (why.empty() ? "read failed" : why));
    }
    in->close();
    return img;
}

}  // namespace sdfmarch

extern "C" __attribute__((visibility("default"))) const sdfmarch::detail::ImageApi* sdfmarch_image_api_v1() {
    using namespace sdfmarch;
    static const detail::ImageApi api = {
        detail::kImageApiVersion,
        static_cast<void (*)(const std::string&, const Framebuffer&)>(&writeImage),
        static_cast<void (*)(const std::string&, int, int, const uint8_t*, std::size_t)>(&writeImage),
        &writeAovExr,
        &writeImageAndAov,
        &formatHoldsFloat,
        &checkWritableFormat,
        &readImage,
    };
    return &api;
}
