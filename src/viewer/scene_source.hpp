#pragma once
// What the viewer shows: a built-in scene or a scene file. A SceneSource is a
// cheap value (a loaded file is shared and immutable), so each frame request
// carries its own and a reload never changes a frame being rendered.
#include <cstddef>
#include <memory>
#include <string>

#include "sdfmarch/builtin.hpp"
#include "sdfmarch/scene_file.hpp"

namespace sdfmarch::viewer {

class SceneSource {
public:
    static SceneSource builtin(SceneId id);
    // Loads a scene file; throws SceneError (file:line:column: what was expected).
    static SceneSource file(const std::string& path);
    // The scene file `path` whose contents are `text` (read by a FileWatch).
    static SceneSource fileText(const std::string& path, const std::string& text);
    const LoadedScene* loaded() const { return file_.get(); }
    bool isFile() const { return !path_.empty(); }
    const std::string& path() const { return path_; }  // the scene file ("" for a built-in scene)

    std::string name() const;         // "hero", or the file's scene name
    std::string commandArgs() const;  // what `sdfmarch render` needs to draw it: "--scene hero", "--scene-file PATH"
    Camera defaultCamera() const;     // the scene's (or the file's) camera
    // The file's settings over `s` (nothing for a built-in scene).
    void applySettings(RenderSettings& s) const;
    RenderStats render(const Camera& cam, const RenderSettings& s, const RenderTarget& t, const RenderOptions& o) const;

private:
    SceneId id_ = SceneId::Hero;
    std::string path_;
    std::shared_ptr<const LoadedScene> file_;
};

// The scene loader's limit on a file (LoadedScene::fromString refuses more).
constexpr std::size_t kMaxSceneFileBytes = std::size_t(64) << 20;

// Watches a scene file for edits. Each poll is one stat(): the file is read
// only when its modification time, size, inode or device changed, and only
// when it is a regular file of at most kMaxSceneFileBytes, opened
// non-blocking, so a FIFO, a device or a link to /dev/zero is reported, never
// read (the event thread that polls never blocks and its memory stays bounded).
class FileWatch {
public:
    enum class Change {
        None,      // as at the last poll (or the first poll, which only records the file)
        Contents,  // new contents: text()
        Problem,   // missing, not a regular file, too large or unreadable: problem() (reported once per change)
    };
    explicit FileWatch(std::string path = "");
    Change poll();
    const std::string& text() const { return last_; }        // the contents read last
    const std::string& problem() const { return problem_; }  // "PATH: what is wrong"
    int reads() const { return reads_; }                     // how many times the file was opened and read

private:
    struct Signature {
        bool exists = false;
        unsigned long long dev = 0, ino = 0, mode = 0;
        long long size = 0, mtimeSec = 0, mtimeNsec = 0;
        bool operator==(const Signature& o) const {
            return exists == o.exists && dev == o.dev && ino == o.ino && mode == o.mode && size == o.size &&
                   mtimeSec == o.mtimeSec && mtimeNsec == o.mtimeNsec;
        }
    };
    bool read(std::string& out);  // false: problem_ says why
    std::string path_, last_, problem_;
    Signature sig_;
    bool first_ = true, lastOk_ = false;
    int reads_ = 0;
};

}  // namespace sdfmarch::viewer
