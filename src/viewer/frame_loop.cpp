#include "frame_loop.hpp"

#include <chrono>
#include <exception>
#include <utility>

namespace sdfmarch::viewer {

void renderFrame(const FrameRequest& r, Frame& f, const std::atomic<bool>* cancel) {
    f.serial = r.serial;
    f.scale = r.scale;
    f.state = r.state;
    f.scene = r.scene;
    f.error.clear();
    f.cancelled = false;
    RenderSettings s = r.state.settings;
    s.width = scaledSize(s.width, r.scale);
    s.height = scaledSize(s.height, r.scale);
    try {
        f.rgba.resize(std::size_t(s.width) * std::size_t(s.height) * 4);
        RenderTarget t;
        t.rgba8 = f.rgba.data();
        RenderOptions o = r.state.options;
        o.progress = {};
        o.cancel = cancel;
        const auto t0 = std::chrono::steady_clock::now();
        f.stats = r.scene.render(r.state.orbit.camera(), s, t, o);
        f.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        f.width = s.width;
        f.height = s.height;
    } catch (const RenderCancelled&) {
        f.cancelled = true;
    } catch (const std::exception& e) {
        f.error = e.what();
    }
}

FrameWorker::FrameWorker(std::function<void()> onFrame) : onFrame_(std::move(onFrame)) {
    thread_ = std::thread([this] { loop(); });
}

FrameWorker::~FrameWorker() {
    {
        std::lock_guard<std::mutex> lock(m_);
        stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
}

void FrameWorker::post(FrameRequest r) {
    {
        std::lock_guard<std::mutex> lock(m_);
        if (busy_ && r.scale > busyScale_) cancel_.store(true, std::memory_order_release);
        pending_ = std::move(r);
        hasPending_ = true;
    }
    cv_.notify_all();
}

bool FrameWorker::take(Frame& out) {
    std::lock_guard<std::mutex> lock(m_);
    if (!hasDone_) return false;
    std::swap(out, done_);
    hasDone_ = false;
    return true;
}

void FrameWorker::waitIdle() {
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait(lock, [this] { return !hasPending_ && !busy_; });
}

void FrameWorker::waitTake(Frame& out) {
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait(lock, [this] { return hasDone_; });
    std::swap(out, done_);
    hasDone_ = false;
}

bool FrameWorker::busy() {
    std::lock_guard<std::mutex> lock(m_);
    return busy_;
}

int FrameWorker::dropped() {
    std::lock_guard<std::mutex> lock(m_);
    return dropped_;
}

void FrameWorker::loop() {
    std::unique_lock<std::mutex> lock(m_);
    for (;;) {
        cv_.wait(lock, [this] { return stop_ || hasPending_; });
        if (stop_) return;
        FrameRequest r = std::move(pending_);
        hasPending_ = false;
        busy_ = true;
        busyScale_ = r.scale;
        cancel_.store(false, std::memory_order_relaxed);  // under the lock: a post() for the frame before cannot reach this one
        lock.unlock();
        renderFrame(r, spare_, &cancel_);
        lock.lock();
        const bool dropped = spare_.cancelled;
        if (dropped) ++dropped_;  // a newer request is pending: no frame to show, nothing to wake for
        else {
            std::swap(spare_, done_);  // the older finished frame (if never taken) is dropped
            hasDone_ = true;
        }
        busy_ = false;
        lock.unlock();
        cv_.notify_all();
        if (onFrame_ && !dropped) onFrame_();
        lock.lock();
    }
}

}  // namespace sdfmarch::viewer
