// The tape as text, one instruction a line (`sdfmarch scene check --tape`,
// LoadedScene::tapeListing and prunedTapeListing).
#include <cstdio>
#include <string>

#include "scene_file/program.hpp"

namespace sdfmarch::detail {

namespace {
const char* primName(int p) {
    static const char* names[] = {"plane-y", "plane", "sphere", "box", "round-box", "box-frame",
                                  "torus", "cylinder", "capsule", "cone", "octahedron", "ellipsoid"};
    return p >= 0 && p < TPrimCount ? names[p] : "?";
}
const char* combName(int c) {
    static const char* names[] = {"set", "union", "intersection", "subtraction", "smooth-union", "smooth-intersection",
                                  "smooth-subtraction"};
    return c >= 0 && c < 7 ? names[c] : "?";
}
std::string num(float v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", double(v));
    return b;
}
}  // namespace

std::string tapeText(const std::vector<TapeInstr>& tape) {
    std::string s;
    for (std::size_t i = 0; i < tape.size(); ++i) {
        const TapeInstr& in = tape[i];
        char head[32];
        std::snprintf(head, sizeof head, "%4zu  ", i);
        s += head;
        auto vec = [](const float* v) { return "(" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + ")"; };
        auto joined = [&]() {
            std::string j = std::string(" -> ") + combName(in.comb >> 1);
            if (in.comb & 1) j += "+id";
            if ((in.comb >> 1) >= 4) j += " k " + num(in.k);
            return j;
        };
        if (in.op <= OpPrimLast) {
            const int variant = opcodeVariant(in.op);
            s += primName(opcodePrim(in.op));
            if (variant == 1) s += " at p - " + vec(in.t);
            if (variant == 2) s += " at affine(p - " + vec(in.t) + ") * " + num(in.post);
            s += joined() + " id " + num(in.id);
        } else {
            switch (in.op) {
                case OpPush: s += "push " + std::to_string(in.slot); break;
                case OpPop: s += "pop " + std::to_string(in.slot) + joined(); break;
                case OpScaleD: s += "d *= " + num(in.k); break;
                case OpRoundD: s += "d -= " + num(in.k); break;
                case OpOnionD: s += "d = |d| - " + num(in.k); break;
                case OpPointSave: s += "save p " + std::to_string(in.slot); break;
                case OpPointRestore: s += "restore p " + std::to_string(in.slot); break;
                case OpPointTranslate: s += "p -= " + vec(in.t); break;
                case OpPointAffine: s += "p = affine(p - " + vec(in.t) + ")"; break;
                case OpPointMirror: s += "p = mirror(p, mask " + std::to_string(in.mask) + ")"; break;
                case OpPointRep: s += "p = repeat(p, " + vec(in.t) + ")"; break;
                case OpPointRepLimited: s += "p = repeat(p, " + vec(in.t) + ", count " + vec(in.a) + ")"; break;
                case OpEnd: s += "end"; break;
                default: s += "?"; break;
            }
        }
        s += "\n";
    }
    return s;
}


}  // namespace sdfmarch::detail
