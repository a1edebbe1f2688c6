// Bounding boxes of a loaded scene in world space: each node's box after its
// transforms (computeBounds), and the box of the finite parts that the pruned
// tapes' octree is laid over (finiteCoreBounds).
#include <algorithm>
#include <cmath>
#include <limits>

#include "scene_file/program.hpp"

namespace sdfmarch::detail {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

struct Box3 {
    Float3 lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
};
Box3 sym(float x, float y, float z) { return {{-x, -y, -z}, {x, y, z}}; }
Box3 everything() { return {{-kInf, -kInf, -kInf}, {kInf, kInf, kInf}}; }
Box3 unite(const Box3& a, const Box3& b) {
    return {{std::fmin(a.lo.x, b.lo.x), std::fmin(a.lo.y, b.lo.y), std::fmin(a.lo.z, b.lo.z)},
            {std::fmax(a.hi.x, b.hi.x), std::fmax(a.hi.y, b.hi.y), std::fmax(a.hi.z, b.hi.z)}};
}
Box3 meet(const Box3& a, const Box3& b) {
    return {{std::fmax(a.lo.x, b.lo.x), std::fmax(a.lo.y, b.lo.y), std::fmax(a.lo.z, b.lo.z)},
            {std::fmin(a.hi.x, b.hi.x), std::fmin(a.hi.y, b.hi.y), std::fmin(a.hi.z, b.hi.z)}};
}
Box3 grow(const Box3& a, float r) {
    return {{a.lo.x - r, a.lo.y - r, a.lo.z - r}, {a.hi.x + r, a.hi.y + r, a.hi.z + r}};
}
float lo(const Float3& v, int k) { return k == 0 ? v.x : (k == 1 ? v.y : v.z); }
float& at(Float3& v, int k) { return k == 0 ? v.x : (k == 1 ? v.y : v.z); }

// The box of R * b (its 8 corners), with infinite extents kept where any entry touches them.
Box3 rotateBox(const Box3& b, const Mat3& R) {
    Box3 r;
    for (int c = 0; c < 8; ++c) {
        const Float3 p{(c & 1) ? b.hi.x : b.lo.x, (c & 2) ? b.hi.y : b.lo.y, (c & 4) ? b.hi.z : b.lo.z};
        const Float3* rows[3] = {&R.r0, &R.r1, &R.r2};
        Float3 q;
        for (int k = 0; k < 3; ++k) {
            float s = 0;
            for (int j = 0; j < 3; ++j) {
                const float m = lo(*rows[k], j), x = lo(p, j);
                if (m != 0) s += m * x;  // 0 * inf contributes nothing
            }
            at(q, k) = s;
        }
        if (std::isnan(q.x) || std::isnan(q.y) || std::isnan(q.z)) return everything();
        r = unite(r, Box3{q, q});
    }
    return r;
}

Box3 bound(const SceneProgram& g, int i) {
    const TreeNode& n = g.nodes[std::size_t(i)];
    const Float3& v = n.v[0];
    switch (n.kind) {
        case NodeKind::Sphere: return sym(n.f[0], n.f[0], n.f[0]);
        case NodeKind::Box:
        case NodeKind::RoundBox:
        case NodeKind::BoxFrame:
        case NodeKind::Ellipsoid: return sym(v.x, v.y, v.z);
        case NodeKind::Torus: return sym(n.f[0] + n.f[1], n.f[1], n.f[0] + n.f[1]);
        case NodeKind::Cylinder: return sym(n.f[1], n.f[0], n.f[1]);
        case NodeKind::Capsule: {
            const Float3 a = n.v[0], b = n.v[1];
            return grow(unite(Box3{a, a}, Box3{b, b}), n.f[0]);
        }
        case NodeKind::Cone: {
            const float r = std::fmax(n.f[1], n.f[2]);
            return sym(r, n.f[0], r);
        }
        case NodeKind::Octahedron: return sym(n.f[0], n.f[0], n.f[0]);
        case NodeKind::Plane: {
            // Axis-aligned planes bound one side.
            Box3 b = everything();
            for (int k = 0; k < 3; ++k) {
                const float nk = lo(v, k);
                const bool axis = std::fabs(nk) == 1.0f;
                if (!axis) continue;
                // dot(p, n) + h <= 0 inside: p_k <= -h / n_k (n_k = +1) or p_k >= h (n_k = -1)
                if (nk > 0) at(b.hi, k) = -n.f[0];
                else at(b.lo, k) = n.f[0];
            }
            return b;
        }
        case NodeKind::Union:
        case NodeKind::SmoothUnion: {
            Box3 b;
            for (int c : n.children) b = unite(b, bound(g, c));
            return n.kind == NodeKind::SmoothUnion ? grow(b, n.f[0] * 0.25f) : b;
        }
        case NodeKind::Intersection:
        case NodeKind::SmoothIntersection: {
            Box3 b = everything();
            for (int c : n.children) b = meet(b, bound(g, c));
            return b;
        }
        case NodeKind::Subtraction:
        case NodeKind::SmoothSubtraction: return bound(g, n.children[0]);
        case NodeKind::Translate: {
            const Box3 b = bound(g, n.children[0]);
            return {{b.lo.x + v.x, b.lo.y + v.y, b.lo.z + v.z}, {b.hi.x + v.x, b.hi.y + v.y, b.hi.z + v.z}};
        }
        case NodeKind::Rotate: return rotateBox(bound(g, n.children[0]), n.rot);
        case NodeKind::Scale: {
            const Box3 b = bound(g, n.children[0]);
            const float s = n.f[0];
            return {{b.lo.x * s, b.lo.y * s, b.lo.z * s}, {b.hi.x * s, b.hi.y * s, b.hi.z * s}};
        }
        case NodeKind::Mirror: {
            Box3 b = bound(g, n.children[0]);
            for (int k = 0; k < 3; ++k) {
                if (!(n.mask & (1 << k))) continue;
                // the child's part at x >= 0, reflected: [-max(hi, 0), max(hi, 0)] on that axis
                const float h = std::fmax(lo(b.hi, k), 0.0f);
                at(b.lo, k) = -h;
                at(b.hi, k) = h;
            }
            return b;
        }
        case NodeKind::Round:
        case NodeKind::Onion: return grow(bound(g, n.children[0]), n.f[0]);
        case NodeKind::Repeat:
        case NodeKind::RepeatLimited: {
            Box3 b = bound(g, n.children[0]);
            for (int k = 0; k < 3; ++k) {
                const float c = lo(n.v[0], k);
                if (!(c > 0)) continue;
                // each cell holds the child's part inside it: at most the cell itself
                const float half = 0.5f * c;
                const float l = std::fmax(lo(b.lo, k), -half), h = std::fmin(lo(b.hi, k), half);
                if (n.kind == NodeKind::Repeat) {
                    at(b.lo, k) = -kInf;
                    at(b.hi, k) = kInf;
                } else {
                    // the outermost cells continue past their edge: keep the child's own extent there
                    const float reach = c * lo(n.v[1], k);
                    at(b.lo, k) = std::fmin(l, lo(b.lo, k)) - reach;
                    at(b.hi, k) = std::fmax(h, lo(b.hi, k)) + reach;
                }
            }
            return b;
        }
    }
    return everything();
}
}  // namespace

SceneBounds nodeBounds(const SceneProgram& prog, int node) {
    const Box3 b = bound(prog, node);
    SceneBounds r;
    r.lo = b.lo;
    r.hi = b.hi;
    return r;
}

SceneBounds computeBounds(const SceneProgram& prog) {
    const Box3 b = bound(prog, prog.root);
    SceneBounds r;
    r.lo = b.lo;
    r.hi = b.hi;
    return r;
}

namespace {
bool finiteBox(const Box3& b) {
    return std::isfinite(b.lo.x) && std::isfinite(b.lo.y) && std::isfinite(b.lo.z) && std::isfinite(b.hi.x) &&
           std::isfinite(b.hi.y) && std::isfinite(b.hi.z) && b.lo.x <= b.hi.x && b.lo.y <= b.hi.y && b.lo.z <= b.hi.z;
}
// The box of the finite parts: a finite subtree's bounds; through unions, the union of their children's.
Box3 finiteCore(const SceneProgram& g, int i) {
    const Box3 b = bound(g, i);
    if (finiteBox(b)) return b;
    const TreeNode& n = g.nodes[std::size_t(i)];
    Box3 r;
    if (n.kind == NodeKind::Union || n.kind == NodeKind::SmoothUnion)
        for (int c : n.children) r = unite(r, finiteCore(g, c));
    return r;
}
}  // namespace

bool finiteCoreBounds(const SceneProgram& prog, Float3& lo, Float3& hi) {
    const Box3 b = finiteCore(prog, prog.root);
    lo = b.lo;
    hi = b.hi;
    return finiteBox(b);
}

}  // namespace sdfmarch::detail
