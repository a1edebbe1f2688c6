#include "script.hpp"

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "view_state.hpp"

namespace sdfmarch::viewer {

namespace {

struct LineParser {
    std::string where;
    std::vector<std::string> words;
    std::size_t next = 1;

    [[noreturn]] void fail(const std::string& why) const { throw std::runtime_error(where + ": " + why); }
    std::string word(const char* what) {
        if (next >= words.size()) fail(std::string("missing ") + what);
        return words[next++];
    }
    long integer(const char* what, long lo, long hi) {
        const std::string w = word(what);
        char* end = nullptr;
        errno = 0;
        const long v = std::strtol(w.c_str(), &end, 10);
        if (w.empty() || *end != '\0' || errno == ERANGE || v < lo || v > hi)
            fail(std::string(what) + " '" + w + "': expected an integer in [" + std::to_string(lo) + ", " +
                 std::to_string(hi) + "]");
        return v;
    }
    bool more() const { return next < words.size(); }
    void end() const {
        if (more()) fail("unexpected '" + words[next] + "'");
    }
};

}  // namespace

std::vector<ScriptEvent> parseScript(const std::string& text, const std::string& fileName) {
    std::vector<ScriptEvent> events;
    std::istringstream in(text);
    std::string raw;
    int lineNo = 0;
    double last = 0;
    while (std::getline(in, raw)) {
        ++lineNo;
        const std::size_t hash = raw.find('#');
        std::istringstream ws(hash == std::string::npos ? raw : raw.substr(0, hash));
        LineParser p;
        p.where = "script " + fileName + " line " + std::to_string(lineNo);
        for (std::string w; ws >> w;) p.words.push_back(w);
        if (p.words.empty()) continue;
        ScriptEvent e;
        e.line = lineNo;
        {
            char* end = nullptr;
            e.ms = std::strtod(p.words[0].c_str(), &end);
            if (*end != '\0' || !(e.ms >= 0) || e.ms > 1e9)
                p.fail("'" + p.words[0] + "' is not a time: each line starts with a time in milliseconds >= 0");
            if (e.ms < last) p.fail("time " + p.words[0] + " is before the previous event's (times must not decrease)");
            last = e.ms;
        }
        const std::string cmd = p.word("command");
        if (cmd == "drag") {
            e.kind = ScriptEvent::Drag;
            e.button = p.word("button");
            if (e.button != "left" && e.button != "right" && e.button != "middle")
                p.fail("drag button '" + e.button + "': expected left, right or middle");
            e.x0 = int(p.integer("x0", -100000, 100000));
            e.y0 = int(p.integer("y0", -100000, 100000));
            e.x1 = int(p.integer("x1", -100000, 100000));
            e.y1 = int(p.integer("y1", -100000, 100000));
            if (p.more()) e.moves = int(p.integer("moves", 1, 10000));
        } else if (cmd == "wheel") {
            e.kind = ScriptEvent::Wheel;
            e.notches = int(p.integer("notches", -1000, 1000));
            if (p.more()) {
                const std::string m = p.word("modifier");
                if (m != "ctrl" && m != "shift") p.fail("wheel modifier '" + m + "': expected ctrl or shift");
                e.modifier = true;
            }
        } else if (cmd == "key") {
            e.kind = ScriptEvent::Key;
            e.key = p.word("key name");
            if (!findKey(e.key)) {
                std::string names;
                for (const KeyBinding& k : keyBindings()) names += (names.empty() ? "" : " ") + std::string(k.key);
                p.fail("unknown key '" + e.key + "': expected one of " + names);
            }
        } else if (cmd == "resize") {
            e.kind = ScriptEvent::Resize;
            e.width = int(p.integer("width", 1, 16384));
            e.height = int(p.integer("height", 1, 16384));
        } else if (cmd == "screenshot" || cmd == "readback") {
            e.kind = cmd == "screenshot" ? ScriptEvent::Screenshot : ScriptEvent::Readback;
            e.path = p.word("path");
        } else if (cmd == "copy") {
            e.kind = ScriptEvent::Copy;
            e.path = p.word("source path");
            e.path2 = p.word("destination path");
        } else if (cmd == "state") {
            e.kind = ScriptEvent::State;
        } else if (cmd == "quit") {
            e.kind = ScriptEvent::Quit;
        } else {
            p.fail("unknown event '" + cmd + "': expected drag, wheel, key, resize, screenshot, readback, state, copy or quit");
        }
        p.end();
        events.push_back(e);
    }
    return events;
}

std::vector<ScriptEvent> loadScript(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw std::runtime_error("--script: cannot read '" + path + "'");
    std::ostringstream s;
    s << f.rdbuf();
    return parseScript(s.str(), path);
}

}  // namespace sdfmarch::viewer
