// Scene files (docs/scene-format.md) into a SceneProgram: every value is
// checked against the format, and every error names the file, line, column
// and JSON path of the value and what was expected there.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "json_dom.hpp"
#include "loader.hpp"
#include "settings_by_name.hpp"

namespace sdfmarch::detail {
namespace {

constexpr double kBig = 1e6;  // largest length or coordinate a scene may use

std::string numText(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

// Another module's message, which may quote a value from the file whole: its
// control characters escaped, and cut after about 300 bytes.
std::string boundedMessage(const std::string& what) {
    const std::string q = quoteForMessage(what, 300);  // "...", with \" and \\ escaped
    std::string out;
    const std::size_t close = q.rfind('"');
    for (std::size_t i = 1; i < close; ++i) {
        if (q[i] == '\\' && (q[i + 1] == '"' || q[i + 1] == '\\')) ++i;  // quotes and backslashes as they were
        out += q[i];
    }
    if (close + 1 < q.size()) out += " ..." + q.substr(close + 1);
    return out;
}

// Text from the file in a message: quoted, escaped and cut (json_dom.hpp).
std::string quote(std::string_view s) { return quoteForMessage(s); }

struct NodeType {
    const char* name;
    NodeKind kind;  // RepeatLimited never appears here: "repeat" with "count" becomes it
    std::vector<const char*> fields;  // besides type, name and material
};

const std::vector<NodeType>& nodeTypes() {
    static const std::vector<NodeType> t = {
        {"sphere", NodeKind::Sphere, {"radius"}},
        {"box", NodeKind::Box, {"half-size"}},
        {"round-box", NodeKind::RoundBox, {"half-size", "radius"}},
        {"box-frame", NodeKind::BoxFrame, {"half-size", "edge"}},
        {"torus", NodeKind::Torus, {"major-radius", "minor-radius"}},
        {"cylinder", NodeKind::Cylinder, {"half-height", "radius"}},
        {"capsule", NodeKind::Capsule, {"a", "b", "radius"}},
        {"cone", NodeKind::Cone, {"half-height", "radius-bottom", "radius-top"}},
        {"octahedron", NodeKind::Octahedron, {"size"}},
        {"plane", NodeKind::Plane, {"normal", "offset"}},
        {"ellipsoid", NodeKind::Ellipsoid, {"radii"}},
        {"union", NodeKind::Union, {"children"}},
        {"intersection", NodeKind::Intersection, {"children"}},
        {"subtraction", NodeKind::Subtraction, {"children"}},
        {"smooth-union", NodeKind::SmoothUnion, {"k", "children"}},
        {"smooth-intersection", NodeKind::SmoothIntersection, {"k", "children"}},
        {"smooth-subtraction", NodeKind::SmoothSubtraction, {"k", "children"}},
        {"translate", NodeKind::Translate, {"offset", "child"}},
        {"rotate", NodeKind::Rotate, {"axis", "degrees", "euler", "child"}},
        {"scale", NodeKind::Scale, {"factor", "child"}},
        {"mirror", NodeKind::Mirror, {"axes", "child"}},
        {"round", NodeKind::Round, {"radius", "child"}},
        {"onion", NodeKind::Onion, {"thickness", "child"}},
        {"repeat", NodeKind::Repeat, {"period", "count", "child"}},
    };
    return t;
}

std::string typeList() {
    std::string s;
    for (const NodeType& t : nodeTypes()) s += (s.empty() ? "" : ", ") + std::string(t.name);
    return s;
}

// A numeric range: lo/hi, each open or closed.
struct Range {
    double lo, hi;
    bool loOpen, hiOpen;
    bool integer = false;
    std::string text() const {
        std::string kind = integer ? "an integer" : "a number";
        if (lo == -kBig && hi == kBig && !loOpen && !hiOpen) return kind + " in [-1e6, 1e6]";
        return kind + " in " + std::string(loOpen ? "(" : "[") + numText(lo) + ", " + numText(hi) + (hiOpen ? ")" : "]");
    }
    bool contains(double v) const {
        if (!std::isfinite(v)) return false;
        if (loOpen ? !(v > lo) : !(v >= lo)) return false;
        if (hiOpen ? !(v < hi) : !(v <= hi)) return false;
        if (integer && std::floor(v) != v) return false;
        return true;
    }
};
const Range kLength{0, kBig, true, false};      // radii, half sizes: (0, 1e6]
const Range kLength0{0, kBig, false, false};    // [0, 1e6]
const Range kCoord{-kBig, kBig, false, false};  // positions, offsets
const Range kColour{0, 1000, false, false};
const Range kFactor{1e-4, 1e4, false, false};
// Ellipsoid radii: the formula divides by r squared and squares again, so a
// smaller radius overflows a float (NaN fields) a short way from the origin.
const Range kRadius{1e-4, kBig, false, false};
const Range kDegrees{-1e5, 1e5, false, false};

class Loader {
public:
    Loader(const std::string& text, const std::string& source, SceneProgram& g) : text_(text), source_(source), g_(g) {}

    void load(const JValue& doc) {
        if (doc.kind() != JValue::Object) fail(doc, "$", "expected an object (a scene file), got " + std::string(doc.kindName()));
        allowOnly(doc, "$", {"sdfmarch", "name", "description", "camera", "light", "settings", "materials", "scene"},
                  "the top level of a scene file");
        const JValue* ver = doc.find("sdfmarch");
        if (!ver) fail(doc, "$", "missing \"sdfmarch\": the format version (1), e.g. {\"sdfmarch\": 1, ...}");
        if (ver->kind() == JValue::Number && !ver->integer() && ver->num() == 1)
            fail(*ver, "sdfmarch", "expected the integer 1 (the only version of the format), got " + describe(*ver) +
                                       ": write the version without a fraction or exponent");
        if (ver->kind() != JValue::Number || !ver->integer() || ver->num() != 1)
            fail(*ver, "sdfmarch", "expected 1 (the only version of the format), got " + describe(*ver));
        if (const JValue* n = doc.find("name")) g_.name = str(*n, "name", "a string");
        if (const JValue* d = doc.find("description")) str(*d, "description", "a string");
        if (const JValue* m = doc.find("materials")) materials(*m, "materials");
        if (const JValue* c = doc.find("camera")) camera(*c, "camera");
        if (const JValue* l = doc.find("light")) light(*l, "light");
        if (const JValue* s = doc.find("settings")) settings(*s, "settings");
        const JValue* root = doc.find("scene");
        if (!root) fail(doc, "$", "missing \"scene\": the root node of the distance field");
        g_.root = node(*root, "scene", 1, -1, 1.0);
        if (defaultUsed_) {
            // Primitives without a material wear a neutral grey with the next free id.
            MaterialDef m;
            m.name = "(default)";
            m.id = defaultId();
            m.type = MaterialType::Solid;
            m.a = {0.5f, 0.5f, 0.5f};
            for (TreeNode& n : g_.nodes)
                if (isPrimitive(n.kind) && n.id < 0) n.id = float(m.id);
            g_.materials.push_back(m);
        }
        checkSettingsTogether(doc);
    }

private:
    const std::string& text_;
    const std::string& source_;
    SceneProgram& g_;
    std::map<std::string, int> matIndex_;  // name -> index in g_.materials
    bool defaultUsed_ = false;
    std::size_t nodesSeen_ = 0;
    const JValue* settingsValue_ = nullptr;

    [[noreturn]] void fail(const JValue& at, const std::string& path, const std::string& what) const {
        failAt(at.offset(), path, what);
    }
    [[noreturn]] void failAt(std::size_t offset, const std::string& path, const std::string& what) const {
        throw SceneError(source_ + ":" + lineColumn(text_, offset) + ": " + path + ": " + what);
    }

    // A value as the file writes it: a number by its own text (1.0 stays 1.0), a string quoted and cut.
    std::string describe(const JValue& v) const {
        switch (v.kind()) {
            case JValue::Number: return numberText(v);
            case JValue::String: return "the string " + quoteForMessage(v.str(), 40);
            case JValue::Bool: return v.boolean() ? "true" : "false";
            default: return v.kindName();
        }
    }

    std::string numberText(const JValue& v) const {
        std::size_t e = v.offset();
        while (e < text_.size() && e - v.offset() < 40 &&
               ((text_[e] >= '0' && text_[e] <= '9') || text_[e] == '-' || text_[e] == '+' || text_[e] == '.' ||
                text_[e] == 'e' || text_[e] == 'E'))
            ++e;
        if (e == v.offset()) return numText(v.num());
        std::string t = text_.substr(v.offset(), e - v.offset());
        if (e < text_.size() && e - v.offset() == 40 && std::isdigit(static_cast<unsigned char>(text_[e]))) t += "...";
        return t;
    }

    // A name from the file as a message shows it: as is when it is plain and short, else quoted, escaped and cut.
    static std::string nameForMessage(std::string_view s) {
        bool plain = !s.empty() && s.size() <= 60;
        for (char c : s)
            plain = plain && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_');
        return plain ? std::string(s) : quoteForMessage(s, 60);
    }
    // A member of a JSON path: .name, or ["name"] when it is not plain.
    static std::string pathName(std::string_view s) {
        const std::string n = nameForMessage(s);
        return n.size() && n[0] == '"' ? "[" + n + "]" : n;
    }

    static std::string join(const std::vector<const char*>& names) {
        std::string s;
        for (const char* n : names) s += (s.empty() ? "" : ", ") + std::string(n);
        return s;
    }

    void allowOnly(const JValue& obj, const std::string& path, const std::vector<const char*>& names,
                   const std::string& what) const {
        for (const JValue::Member& m : obj.members()) {
            const std::string_view k = m.key->str();
            bool ok = false;
            for (const char* n : names) ok = ok || k == n;
            if (!ok)
                failAt(m.key->offset(), path, "unknown field " + quote(k) + " in " + what + " (expected: " + join(names) + ")");
        }
    }

    std::string str(const JValue& v, const std::string& path, const std::string& expected) const {
        if (v.kind() != JValue::String) fail(v, path, "expected " + expected + ", got " + describe(v));
        return std::string(v.str());
    }

    double number(const JValue& v, const std::string& path, const Range& r) const {
        if (v.kind() != JValue::Number) fail(v, path, "expected " + r.text() + ", got " + describe(v));
        if (!r.contains(v.num())) fail(v, path, "expected " + r.text() + ", got " + describe(v));
        floatHolds(v, path, r);
        return v.num();
    }
    // Scene numbers become floats: one that a float holds only as 0 or a subnormal (which packets may
    // flush to 0 and the scalar oracle keeps) is refused.
    void floatHolds(const JValue& v, const std::string& path, const Range& r) const {
        const double x = v.num();
        if (x != 0 && std::fabs(x) < double(std::numeric_limits<float>::min()))
            fail(v, path, "expected " + r.text() + ", got " + describe(v) + ", below the smallest normal float (" +
                              numText(double(std::numeric_limits<float>::min())) + "): write 0 or a larger number");
    }
    float fnum(const JValue& v, const std::string& path, const Range& r) const { return float(number(v, path, r)); }

    Float3 vec3(const JValue& v, const std::string& path, const Range& r) const {
        const std::string expected = "an array of 3 numbers, each " + r.text().substr(r.text().find(' ') + 1);
        if (v.kind() != JValue::Array || v.size() != 3)
            fail(v, path, "expected " + expected + ", got " + (v.kind() == JValue::Array ? "an array of " + std::to_string(v.size()) : describe(v)));
        float c[3];
        const JValue* item = v.first();
        for (int k = 0; k < 3; ++k, item = item->next()) {
            const JValue& e = *item;
            const std::string p = path + "[" + std::to_string(k) + "]";
            if (e.kind() != JValue::Number || !r.contains(e.num())) fail(e, p, "expected " + r.text() + ", got " + describe(e));
            floatHolds(e, p, r);
            c[k] = float(e.num());
        }
        return {c[0], c[1], c[2]};
    }

    const JValue& need(const JValue& obj, const char* key, const std::string& path, const std::string& what,
                       const std::string& expected) const {
        const JValue* v = obj.find(key);
        if (!v) fail(obj, path, what + " needs " + quote(key) + " (" + expected + ")");
        return *v;
    }

    // ------------------------------------------------------------ materials

    int defaultId() const {
        int id = 0;
        for (const MaterialDef& m : g_.materials) id = std::max(id, m.id + 1);
        return id;
    }

    void materials(const JValue& v, const std::string& path) {
        if (v.kind() != JValue::Object)
            fail(v, path, "expected an object of named materials, e.g. {\"ground\": {\"type\": \"checker\"}}, got " + describe(v));
        std::set<int> ids;
        int next = 0;
        for (const JValue::Member& member : v.members()) {
            const std::string name(member.key->str());
            const JValue& m = *member.value;
            const std::string pn = pathName(name);
            const std::string p = path + (pn[0] == '[' ? "" : ".") + pn;
            if (name.empty()) failAt(member.key->offset(), path, "a material needs a non-empty name");
            MaterialDef d = material(m, p);
            d.name = name;
            if (const JValue* id = m.find("id")) {
                d.id = int(number(*id, p + ".id", Range{0, 65535, false, false, true}));
            } else {
                while (ids.count(next)) ++next;
                d.id = next;
            }
            if (ids.count(d.id)) fail(m.find("id") ? *m.find("id") : m, p + ".id", "material id " + std::to_string(d.id) + " is used twice");
            ids.insert(d.id);
            next = std::max(next, d.id + 1);
            matIndex_[name] = int(g_.materials.size());
            g_.materials.push_back(d);
        }
    }

    MaterialDef material(const JValue& m, const std::string& p) const {
        if (m.kind() != JValue::Object) fail(m, p, "expected a material object with a \"type\", got " + describe(m));
        const JValue& tv = need(m, "type", p, "a material", "solid, checker, stripes or palette");
        const std::string type = str(tv, p + ".type", "solid, checker, stripes or palette");
        MaterialDef d;
        auto vec = [&](const char* key, Float3 def, const Range& r) {
            const JValue* x = m.find(key);
            return x ? vec3(*x, p + "." + key, r) : def;
        };
        auto num = [&](const char* key, float def, const Range& r) {
            const JValue* x = m.find(key);
            return x ? fnum(*x, p + "." + key, r) : def;
        };
        if (type == "solid") {
            allowOnly(m, p, {"type", "id", "color"}, "a solid material");
            d.type = MaterialType::Solid;
            d.a = vec3(need(m, "color", p, "a solid material", "an array of 3 numbers"), p + ".color", kColour);
        } else if (type == "checker") {
            allowOnly(m, p, {"type", "id", "a", "b", "scale"}, "a checker material");
            d.type = MaterialType::Checker;
            d.a = vec("a", {0.30f, 0.30f, 0.30f}, kColour);
            d.b = vec("b", {0.12f, 0.12f, 0.12f}, kColour);
            d.scale = num("scale", 1.0f, kLength);
        } else if (type == "stripes") {
            allowOnly(m, p, {"type", "id", "a", "b", "frequency", "direction"}, "a stripes material");
            d.type = MaterialType::Stripes;
            d.a = vec("a", {0.40f, 0.12f, 0.06f}, kColour);
            d.b = vec("b", {0.42f, 0.36f, 0.22f}, kColour);
            d.freq = num("frequency", 14.0f, kLength);
            d.dir = vec("direction", {1, 1, 0}, kCoord);
        } else if (type == "palette") {
            allowOnly(m, p, {"type", "id", "a", "b", "c", "d", "direction", "gain"}, "a palette material");
            d.type = MaterialType::Palette;
            const Range r{-1000, 1000, false, false};
            d.a = vec("a", {0.5f, 0.5f, 0.5f}, r);
            d.b = vec("b", {0.5f, 0.5f, 0.5f}, r);
            d.c = vec("c", {1, 1, 1}, r);
            d.d = vec("d", {0.0f, 0.33f, 0.67f}, r);
            d.dir = vec("direction", {0.25f, 0.6f, 0.0f}, kCoord);
            d.gain = num("gain", 0.35f, Range{0, 1000, false, false});
        } else {
            fail(tv, p + ".type", "unknown material type " + quote(type) + ": expected solid, checker, stripes or palette");
        }
        return d;
    }

    // ------------------------------------------------------------ camera, light, settings

    void camera(const JValue& v, const std::string& path) {
        if (v.kind() != JValue::Object) fail(v, path, "expected a camera object (orbit or look-at), got " + describe(v));
        auto num = [&](const char* key, float def, const Range& r) {
            const JValue* x = v.find(key);
            return x ? fnum(*x, path + "." + key, r) : def;
        };
        const Range fov{0, 180, true, true};
        try {
            if (v.find("eye")) {
                allowOnly(v, path, {"eye", "target", "up", "fov"}, "a look-at camera");
                const Float3 eye = vec3(*v.find("eye"), path + ".eye", kCoord);
                const Float3 ta = v.find("target") ? vec3(*v.find("target"), path + ".target", kCoord) : Float3{0, 0, 0};
                const Float3 up = v.find("up") ? vec3(*v.find("up"), path + ".up", kCoord) : Float3{0, 1, 0};
                g_.camera = Camera::lookAt(eye, ta, up, num("fov", 45, fov));
            } else {
                allowOnly(v, path, {"target", "radius", "yaw", "pitch", "fov"},
                          "an orbit camera (a look-at camera has \"eye\")");
                const Float3 ta = v.find("target") ? vec3(*v.find("target"), path + ".target", kCoord) : Float3{0, 0, 0};
                const float r = fnum(need(v, "radius", path, "an orbit camera", "a number > 0"), path + ".radius", kLength);
                g_.camera = Camera::orbit(ta, r, num("yaw", 0, kDegrees), num("pitch", 0, Range{-90, 90, true, true}),
                                          num("fov", 45, fov));
            }
            cameraBasis(g_.camera);
        } catch (const SceneError&) {
            throw;
        } catch (const std::exception& e) {
            fail(v, path, "not a usable camera: " + boundedMessage(e.what()));
        }
        g_.hasCamera = true;
    }

    void light(const JValue& v, const std::string& path) {
        if (v.kind() != JValue::Object) fail(v, path, "expected a light object, got " + describe(v));
        allowOnly(v, path, {"direction", "color", "strength"}, "the light");
        if (const JValue* d = v.find("direction")) setting(*d, path + ".direction", "light-dir");
        if (const JValue* c = v.find("color")) setting(*c, path + ".color", "sun-col");
        if (const JValue* s = v.find("strength")) setting(*s, path + ".strength", "sun-strength");
    }

    void settings(const JValue& v, const std::string& path) {
        if (v.kind() != JValue::Object)
            fail(v, path, "expected an object of render settings by their command-line names, got " + describe(v));
        settingsValue_ = &v;
        // stages before shadows (a shadow mode applies to the stage list), then the rest in file order
        for (int pass = 0; pass < 3; ++pass)
            for (const JValue::Member& m : v.members()) {
                const std::string name(m.key->str());
                const int want = name == "stages" ? 0 : (name == "shadows" ? 1 : 2);
                if (want != pass) continue;
                if (!isSettingName(name))
                    failAt(m.key->offset(), path, "unknown setting " + quote(name) + " (expected a render option's name without --: " +
                                                      settingNames() + ")");
                setting(*m.value, path + "." + name, name);
            }
    }

    // One setting as the CLI text its option takes, checked now.
    void setting(const JValue& v, const std::string& path, const std::string& name) {
        std::string textValue;
        const SettingKind kind = settingKind(name);
        if (kind == SettingKind::Vec3) {
            if (v.kind() == JValue::Array) {
                const Float3 c = vec3(v, path, Range{-1e30, 1e30, false, false});
                textValue = numText(c.x) + "," + numText(c.y) + "," + numText(c.z);
            } else {
                textValue = str(v, path, "an array of 3 numbers");
            }
        } else if (kind == SettingKind::Number) {
            if (v.kind() != JValue::Number) fail(v, path, "expected a number, got " + describe(v));
            if (!std::isfinite(v.num())) fail(v, path, "expected a finite number, got " + describe(v));
            textValue = numText(v.num());
        } else {
            textValue = str(v, path, "a string");
        }
        try {
            RenderSettings probe;
            applySettingText(probe, name, textValue);
        } catch (const std::exception& e) {
            fail(v, path, boundedMessage(e.what()));
        }
        g_.settings.push_back({name, textValue});
    }

    void checkSettingsTogether(const JValue& doc) {
        RenderSettings s;
        try {
            for (const auto& kv : g_.settings) applySettingText(s, kv.first, kv.second);
            s.validate();
        } catch (const std::exception& e) {
            fail(settingsValue_ ? *settingsValue_ : doc, settingsValue_ ? "settings" : "$", boundedMessage(e.what()));
        }
    }

    // ------------------------------------------------------------ nodes

    // `scale`: the product of the scale factors from the root down to v.
    int node(const JValue& v, const std::string& path, int depth, int inheritedMaterial, double scale) {
        if (depth > kMaxNodeDepth)
            fail(v, path, "the tree is deeper than " + std::to_string(kMaxNodeDepth) + " nodes (nest fewer modifiers and combinations)");
        // Every node counts (combinations and modifiers too), in file order.
        if (++nodesSeen_ > kMaxNodes)
            fail(v, path, "the scene has more than " + std::to_string(kMaxNodes) + " nodes (this is node " +
                              std::to_string(nodesSeen_) + ", counting every node in file order)");
        if (v.kind() != JValue::Object)
            fail(v, path, "expected a node (an object with a \"type\"), got " + describe(v));
        const JValue* tv = v.find("type");
        if (!tv) fail(v, path, "a node needs \"type\" (one of " + typeList() + ")");
        const std::string type = str(*tv, path + ".type", "a node type");
        const NodeType* nt = nullptr;
        for (const NodeType& t : nodeTypes())
            if (type == t.name) nt = &t;
        if (!nt) fail(*tv, path + ".type", "unknown node type " + quote(type) + ": expected one of " + typeList());
        std::vector<const char*> allowed = {"type", "name", "material"};
        for (const char* f : nt->fields) allowed.push_back(f);
        const std::string what = std::string("a ") + nt->name + " node";
        allowOnly(v, path, allowed, what);
        if (const JValue* nm = v.find("name")) str(*nm, path + ".name", "a string");

        int mat = inheritedMaterial;
        if (const JValue* m = v.find("material")) {
            const std::string name = str(*m, path + ".material", "a material name");
            auto it = matIndex_.find(name);
            if (it == matIndex_.end()) {
                std::string names;
                std::size_t listed = 0;
                for (const MaterialDef& d : g_.materials) {
                    if (names.size() > 200) break;
                    names += (names.empty() ? "" : ", ") + nameForMessage(d.name);
                    ++listed;
                }
                if (listed < g_.materials.size())
                    names += " ... (" + std::to_string(g_.materials.size()) + " in all)";
                fail(*m, path + ".material",
                     "unknown material " + quote(name) + ": " + (names.empty() ? "the file defines no \"materials\"" : "expected one of " + names));
            }
            mat = it->second;
        }

        TreeNode n;
        n.kind = nt->kind;
        n.path = path;
        auto req = [&](const char* key, const std::string& expected) -> const JValue& {
            return need(v, key, path, what, expected);
        };
        auto num = [&](const char* key, const Range& r) {
            const JValue* x = v.find(key);
            return fnum(x ? *x : req(key, r.text()), path + "." + key, r);
        };
        auto vec = [&](const char* key, const Range& r) {
            return vec3(req(key, "an array of 3 numbers"), path + "." + key, r);
        };
        auto child = [&]() {
            const JValue& c = req("child", "a node");
            return node(c, path + ".child", depth + 1, mat, scale);
        };
        auto minOf = [](const Float3& a) { return std::fmin(a.x, std::fmin(a.y, a.z)); };

        switch (n.kind) {
            case NodeKind::Sphere: n.f[0] = num("radius", kLength); break;
            case NodeKind::Box: n.v[0] = vec("half-size", kLength); break;
            case NodeKind::RoundBox:
                n.v[0] = vec("half-size", kLength);
                n.f[0] = num("radius", Range{0, minOf(n.v[0]), false, false});
                break;
            case NodeKind::BoxFrame:
                n.v[0] = vec("half-size", kLength);
                n.f[0] = num("edge", Range{0, minOf(n.v[0]), true, false});
                break;
            case NodeKind::Torus:
                n.f[0] = num("major-radius", kLength);
                n.f[1] = num("minor-radius", kLength);
                break;
            case NodeKind::Cylinder:
                n.f[0] = num("half-height", kLength);
                n.f[1] = num("radius", kLength);
                break;
            case NodeKind::Capsule:
                n.v[0] = vec("a", kCoord);
                n.v[1] = vec("b", kCoord);
                n.f[0] = num("radius", kLength);
                if (n.v[0].x == n.v[1].x && n.v[0].y == n.v[1].y && n.v[0].z == n.v[1].z)
                    fail(*v.find("b"), path + ".b", "expected an end point other than \"a\" (use a sphere for a point)");
                break;
            case NodeKind::Cone:
                n.f[0] = num("half-height", kLength);
                n.f[1] = num("radius-bottom", kLength0);
                n.f[2] = num("radius-top", kLength0);
                if (n.f[1] == 0 && n.f[2] == 0) fail(v, path, "a cone needs a radius above 0 at one end at least");
                break;
            case NodeKind::Octahedron: n.f[0] = num("size", kLength); break;
            case NodeKind::Plane: {
                Float3 nn{0, 1, 0};
                if (const JValue* x = v.find("normal")) {
                    nn = vec3(*x, path + ".normal", kCoord);
                    const double l = std::sqrt(double(nn.x) * nn.x + double(nn.y) * nn.y + double(nn.z) * nn.z);
                    if (!(l > 0)) fail(*x, path + ".normal", "expected a non-zero vector");
                    nn = {float(nn.x / l), float(nn.y / l), float(nn.z / l)};
                }
                n.v[0] = nn;
                n.f[0] = v.find("offset") ? fnum(*v.find("offset"), path + ".offset", kCoord) : 0.0f;
                break;
            }
            case NodeKind::Ellipsoid: n.v[0] = vec("radii", kRadius); break;
            case NodeKind::SmoothUnion:
            case NodeKind::SmoothIntersection:
            case NodeKind::SmoothSubtraction:
                n.f[0] = num("k", kLength);
                [[fallthrough]];
            case NodeKind::Union:
            case NodeKind::Intersection:
            case NodeKind::Subtraction: {
                const JValue& cs = req("children", "an array of nodes");
                if (cs.kind() != JValue::Array || cs.size() == 0)
                    fail(cs, path + ".children", "expected an array of one or more nodes, got " +
                                                     (cs.kind() == JValue::Array ? std::string("an empty array") : describe(cs)));
                const JValue* c = cs.first();
                for (std::size_t i = 0; i < cs.size(); ++i, c = c->next())
                    n.children.push_back(node(*c, path + ".children[" + std::to_string(i) + "]", depth + 1, mat, scale));
                break;
            }
            case NodeKind::Translate:
                n.v[0] = vec("offset", kCoord);
                n.children.push_back(child());
                break;
            case NodeKind::Rotate: {
                const JValue* axis = v.find("axis");
                const JValue* deg = v.find("degrees");
                const JValue* euler = v.find("euler");
                if (euler && (axis || deg))
                    fail(*euler, path + ".euler", "give either \"euler\" or \"axis\" and \"degrees\", not both");
                if (euler) {
                    const Float3 e = vec3(*euler, path + ".euler", kDegrees);
                    n.rot = rotationEulerXYZ(e);
                } else {
                    if (!axis) fail(v, path, "a rotate node needs \"axis\" and \"degrees\" (or \"euler\": [x, y, z] degrees)");
                    const Float3 a = vec3(*axis, path + ".axis", kCoord);
                    if (a.x == 0 && a.y == 0 && a.z == 0) fail(*axis, path + ".axis", "expected a non-zero axis");
                    n.rot = rotationAxisAngle(a, num("degrees", kDegrees));
                }
                n.inv = transpose(n.rot);
                n.children.push_back(child());
                break;
            }
            case NodeKind::Scale: {
                n.f[0] = num("factor", kFactor);
                // The tape folds a chain of scales into one map: the product must stay where a float can follow it.
                // (the file's numbers, not their floats: 1e-4 is a float a little below 1e-4)
                scale *= v.find("factor")->num();
                if (!(scale >= kFactor.lo * (1 - 1e-9) && scale <= kFactor.hi * (1 + 1e-9)))
                    fail(*v.find("factor"), path + ".factor",
                         "the scale factors from the root down to here multiply to " + numText(scale) +
                             ": expected a product in [1e-4, 1e4], as for one factor (a float cannot follow a larger or smaller scale)");
                n.children.push_back(child());
                break;
            }
            case NodeKind::Mirror: {
                const JValue& a = req("axes", "a string of x, y and z, e.g. \"xz\"");
                const std::string s = str(a, path + ".axes", "a string of x, y and z, e.g. \"xz\"");
                int mask = 0;
                for (char ch : s) {
                    const int bit = ch == 'x' ? 1 : (ch == 'y' ? 2 : (ch == 'z' ? 4 : 0));
                    if (!bit || (mask & bit)) fail(a, path + ".axes", "expected each of x, y, z at most once, e.g. \"xz\", got " + quote(s));
                    mask |= bit;
                }
                if (!mask) fail(a, path + ".axes", "expected at least one axis, e.g. \"x\"");
                n.mask = mask;
                n.children.push_back(child());
                break;
            }
            case NodeKind::Round:
                n.f[0] = num("radius", kLength0);
                n.children.push_back(child());
                break;
            case NodeKind::Onion:
                n.f[0] = num("thickness", kLength);
                n.children.push_back(child());
                break;
            case NodeKind::Repeat: {
                n.v[0] = vec("period", kLength0);
                if (!(n.v[0].x > 0 || n.v[0].y > 0 || n.v[0].z > 0))
                    fail(*v.find("period"), path + ".period", "expected a period above 0 on one axis at least (0: no repetition)");
                if (const JValue* c = v.find("count")) {
                    n.kind = NodeKind::RepeatLimited;
                    n.v[1] = vec3(*c, path + ".count", Range{0, 1e6, false, false, true});
                }
                n.children.push_back(child());
                break;
            }
            default: break;
        }
        if (isPrimitive(n.kind)) {
            ++g_.primitives;
            if (mat >= 0) {
                n.id = float(g_.materials[std::size_t(mat)].id);
            } else {
                n.id = -1;  // the default material, given its id once all are known
                defaultUsed_ = true;
            }
        }
        g_.nodes.push_back(std::move(n));
        return int(g_.nodes.size() - 1);
    }
};

}  // namespace

void loadProgram(const std::string& text, const std::string& source, SceneProgram& g) {
    const JDoc doc = parseJson(text, source);
    g.source = source;
    g.nodes.reserve(std::min(doc.objectCount(), kMaxNodes));
    Loader(text, source, g).load(doc.root());
}

}  // namespace sdfmarch::detail
