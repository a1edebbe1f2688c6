#include "scene_source.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>

namespace sdfmarch::viewer {

SceneSource SceneSource::builtin(SceneId id) {
    SceneSource s;
    s.id_ = id;
    return s;
}

SceneSource SceneSource::file(const std::string& path) {
    SceneSource s;
    s.file_ = std::make_shared<const LoadedScene>(LoadedScene::fromFile(path));
    s.path_ = path;
    return s;
}

SceneSource SceneSource::fileText(const std::string& path, const std::string& text) {
    SceneSource s;
    s.file_ = std::make_shared<const LoadedScene>(LoadedScene::fromString(text, path));
    s.path_ = path;
    return s;
}

namespace {
std::string shellWord(const std::string& w) {
    bool plain = !w.empty();
    for (char c : w)
        plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || std::string("_./-=,:+").find(c) != std::string::npos);
    if (plain) return w;
    std::string q = "'";
    for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}
}  // namespace

std::string SceneSource::name() const {
    if (file_) return file_->name();
    return sceneName(id_);
}

std::string SceneSource::commandArgs() const {
    if (isFile()) return "--scene-file " + shellWord(path_);
    return std::string("--scene ") + sceneName(id_);
}

Camera SceneSource::defaultCamera() const {
    if (file_) return file_->camera();
    return sdfmarch::defaultCamera(id_);
}

void SceneSource::applySettings(RenderSettings& s) const {
    if (file_) file_->applySettings(s);
}

RenderStats SceneSource::render(const Camera& cam, const RenderSettings& s, const RenderTarget& t,
                                const RenderOptions& o) const {
    if (file_) return sdfmarch::render(*file_, cam, s, t, o);
    return renderBuiltin(id_, cam, s, t, o);
}

FileWatch::FileWatch(std::string path) : path_(std::move(path)) {}

namespace {
std::string sizeText(long long bytes) { return std::to_string(bytes >> 20) + " MB"; }
}  // namespace

bool FileWatch::read(std::string& out) {
    // O_NONBLOCK: opening a FIFO that appeared since the stat does not wait for a writer.
    const int fd = ::open(path_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) {
        problem_ = path_ + ": cannot open the scene file (" + std::strerror(errno) + ")";
        return false;
    }
    ++reads_;
    struct stat st {};
    bool ok = ::fstat(fd, &st) == 0;
    if (!ok) problem_ = path_ + ": cannot read the scene file (" + std::strerror(errno) + ")";
    else if (!S_ISREG(st.st_mode)) problem_ = path_ + ": not a regular file (it is not read)", ok = false;
    else if (std::size_t(st.st_size) > kMaxSceneFileBytes)
        problem_ = path_ + ": the file is larger than " + sizeText(kMaxSceneFileBytes), ok = false;
    out.clear();
    if (ok) {
        out.reserve(std::size_t(st.st_size));
        char buf[1 << 16];
        for (;;) {  // at most kMaxSceneFileBytes + 1 bytes, whatever the file grows to meanwhile
            const ssize_t n = ::read(fd, buf, sizeof buf);
            if (n < 0 && errno == EINTR) continue;
            if (n < 0) {
                problem_ = path_ + ": cannot read the scene file (" + std::strerror(errno) + ")";
                ok = false;
                break;
            }
            if (n == 0) break;
            out.append(buf, std::size_t(n));
            if (out.size() > kMaxSceneFileBytes) {
                problem_ = path_ + ": the file is larger than " + sizeText(kMaxSceneFileBytes);
                ok = false;
                break;
            }
        }
    }
    ::close(fd);
    if (!ok) out.clear();
    return ok;
}

FileWatch::Change FileWatch::poll() {
    if (path_.empty()) return Change::None;
    struct stat st {};
    Signature now;
    if (::stat(path_.c_str(), &st) == 0) {
        now.exists = true;
        now.dev = st.st_dev;
        now.ino = st.st_ino;
        now.mode = st.st_mode & S_IFMT;
        now.size = st.st_size;
        now.mtimeSec = st.st_mtim.tv_sec;
        now.mtimeNsec = st.st_mtim.tv_nsec;
    }
    const bool first = first_;
    first_ = false;
    if (!first && now == sig_) return Change::None;
    sig_ = now;
    std::string text;
    bool ok = false;
    if (!now.exists) problem_ = path_ + ": the scene file is missing";
    else if (!S_ISREG(mode_t(now.mode))) problem_ = path_ + ": not a regular file (it is not read)";
    else if (std::size_t(now.size) > kMaxSceneFileBytes)
        problem_ = path_ + ": the file is larger than " + sizeText(kMaxSceneFileBytes);
    else ok = read(text);
    if (!ok) {
        lastOk_ = false;
        last_.clear();
        return first ? Change::None : Change::Problem;
    }
    const bool same = lastOk_ && text == last_;  // touched, or written back as it was
    last_ = std::move(text);
    lastOk_ = true;
    problem_.clear();
    return first || same ? Change::None : Change::Contents;
}

}  // namespace sdfmarch::viewer
