#pragma once
// Contact sheets: renders laid out in a grid, each under a labelled dark strip.
// Header-only so the tests can locate cells and rasterise labels the same way.
//
//   gutter | strip (label) | gutter ...
//          | cell image    |
//   gutter ...
//
// Sheet size: cols*W + (cols+1)*gutter by rows*(strip + H) + (rows+1)*gutter.
// renderSheet() is the one routine the sheet commands (stages, materials) use.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "font.hpp"
#include "sdfmarch/image.hpp"
#include "sdfmarch/types.hpp"

namespace sdfmarch::cli {

struct SheetLayout {
    static constexpr int kGutter = 4;   // dark space around and between cells
    static constexpr int kStrip = 20;   // label strip above each cell: 14-pixel text, 3 pixels above and below
    static constexpr int kScale = 2;    // 5x7 glyphs drawn at 10x14
    static constexpr int kTextX = 6, kTextY = 3;
    int cols = 3, rows = 3, cellW = 320, cellH = 180;

    int width() const { return cols * cellW + (cols + 1) * kGutter; }
    int height() const { return rows * (cellH + kStrip) + (rows + 1) * kGutter; }
    int cellX(int i) const { return kGutter + (i % cols) * (cellW + kGutter); }
    int stripY(int i) const { return kGutter + (i / cols) * (cellH + kStrip + kGutter); }
    int imageY(int i) const { return stripY(i) + kStrip; }
    // Fails before any rendering when the sheet would exceed the image size limit.
    void check() const {
        if (width() > 16384 || height() > 16384)
            throw std::invalid_argument("sheet of " + std::to_string(cols) + "x" + std::to_string(rows) + " cells of " +
                                        std::to_string(cellW) + "x" + std::to_string(cellH) + " would be " +
                                        std::to_string(width()) + "x" + std::to_string(height()) +
                                        " pixels, more than 16384 on a side: use a smaller --width/--height");
    }
};

constexpr uint8_t kSheetBackground[3] = {12, 12, 14};
constexpr uint8_t kStripColour[3] = {34, 34, 40};
constexpr uint8_t kInkColour[3] = {236, 236, 236};

// The sheet's float colour (fb.rgb) is kept in step with the 8-bit one where
// the sheet has it (a sheet for a float format such as .exr).
inline void setPixel(Framebuffer& fb, int x, int y, const uint8_t c[3]) {
    const std::size_t i = std::size_t(y) * std::size_t(fb.width) + std::size_t(x);
    const bool floats = !fb.rgb.empty();
    for (int k = 0; k < 3; ++k) {
        fb.rgba8[i * 4 + std::size_t(k)] = c[k];
        if (floats) fb.rgb[i * 3 + std::size_t(k)] = float(c[k]) / 255.0f;
    }
    fb.rgba8[i * 4 + 3] = 255;
}

inline void fillSheet(Framebuffer& sheet) {
    for (int y = 0; y < sheet.height; ++y)
        for (int x = 0; x < sheet.width; ++x) setPixel(sheet, x, y, kSheetBackground);
}

// Draws the label strip of cell i (strip colour, then the text clipped to the cell).
inline void drawStrip(Framebuffer& sheet, const SheetLayout& L, int i, const std::string& label) {
    const int x0 = L.cellX(i), y0 = L.stripY(i);
    for (int y = y0; y < y0 + SheetLayout::kStrip; ++y)
        for (int x = x0; x < x0 + L.cellW; ++x) setPixel(sheet, x, y, kStripColour);
    drawText(sheet.rgba8.data(), sheet.width, sheet.height, x0 + SheetLayout::kTextX, y0 + SheetLayout::kTextY, label,
             SheetLayout::kScale, kInkColour, x0, x0 + L.cellW);
    // Keep the float buffer (used for float formats such as .exr) in step with the 8-bit one.
    if (sheet.rgb.empty()) return;
    for (int y = y0; y < y0 + SheetLayout::kStrip; ++y)
        for (int x = x0; x < x0 + L.cellW; ++x) {
            const std::size_t j = std::size_t(y) * std::size_t(sheet.width) + std::size_t(x);
            for (int k = 0; k < 3; ++k) sheet.rgb[j * 3 + std::size_t(k)] = float(sheet.rgba8[j * 4 + std::size_t(k)]) / 255.0f;
        }
}

// Copies a cellW x cellH render into cell i and labels it.
inline void placeCell(Framebuffer& sheet, const SheetLayout& L, int i, const Framebuffer& cell, const std::string& label) {
    if (cell.width != L.cellW || cell.height != L.cellH)
        throw std::logic_error("placeCell: the render does not match the sheet's cell size");
    if (!sheet.rgb.empty() && cell.rgb.empty())
        throw std::logic_error("placeCell: the sheet holds float colour, the cell's render has none");
    drawStrip(sheet, L, i, label);
    const int x0 = L.cellX(i), y0 = L.imageY(i);
    const bool floats = !sheet.rgb.empty();
    for (int y = 0; y < L.cellH; ++y)
        for (int x = 0; x < L.cellW; ++x) {
            const std::size_t s = std::size_t(y) * std::size_t(L.cellW) + std::size_t(x);
            const std::size_t d = std::size_t(y0 + y) * std::size_t(sheet.width) + std::size_t(x0 + x);
            for (int k = 0; k < 4; ++k) sheet.rgba8[d * 4 + std::size_t(k)] = cell.rgba8[s * 4 + std::size_t(k)];
            if (floats)
                for (int k = 0; k < 3; ++k) sheet.rgb[d * 3 + std::size_t(k)] = cell.rgb[s * 3 + std::size_t(k)];
        }
}

// What a sheet's cells cost: their work summed, the backend of the last cell.
struct SheetFigures {
    RenderStats total;
    double seconds = 0;
    void add(const RenderStats& cell) {
        total.add(cell);
        total.isa = cell.isa;
        total.lanes = cell.lanes;
        total.threads = cell.threads;
        seconds += cell.seconds;
    }
};

// A contact sheet of labels.size() cells, `cols` to a row, each cellW x cellH:
// checks the size before any rendering, renders cell i with
// renderCell(i, framebuffer) (which returns the render's figures), places and
// labels it, and writes the sheet to `out`. The sheet and each cell's
// framebuffer hold float colour only when out's format does (.exr and the
// like): an 8-bit sheet allocates no float buffers.
template <class RenderCell>
SheetFigures renderSheet(const std::string& out, SheetLayout& L, int cols, int cellW, int cellH, int aa,
                         const std::vector<std::string>& labels, RenderCell&& renderCell) {
    L.cols = cols;
    L.rows = (int(labels.size()) + cols - 1) / cols;
    L.cellW = cellW;
    L.cellH = cellH;
    L.check();
    const bool floats = formatHoldsFloat(out);
    Framebuffer sheet(L.width(), L.height(), false, false, 1, floats);
    fillSheet(sheet);
    SheetFigures fig;
    for (std::size_t i = 0; i < labels.size(); ++i) {
        Framebuffer cell(cellW, cellH, false, false, aa, floats);
        fig.add(renderCell(int(i), cell));
        placeCell(sheet, L, int(i), cell, labels[i]);
    }
    writeImage(out, sheet);
    return fig;
}

}  // namespace sdfmarch::cli
