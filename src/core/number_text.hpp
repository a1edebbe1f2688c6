#pragma once
// Numbers as text, both ways, with one set of rules for every setting, option
// and message.
//
// Out: the shortest text that reads back as the same value (as a float when it
// is one), so 1e+30 prints as 1e+30 and the float just above it as
// 1.00000002e+30, never rounded into a bound it does not meet.
//
// In: the whole text is a plain decimal number, nothing else. An integer is
// [+-]digits; a real number is [+-]digits[.digits][(e|E)[+-]digits] (either
// side of the point may be empty, not both). Refused: an empty text, spaces
// anywhere, hexadecimal (0x10, 0x1p3), inf, nan, trailing characters, and a
// value the type cannot hold (an integer overflow, a real that overflows to
// infinity; one that underflows reads as the tiny value or zero it rounds to).
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <type_traits>

namespace sdfmarch::detail {

inline std::string numberText(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    const bool isFloat = double(float(v)) == v;
    char buf[64];
    for (int prec = 6; prec <= 17; ++prec) {
        std::snprintf(buf, sizeof buf, "%.*g", prec, v);
        const double back = std::strtod(buf, nullptr);
        // As a float both ways: read as a float, and read as a double then rounded.
        if (isFloat ? float(back) == float(v) && std::strtof(buf, nullptr) == float(v) : back == v) break;
    }
    return buf;
}

namespace number_text {
inline bool digit(char c) { return c >= '0' && c <= '9'; }
// True when the whole of `s` is a real number of the grammar above.
inline bool isDecimalReal(const std::string& s) {
    std::size_t i = 0, n = s.size();
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t digits = 0;
    while (i < n && digit(s[i])) ++i, ++digits;
    if (i < n && s[i] == '.') {
        ++i;
        while (i < n && digit(s[i])) ++i, ++digits;
    }
    if (digits == 0) return false;
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        ++i;
        if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
        std::size_t e = 0;
        while (i < n && digit(s[i])) ++i, ++e;
        if (e == 0) return false;
    }
    return i == n;
}
inline bool isDecimalInteger(const std::string& s) {
    std::size_t i = 0;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    if (i == s.size()) return false;
    for (; i < s.size(); ++i)
        if (!digit(s[i])) return false;
    return true;
}
}  // namespace number_text

// Whole-text integer by the rules above; false on anything else.
inline bool parseInteger(const std::string& text, long& out) {
    if (!number_text::isDecimalInteger(text)) return false;
    errno = 0;
    const long v = std::strtol(text.c_str(), nullptr, 10);
    if (errno == ERANGE) return false;
    out = v;
    return true;
}
inline bool parseInteger(const std::string& text, int& out) {
    long v = 0;
    if (!parseInteger(text, v) || v < INT_MIN || v > INT_MAX) return false;
    out = int(v);
    return true;
}

// Whole-text real number by the rules above, rounded once to the type (float
// or double); false on anything else.
template <class T>
bool parseReal(const std::string& text, T& out) {
    static_assert(std::is_same<T, float>::value || std::is_same<T, double>::value, "float or double");
    if (!number_text::isDecimalReal(text)) return false;
    errno = 0;
    T v;
    if constexpr (std::is_same<T, float>::value) v = std::strtof(text.c_str(), nullptr);
    else v = std::strtod(text.c_str(), nullptr);
    if (errno == ERANGE && std::isinf(v)) return false;
    out = v;
    return true;
}

// What the rules accept, for messages: "a decimal number" / "a whole decimal number".
constexpr const char* kRealRule = "a decimal number such as 2, -0.5 or 1e-3";
constexpr const char* kIntegerRule = "a whole decimal number";

}  // namespace sdfmarch::detail
