#pragma once
// Scripted input for `sdfmarch view --script FILE`: timed events that drive
// the viewer deterministically. Script time is not wall time: before each
// event the viewer finishes every frame the events before it asked for (and
// the refinement to full resolution when the camera has been still for the
// refine delay of script time), so what is on screen never depends on speed.
//
// One event a line, `#` starts a comment:
//   <ms> drag <left|right|middle> X0 Y0 X1 Y1 [MOVES]   press, MOVES motion events (default 10), release
//   <ms> wheel N [ctrl|shift]                         N notches (> 0 toward the scene)
//   <ms> key NAME                                     a key of the controls (1..7, V, S, ..., F12, Escape)
//   <ms> resize W H                                   the window's new size in pixels
//   <ms> screenshot PATH                              as the screenshot key, to PATH (and PATH's .txt)
//   <ms> readback PATH                                what is on screen now, read back from the renderer, as PNG
//   <ms> state                                        prints "state: <sdfmarch render command line>"
//   <ms> copy SRC DST                                 copies a file (to edit a scene file mid-script)
//   <ms> quit                                         closes the window
#include <string>
#include <vector>

namespace sdfmarch::viewer {

struct ScriptEvent {
    enum Kind { Drag, Wheel, Key, Resize, Screenshot, Readback, State, Copy, Quit } kind = Quit;
    double ms = 0;
    int line = 0;
    std::string button;        // drag: left, right, middle
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0, moves = 10;
    int notches = 0;           // wheel
    bool modifier = false;     // wheel: ctrl or shift held
    std::string key;           // key name
    int width = 0, height = 0; // resize
    std::string path, path2;   // screenshot/readback; copy SRC DST
};

// Throws std::runtime_error naming the file, the line and the problem.
std::vector<ScriptEvent> parseScript(const std::string& text, const std::string& fileName);
std::vector<ScriptEvent> loadScript(const std::string& path);

}  // namespace sdfmarch::viewer
