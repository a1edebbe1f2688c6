#include "scene_source.hpp"

#include <cctype>
#include <fstream>
#include <sstream>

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

bool FileWatch::changed() {
    if (path_.empty()) return false;
    std::ifstream f(path_, std::ios::binary);
    std::ostringstream s;
    if (f) s << f.rdbuf();
    const bool exists = bool(f);
    std::string now = s.str();
    const bool diff = !first_ && (now != last_ || exists != existed_);
    first_ = false;
    existed_ = exists;
    last_ = std::move(now);
    return diff;
}

}  // namespace sdfmarch::viewer
