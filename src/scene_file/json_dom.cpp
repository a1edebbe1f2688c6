#include "json_dom.hpp"

#include <iterator>

#include <nlohmann/json.hpp>

#include "sdfmarch/scene_file.hpp"

namespace sdfmarch::detail {

const JValue* JValue::find(const std::string& key) const {
    for (const auto& m : members)
        if (m.first == key) return &m.second;
    return nullptr;
}

const char* JValue::kindName() const {
    switch (kind) {
        case Null: return "null";
        case Bool: return "a boolean";
        case Number: return "a number";
        case String: return "a string";
        case Array: return "an array";
        case Object: return "an object";
    }
    return "?";
}

std::string lineColumn(const std::string& text, std::size_t offset) {
    if (offset > text.size()) offset = text.size();
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i < offset; ++i) {
        if (text[i] == '\n') {
            ++line;
            col = 1;
        } else {
            ++col;
        }
    }
    return std::to_string(line) + ":" + std::to_string(col);
}

namespace {

// A character iterator that publishes how far nlohmann's lexer has read.
struct CountingIter {
    using iterator_category = std::forward_iterator_tag;
    using value_type = char;
    using difference_type = std::ptrdiff_t;
    using pointer = const char*;
    using reference = const char&;
    const char* p = nullptr;
    const char** pos = nullptr;
    reference operator*() const { return *p; }
    CountingIter& operator++() {
        ++p;
        if (pos) *pos = p;
        return *this;
    }
    CountingIter operator++(int) {
        CountingIter c = *this;
        ++*this;
        return c;
    }
    bool operator==(const CountingIter& o) const { return p == o.p; }
    bool operator!=(const CountingIter& o) const { return p != o.p; }
};

using json = nlohmann::json;

struct DomBuilder {
    const std::string& text;
    const std::string& source;
    const char* cur = nullptr;        // how far the lexer has read
    std::size_t lastEnd = 0;          // where the previous event's token ended
    std::vector<JValue*> stack;       // open arrays and objects
    JValue root;
    bool haveRoot = false;
    std::string error;                // set when the handler stops the parse
    std::size_t errorOffset = 0;

    DomBuilder(const std::string& t, const std::string& s) : text(t), source(s) {}

    // The start of the token just read: the first character after the previous
    // token that is not white space or a separator.
    std::size_t tokenStart() {
        std::size_t i = lastEnd;
        while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\n' || text[i] == '\r' ||
                                   text[i] == ',' || text[i] == ':'))
            ++i;
        lastEnd = std::size_t(cur - text.data());
        return i;
    }

    JValue* place(JValue v) {
        if (stack.empty()) {
            root = std::move(v);
            haveRoot = true;
            return &root;
        }
        JValue* top = stack.back();
        if (top->kind == JValue::Array) {
            top->items.push_back(std::move(v));
            return &top->items.back();
        }
        top->members.back().second = std::move(v);
        return &top->members.back().second;
    }

    bool scalar(JValue v) {
        v.offset = tokenStart();
        place(std::move(v));
        return true;
    }

    bool null() { return scalar(JValue{}); }
    bool boolean(bool b) {
        JValue v;
        v.kind = JValue::Bool;
        v.b = b;
        return scalar(std::move(v));
    }
    bool number_integer(json::number_integer_t n) {
        JValue v;
        v.kind = JValue::Number;
        v.num = double(n);
        v.integer = true;
        return scalar(std::move(v));
    }
    bool number_unsigned(json::number_unsigned_t n) {
        JValue v;
        v.kind = JValue::Number;
        v.num = double(n);
        v.integer = true;
        return scalar(std::move(v));
    }
    bool number_float(json::number_float_t x, const std::string&) {
        JValue v;
        v.kind = JValue::Number;
        v.num = x;
        return scalar(std::move(v));
    }
    bool string(std::string& s) {
        JValue v;
        v.kind = JValue::String;
        v.str = std::move(s);
        return scalar(std::move(v));
    }
    bool binary(json::binary_t&) { return scalar(JValue{}); }

    bool open(JValue::Kind k) {
        JValue v;
        v.kind = k;
        v.offset = tokenStart();
        if (int(stack.size()) >= kMaxJsonDepth) {
            error = "nesting deeper than " + std::to_string(kMaxJsonDepth) + " arrays and objects";
            errorOffset = v.offset;
            return false;
        }
        stack.push_back(place(std::move(v)));
        return true;
    }
    bool start_object(std::size_t) { return open(JValue::Object); }
    bool start_array(std::size_t) { return open(JValue::Array); }
    bool end_object() {
        lastEnd = std::size_t(cur - text.data());
        stack.pop_back();
        return true;
    }
    bool end_array() { return end_object(); }
    bool key(std::string& k) {
        const std::size_t at = tokenStart();
        JValue* top = stack.back();
        for (const auto& m : top->members)
            if (m.first == k) {
                error = "duplicate key \"" + k + "\" in an object";
                errorOffset = at;
                return false;
            }
        top->members.emplace_back(k, JValue{});
        top->keyOffsets.push_back(at);
        return true;
    }
    bool parse_error(std::size_t position, const std::string& lastToken, const nlohmann::detail::exception& ex) {
        std::string what = ex.what();
        // "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error ..." -> "syntax error ..."
        const std::size_t col = what.find("column ");
        if (col != std::string::npos) {
            const std::size_t colon = what.find(": ", col);
            if (colon != std::string::npos) what = what.substr(colon + 2);
        } else if (what.rfind("[json.exception", 0) == 0 && what.find("] ") != std::string::npos) {
            what = what.substr(what.find("] ") + 2);
        }
        error = what;
        // nlohmann counts the characters read; the offending token is the last of them: point at its start.
        // (At the end of the input nlohmann counts the end as a character read.)
        const std::size_t read = position < text.size() ? position : text.size();
        errorOffset = read >= lastToken.size() ? read - lastToken.size() : 0;
        return false;
    }
};

}  // namespace

JValue parseJson(const std::string& text, const std::string& source) {
    DomBuilder b(text, source);
    b.cur = text.data();
    CountingIter first{text.data(), &b.cur}, last{text.data() + text.size(), nullptr};
    const bool ok = json::sax_parse(first, last, &b);
    if (!ok || !b.haveRoot) {
        const std::string why = b.error.empty() ? "not a JSON document" : b.error;
        throw SceneError(source + ":" + lineColumn(text, b.errorOffset) + ": invalid JSON: " + why);
    }
    return std::move(b.root);
}

}  // namespace sdfmarch::detail
