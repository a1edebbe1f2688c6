#pragma once
// `sdfmarch render --frames A:B` (an orbit sweep written to a file-name
// pattern) and `render` inside an MPI job (frames, or one frame's bands of
// rows, shared among the ranks). The work sharing is src/mpi/cluster.hpp.
#include <string>

#include <CLI/CLI.hpp>

#include "options.hpp"
#include "sdfmarch/camera.hpp"

namespace sdfmarch::cli {

// "A:B": frames A to B, both included, 0 <= A <= B.
struct FrameRange {
    int first = 0, last = 0;
    int count() const { return last - first + 1; }
    static FrameRange parse(const std::string& text);  // throws std::invalid_argument naming --frames
};

// A file name with exactly one integer conversion: %d, %i or %u with an
// optional 0 flag and width (%04d); %% is a literal %. Nothing else may follow a %.
struct FramePattern {
    std::string prefix, suffix;
    int width = 0;
    bool zeroPad = false;
    std::string format(int frame) const;
    // The frame whose name `path` is (format(frame) == path), or -1.
    int frameOf(const std::string& path) const;
    // Throws std::invalid_argument naming `what` (--out, --aov) and the problem.
    static FramePattern parse(const std::string& text, const std::string& what);
};

// The camera of `frame`: each orbit number (yaw, pitch, radius) linear from
// `from` at range.first to `to` at range.last; target and fov from `from`.
// The end frames get the end numbers exactly.
Camera orbitAt(const OrbitDefaults& from, const OrbitDefaults& to, const FrameRange& range, int frame);

// Resume: a frame on disk counts as complete when the file reads back as an
// image of the expected size (writes are temp-then-rename, so a file under the
// final name was written whole; reading it back also rejects a file some
// other program truncated). A file there that is not complete gets the
// reason in `why` (when given): what reading it back said, or its size.
bool imageComplete(const std::string& path, int width, int height, std::string* why = nullptr);

// The options `render` adds for animations and MPI jobs.
struct FrameArgs {
    std::string frames;
    float yawEnd = 0, pitchEnd = 0, radiusEnd = 0;
    std::string rankIsa = "same";
    int bandRows = 0;
    CLI::Option *framesOpt = nullptr, *yawEndOpt = nullptr, *pitchEndOpt = nullptr, *radiusEndOpt = nullptr;

    void add(CLI::App* app);
    bool animation() const { return framesOpt && framesOpt->count() > 0; }
    // True when render must go through runFrames: --frames, or an MPI launcher started the process.
    bool wanted() const;
};

// The render command for animations and MPI jobs; returns the exit code.
int runFrames(const RenderArgs& args, const FrameArgs& fa, const std::string& out, const std::string& aov);

}  // namespace sdfmarch::cli
