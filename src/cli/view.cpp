// `sdfmarch view`: the interactive viewer (SDL2 window; the CPU renders into a
// streaming texture on a worker thread). The state and the controls are in
// src/viewer/ (no window library there); this file is the window, the event
// loop, the scripted mode and the frame-rate benchmark.
#include "view.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "options.hpp"
#include "sdfmarch/image.hpp"
#include "../viewer/frame_loop.hpp"
#include "../viewer/overlay.hpp"
#include "../viewer/script.hpp"
#include "../viewer/view_state.hpp"

#ifdef SDFMARCH_HAVE_SDL
#include <SDL.h>
#endif

namespace sdfmarch::cli {

namespace {

using namespace sdfmarch::viewer;

const char* kViewExitText =
    "Exit status: 0 the window was closed (or the script or benchmark finished); 2 bad arguments, invalid "
    "settings, no display and no headless video driver, a viewer-less build, or any other error.";

std::string controlsFooter() {
    std::string s = "Controls in the window:\n";
    for (const std::string& l : controlsText()) s += "  " + l + "\n";
    s += "Headless: SDL_VIDEODRIVER=offscreen (or dummy) runs without a display, e.g. with --script or --bench.\n";
    return s + kViewExitText;
}

struct ViewCmd {
    RenderArgs args;
    std::string script, shotDir = ".";
    int bench = 0;
    bool noLowRes = false;
    int lowResScale = 2;
    double refineMs = 150;

    int run();
};

#ifndef SDFMARCH_HAVE_SDL

int ViewCmd::run() {
    std::cerr << "error: view: this sdfmarch was built without a viewer (SDL2 was not found at build time; install "
                 "libsdl2-dev and rebuild)"
              << std::endl;
    return kExitError;
}

#else

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
// CPU time of the calling thread (what the window costs the event thread, whatever else runs on the machine).
double threadCpuMs() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

std::string sdlError() {
    const char* e = SDL_GetError();
    return e && *e ? e : "no reason given";
}

std::string txtBeside(const std::string& png) {
    std::filesystem::path p(png);
    p.replace_extension(".txt");
    return p.string();
}

class Viewer {
public:
    Viewer(ViewState state, SceneSource scene, const ViewCmd& cmd)
        : cmd_(cmd), state_(std::move(state)), scene_(std::move(scene)), watch_(scene_.path()) {
        watch_.poll();  // records the file as loaded
    }
    ~Viewer() { close(); }

    // Throws std::runtime_error with the headless hint when no window can be opened.
    void open();
    int runInteractive();
    int runScript(const std::vector<ScriptEvent>& events);
    int runBench(int frames);

private:
    // ---- state and requests
    void changed(bool moving) {
        ++serial_;
        dirty_ = true;
        if (moving) {
            movingScale_ = state_.lowResWhileMoving && cmd_.lowResScale > 1 ? cmd_.lowResScale : 1;
            lastMove_ = now();
        } else {
            movingScale_ = 1;
        }
    }
    void post(int scale) {
        FrameRequest r;
        r.serial = serial_;
        r.state = state_;
        r.scene = scene_;
        r.scale = scale;
        worker_->post(std::move(r));
        postedSerial_ = serial_;
        postedScale_ = scale;
        dirty_ = false;
    }
    void postIfDirty() {
        if (dirty_) post(movingScale_);
    }
    // A full-resolution frame of the current state is needed and not yet asked for.
    bool refineDue() const {
        if (dirty_ || postedScale_ == 1) return false;
        return pendingShot_.size() > 0 || now() - lastMove_ >= cmd_.refineMs;
    }
    double now() const { return scripted_ ? scriptClock_ : msSince(start_); }

    // ---- events
    void pumpEvents();
    void handle(const SDL_Event& e);
    void act(Action a);

    // ---- presenting
    bool presentNewest();  // takes the newest finished frame, uploads it and presents; false when none
    void uploadFrame();
    void updateOverlay();
    void drawScreen(bool present = true);
    void maybeShoot();
    void writeShot(const std::string& path);
    void readback(const std::string& path);
    void resizeTo(int w, int h);
    void checkReload();
    void syncOutputSize();
    void close();

    const ViewCmd& cmd_;
    ViewState state_;
    SceneSource scene_;
    FileWatch watch_;
    double lastWatch_ = -1e9;
    std::unique_ptr<FrameWorker> worker_;
    SDL_Window* window_ = nullptr;
    SDL_Renderer* renderer_ = nullptr;
    SDL_Texture* frameTex_ = nullptr;
    SDL_Texture* overlayTex_ = nullptr;
    SDL_Texture* helpTex_ = nullptr;
    int frameTexW_ = 0, frameTexH_ = 0, overlayTexW_ = 0, overlayTexH_ = 0;
    PanelImage overlay_, help_;
    Uint32 wakeEvent_ = 0;
    bool sdlUp_ = false, running_ = true, dirty_ = false, scripted_ = false;
    uint64_t serial_ = 1, postedSerial_ = 0;
    int postedScale_ = 1, movingScale_ = 1, dragButton_ = 0;
    double lastMove_ = -1e9, scriptClock_ = 0;
    Clock::time_point start_ = Clock::now();
    Frame shown_;     // the frame on screen
    Frame incoming_;  // the frame shown before it, whose buffer goes back to the worker at the next take
    bool haveFrame_ = false;
    std::string message_, error_, pendingShot_;
    int shotCounter_ = 0;
    std::vector<double> presentTimes_;  // for the frame rate: presents of the last second
    // benchmark figures of the last present
    double lastUploadMs_ = 0, lastOverlayMs_ = 0, lastPresentMs_ = 0, lastWindowCpuMs_ = 0;
};

// With no driver asked for, no WAYLAND_DISPLAY and no XDG_RUNTIME_DIR, Wayland
// cannot connect, and probing it only prints libwayland's "XDG_RUNTIME_DIR is
// invalid" as if it were ours: SDL then tries every other driver it has.
void skipHopelessWayland() {
    auto unset = [](const char* v) {
        const char* e = SDL_getenv(v);
        return !e || !*e;
    };
    if (!unset("SDL_VIDEODRIVER") || !unset("WAYLAND_DISPLAY") || !unset("XDG_RUNTIME_DIR")) return;
    std::string drivers;
    for (int i = 0; i < SDL_GetNumVideoDrivers(); ++i) {
        const std::string d = SDL_GetVideoDriver(i) ? SDL_GetVideoDriver(i) : "";
        if (!d.empty() && d != "wayland") drivers += (drivers.empty() ? "" : ",") + d;
    }
    if (!drivers.empty()) SDL_SetHint(SDL_HINT_VIDEODRIVER, drivers.c_str());
}

void Viewer::open() {
    SDL_SetHint(SDL_HINT_RENDER_SCALE_QUALITY, "0");  // nearest: the low-resolution frames stay crisp and exact
    skipHopelessWayland();
    if (SDL_Init(SDL_INIT_VIDEO) != 0)
        throw std::runtime_error(
            "view: cannot open a window: no display and no usable video driver (SDL: " + sdlError() +
            "). On a desktop, run it inside an X11 or Wayland session; without a display, set "
            "SDL_VIDEODRIVER=offscreen (or dummy) or run it under xvfb-run -a");
    sdlUp_ = true;
    // SDL falls back to a driver without a screen when it finds no display: a
    // window nobody sees that runs until killed. Fine when asked for by name or
    // for a run that ends on its own; else it is the no-display error.
    const char* asked = SDL_getenv("SDL_VIDEODRIVER");
    const std::string picked = SDL_GetCurrentVideoDriver() ? SDL_GetCurrentVideoDriver() : "";
    if (!(asked && *asked) && (picked == "offscreen" || picked == "dummy") && cmd_.script.empty() && cmd_.bench == 0)
        throw std::runtime_error(
            "view: cannot open a window: no display (DISPLAY and WAYLAND_DISPLAY are not usable; SDL fell back to its "
            "'" + picked + "' video driver, which shows nothing). On a desktop, run it inside an X11 or Wayland "
            "session; without a display, use --script or --bench (with SDL_VIDEODRIVER=offscreen or dummy) or run it "
            "under xvfb-run -a");
    const int w = state_.settings.width, h = state_.settings.height;
    window_ = SDL_CreateWindow(("sdfmarch view: " + scene_.name()).c_str(), SDL_WINDOWPOS_CENTERED,
                               SDL_WINDOWPOS_CENTERED, w, h, SDL_WINDOW_RESIZABLE);
    if (!window_)
        throw std::runtime_error("view: cannot open a window (video driver " +
                                 std::string(SDL_GetCurrentVideoDriver() ? SDL_GetCurrentVideoDriver() : "none") +
                                 "): " + sdlError() + ". Without a display, set SDL_VIDEODRIVER=offscreen (or dummy)");
    // Headless drivers get SDL's software renderer unless SDL_RENDER_DRIVER says otherwise: their GL path
    // would be Mesa's llvmpipe, which spends CPU the frame needs (a 1280x720 upload cost 30 ms there).
    const std::string driver = SDL_GetCurrentVideoDriver() ? SDL_GetCurrentVideoDriver() : "";
    const char* renderDriver = SDL_getenv("SDL_RENDER_DRIVER");
    const bool headless = driver == "offscreen" || driver == "dummy";
    renderer_ = SDL_CreateRenderer(window_, -1, headless && !(renderDriver && *renderDriver) ? SDL_RENDERER_SOFTWARE : 0);
    if (!renderer_) renderer_ = SDL_CreateRenderer(window_, -1, SDL_RENDERER_SOFTWARE);
    if (!renderer_) throw std::runtime_error("view: cannot create a renderer for the window: " + sdlError());
    wakeEvent_ = SDL_RegisterEvents(1);
    const Uint32 wake = wakeEvent_;
    worker_ = std::make_unique<FrameWorker>([wake] {
        SDL_Event e{};
        e.type = wake;
        SDL_PushEvent(&e);  // thread-safe: wakes the event loop
    });
    syncOutputSize();
    changed(false);  // the first frame
    std::vector<PanelLine> lines;
    for (const std::string& l : controlsText()) lines.push_back({l});
    drawPanel(lines, 2, help_);
}

void Viewer::close() {
    worker_.reset();
    if (frameTex_) SDL_DestroyTexture(frameTex_);
    if (overlayTex_) SDL_DestroyTexture(overlayTex_);
    if (helpTex_) SDL_DestroyTexture(helpTex_);
    if (renderer_) SDL_DestroyRenderer(renderer_);
    if (window_) SDL_DestroyWindow(window_);
    frameTex_ = overlayTex_ = helpTex_ = nullptr;
    renderer_ = nullptr;
    window_ = nullptr;
    if (sdlUp_) SDL_Quit();
    sdlUp_ = false;
}

void Viewer::syncOutputSize() {
    int w = 0, h = 0;
    if (SDL_GetRendererOutputSize(renderer_, &w, &h) != 0 || w <= 0 || h <= 0) SDL_GetWindowSize(window_, &w, &h);
    w = std::clamp(w, 1, 16384);
    h = std::clamp(h, 1, 16384);
    if (w == state_.settings.width && h == state_.settings.height) return;
    state_.settings.width = w;
    state_.settings.height = h;
    changed(false);
}

void Viewer::resizeTo(int w, int h) {
    SDL_SetWindowSize(window_, w, h);
    pumpEvents();
    syncOutputSize();
}

// A scene file that changed on disk is loaded again; a broken one keeps the
// last good scene on screen and shows the error until the file is fixed.
void Viewer::checkReload() {
    if (!scene_.isFile()) return;
    const FileWatch::Change change = watch_.poll();
    if (change == FileWatch::Change::None) return;
    try {
        if (change == FileWatch::Change::Problem) throw std::runtime_error(watch_.problem());
        SceneSource fresh = SceneSource::fileText(scene_.path(), watch_.text());
        RenderSettings before, after;
        scene_.applySettings(before);
        fresh.applySettings(after);
        applyChangedSettings(before, after, state_.settings);
        scene_ = std::move(fresh);
        error_.clear();
        message_ = "reloaded " + scene_.path();
        std::cout << "reloaded: " << scene_.path() << std::endl;
        changed(false);
    } catch (const std::exception& e) {
        error_ = e.what();
        std::cerr << "error: reload: " << e.what() << " (the last good scene stays on screen)" << std::endl;
        if (haveFrame_) {
            updateOverlay();
            drawScreen();
        }
    }
}

void Viewer::act(Action a) {
    switch (a) {
        case Action::Quit: running_ = false; return;
        case Action::Screenshot: {
            namespace fs = std::filesystem;
            std::string p;
            do p = (fs::path(cmd_.shotDir) / ("sdfmarch-view-" + std::to_string(++shotCounter_) + ".png")).string();
            while (fs::exists(p));
            pendingShot_ = p;
            message_ = "screenshot pending: " + p;
            return;
        }
        default: break;
    }
    message_ = applyAction(state_, a);
    if (a == Action::ToggleOverlay || a == Action::ToggleHelp || a == Action::ToggleLowRes) {
        if (haveFrame_) drawScreen();
        return;
    }
    changed(false);
}

void Viewer::handle(const SDL_Event& e) {
    switch (e.type) {
        case SDL_QUIT: running_ = false; break;
        case SDL_WINDOWEVENT:
            if (e.window.event == SDL_WINDOWEVENT_CLOSE) running_ = false;
            else if (e.window.event == SDL_WINDOWEVENT_SIZE_CHANGED) syncOutputSize();
            else if (e.window.event == SDL_WINDOWEVENT_EXPOSED && haveFrame_) drawScreen();
            break;
        case SDL_KEYDOWN: {
            if (e.key.repeat) break;
            const KeyBinding* k = findKey(SDL_GetKeyName(e.key.keysym.sym));
            if (k) act(k->action);
            break;
        }
        case SDL_MOUSEBUTTONDOWN:
            if (dragButton_ == 0) dragButton_ = e.button.button;
            break;
        case SDL_MOUSEBUTTONUP:
            if (e.button.button == dragButton_) dragButton_ = 0;
            break;
        case SDL_MOUSEMOTION:
            if (dragButton_ == SDL_BUTTON_LEFT) {
                orbitDrag(state_, e.motion.xrel, e.motion.yrel);
                changed(true);
            } else if (dragButton_ == SDL_BUTTON_RIGHT || dragButton_ == SDL_BUTTON_MIDDLE) {
                panDrag(state_, e.motion.xrel, e.motion.yrel);
                changed(true);
            }
            break;
        case SDL_MOUSEWHEEL: {
            int y = e.wheel.y;
            if (e.wheel.direction == SDL_MOUSEWHEEL_FLIPPED) y = -y;
            if (y == 0) break;
            if (SDL_GetModState() & (KMOD_CTRL | KMOD_SHIFT)) fovWheel(state_, y);
            else zoomWheel(state_, y);
            changed(true);
            break;
        }
        default: break;
    }
}

void Viewer::pumpEvents() {
    SDL_Event e;
    while (SDL_PollEvent(&e)) handle(e);
}

void Viewer::uploadFrame() {
    const auto t0 = Clock::now();
    const double c0 = threadCpuMs();
    if (!frameTex_ || frameTexW_ != shown_.width || frameTexH_ != shown_.height) {
        if (frameTex_) SDL_DestroyTexture(frameTex_);
        frameTex_ = SDL_CreateTexture(renderer_, SDL_PIXELFORMAT_ABGR8888, SDL_TEXTUREACCESS_STREAMING, shown_.width,
                                      shown_.height);
        if (!frameTex_) throw std::runtime_error("view: cannot create the frame texture: " + sdlError());
        frameTexW_ = shown_.width;
        frameTexH_ = shown_.height;
    }
    // ABGR8888 is R, G, B, A in memory on little-endian machines: the renderer's RGBA8 as it is.
    if (SDL_UpdateTexture(frameTex_, nullptr, shown_.rgba.data(), shown_.width * 4) != 0)
        throw std::runtime_error("view: cannot upload the frame: " + sdlError());
    lastUploadMs_ = msSince(t0);
    lastWindowCpuMs_ = threadCpuMs() - c0;
}

void Viewer::updateOverlay() {
    const auto t0 = Clock::now();
    const double t = msSince(start_);
    presentTimes_.push_back(t);
    presentTimes_.erase(presentTimes_.begin(),
                        std::find_if(presentTimes_.begin(), presentTimes_.end(), [&](double x) { return x > t - 1000; }));
    double fps = -1;  // idle: fewer than two frames in the last second
    if (presentTimes_.size() >= 2)
        fps = 1000.0 * double(presentTimes_.size() - 1) / std::max(1e-3, presentTimes_.back() - presentTimes_.front());
    drawPanel(overlayLines(shown_, fps, message_, error_), shown_.state.settings.width >= 900 ? 2 : 1, overlay_);
    if (!overlayTex_ || overlayTexW_ < overlay_.width || overlayTexH_ < overlay_.height) {
        if (overlayTex_) SDL_DestroyTexture(overlayTex_);
        overlayTexW_ = std::max(overlay_.width, overlayTexW_);
        overlayTexH_ = std::max(overlay_.height, overlayTexH_);
        overlayTex_ = SDL_CreateTexture(renderer_, SDL_PIXELFORMAT_ABGR8888, SDL_TEXTUREACCESS_STREAMING, overlayTexW_,
                                        overlayTexH_);
        if (!overlayTex_) throw std::runtime_error("view: cannot create the overlay texture: " + sdlError());
        SDL_SetTextureBlendMode(overlayTex_, SDL_BLENDMODE_BLEND);
    }
    SDL_Rect r{0, 0, overlay_.width, overlay_.height};
    if (overlay_.width > 0) SDL_UpdateTexture(overlayTex_, &r, overlay_.rgba.data(), overlay_.width * 4);
    lastOverlayMs_ = msSince(t0);
}

void Viewer::drawScreen(bool present) {
    const auto t0 = Clock::now();
    const double c0 = threadCpuMs();
    SDL_SetRenderDrawColor(renderer_, 0, 0, 0, 255);
    SDL_RenderClear(renderer_);
    if (frameTex_) SDL_RenderCopy(renderer_, frameTex_, nullptr, nullptr);  // stretched when moving
    if (state_.overlay && !state_.help && overlayTex_ && overlay_.width > 0) {
        SDL_Rect src{0, 0, overlay_.width, overlay_.height}, dst{8, 8, overlay_.width, overlay_.height};
        SDL_RenderCopy(renderer_, overlayTex_, &src, &dst);
    }
    if (state_.help && help_.width > 0) {
        if (!helpTex_) {
            helpTex_ = SDL_CreateTexture(renderer_, SDL_PIXELFORMAT_ABGR8888, SDL_TEXTUREACCESS_STATIC, help_.width,
                                         help_.height);
            if (helpTex_) {
                SDL_SetTextureBlendMode(helpTex_, SDL_BLENDMODE_BLEND);
                SDL_UpdateTexture(helpTex_, nullptr, help_.rgba.data(), help_.width * 4);
            }
        }
        int w = 0, h = 0;
        SDL_GetRendererOutputSize(renderer_, &w, &h);
        SDL_Rect dst{std::max(0, (w - help_.width) / 2), std::max(0, (h - help_.height) / 2), help_.width, help_.height};
        if (helpTex_) SDL_RenderCopy(renderer_, helpTex_, nullptr, &dst);
    }
    if (present) SDL_RenderPresent(renderer_);
    lastPresentMs_ = msSince(t0);
    lastWindowCpuMs_ += threadCpuMs() - c0;
}

bool Viewer::presentNewest() {
    Frame& f = incoming_;  // hands the buffer of the frame shown before back to the worker
    if (!worker_->take(f)) return false;
    if (!f.error.empty()) {
        error_ = "render failed: " + f.error;  // the last good frame stays on screen
        if (haveFrame_) {
            updateOverlay();
            drawScreen();
        }
        return true;
    }
    std::swap(shown_, f);
    haveFrame_ = true;
    if (error_.rfind("render failed: ", 0) == 0) error_.clear();
    uploadFrame();
    updateOverlay();
    drawScreen();
    maybeShoot();
    return true;
}

void Viewer::maybeShoot() {
    if (pendingShot_.empty() || !haveFrame_ || !shown_.full() || shown_.serial != serial_ || dirty_) return;
    const std::string p = pendingShot_;
    pendingShot_.clear();
    writeShot(p);
}

void Viewer::writeShot(const std::string& path) {
    try {
        checkOutputPath(path, "screenshot");
        writeImage(path, shown_.width, shown_.height, shown_.rgba.data());
        const std::string cmdLine = renderCommandLine(shown_.state, shown_.scene, path);
        const std::string txt = txtBeside(path);
        std::ofstream f(txt, std::ios::binary);
        f << cmdLine << "\n";
        if (!f) throw std::runtime_error("cannot write '" + txt + "'");
        std::cout << "screenshot: " << path << " (command line in " << txt << ")\n" << cmdLine << std::endl;
        message_ = "screenshot: " + path;
    } catch (const std::exception& e) {
        if (scripted_) throw;  // a script's screenshot that fails fails the run (exit 2)
        std::cerr << "error: " << e.what() << std::endl;
        message_.clear();
        error_ = std::string("screenshot failed: ") + e.what();
    }
    if (haveFrame_) {
        updateOverlay();
        drawScreen();
    }
}

void Viewer::readback(const std::string& path) {
    drawScreen(false);
    int w = 0, h = 0;
    SDL_GetRendererOutputSize(renderer_, &w, &h);
    std::vector<uint8_t> px(std::size_t(w) * std::size_t(h) * 4);
    if (SDL_RenderReadPixels(renderer_, nullptr, SDL_PIXELFORMAT_ABGR8888, px.data(), w * 4) != 0)
        throw std::runtime_error("view: cannot read the screen back: " + sdlError());
    SDL_RenderPresent(renderer_);
    checkOutputPath(path, "readback");
    writeImage(path, w, h, px.data());
    std::cout << "readback: " << path << " " << w << "x" << h << std::endl;
}

int Viewer::runInteractive() {
    while (running_) {
        if (now() - lastWatch_ >= 250) {
            lastWatch_ = now();
            checkReload();
        }
        postIfDirty();
        if (refineDue()) post(1);
        // Sleep until an event or a finished frame; wake in time for the refinement.
        int timeout = scene_.isFile() ? 50 : 100;
        if (postedScale_ > 1 && !dirty_) timeout = int(std::clamp(cmd_.refineMs - (now() - lastMove_), 1.0, 100.0));
        SDL_Event e;
        if (SDL_WaitEventTimeout(&e, timeout)) {
            if (e.type != wakeEvent_) handle(e);
            pumpEvents();
        }
        while (presentNewest()) {
        }
        maybeShoot();  // the screenshot key on a frame already on screen
    }
    return kExitOk;
}

int Viewer::runScript(const std::vector<ScriptEvent>& events) {
    scripted_ = true;
    // Finish every frame asked for before script time `t`, and the refinement due by then.
    auto settle = [&](double t) {
        for (;;) {
            pumpEvents();
            postIfDirty();
            worker_->waitIdle();
            while (presentNewest()) {
            }
            pumpEvents();
            if (dirty_) continue;
            scriptClock_ = std::max(scriptClock_, t);
            if (refineDue()) {
                post(1);
                continue;
            }
            maybeShoot();
            return;
        }
    };
    for (const ScriptEvent& ev : events) {
        if (!running_) break;
        settle(ev.ms);
        checkReload();  // a file the events before changed
        settle(ev.ms);
        auto push = [&](SDL_Event e) {
            SDL_PushEvent(&e);
            pumpEvents();
        };
        switch (ev.kind) {
            case ScriptEvent::Drag: {
                const Uint8 button = ev.button == "left" ? SDL_BUTTON_LEFT : ev.button == "right" ? SDL_BUTTON_RIGHT : SDL_BUTTON_MIDDLE;
                SDL_Event e{};
                e.type = SDL_MOUSEBUTTONDOWN;
                e.button.button = button;
                e.button.state = SDL_PRESSED;
                e.button.x = ev.x0;
                e.button.y = ev.y0;
                push(e);
                int x = ev.x0, y = ev.y0;
                for (int k = 1; k <= ev.moves; ++k) {
                    const int nx = ev.x0 + int((long(ev.x1 - ev.x0) * k) / ev.moves);
                    const int ny = ev.y0 + int((long(ev.y1 - ev.y0) * k) / ev.moves);
                    SDL_Event m{};
                    m.type = SDL_MOUSEMOTION;
                    m.motion.state = SDL_BUTTON(button);
                    m.motion.x = nx;
                    m.motion.y = ny;
                    m.motion.xrel = nx - x;
                    m.motion.yrel = ny - y;
                    x = nx;
                    y = ny;
                    push(m);
                    settle(ev.ms);  // each motion's frame finishes before the next motion
                }
                SDL_Event u{};
                u.type = SDL_MOUSEBUTTONUP;
                u.button.button = button;
                u.button.state = SDL_RELEASED;
                u.button.x = x;
                u.button.y = y;
                push(u);
                break;
            }
            case ScriptEvent::Wheel: {
                SDL_Event e{};
                e.type = SDL_MOUSEWHEEL;
                e.wheel.y = ev.notches;
                e.wheel.direction = SDL_MOUSEWHEEL_NORMAL;
                const SDL_Keymod saved = SDL_GetModState();
                if (ev.modifier) SDL_SetModState(SDL_Keymod(saved | KMOD_LCTRL));
                push(e);
                SDL_SetModState(saved);
                break;
            }
            case ScriptEvent::Key: {
                SDL_Event e{};
                e.type = SDL_KEYDOWN;
                e.key.state = SDL_PRESSED;
                e.key.keysym.sym = SDL_GetKeyFromName(findKey(ev.key)->key);
                e.key.keysym.scancode = SDL_GetScancodeFromKey(e.key.keysym.sym);
                push(e);
                break;
            }
            case ScriptEvent::Resize: resizeTo(ev.width, ev.height); break;
            case ScriptEvent::Screenshot: pendingShot_ = ev.path; break;
            case ScriptEvent::Readback: readback(ev.path); break;
            case ScriptEvent::State:
                std::cout << "state: " << renderCommandLine(state_, scene_, "OUT.png") << std::endl;
                break;
            case ScriptEvent::Copy: {
                std::error_code ec;
                std::filesystem::copy_file(ev.path, ev.path2, std::filesystem::copy_options::overwrite_existing, ec);
                if (ec)
                    throw std::runtime_error("script line " + std::to_string(ev.line) + ": cannot copy '" + ev.path +
                                             "' to '" + ev.path2 + "': " + ec.message());
                break;
            }
            case ScriptEvent::Quit: {
                SDL_Event e{};
                e.type = SDL_WINDOWEVENT;
                e.window.event = SDL_WINDOWEVENT_CLOSE;
                e.window.windowID = SDL_GetWindowID(window_);
                push(e);
                break;
            }
        }
    }
    if (running_) settle(scriptClock_);
    if (!pendingShot_.empty()) throw std::runtime_error("view: the script ended before its screenshot was written");
    return kExitOk;
}

int Viewer::runBench(int frames) {
    constexpr int kWarmup = 2;
    const int total = frames + kWarmup;
    auto request = [&](int k) {
        ViewState s = state_;
        s.orbit.yaw = state_.home.yaw + 360.0f * float(k) / float(total);
        FrameRequest r;
        r.serial = uint64_t(k) + 1;
        r.state = s;
        r.scene = scene_;
        r.scale = 1;
        worker_->post(std::move(r));
    };
    request(0);
    double renderMs = 0, uploadMs = 0, overlayMs = 0, presentMs = 0, windowCpuMs = 0;
    Clock::time_point t0 = Clock::now();
    for (int k = 0; k < total; ++k) {
        Frame& f = incoming_;
        worker_->waitTake(f);
        if (k + 1 < total) request(k + 1);  // the next frame renders while this one is shown
        if (!f.error.empty()) throw std::runtime_error("view --bench: " + f.error);
        if (k == kWarmup) t0 = Clock::now();
        std::swap(shown_, f);
        haveFrame_ = true;
        uploadFrame();
        updateOverlay();
        drawScreen();
        pumpEvents();
        if (k >= kWarmup) {
            renderMs += shown_.ms;
            uploadMs += lastUploadMs_;
            overlayMs += lastOverlayMs_;
            presentMs += lastPresentMs_;
            windowCpuMs += lastWindowCpuMs_;
        }
        if (!running_) break;
    }
    const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
    const double n = double(frames);
    SDL_RendererInfo info{};
    SDL_GetRendererInfo(renderer_, &info);
    const char* driver = SDL_GetCurrentVideoDriver();
    char buf[768];
    std::snprintf(buf, sizeof buf,
                  "view bench %s %dx%d %sx%d %d %s: %d frames in %.3f s = %.1f fps (after %d warm-up frames, overlay "
                  "%s); per frame: render %.2f ms, overlay %.3f ms, texture upload %.3f ms, present %.3f ms "
                  "(window and upload %.3f ms wall, %.3f ms CPU of the event thread); video driver %s, renderer %s",
                  scene_.name().c_str(), state_.settings.width, state_.settings.height, isaName(shown_.stats.isa),
                  shown_.stats.lanes, shown_.stats.threads, shown_.stats.threads == 1 ? "thread" : "threads", frames,
                  secs, n / secs, kWarmup, state_.overlay ? "on" : "off", renderMs / n, overlayMs / n, uploadMs / n,
                  presentMs / n, (uploadMs + presentMs) / n, windowCpuMs / n, driver ? driver : "?", info.name ? info.name : "?");
    std::cout << buf << std::endl;
    return kExitOk;
}

int ViewCmd::run() {
    SceneSource scene = SceneSource::builtin(args.sceneId());
    ViewState st;
    st.settings = args.resolveSettings();
    if (!args.sceneFile.empty()) {
        scene = SceneSource::file(args.sceneFile);
        // The file's settings, then the ones given on the command line over them.
        RenderSettings base = args.settings;
        scene.applySettings(base);
        st.settings = args.resolveSettings(base);
    }
    st.options = args.resolveOptions();
    if (st.options.isaAuto) {  // explicit, so the screenshot's command line names it and the ISA key cycles from it
        st.options.isaAuto = false;
        st.options.isa = bestIsa();
    }
    const OrbitDefaults d = orbitDefaults(scene.name(), args.resolveCamera(orbitDefaults(scene.name(), scene.defaultCamera())));
    st.orbit.target = d.target;
    st.orbit.radius = d.radius;
    st.orbit.yaw = d.yaw;
    st.orbit.pitch = std::clamp(d.pitch, -kPitchLimit, kPitchLimit);
    st.orbit.fov = d.fov;
    cameraBasis(st.orbit.camera());
    st.home = st.orbit;
    st.lowResWhileMoving = !noLowRes;
    if (!std::filesystem::is_directory(shotDir)) throw std::invalid_argument("--shot-dir: '" + shotDir + "' is not a directory");
    std::vector<ScriptEvent> events;
    if (!script.empty()) events = loadScript(script);
    const std::string note = args.shadowsNote();
    if (!note.empty()) std::cerr << note << "\n";

    Viewer v(st, scene, *this);
    v.open();
    if (bench > 0) return v.runBench(bench);
    if (!script.empty()) return v.runScript(events);
    return v.runInteractive();
}

#endif  // SDFMARCH_HAVE_SDL

}  // namespace

Command addView(CLI::App& root) {
    auto cmd = std::make_shared<ViewCmd>();
    CLI::App* app = root.add_subcommand(
        "view",
        "Open an interactive window on a built-in scene or a scene file (reloaded when it changes on disk): drag to orbit, toggle the stages, watch the cost. Every "
        "render option applies (--width/--height give the window's starting size). Rendering runs off the event "
        "thread and the window shows the newest finished frame; while the camera moves frames render at 1/2 "
        "resolution and refine when it stops (--no-lowres turns that off). The screenshot key writes a PNG and the "
        "`sdfmarch render` command line that reproduces it (printed and saved beside it as .txt).");
    app->add_option("--script", cmd->script,
                    "drive the window from a file of timed events (drag, wheel, key, resize, screenshot, readback, "
                    "state, copy, quit; see docs/viewer.md), in script time, then exit")
        ->group("Viewer");
    CLI::Option* scriptOpt = app->get_option("--script");
    app->add_option("--bench", cmd->bench,
                    "render N full frames along a fixed orbit (one turn of yaw) through the window and print the frame "
                    "rate and what the window and texture upload cost per frame")
        ->check(CLI::Range(1, 1000000))
        ->excludes(scriptOpt)
        ->group("Viewer");
    app->add_flag("--no-lowres", cmd->noLowRes, "always render at full resolution, also while the camera moves")->group("Viewer");
    app->add_option("--lowres-scale", cmd->lowResScale,
                    "while moving, render 1/N of the width and height (default " + std::to_string(cmd->lowResScale) + ")")
        ->check(CLI::Range(1, 16))
        ->group("Viewer");
    app->add_option("--refine-ms", cmd->refineMs,
                    "milliseconds the camera must be still before the full-resolution frame (default 150)")
        ->check(CLI::Range(0.0, 60000.0))
        ->group("Viewer");
    app->add_option("--shot-dir", cmd->shotDir, "directory for the screenshot key's files (default .)")->group("Viewer");
    cmd->args.add(app, kSceneOpt | kLookOpt | kNormalsOpt | kCameraOpt | kIsaOpt | kRunOpt | kSettingsOpt,
                  builtinOrbits());
    app->footer(controlsFooter());
    return {app, [cmd] { return cmd->run(); }};
}

}  // namespace sdfmarch::cli
