#pragma once
// The viewer's overlay and help panel: lines of text in the project's 5x7
// bitmap font (src/cli/font.hpp) on a translucent dark panel, as an RGBA
// image the window blends over the frame.
#include <cstdint>
#include <string>
#include <vector>

#include "frame_loop.hpp"

namespace sdfmarch::viewer {

struct PanelLine {
    std::string text;
    uint8_t ink[3] = {255, 255, 255};
};

struct PanelImage {
    int width = 0, height = 0;
    std::vector<uint8_t> rgba;  // straight (not premultiplied) alpha, for SDL_BLENDMODE_BLEND
};

constexpr int kPanelPad = 4;

// Draws the lines at `scale` (pixels per font pixel) into `out`, sized to fit.
void drawPanel(const std::vector<PanelLine>& lines, int scale, PanelImage& out);

// The overlay's lines: frame rate (fps < 0: "idle"), ms per frame, steps and field samples per
// pixel, ISA, lanes, threads, size and look; then `message` (the last key's
// effect) and `error` (in red) when not empty.
std::vector<PanelLine> overlayLines(const Frame& f, double fps, const std::string& message, const std::string& error);

// Blends `panel` onto an RGBA image at (x, y), the way the window does (for the
// window-less frame loop and its benchmark).
void blendPanel(const PanelImage& panel, int x, int y, uint8_t* rgba, int width, int height);

}  // namespace sdfmarch::viewer
