#pragma once
// A JSON document with the byte offset of every value and key, parsed by
// nlohmann-json's SAX interface (nlohmann's own DOM keeps no positions), so
// that every error in a scene file can name its line and column.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace sdfmarch::detail {

struct JValue {
    enum Kind { Null, Bool, Number, String, Array, Object } kind = Null;
    bool b = false;
    double num = 0;
    bool integer = false;        // written without fraction or exponent (and fits in 64 bits)
    std::string str;
    std::vector<JValue> items;                            // Array
    std::vector<std::pair<std::string, JValue>> members;  // Object, in file order
    std::vector<std::size_t> keyOffsets;                  // Object: where each key starts
    std::size_t offset = 0;                               // where the value starts

    const JValue* find(const std::string& key) const;
    const char* kindName() const;  // "a number", "an object", ...
};

// The deepest nesting of arrays and objects a scene file may have.
constexpr int kMaxJsonDepth = 200;

// Parses `text`; throws SceneError "source:line:column: invalid JSON: ..."
// (duplicate keys and nesting deeper than kMaxJsonDepth are errors too).
JValue parseJson(const std::string& text, const std::string& source);

// "line:column" (both from 1; the column counts bytes) of a byte offset.
std::string lineColumn(const std::string& text, std::size_t offset);

}  // namespace sdfmarch::detail
