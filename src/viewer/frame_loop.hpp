#pragma once
// The viewer's frame loop without a window: one frame rendered from a
// snapshot of the state, and a worker thread that renders the newest request
// while the event thread goes on taking input (it never waits for a frame).
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "scene_source.hpp"
#include "view_state.hpp"

namespace sdfmarch::viewer {

struct FrameRequest {
    uint64_t serial = 0;  // the state's version: a frame is current when its serial is the newest
    ViewState state;      // settings.width/height: the full (window) size
    SceneSource scene;
    int scale = 1;        // 1: full resolution; n: 1/n of the width and height (while moving)
};

struct Frame {
    uint64_t serial = 0;
    int scale = 1;
    int width = 0, height = 0;  // the rendered size (the full size divided by scale, at least 1)
    std::vector<uint8_t> rgba;  // width * height * 4
    RenderStats stats;
    double ms = 0;              // wall time of the render call
    ViewState state;
    SceneSource scene;
    std::string error;          // non-empty when the render threw (rgba is then untouched)
    bool cancelled = false;     // the render was stopped between tiles (rgba is then partial)
    bool full() const { return scale == 1 && error.empty() && !cancelled; }
};

// The rendered size of a full size at a scale.
inline int scaledSize(int full, int scale) { return full / scale > 0 ? full / scale : 1; }

// Renders the request into `f` (its buffer is reused); never throws. A
// `cancel` flag set meanwhile stops the render between tiles (f.cancelled).
void renderFrame(const FrameRequest& r, Frame& f, const std::atomic<bool>* cancel = nullptr);

// One render thread. post() replaces a request that has not started yet, so
// the worker always starts on the newest state; take() hands over the newest
// finished frame. onFrame runs on the worker after each frame (to wake the
// event loop). A request coarser than the frame in flight (the camera starts
// moving while a full-resolution frame renders) drops that frame between two
// tiles, so the moving frame starts at once; a request at the same or a finer
// scale lets the frame in flight finish (a steady drag still shows frames).
class FrameWorker {
public:
    explicit FrameWorker(std::function<void()> onFrame = {});
    ~FrameWorker();
    FrameWorker(const FrameWorker&) = delete;
    FrameWorker& operator=(const FrameWorker&) = delete;

    void post(FrameRequest r);
    bool take(Frame& out);  // swaps the newest finished frame into `out`; false when none came since the last take
    void waitIdle();        // until nothing is pending or rendering (scripted runs)
    void waitTake(Frame& out);  // blocks until a finished frame is there, then take()s it (benchmark)
    bool busy();                // a frame is rendering now
    int dropped();              // frames dropped in flight so far

private:
    void loop();
    std::function<void()> onFrame_;
    std::mutex m_;
    std::condition_variable cv_;
    FrameRequest pending_;
    bool hasPending_ = false, busy_ = false, hasDone_ = false, stop_ = false;
    int busyScale_ = 1, dropped_ = 0;
    std::atomic<bool> cancel_{false};  // set by post() for the frame in flight
    Frame done_, spare_;
    std::thread thread_;
};

}  // namespace sdfmarch::viewer
