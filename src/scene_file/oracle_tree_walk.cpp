// The scalar oracle's view of a loaded scene: the node tree walked by plain
// recursion with the vocabulary's functions (sdf.hpp), sharing no control
// flow with the tape. Built for the portable baseline (no ISA flags).
#include "sdfmarch/detail/testing_hooks.hpp"
#include "tape/tape_interpreter.hpp"

SDFMARCH_KERNEL_BEGIN
namespace oracle {
namespace {

using detail::NodeKind;
using detail::SceneProgram;
using detail::TreeNode;

bool isUp(const Float3& n) { return n.x == 0.0f && n.y == 1.0f && n.z == 0.0f; }

Dist<float> walk(const SceneProgram& g, int index, const Vec3<float>& p) {
    const TreeNode& n = g.nodes[std::size_t(index)];
    switch (n.kind) {
        case NodeKind::Sphere: return {sdSphere(p, n.f[0]), n.id};
        case NodeKind::Box: return {sdBox(p, n.v[0]), n.id};
        case NodeKind::RoundBox: return {sdRoundBox(p, n.v[0], n.f[0]), n.id};
        case NodeKind::BoxFrame: return {sdBoxFrame(p, n.v[0], n.f[0]), n.id};
        case NodeKind::Torus: return {sdTorusY(p, n.f[0], n.f[1]), n.id};
        case NodeKind::Cylinder: return {sdCappedCylinderY(p, n.f[0], n.f[1]), n.id};
        case NodeKind::Capsule: return {sdCapsule(p, n.v[0], n.v[1], n.f[0]), n.id};
        case NodeKind::Cone: return {sdCappedConeY(p, n.f[0], n.f[1], n.f[2]), n.id};
        case NodeKind::Octahedron: return {sdOctahedron(p, n.f[0]), n.id};
        case NodeKind::Plane:
            return {isUp(n.v[0]) && n.f[0] == 0.0f ? sdPlaneY(p) : sdPlane(p, n.v[0], n.f[0]), n.id};
        case NodeKind::Ellipsoid: return {sdEllipsoid(p, n.v[0]), n.id};

        case NodeKind::Union:
        case NodeKind::Intersection:
        case NodeKind::Subtraction:
        case NodeKind::SmoothUnion:
        case NodeKind::SmoothIntersection:
        case NodeKind::SmoothSubtraction: {
            // Left to right; the id is the one of the child that decides the
            // sharp combination (the nearer for unions, the farther for
            // intersections, the cutter where it cuts); the first wins ties.
            Dist<float> acc = walk(g, n.children[0], p);
            const float k = n.f[0];
            for (std::size_t i = 1; i < n.children.size(); ++i) {
                const Dist<float> b = walk(g, n.children[i], p);
                switch (n.kind) {
                    case NodeKind::Union:
                        if (::sdfmarch::detail::testing::oracleTieToLater && b.d == acc.d) acc = b;  // unsound: tests only
                        else acc = opU(acc, b);
                        break;
                    case NodeKind::Intersection:
                        if (b.d > acc.d) acc = b;
                        break;
                    case NodeKind::Subtraction:
                        if (-b.d > acc.d) acc = {-b.d, b.id};
                        break;
                    case NodeKind::SmoothUnion:
                        acc = {smin(acc.d, b.d, k),
                               b.d < acc.d || (::sdfmarch::detail::testing::oracleTieToLater && b.d == acc.d) ? b.id : acc.id};
                        break;
                    case NodeKind::SmoothIntersection:
                        acc = {smax(acc.d, b.d, k), b.d > acc.d ? b.id : acc.id};
                        break;
                    default:
                        acc = {opSmoothSubtraction(acc.d, b.d, k), -b.d > acc.d ? b.id : acc.id};
                        break;
                }
            }
            return acc;
        }

        case NodeKind::Translate: return walk(g, n.children[0], opTranslate(p, n.v[0]));
        case NodeKind::Rotate: return walk(g, n.children[0], opTransform(p, n.inv, Float3{0, 0, 0}));
        case NodeKind::Scale: {
            Dist<float> r = walk(g, n.children[0], opScalePoint(p, n.f[0]));
            r.d = r.d * n.f[0];
            return r;
        }
        case NodeKind::Mirror: return walk(g, n.children[0], opSymmetry(p, n.mask));
        case NodeKind::Round: {
            Dist<float> r = walk(g, n.children[0], p);
            r.d = opRound(r.d, n.f[0]);
            return r;
        }
        case NodeKind::Onion: {
            Dist<float> r = walk(g, n.children[0], p);
            r.d = opOnion(r.d, n.f[0]);
            return r;
        }
        case NodeKind::Repeat: {
            Vec3<float> q = p;
            if (n.v[0].x > 0) q.x = opRep(p.x, n.v[0].x);
            if (n.v[0].y > 0) q.y = opRep(p.y, n.v[0].y);
            if (n.v[0].z > 0) q.z = opRep(p.z, n.v[0].z);
            return walk(g, n.children[0], q);
        }
        case NodeKind::RepeatLimited: {
            Vec3<float> q = p;
            if (n.v[0].x > 0) q.x = opRepLimited(p.x, n.v[0].x, n.v[1].x);
            if (n.v[0].y > 0) q.y = opRepLimited(p.y, n.v[0].y, n.v[1].y);
            if (n.v[0].z > 0) q.z = opRepLimited(p.z, n.v[0].z, n.v[1].z);
            return walk(g, n.children[0], q);
        }
    }
    return {0.0f, 0.0f};
}

}  // namespace

Dist<float> walkMap(const SceneProgram& prog, const Vec3<float>& p) { return walk(prog, prog.root, p); }
float walkDist(const SceneProgram& prog, const Vec3<float>& p) { return walk(prog, prog.root, p).d; }

}  // namespace oracle
SDFMARCH_KERNEL_END
