#pragma once
// A JSON document with the byte offset of every value and key, so that every
// error in a scene file can name its line and column.
//
// Compact: the values sit in one array in document order, 16 bytes each
// whatever their kind (a container holds how many entries its subtree spans,
// so its children follow it; an object's entries are key, value, key, ...).
// Strings without escapes point into the text (which must outlive the
// document); decoded strings live in a pool that never moves. Parsing is one
// pass, linear in the text, duplicate keys included (hashed past a few keys).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace sdfmarch::detail {

class JValue {
public:
    enum Kind : uint8_t { Null, Bool, Number, String, Array, Object };

    Kind kind() const { return Kind(bits_ & 7u); }
    bool boolean() const { return n_ != 0; }
    double num() const { return u_.num; }
    bool integer() const { return (bits_ & 8u) != 0;  }  // written without fraction or exponent (and fits in 64 bits)
    std::string_view str() const { return {u_.str, n_}; }
    std::size_t offset() const { return bits_ >> 4; }  // where the value (or key) starts in the text
    // Arrays: the number of items; objects: the number of members.
    std::size_t size() const { return (kind() == Array || kind() == Object) ? n_ : 0; }

    // The entry after this value and its subtree.
    const JValue* next() const { return this + ((kind() == Array || kind() == Object) ? u_.span : 1); }
    // Array items, in order: first() then next() ...; item(k) walks k steps.
    const JValue* first() const { return this + 1; }
    const JValue* item(std::size_t k) const;
    // Object members: key(i) is a String (offset: where the key starts), value(i) follows it.
    struct Member {
        const JValue* key;
        const JValue* value;
    };
    std::vector<Member> members() const;
    const JValue* find(std::string_view key) const;
    const char* kindName() const;  // "a number", "an object", ...

private:
    friend struct JsonParser;
    uint32_t bits_ = 0;  // kind (3 bits), integer (1 bit), offset (28 bits: texts below 256 MB)
    uint32_t n_ = 0;     // string length, item or member count, boolean
    union U {
        double num;
        const char* str;
        uint64_t span;  // containers: entries including this one and every descendant
    } u_{0.0};
};
static_assert(sizeof(JValue) == 16, "a JSON value takes 16 bytes");

class JDoc {
public:
    const JValue& root() const { return values_.front(); }
    std::size_t valueCount() const { return values_.size(); }
    std::size_t objectCount() const { return objects_; }

private:
    friend struct JsonParser;
    std::vector<JValue> values_;
    std::vector<char> pool_;  // decoded strings (reserved once: never moves)
    std::size_t objects_ = 0;
};

// The deepest nesting of arrays and objects a scene file may have.
constexpr int kMaxJsonDepth = 200;

// Parses `text` (kept alive by the caller as long as the document); throws
// SceneError "source:line:column: invalid JSON: ..." naming the byte where the
// text stops being JSON (duplicate keys, NUL bytes and nesting deeper than
// kMaxJsonDepth are errors too).
JDoc parseJson(const std::string& text, const std::string& source);

// "line:column" (both from 1; the column counts bytes) of a byte offset.
std::string lineColumn(const std::string& text, std::size_t offset);

// `s` as a JSON string literal fit for a message: quotes and backslashes
// escaped, control characters (C0, DEL and C1) as \n, \t or \u001b, and cut
// after about `limit` bytes (on a character boundary), saying how long it was.
std::string quoteForMessage(std::string_view s, std::size_t limit = 200);

}  // namespace sdfmarch::detail
