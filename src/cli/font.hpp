#pragma once
// A small built-in 5x7 bitmap font for labels in contact sheets, so sheets
// need no font files and come out byte-identical on every machine.
// Header-only so the tests can rasterise the same labels and compare.
#include <cstddef>
#include <cstdint>
#include <string>

namespace sdfmarch::cli {

constexpr int kGlyphW = 5, kGlyphH = 7;

struct Glyph {
    char c;
    const char* rows[kGlyphH];  // kGlyphW characters each: '#' ink, ' ' paper
};

// Upper and lower case, digits and a little punctuation. Lower-case letters
// with descenders (g j p q y) have a three-row body, as on 5x7 LCD fonts.
inline const Glyph* glyphTable(std::size_t& count) {
    static const Glyph table[] = {
        {' ', {"     ", "     ", "     ", "     ", "     ", "     ", "     "}},
        {'A', {" ### ", "#   #", "#   #", "#####", "#   #", "#   #", "#   #"}},
        {'B', {"#### ", "#   #", "#   #", "#### ", "#   #", "#   #", "#### "}},
        {'C', {" ### ", "#   #", "#    ", "#    ", "#    ", "#   #", " ### "}},
        {'D', {"#### ", "#   #", "#   #", "#   #", "#   #", "#   #", "#### "}},
        {'E', {"#####", "#    ", "#    ", "#### ", "#    ", "#    ", "#####"}},
        {'F', {"#####", "#    ", "#    ", "#### ", "#    ", "#    ", "#    "}},
        {'G', {" ### ", "#   #", "#    ", "# ###", "#   #", "#   #", " ####"}},
        {'H', {"#   #", "#   #", "#   #", "#####", "#   #", "#   #", "#   #"}},
        {'I', {" ### ", "  #  ", "  #  ", "  #  ", "  #  ", "  #  ", " ### "}},
        {'J', {"  ###", "   # ", "   # ", "   # ", "   # ", "#  # ", " ##  "}},
        {'K', {"#   #", "#  # ", "# #  ", "##   ", "# #  ", "#  # ", "#   #"}},
        {'L', {"#    ", "#    ", "#    ", "#    ", "#    ", "#    ", "#####"}},
        {'M', {"#   #", "## ##", "# # #", "# # #", "#   #", "#   #", "#   #"}},
        {'N', {"#   #", "#   #", "##  #", "# # #", "#  ##", "#   #", "#   #"}},
        {'O', {" ### ", "#   #", "#   #", "#   #", "#   #", "#   #", " ### "}},
        {'P', {"#### ", "#   #", "#   #", "#### ", "#    ", "#    ", "#    "}},
        {'Q', {" ### ", "#   #", "#   #", "#   #", "# # #", "#  # ", " ## #"}},
        {'R', {"#### ", "#   #", "#   #", "#### ", "# #  ", "#  # ", "#   #"}},
        {'S', {" ####", "#    ", "#    ", " ### ", "    #", "    #", "#### "}},
        {'T', {"#####", "  #  ", "  #  ", "  #  ", "  #  ", "  #  ", "  #  "}},
        {'U', {"#   #", "#   #", "#   #", "#   #", "#   #", "#   #", " ### "}},
        {'V', {"#   #", "#   #", "#   #", "#   #", "#   #", " # # ", "  #  "}},
        {'W', {"#   #", "#   #", "#   #", "# # #", "# # #", "# # #", " # # "}},
        {'X', {"#   #", "#   #", " # # ", "  #  ", " # # ", "#   #", "#   #"}},
        {'Y', {"#   #", "#   #", " # # ", "  #  ", "  #  ", "  #  ", "  #  "}},
        {'Z', {"#####", "    #", "   # ", "  #  ", " #   ", "#    ", "#####"}},
        {'a', {"     ", "     ", " ### ", "    #", " ####", "#   #", " ####"}},
        {'b', {"#    ", "#    ", "# ## ", "##  #", "#   #", "#   #", "#### "}},
        {'c', {"     ", "     ", " ### ", "#    ", "#    ", "#   #", " ### "}},
        {'d', {"    #", "    #", " ## #", "#  ##", "#   #", "#   #", " ####"}},
        {'e', {"     ", "     ", " ### ", "#   #", "#####", "#    ", " ### "}},
        {'f', {"  ## ", " #  #", " #   ", "###  ", " #   ", " #   ", " #   "}},
        {'g', {"     ", "     ", " ####", "#   #", " ####", "    #", " ### "}},
        {'h', {"#    ", "#    ", "# ## ", "##  #", "#   #", "#   #", "#   #"}},
        {'i', {"  #  ", "     ", " ##  ", "  #  ", "  #  ", "  #  ", " ### "}},
        {'j', {"   # ", "     ", "  ## ", "   # ", "   # ", "#  # ", " ##  "}},
        {'k', {"#    ", "#    ", "#  # ", "# #  ", "##   ", "# #  ", "#  # "}},
        {'l', {" ##  ", "  #  ", "  #  ", "  #  ", "  #  ", "  #  ", " ### "}},
        {'m', {"     ", "     ", "## # ", "# # #", "# # #", "#   #", "#   #"}},
        {'n', {"     ", "     ", "# ## ", "##  #", "#   #", "#   #", "#   #"}},
        {'o', {"     ", "     ", " ### ", "#   #", "#   #", "#   #", " ### "}},
        {'p', {"     ", "     ", "#### ", "#   #", "#### ", "#    ", "#    "}},
        {'q', {"     ", "     ", " ####", "#   #", " ####", "    #", "    #"}},
        {'r', {"     ", "     ", "# ## ", "##  #", "#    ", "#    ", "#    "}},
        {'s', {"     ", "     ", " ####", "#    ", " ### ", "    #", "#### "}},
        {'t', {" #   ", " #   ", "###  ", " #   ", " #   ", " #  #", "  ## "}},
        {'u', {"     ", "     ", "#   #", "#   #", "#   #", "#  ##", " ## #"}},
        {'v', {"     ", "     ", "#   #", "#   #", "#   #", " # # ", "  #  "}},
        {'w', {"     ", "     ", "#   #", "#   #", "# # #", "# # #", " # # "}},
        {'x', {"     ", "     ", "#   #", " # # ", "  #  ", " # # ", "#   #"}},
        {'y', {"     ", "     ", "#   #", "#   #", " ####", "    #", " ### "}},
        {'z', {"     ", "     ", "#####", "   # ", "  #  ", " #   ", "#####"}},
        {'0', {" ### ", "#   #", "#  ##", "# # #", "##  #", "#   #", " ### "}},
        {'1', {"  #  ", " ##  ", "  #  ", "  #  ", "  #  ", "  #  ", " ### "}},
        {'2', {" ### ", "#   #", "    #", "   # ", "  #  ", " #   ", "#####"}},
        {'3', {"#####", "   # ", "  #  ", "   # ", "    #", "#   #", " ### "}},
        {'4', {"   # ", "  ## ", " # # ", "#  # ", "#####", "   # ", "   # "}},
        {'5', {"#####", "#    ", "#### ", "    #", "    #", "#   #", " ### "}},
        {'6', {"  ## ", " #   ", "#    ", "#### ", "#   #", "#   #", " ### "}},
        {'7', {"#####", "    #", "   # ", "  #  ", " #   ", " #   ", " #   "}},
        {'8', {" ### ", "#   #", "#   #", " ### ", "#   #", "#   #", " ### "}},
        {'9', {" ### ", "#   #", "#   #", " ####", "    #", "   # ", " ##  "}},
        {'+', {"     ", "  #  ", "  #  ", "#####", "  #  ", "  #  ", "     "}},
        {'-', {"     ", "     ", "     ", "#####", "     ", "     ", "     "}},
        {'(', {"   # ", "  #  ", " #   ", " #   ", " #   ", "  #  ", "   # "}},
        {')', {" #   ", "  #  ", "   # ", "   # ", "   # ", "  #  ", " #   "}},
        {'.', {"     ", "     ", "     ", "     ", "     ", " ##  ", " ##  "}},
        {',', {"     ", "     ", "     ", "     ", " ##  ", "  #  ", " #   "}},
        {':', {"     ", " ##  ", " ##  ", "     ", " ##  ", " ##  ", "     "}},
        {'/', {"     ", "    #", "   # ", "  #  ", " #   ", "#    ", "     "}},
        {'?', {" ### ", "#   #", "    #", "   # ", "  #  ", "     ", "  #  "}},
    };
    count = sizeof table / sizeof table[0];
    return table;
}

// The glyph of `c`, or '?' for a character the font lacks.
inline const Glyph& glyphFor(char c) {
    std::size_t n = 0;
    const Glyph* t = glyphTable(n);
    const Glyph* fallback = t;
    for (std::size_t i = 0; i < n; ++i) {
        if (t[i].c == c) return t[i];
        if (t[i].c == '?') fallback = &t[i];
    }
    return *fallback;
}

// One column of space between glyphs.
inline int textWidth(const std::string& text, int scale) {
    return text.empty() ? 0 : int(text.size()) * (kGlyphW + 1) * scale - scale;
}
inline int textHeight(int scale) { return kGlyphH * scale; }

// Draws `text` with its top-left corner at (x, y) into an RGBA8 image of
// w x h pixels (stride w*4), clipped to [clipX0, clipX1) horizontally and the
// image vertically. Only ink pixels are written.
inline void drawText(uint8_t* rgba, int w, int h, int x, int y, const std::string& text, int scale, const uint8_t ink[3],
                     int clipX0, int clipX1) {
    for (std::size_t k = 0; k < text.size(); ++k) {
        const Glyph& g = glyphFor(text[k]);
        const int gx = x + int(k) * (kGlyphW + 1) * scale;
        for (int r = 0; r < kGlyphH; ++r)
            for (int c = 0; c < kGlyphW; ++c) {
                if (g.rows[r][c] != '#') continue;
                for (int sy = 0; sy < scale; ++sy)
                    for (int sx = 0; sx < scale; ++sx) {
                        const int px = gx + c * scale + sx, py = y + r * scale + sy;
                        if (px < clipX0 || px >= clipX1 || px < 0 || px >= w || py < 0 || py >= h) continue;
                        uint8_t* p = rgba + (std::size_t(py) * std::size_t(w) + std::size_t(px)) * 4;
                        p[0] = ink[0];
                        p[1] = ink[1];
                        p[2] = ink[2];
                        p[3] = 255;
                    }
            }
    }
}

}  // namespace sdfmarch::cli
