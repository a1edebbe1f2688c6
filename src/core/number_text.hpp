#pragma once
// Numbers in messages: the shortest text that reads back as the same value (as
// a float when it is one), so 1e+30 prints as 1e+30 and the float just above
// it as 1.00000002e+30, never rounded into a bound it does not meet.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace sdfmarch::detail {

inline std::string numberText(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    const bool isFloat = double(float(v)) == v;
    char buf[64];
    for (int prec = 6; prec <= 17; ++prec) {
        std::snprintf(buf, sizeof buf, "%.*g", prec, v);
        const double back = std::strtod(buf, nullptr);
        if (isFloat ? float(back) == float(v) : back == v) break;
    }
    return buf;
}

}  // namespace sdfmarch::detail
