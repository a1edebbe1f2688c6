#include "json_dom.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <unordered_set>

#include "sdfmarch/scene_file.hpp"

namespace sdfmarch::detail {

const JValue* JValue::item(std::size_t k) const {
    const JValue* p = first();
    for (std::size_t i = 0; i < k; ++i) p = p->next();
    return p;
}

std::vector<JValue::Member> JValue::members() const {
    std::vector<Member> m;
    if (kind() != Object) return m;
    m.reserve(n_);
    const JValue* p = first();
    for (uint32_t i = 0; i < n_; ++i) {
        m.push_back({p, p + 1});
        p = (p + 1)->next();
    }
    return m;
}

const JValue* JValue::find(std::string_view key) const {
    if (kind() != Object) return nullptr;
    const JValue* p = first();
    for (uint32_t i = 0; i < n_; ++i) {
        if (p->str() == key) return p + 1;
        p = (p + 1)->next();
    }
    return nullptr;
}

const char* JValue::kindName() const {
    switch (kind()) {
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

std::string quoteForMessage(std::string_view s, std::size_t limit) {
    std::string out = "\"";
    std::size_t i = 0;
    for (; i < s.size(); ++i) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        // Cut before a character that would pass the limit (never inside a UTF-8 sequence).
        if (i >= limit && (c & 0xC0) != 0x80) break;
        char esc[8];
        if (c == '"' || c == '\\') {
            out += '\\';
            out.push_back(char(c));
        } else if (c == '\n') {
            out += "\\n";
        } else if (c == '\t') {
            out += "\\t";
        } else if (c == '\r') {
            out += "\\r";
        } else if (c < 0x20 || c == 0x7F) {
            std::snprintf(esc, sizeof esc, "\\u%04x", unsigned(c));
            out += esc;
        } else if (c == 0xC2 && i + 1 < s.size() && static_cast<unsigned char>(s[i + 1]) >= 0x80 &&
                   static_cast<unsigned char>(s[i + 1]) <= 0x9F) {
            // C1 controls (U+0080..U+009F: CSI, OSC, ...) act on some terminals too.
            std::snprintf(esc, sizeof esc, "\\u%04x", unsigned(static_cast<unsigned char>(s[i + 1])));
            out += esc;
            ++i;
        } else if (c >= 0x80 && (c < 0xC2 || c > 0xF4)) {
            // not UTF-8 (JSON strings are checked, but a message may quote other text)
            std::snprintf(esc, sizeof esc, "\\x%02x", unsigned(c));
            out += esc;
        } else {
            out.push_back(char(c));
        }
    }
    out += '"';
    if (i < s.size()) out += " (cut: " + std::to_string(s.size()) + " bytes in all)";
    return out;
}

namespace {
struct JsonError {
    std::size_t offset;
    std::string what;
};

// Keys of one open object, hashed once it has more than a few.
struct KeySet {
    std::vector<std::string_view> keys;
    std::unordered_set<std::string_view> hashed;
    void clear() {
        keys.clear();
        hashed.clear();
    }
    // false: already there
    bool insert(std::string_view k) {
        if (!hashed.empty()) return hashed.insert(k).second;
        for (std::string_view e : keys)
            if (e == k) return false;
        keys.push_back(k);
        if (keys.size() > 8) hashed.insert(keys.begin(), keys.end());
        return true;
    }
};
}  // namespace

struct JsonParser {
    const std::string& text;
    const char* const b;  // the text
    const std::size_t size;
    std::size_t i = 0;
    JDoc& doc;
    std::vector<KeySet> keySets;  // by depth

    JsonParser(const std::string& t, JDoc& d) : text(t), b(t.data()), size(t.size()), doc(d) {}

    [[noreturn]] static void fail(std::size_t at, std::string what) { throw JsonError{at, std::move(what)}; }

    int peek() const { return i < size ? static_cast<unsigned char>(b[i]) : -1; }

    void skipSpace() {
        while (i < size && (b[i] == ' ' || b[i] == '\n' || b[i] == '\r' || b[i] == '\t')) ++i;
    }

    // What a byte that starts a token is, as the messages name it.
    std::string tokenName(std::size_t at) const {
        if (at >= size) return "end of input";
        const unsigned char c = static_cast<unsigned char>(b[at]);
        char buf[48];
        switch (c) {
            case '"': return "string literal";
            case '[': case ']': case '{': case '}': case ':': case ',':
                std::snprintf(buf, sizeof buf, "'%c'", c);
                return buf;
            case 0: return "NUL byte";
            default: break;
        }
        if (c == '-' || (c >= '0' && c <= '9')) return "number literal";
        if (c < 0x20 || c == 0x7F) {
            std::snprintf(buf, sizeof buf, "control character U+%04X", unsigned(c));
            return buf;
        }
        if (c >= 0x80) {
            std::snprintf(buf, sizeof buf, "byte 0x%02X", unsigned(c));
            return buf;
        }
        if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z')) return "literal " + word(at);
        std::snprintf(buf, sizeof buf, "'%c'", c);
        return buf;
    }

    // The run of letters, digits, + - . at `at`, quoted for a message.
    std::string word(std::size_t at) const {
        std::size_t e = at;
        while (e < size && ((b[e] >= 'a' && b[e] <= 'z') || (b[e] >= 'A' && b[e] <= 'Z') || (b[e] >= '0' && b[e] <= '9') ||
                            b[e] == '+' || b[e] == '-' || b[e] == '.' || b[e] == '_'))
            ++e;
        return quoteForMessage(std::string_view(b + at, e - at), 40);
    }

    JValue& push(JValue::Kind k, std::size_t at) {
        doc.values_.emplace_back();
        JValue& v = doc.values_.back();
        v.bits_ = uint32_t(k) | uint32_t(at << 4);
        return v;
    }

    void parseDocument() {
        if (size >= (std::size_t(1) << 28)) fail(0, "the text is larger than 256 MB");
        // An upper bound of the number of values and keys: each but the first follows one of [ { , :
        std::size_t bound = 1;
        for (std::size_t k = 0; k < size; ++k) {
            const char c = b[k];
            bound += (c == '[') | (c == '{') | (c == ',') | (c == ':');
        }
        doc.values_.reserve(bound);
        doc.pool_.reserve(size);  // decoded strings are never longer than their text
        if (size >= 3 && b[0] == '\xEF' && b[1] == '\xBB' && b[2] == '\xBF') i = 3;  // a UTF-8 byte order mark
        skipSpace();
        value(0, "value");
        skipSpace();
        if (i < size) fail(i, "syntax error while parsing value - unexpected " + tokenName(i) + "; expected end of input");
    }

    void value(int depth, const char* context) {
        const int c = peek();
        const std::size_t at = i;
        switch (c) {
            case '{': return object(depth + 1);
            case '[': return array(depth + 1);
            case '"': {
                JValue& v = push(JValue::String, at);
                stringBody(v);
                return;
            }
            case 't': literal("true", JValue::Bool, 1, context); return;
            case 'f': literal("false", JValue::Bool, 0, context); return;
            case 'n': literal("null", JValue::Null, 0, context); return;
            default: break;
        }
        if (c == '-' || (c >= '0' && c <= '9')) return number(context);
        if (c == 'N' || c == 'I')
            fail(at, std::string("syntax error while parsing ") + context + " - invalid literal " + word(at) +
                         " (JSON has no NaN or Infinity)");
        fail(at, std::string("syntax error while parsing ") + context + " - unexpected " + tokenName(at) +
                     "; expected a value");
    }

    void literal(const char* word_, JValue::Kind k, uint32_t n, const char* context) {
        const std::size_t at = i;
        const std::size_t len = std::char_traits<char>::length(word_);
        for (std::size_t k2 = 0; k2 < len; ++k2)
            if (i + k2 >= size || b[i + k2] != word_[k2])
                fail(at, std::string("syntax error while parsing ") + context + " - invalid literal " +
                                                        word(at) + "; expected " + word_);
        const std::size_t e = i + len;
        if (e < size && ((b[e] >= 'a' && b[e] <= 'z') || (b[e] >= 'A' && b[e] <= 'Z') || (b[e] >= '0' && b[e] <= '9')))
            fail(at, std::string("syntax error while parsing ") + context + " - invalid literal " + word(at) + "; expected " +
                        word_);
        JValue& v = push(k, at);
        v.n_ = n;
        i = e;
    }

    void number(const char* context) {
        const std::size_t at = i;
        auto digit = [&](std::size_t k) { return k < size && b[k] >= '0' && b[k] <= '9'; };
        auto bad = [&](const char* what) {
            fail(i, std::string("syntax error while parsing ") + context + " - invalid number " +
                        quoteForMessage(std::string_view(b + at, i - at), 40) + ": " + what);
        };
        bool neg = false;
        if (b[i] == '-') {
            neg = true;
            ++i;
        }
        const std::size_t intStart = i;
        if (neg && i < size && (b[i] == 'I' || b[i] == 'N'))
            fail(at, std::string("syntax error while parsing ") + context + " - invalid literal " + word(at) +
                         " (JSON has no NaN or Infinity)");
        if (!digit(i)) bad("expected a digit after '-'");
        if (b[i] == '0') {
            ++i;
            if (digit(i)) bad("a number may not start with 0 unless it is 0");
        } else {
            while (digit(i)) ++i;
        }
        const std::size_t intEnd = i;
        bool integer = true;
        std::size_t fracStart = i, fracEnd = i;
        if (i < size && b[i] == '.') {
            integer = false;
            ++i;
            if (!digit(i)) bad("expected a digit after '.'");
            fracStart = i;
            while (digit(i)) ++i;
            fracEnd = i;
        }
        long long exp10 = 0;
        if (i < size && (b[i] == 'e' || b[i] == 'E')) {
            integer = false;
            ++i;
            bool eneg = false;
            if (i < size && (b[i] == '+' || b[i] == '-')) eneg = b[i++] == '-';
            if (!digit(i)) bad("expected a digit in the exponent");
            while (digit(i)) {
                if (exp10 < 100000000) exp10 = exp10 * 10 + (b[i] - '0');
                ++i;
            }
            if (eneg) exp10 = -exp10;
        }
        JValue& v = push(JValue::Number, at);
        double x = 0;
        const auto r = std::from_chars(b + at, b + i, x);
        if (r.ec == std::errc::result_out_of_range) {
            // Overflow is an error; a value too small for a double is 0 (as strtod gives).
            long long mag = exp10;  // the decimal exponent of the first non-zero digit
            std::size_t k = intStart;
            while (k < intEnd && b[k] == '0') ++k;
            if (k < intEnd) {
                mag += (long long)(intEnd - k) - 1;
            } else {
                k = fracStart;
                while (k < fracEnd && b[k] == '0') ++k;
                mag -= (long long)(k - fracStart) + 1;
            }
            if (mag > 0)
                fail(at, "number overflow parsing '" + std::string(b + at, std::min<std::size_t>(i - at, 40)) +
                             (i - at > 40 ? "...'" : "'"));
            x = neg ? -0.0 : 0.0;
        } else if (r.ec != std::errc() || r.ptr != b + i) {
            fail(at, "invalid number");
        }
        if (integer) {
            // Fits in 64 bits (signed when negative): at most 19 digits, or 20 not above 18446744073709551615.
            const std::size_t digits = intEnd - intStart;
            if (neg) {
                integer = digits < 19 || (digits == 19 && std::string_view(b + intStart, 19) <= "9223372036854775808");
            } else {
                integer = digits < 20 || (digits == 20 && std::string_view(b + intStart, 20) <= "18446744073709551615");
            }
        }
        v.u_.num = x;
        if (integer) v.bits_ |= 8u;
    }

    // At the opening quote: reads the string into v (pointing into the text when it has no escapes).
    void stringBody(JValue& v) {
        const std::size_t open = i;
        ++i;
        const std::size_t start = i;
        bool escaped = false;
        std::size_t poolStart = 0;
        std::vector<char>& pool = doc.pool_;
        auto bad = [&](std::size_t at, const std::string& what) {
            fail(at, "syntax error while parsing value - invalid string: " + what);
        };
        for (;;) {
            if (i >= size) bad(open, "missing closing quote");
            const unsigned char c = static_cast<unsigned char>(b[i]);
            if (c == '"') break;
            if (c < 0x20) {
                char buf[80];
                std::snprintf(buf, sizeof buf, "control character U+%04X%s must be escaped", unsigned(c),
                              c == 0 ? " (NUL)" : (c == '\n' ? " (line feed)" : ""));
                bad(i, buf);
            }
            if (c == '\\') {
                if (!escaped) {
                    escaped = true;
                    poolStart = pool.size();
                    pool.insert(pool.end(), b + start, b + i);
                }
                const std::size_t at = i;
                ++i;
                if (i >= size) bad(open, "missing closing quote");
                switch (b[i]) {
                    case '"': pool.push_back('"'); break;
                    case '\\': pool.push_back('\\'); break;
                    case '/': pool.push_back('/'); break;
                    case 'b': pool.push_back('\b'); break;
                    case 'f': pool.push_back('\f'); break;
                    case 'n': pool.push_back('\n'); break;
                    case 'r': pool.push_back('\r'); break;
                    case 't': pool.push_back('\t'); break;
                    case 'u': {
                        unsigned cp = hex4(at);
                        if (cp >= 0xDC00 && cp <= 0xDFFF) bad(at, "a low surrogate \\u" + hexText(cp) + " without a high one before it");
                        if (cp >= 0xD800 && cp <= 0xDBFF) {
                            if (!(i + 2 < size && b[i + 1] == '\\' && b[i + 2] == 'u'))
                                bad(at, "the high surrogate \\u" + hexText(cp) + " must be followed by a low one (\\uDC00..\\uDFFF)");
                            const std::size_t at2 = i + 1;
                            i += 2;
                            const unsigned lo = hex4(at2);
                            if (!(lo >= 0xDC00 && lo <= 0xDFFF))
                                bad(at2, "the high surrogate \\u" + hexText(cp) + " must be followed by a low one (\\uDC00..\\uDFFF)");
                            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
                        }
                        utf8(pool, cp);
                        break;
                    }
                    default: bad(at, "forbidden character after backslash (expected one of \" \\ / b f n r t u)");
                }
                ++i;
                continue;
            }
            std::size_t len = 1;
            if (c >= 0x80) len = utf8Length(i);
            if (escaped) pool.insert(pool.end(), b + i, b + i + len);
            i += len;
        }
        if (escaped) {
            v.u_.str = pool.data() + poolStart;
            v.n_ = uint32_t(pool.size() - poolStart);
        } else {
            v.u_.str = b + start;
            v.n_ = uint32_t(i - start);
        }
        ++i;  // the closing quote
    }

    static std::string hexText(unsigned cp) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "%04X", cp);
        return buf;
    }

    // At 'u' after the backslash at `at`: reads 4 hex digits, leaves i on the last.
    unsigned hex4(std::size_t at) {
        unsigned cp = 0;
        for (int k = 0; k < 4; ++k) {
            ++i;
            const int c = peek();
            int d = -1;
            if (c >= '0' && c <= '9') d = c - '0';
            else if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
            else if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
            if (d < 0) fail(at, "syntax error while parsing value - invalid string: '\\u' must be followed by 4 hex digits");
            cp = cp * 16 + unsigned(d);
        }
        return cp;
    }

    static void utf8(std::vector<char>& out, unsigned cp) {
        if (cp < 0x80) {
            out.push_back(char(cp));
        } else if (cp < 0x800) {
            out.push_back(char(0xC0 | (cp >> 6)));
            out.push_back(char(0x80 | (cp & 0x3F)));
        } else if (cp < 0x10000) {
            out.push_back(char(0xE0 | (cp >> 12)));
            out.push_back(char(0x80 | ((cp >> 6) & 0x3F)));
            out.push_back(char(0x80 | (cp & 0x3F)));
        } else {
            out.push_back(char(0xF0 | (cp >> 18)));
            out.push_back(char(0x80 | ((cp >> 12) & 0x3F)));
            out.push_back(char(0x80 | ((cp >> 6) & 0x3F)));
            out.push_back(char(0x80 | (cp & 0x3F)));
        }
    }

    // The length of the well-formed UTF-8 sequence at k, or an error at its first bad byte.
    std::size_t utf8Length(std::size_t k) const {
        auto byte = [&](std::size_t j) { return j < size ? static_cast<unsigned char>(b[j]) : 0u; };
        const unsigned c = byte(k);
        unsigned lo = 0x80, hi = 0xBF;
        std::size_t len;
        if (c >= 0xC2 && c <= 0xDF) {
            len = 2;
        } else if (c >= 0xE0 && c <= 0xEF) {
            len = 3;
            if (c == 0xE0) lo = 0xA0;
            if (c == 0xED) hi = 0x9F;  // no surrogates
        } else if (c >= 0xF0 && c <= 0xF4) {
            len = 4;
            if (c == 0xF0) lo = 0x90;
            if (c == 0xF4) hi = 0x8F;
        } else {
            fail(k, "syntax error while parsing value - invalid string: ill-formed UTF-8 byte 0x" + hexByte(c));
        }
        for (std::size_t j = 1; j < len; ++j) {
            const unsigned d = byte(k + j);
            if (d < (j == 1 ? lo : 0x80u) || d > (j == 1 ? hi : 0xBFu))
                fail(k + j < size ? k + j : size,
                     "syntax error while parsing value - invalid string: ill-formed UTF-8 byte 0x" + hexByte(d));
        }
        return len;
    }

    static std::string hexByte(unsigned c) {
        char buf[4];
        std::snprintf(buf, sizeof buf, "%02X", c);
        return buf;
    }

    void open(int depth) {
        if (depth > kMaxJsonDepth) fail(i, "nesting deeper than " + std::to_string(kMaxJsonDepth) + " arrays and objects");
    }

    void close(std::size_t index, uint32_t count) {
        JValue& v = doc.values_[index];
        v.n_ = count;
        v.u_.span = doc.values_.size() - index;
    }

    void array(int depth) {
        open(depth);
        const std::size_t index = doc.values_.size();
        push(JValue::Array, i);
        ++i;
        uint32_t count = 0;
        skipSpace();
        if (peek() == ']') {
            ++i;
            return close(index, 0);
        }
        for (;;) {
            skipSpace();
            value(depth, "value");
            ++count;
            skipSpace();
            const int c = peek();
            if (c == ']') {
                ++i;
                return close(index, count);
            }
            if (c != ',')
                fail(i, "syntax error while parsing array - unexpected " + tokenName(i) + "; expected ']'");
            const std::size_t comma = i;
            ++i;
            skipSpace();
            if (peek() == ']') fail(comma, "syntax error while parsing array - a comma before ']' (JSON allows no trailing comma)");
        }
    }

    void object(int depth) {
        open(depth);
        const std::size_t index = doc.values_.size();
        push(JValue::Object, i);
        ++doc.objects_;
        ++i;
        if (keySets.size() <= std::size_t(depth)) keySets.resize(std::size_t(depth) + 1);
        keySets[std::size_t(depth)].clear();
        uint32_t count = 0;
        skipSpace();
        if (peek() == '}') {
            ++i;
            return close(index, 0);
        }
        for (;;) {
            skipSpace();
            if (peek() != '"')
                fail(i, "syntax error while parsing object key - unexpected " + tokenName(i) + "; expected string literal");
            const std::size_t at = i;
            JValue& k = push(JValue::String, at);
            stringBody(k);
            if (!keySets[std::size_t(depth)].insert(k.str()))
                fail(at, "duplicate key " + quoteForMessage(k.str()) + " in an object");
            skipSpace();
            if (peek() != ':')
                fail(i, "syntax error while parsing object separator - unexpected " + tokenName(i) + "; expected ':'");
            ++i;
            skipSpace();
            value(depth, "object value");
            ++count;
            skipSpace();
            const int c = peek();
            if (c == '}') {
                ++i;
                return close(index, count);
            }
            if (c != ',') fail(i, "syntax error while parsing object - unexpected " + tokenName(i) + "; expected '}'");
            const std::size_t comma = i;
            ++i;
            skipSpace();
            if (peek() == '}') fail(comma, "syntax error while parsing object - a comma before '}' (JSON allows no trailing comma)");
        }
    }
};

JDoc parseJson(const std::string& text, const std::string& source) {
    JDoc doc;
    JsonParser p(text, doc);
    try {
        p.parseDocument();
    } catch (const JsonError& e) {
        throw SceneError(source + ":" + lineColumn(text, e.offset) + ": invalid JSON: " + e.what);
    }
    return doc;
}

}  // namespace sdfmarch::detail
