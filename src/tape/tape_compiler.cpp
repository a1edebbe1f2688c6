// The tape compiler: the node tree becomes a flat register program. Chains of
// translate/rotate/scale compose into one affine map, folded into the
// primitive that uses it (translations alone stay a subtraction, as a compiled
// scene writes them); a primitive is one coarse instruction that also joins
// its value into the accumulator; point modifiers that do not commute with
// affine maps (mirror, repetition) run once on the point for their subtree.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "scene_file/program.hpp"
#include "sdfmarch/detail/testing_hooks.hpp"
#include "sdfmarch/interval.hpp"
#include "tape/bound_tree.hpp"
#include "tape/cell_compile.hpp"
#include "tape/prune_trace.hpp"
#include "tape/tape_jit.hpp"

namespace sdfmarch::detail {
namespace {

bool isIdentity(const Mat3& m) {
    return m.r0.x == 1 && m.r0.y == 0 && m.r0.z == 0 && m.r1.x == 0 && m.r1.y == 1 && m.r1.z == 0 && m.r2.x == 0 &&
           m.r2.y == 0 && m.r2.z == 1;
}

// The placement of a subtree in the frame where the point is: x = F(local) = S * R * local + c.
struct Xf {
    Mat3 R;
    float S = 1;
    Float3 c{0, 0, 0};
    bool rotated = false;
    bool translateOnly() const { return !rotated && S == 1.0f; }
    bool identity() const { return translateOnly() && c.x == 0 && c.y == 0 && c.z == 0; }
    // The local point is m * (x - c): m = R^T / S.
    Mat3 inverseLinear() const {
        Mat3 m = transpose(R);
        const float inv = 1.0f / S;
        for (Float3* r : {&m.r0, &m.r1, &m.r2}) r->x *= inv, r->y *= inv, r->z *= inv;
        return m;
    }
};

Xf compose(const Xf& x, const TreeNode& n) {
    Xf r = x;
    switch (n.kind) {
        case NodeKind::Translate:
            if (x.translateOnly()) {
                r.c = {x.c.x + n.v[0].x, x.c.y + n.v[0].y, x.c.z + n.v[0].z};
            } else {
                const Float3 o = x.R * n.v[0];
                r.c = {x.c.x + x.S * o.x, x.c.y + x.S * o.y, x.c.z + x.S * o.z};
            }
            break;
        case NodeKind::Rotate:
            r.R = x.R * n.rot;
            r.rotated = !isIdentity(r.R);
            break;
        case NodeKind::Scale: r.S = x.S * n.f[0]; break;
        default: break;
    }
    return r;
}

// The ranges of one-instruction children met in one compile, by node index:
// a thread's arrays, reset by a new generation instead of by clearing them.
struct RangeMemo {
    std::vector<TapeRange> r;
    std::vector<uint32_t> stamp;
    uint32_t gen = 0;
    void start(std::size_t nodes) {
        if (stamp.size() < nodes) {
            stamp.assign(nodes, 0);
            r.resize(nodes);
            gen = 0;
        }
        if (++gen == 0) {  // wrapped: forget every stamp
            std::fill(stamp.begin(), stamp.end(), 0u);
            gen = 1;
        }
    }
    bool has(int i) const { return stamp[std::size_t(i)] == gen; }
    const TapeRange& at(int i) const { return r[std::size_t(i)]; }
    void put(int i, const TapeRange& v) {
        r[std::size_t(i)] = v;
        stamp[std::size_t(i)] = gen;
    }
};

// The instruction (joining by set) of every one-instruction child met, by
// node index: a node has one path from the root, so one placement and one
// instruction in every compile of the scene (the box only changes its
// range). A thread's, for the scene of one load (its serial) at a time.
struct InstrCache {
    // At most this many instructions (96 bytes each: 6 MB) a thread; past it
    // the others are emitted each time they are needed.
    static constexpr std::size_t kMaxInstructions = std::size_t(1) << 16;
    uint64_t serial = 0;
    std::vector<int32_t> at;  // -2: not yet known, -1: not one instruction, else 0 (not kept) or 1 + its index in `in`
    std::vector<TapeInstr> in;
    void start(const SceneProgram& prog) {
        if (serial == prog.serial && at.size() == prog.nodes.size()) return;
        serial = prog.serial;
        at.assign(prog.nodes.size(), -2);
        in.clear();
    }
};

// A child of a fold being pruned (Compiler::prunedCombination).
struct FoldChild {
    int node = 0, pos = 0;  // its node index and position in the fold's children
    bool simple = false;    // one instruction
    bool keep = false;
    std::size_t start = 0, end = 0;  // its code in the tape being compiled, with the rooms of a push and a pop
    TapeRange range{0, 0};  // its value over the box
    float upper = std::numeric_limits<float>::infinity();  // union: what its one-instruction leaves promise
};

// A thread's buffers for pruned compiles: the folds' child records (a stack:
// each fold's above those of the folds enclosing it) and the tape being built.
struct CompileScratch {
    std::vector<FoldChild> kids;
    std::vector<TapeInstr> out;
};

struct Compiler {
    const SceneProgram& g;
    std::vector<TapeInstr> out;
    // Per node: the one material id of its subtree, or -1 (-2: not yet known).
    // A pruned compile reads the program's, all known (compileTape), and writes none.
    std::vector<int32_t>& constId;
    // Pruning (compilePrunedTapes): the box the point register P holds at the
    // instruction being emitted, for every point of the region.
    bool prune = false;
    Float3 boxLo, boxHi;
    // Optional: the children a region holding this one kept (bits by node
    // index; the others are left out unexamined), and the set this compile keeps.
    const std::vector<int32_t>* parentKept = nullptr;
    std::vector<int32_t>* kept = nullptr;
    // Pruning a union nested in unions (through translations only): an upper
    // bound, over the region, of the enclosing fold's result. min is
    // associative, so a child that stays above it everywhere never decides the
    // outer result either, wherever it sits in the chain.
    float unionBound = std::numeric_limits<float>::infinity();
    // The ranges of one-instruction children, by node index (each node has one
    // path, so one frame and one box per compile; shared with sub-compiles).
    RangeMemo* simpleRanges = nullptr;
    // Optional: every fold's decision (compilePrunedTapesTraced), and the fold
    // whose bound unionBound is (-1: none).
    std::vector<PruneFold>* trace = nullptr;
    int enclosingFold = -1;
    // Pruning: the child records' stack, and the last fold compiled (its code
    // in out and the range of its value over the box).
    CompileScratch* scratch = nullptr;
    InstrCache* instrs = nullptr;
    struct {
        std::size_t start = ~std::size_t(0), end = ~std::size_t(0);
        TapeRange range{0, 0};
    } lastFold;
    TapeInstr oneInstr;  // simpleInstr's, without a cache

    Compiler(const SceneProgram& prog, std::vector<int32_t>& ids) : g(prog), constId(ids) {}

    // The positions in n.children of the children to look at, in order: all
    // of them, or those the larger region kept. Nodes come children first, so
    // the kept entries of n's subtree lie in [subtreeStart, n), its children
    // among them in order: the work follows what was kept, not n's child count.
    template <class F>
    void forEachCandidate(int ni, F&& f) const {
        const TreeNode& n = node(ni);
        if (!parentKept) {
            for (std::size_t c = 0; c < n.children.size(); ++c) f(c);
            return;
        }
        const std::vector<int32_t>& k = *parentKept;
        auto it = std::lower_bound(k.begin(), k.end(), g.subtreeStart[std::size_t(ni)]);
        const auto end = std::lower_bound(it, k.end(), int32_t(ni));
        std::size_t c = 0;
        for (; it != end; ++it) {
            if (g.parent[std::size_t(*it)] != ni) continue;
            while (n.children[c] != *it) ++c;  // both ascending
            f(c);
        }
    }
    int indexOf(const TreeNode& n) const { return int(&n - g.nodes.data()); }

    const TreeNode& node(int i) const { return g.nodes[std::size_t(i)]; }

    int idOf(int i) {
        int& c = constId[std::size_t(i)];
        if (c != -2) return c;
        const TreeNode& n = node(i);
        if (isPrimitive(n.kind)) return c = int(n.id);
        int r = idOf(n.children[0]);
        for (std::size_t k = 1; k < n.children.size(); ++k)
            if (idOf(n.children[k]) != r) r = -1;
        return c = r;
    }

    void emit(const TapeInstr& in) {
        // (A pruned tape is never longer than the full one, which this bounds;
        // it has room for pushes and pops and dropped code while it is built.)
        if (!prune && out.size() >= 4 * kMaxNodes) throw std::length_error("tape too long");
        out.push_back(in);
    }
    void emitOp(uint8_t op, uint8_t slot = 0, float k = 0) {
        TapeInstr in;
        in.op = op;
        in.slot = slot;
        in.k = k;
        emit(in);
    }
    static void checkSlot(int slot) {
        if (slot >= kTapeStack) throw std::length_error("scene nests deeper than the tape's stack");
    }

    // A primitive under transforms only: one fused instruction.
    bool simple(int i) const {
        const TreeNode* n = &node(i);
        while (isRigidOrScale(n->kind)) n = &node(n->children[0]);
        return isPrimitive(n->kind);
    }

    void emitPrim(const TreeNode& n, const Xf& xf, uint8_t comb, float k) {
        TapeInstr in;
        in.comb = comb;
        in.k = k;
        in.id = n.id;
        int prim = TSphere;
        switch (n.kind) {
            case NodeKind::Sphere: prim = TSphere; in.a[0] = n.f[0]; break;
            case NodeKind::Box: prim = TBox; in.a[0] = n.v[0].x, in.a[1] = n.v[0].y, in.a[2] = n.v[0].z; break;
            case NodeKind::RoundBox:
                prim = TRoundBox;
                in.a[0] = n.v[0].x, in.a[1] = n.v[0].y, in.a[2] = n.v[0].z, in.a[3] = n.f[0];
                break;
            case NodeKind::BoxFrame:
                prim = TBoxFrame;
                in.a[0] = n.v[0].x, in.a[1] = n.v[0].y, in.a[2] = n.v[0].z, in.a[3] = n.f[0];
                break;
            case NodeKind::Torus: prim = TTorus; in.a[0] = n.f[0], in.a[1] = n.f[1]; break;
            case NodeKind::Cylinder: prim = TCylinder; in.a[0] = n.f[0], in.a[1] = n.f[1]; break;
            case NodeKind::Capsule: {
                prim = TCapsule;
                const Float3 a = n.v[0], b = n.v[1];
                const Float3 ba{b.x - a.x, b.y - a.y, b.z - a.z};
                in.a[0] = a.x, in.a[1] = a.y, in.a[2] = a.z;
                in.a[3] = ba.x, in.a[4] = ba.y, in.a[5] = ba.z;
                in.a[6] = ba.x * ba.x + ba.y * ba.y + ba.z * ba.z;  // as dot(ba, ba) in sdCapsule
                in.a[7] = n.f[0];
                break;
            }
            case NodeKind::Cone: prim = TCone; in.a[0] = n.f[0], in.a[1] = n.f[1], in.a[2] = n.f[2]; break;
            case NodeKind::Octahedron: prim = TOctahedron; in.a[0] = n.f[0]; break;
            case NodeKind::Plane:
                if (n.v[0].x == 0 && n.v[0].y == 1 && n.v[0].z == 0 && n.f[0] == 0) {
                    prim = TPlaneY;
                } else {
                    prim = TPlane;
                    in.a[0] = n.v[0].x, in.a[1] = n.v[0].y, in.a[2] = n.v[0].z, in.a[3] = n.f[0];
                }
                break;
            case NodeKind::Ellipsoid:
                prim = TEllipsoid;
                in.a[0] = n.v[0].x, in.a[1] = n.v[0].y, in.a[2] = n.v[0].z;
                break;
            default: throw std::logic_error("emitPrim: not a primitive");
        }
        int variant = 0;
        if (!xf.translateOnly()) {
            variant = 2;
            in.m = xf.inverseLinear();
            in.post = xf.S;
        } else if (!xf.identity()) {
            variant = 1;
        }
        in.t[0] = xf.c.x, in.t[1] = xf.c.y, in.t[2] = xf.c.z;
        const int join = joinOf(comb);
        in.op = primOpcode(prim, variant, join);
        emit(in);
    }

    static uint8_t combOf(NodeKind k) {
        switch (k) {
            case NodeKind::Union: return CUnion;
            case NodeKind::Intersection: return CInter;
            case NodeKind::Subtraction: return CSub;
            case NodeKind::SmoothUnion: return CSUnion;
            case NodeKind::SmoothIntersection: return CSInter;
            default: return CSSub;
        }
    }

    // The subtree's value joins the accumulator through comb.
    void into(int i, const Xf& xf, uint8_t comb, float k, int depth, int pdepth) {
        if (simple(i)) {
            Xf x = xf;
            const TreeNode* n = &node(i);
            while (isRigidOrScale(n->kind)) {
                x = compose(x, *n);
                n = &node(n->children[0]);
            }
            emitPrim(*n, x, comb, k);
            return;
        }
        if ((comb & ~1u) == CSet) {
            value(i, xf, depth, pdepth);
            return;
        }
        pushed(depth, comb, k, [&] { value(i, xf, depth + 1, pdepth); });
    }

    // The push and the pop (joining with comb) around a value kept on the stack at depth.
    static TapeInstr pushInstr(int depth) {
        TapeInstr push;
        push.op = OpPush;
        push.slot = uint8_t(depth);
        return push;
    }
    static TapeInstr popInstr(int depth, uint8_t comb, float k) {
        TapeInstr pop;
        pop.op = OpPop;
        pop.slot = uint8_t(depth);
        pop.comb = comb;
        pop.k = k;
        return pop;
    }

    // A value that joins the accumulator through the stack: push, its code, pop with comb.
    template <class Body>
    void pushed(int depth, uint8_t comb, float k, Body body) {
        checkSlot(depth);
        emit(pushInstr(depth));
        body();
        emit(popInstr(depth, comb, k));
    }

    // Evaluates the subtree at the point mapped by xf, into the accumulator.
    void value(int i, const Xf& xf, int depth, int pdepth) {
        const TreeNode& n = node(i);
        if (isRigidOrScale(n.kind)) return value(n.children[0], compose(xf, n), depth, pdepth);
        if (isPrimitive(n.kind)) return emitPrim(n, xf, CSet + 1, 0);
        // The enclosing union's bound holds for this node's value only while the
        // node is a union in the same units; anything else starts afresh.
        struct BoundScope {
            float& b;
            const float saved;
            BoundScope(float& bound, bool keep) : b(bound), saved(bound) {
                if (!keep) b = std::numeric_limits<float>::infinity();
            }
            ~BoundScope() { b = saved; }
        } scope(unionBound, n.kind == NodeKind::Union && xf.translateOnly());
        const bool pointOp = n.kind == NodeKind::Mirror || n.kind == NodeKind::Repeat || n.kind == NodeKind::RepeatLimited;
        if ((isCombination(n.kind) && !xf.translateOnly()) || (pointOp && !xf.identity())) return materialise(i, xf, depth, pdepth);
        if (isCombination(n.kind)) {
            const bool sharp = n.kind == NodeKind::Union || n.kind == NodeKind::Intersection || n.kind == NodeKind::Subtraction;
            if (prune && sharp && n.children.size() > 1) return prunedCombination(n, xf, depth, pdepth);
            const uint8_t base = combOf(n.kind);
            const float k = n.f[0] * xf.S;
            into(n.children[0], xf, CSet + 1, 0, depth, pdepth);
            int acc = idOf(n.children[0]);
            for (std::size_t c = 1; c < n.children.size(); ++c) {
                const int cid = idOf(n.children[c]);
                const bool sameId = acc >= 0 && acc == cid;
                into(n.children[c], xf, uint8_t(base + (sameId ? 0 : 1)), k, depth, pdepth);
                if (!sameId) acc = -1;
            }
            return;
        }
        if (pointOp) {
            checkSlot(pdepth);
            emitOp(OpPointSave, uint8_t(pdepth));
            TapeInstr in;
            if (n.kind == NodeKind::Mirror) {
                in.op = OpPointMirror;
                in.mask = uint8_t(n.mask);
            } else {
                in.op = n.kind == NodeKind::Repeat ? OpPointRep : OpPointRepLimited;
                in.mask = uint8_t((n.v[0].x > 0 ? 1 : 0) | (n.v[0].y > 0 ? 2 : 0) | (n.v[0].z > 0 ? 4 : 0));
                in.t[0] = n.v[0].x, in.t[1] = n.v[0].y, in.t[2] = n.v[0].z;
                in.a[0] = n.v[1].x, in.a[1] = n.v[1].y, in.a[2] = n.v[1].z;
            }
            emit(in);
            const Float3 lo = boxLo, hi = boxHi;
            if (prune) tapePointBox(in, boxLo, boxHi);
            value(n.children[0], Xf{}, depth, pdepth + 1);
            boxLo = lo, boxHi = hi;
            emitOp(OpPointRestore, uint8_t(pdepth));
            return;
        }
        // Round and onion: in the frame of the point, scaled with it.
        value(n.children[0], xf, depth, pdepth);
        emitOp(n.kind == NodeKind::Round ? OpRoundD : OpOnionD, 0, n.f[0] * xf.S);
    }

    // Whether the child is one instruction, and that instruction (joining by
    // set), emitted once for the scene where a cache serves.
    bool simpleChild(int i) {
        if (!instrs) return simple(i);
        int32_t& a = instrs->at[std::size_t(i)];
        if (a == -2) a = simple(i) ? 0 : -1;
        return a >= 0;
    }
    const TapeInstr& simpleInstr(int i, const Xf& xf) {
        if (instrs && instrs->at[std::size_t(i)] > 0) return instrs->in[std::size_t(instrs->at[std::size_t(i)] - 1)];
        into(i, xf, CSet + 1, 0, 0, 0);  // (a primitive's instruction uses no stack slot)
        oneInstr = out.back();
        out.pop_back();
        if (instrs && instrs->in.size() < InstrCache::kMaxInstructions) {
            instrs->in.push_back(oneInstr);
            instrs->at[std::size_t(i)] = int32_t(instrs->in.size());
        }
        return oneInstr;
    }

    // The range over the region of a one-instruction child.
    TapeRange simpleRange(int i, const Xf& xf) {
        if (simpleRanges && simpleRanges->has(i)) return simpleRanges->at(i);
        TapeInstr one[2];
        one[0] = simpleInstr(i, xf);  // one[1]: OpEnd
        const TapeRange r = tapeRange(one, boxLo, boxHi);
        if (simpleRanges) simpleRanges->put(i, r);
        return r;
    }

    // An upper bound over the region of a subtree's value, from its
    // one-instruction children through nested unions (infinity where that is
    // all it can say: other subtrees would need their own compile). Kept by
    // node (in the hi of the memo's ranges): computed once a compile, though
    // every union above a union asks for it.
    float unionUpperBound(int i, Xf xf, int depth, int pdepth) {
        if (simpleChild(i)) return simpleRange(i, xf).hi;
        if (simpleRanges && simpleRanges->has(i)) return simpleRanges->at(i).hi;
        const TreeNode* n = &node(i);
        while (isRigidOrScale(n->kind)) {
            xf = compose(xf, *n);
            n = &node(n->children[0]);
        }
        float m = std::numeric_limits<float>::infinity();
        if (n->kind == NodeKind::Union && xf.translateOnly())
            forEachCandidate(indexOf(*n), [&](std::size_t c) {
                m = std::fmin(m, unionUpperBound(n->children[c], xf, depth + 1, pdepth));
            });
        if (simpleRanges) simpleRanges->put(i, TapeRange{-std::numeric_limits<float>::infinity(), m});
        return m;
    }

    // A sharp combination for the region: each child's code is compiled (pruned
    // in turn) in place at the end of the tape and its range over the region
    // taken; a child whose range proves it never decides the fold anywhere in
    // the region is left out. Why that keeps every bit (docs/bounds.md,
    // "Pruned tapes"): min and max are exact, so dropping values that are
    // strictly above (union) or below (intersection, subtraction's cutters) the
    // result everywhere leaves the result and the first child reaching it,
    // whose id wins ties, as they were. The kept children's code is the code
    // the full compile emits.
    //
    // The cost follows the children looked at, with no allocation per child:
    // their records sit on a thread's stack shared by the nested folds, their code is written
    // once where the fold's code goes (a non-first child between a push and a
    // pop left as room) and closed up over the dropped ones, and the range of
    // a child that is itself a fold is that fold's, from its kept children's
    // ranges (the interval run of its code computes the very same min / max
    // of them, exact operations), not a run of its code.
    void prunedCombination(const TreeNode& n, const Xf& xf, int depth, int pdepth) {
        std::vector<FoldChild>& kids = scratch->kids;
        const std::size_t base = kids.size();  // this fold's records: kids[base, base + count)
        forEachCandidate(indexOf(n), [&](std::size_t c) {
            FoldChild k;
            k.node = n.children[c];
            k.pos = int(c);
            k.simple = simpleChild(k.node);
            kids.push_back(k);
        });
        const std::size_t count = kids.size() - base;
        // (kids may grow in the nested folds: indices, never references, across them)
        auto kid = [&](std::size_t c) -> FoldChild& { return scratch->kids[base + c]; };
        int fold = -1;
        if (trace) {  // the fold's place, before the folds inside it
            fold = int(trace->size());
            trace->emplace_back();
        }
        // The first child's code sits at this depth in the full compile, the others one deeper (after a push).
        auto depthOf = [&](std::size_t c) { return kid(c).pos == 0 ? depth : depth + 1; };
        // A union's result is at most this everywhere: the enclosing unions'
        // bound and what its children's one-instruction leaves promise, so the
        // unions among its children prune against all of it.
        float bound = std::numeric_limits<float>::infinity();
        if (n.kind == NodeKind::Union) {
            bound = unionBound;
            for (std::size_t c = 0; c < count; ++c) {
                const float u = unionUpperBound(kid(c).node, xf, depthOf(c), pdepth);
                kid(c).upper = u;
                bound = std::fmin(bound, u);
            }
        }
        const std::size_t at = out.size();  // where the fold's code goes
        for (std::size_t c = 0; c < count; ++c) {
            const int ch = kid(c).node;
            const std::size_t start = out.size();
            kid(c).start = start;
            if (kid(c).simple) {
                kid(c).range = simpleRange(ch, xf);
                emit(simpleInstr(ch, xf));
                kid(c).end = out.size();
                continue;
            }
            emit(pushInstr(depth));  // room for the push (kept, not first)
            const float outerBound = unionBound;
            const int outerFold = enclosingFold;
            unionBound = bound;
            enclosingFold = fold;
            into(ch, xf, CSet + 1, 0, depthOf(c), pdepth);
            unionBound = outerBound;
            enclosingFold = outerFold;
            const std::size_t codeStart = start + 1, codeEnd = out.size();
            TapeRange r;
            if (codeEnd == codeStart) {
                // A union every child of which stays above the enclosing bound:
                // it never decides the fold either.
                r = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity()};
            } else if (lastFold.start == codeStart && lastFold.end == codeEnd) {
                r = lastFold.range;
            } else {
                TapeInstr end;
                end.op = OpEnd;
                out.push_back(end);
                r = tapeRange(out.data() + codeStart, boxLo, boxHi);
                out.pop_back();
            }
            kid(c).range = r;
            emit(popInstr(depth, 0, 0.0f));  // room for the pop
            kid(c).end = out.size();
        }
        // The values that fold: the children's, negated for subtraction's
        // cutters. Children left out by the larger region take no part.
        // (margin: 0, except in the tests' unsound variant, testing_hooks.hpp.)
        const float margin = testing::pruneMargin;
        FoldChild* K = kids.data() + base;
        if (n.kind == NodeKind::Union) {
            float m = bound;  // the result (and the enclosing unions') is at most this everywhere
            for (std::size_t c = 0; c < count; ++c) m = std::fmin(m, K[c].range.hi);
            for (std::size_t c = 0; c < count; ++c) K[c].keep = !(K[c].range.lo > m - margin);
        } else if (n.kind == NodeKind::Intersection) {
            float m = -std::numeric_limits<float>::infinity();  // the result is at least this everywhere
            for (std::size_t c = 0; c < count; ++c) m = std::fmax(m, K[c].range.lo);
            for (std::size_t c = 0; c < count; ++c) K[c].keep = !(K[c].range.hi < m + margin);
        } else {  // subtraction: max(base, -cutter, ...); the base always stays (it is the fold's start)
            // (A subtraction's base is always kept, so it is always position 0 here.)
            float m = K[0].range.lo;
            for (std::size_t c = 1; c < count; ++c) m = std::fmax(m, -K[c].range.hi);
            K[0].keep = true;
            for (std::size_t c = 1; c < count; ++c) K[c].keep = !(-K[c].range.lo < m + margin);
        }
        if (trace) traceFold(fold, n, xf, depth, pdepth, K, count);
        if (kept)
            for (std::size_t c = 0; c < count; ++c)
                if (K[c].keep) kept->push_back(K[c].node);
        // The kept children's code, closed up from `at` on: each child's code
        // there is never longer than the room it had, so it never overtakes
        // what is still to move. The fold's range on the way, as its code's
        // interval run computes it (the first value set, each next one joined).
        const uint8_t baseComb = combOf(n.kind);
        const float k = n.f[0] * xf.S;
        std::size_t w = at;
        bool first = true;
        int acc = -1;
        Interval r(std::numeric_limits<float>::infinity());  // (no child kept: no code, a range never read)
        for (std::size_t c = 0; c < count; ++c) {
            const FoldChild& f = K[c];
            if (!f.keep) continue;
            const Interval v(f.range.lo, f.range.hi);
            const int cid = idOf(f.node);
            if (first) {
                if (f.simple) out[w++] = out[f.start];  // set (CSet + 1) as emitted
                else w = moveCode(f, w);
                acc = cid;
                first = false;
                r = v;
                continue;
            }
            const bool sameId = acc >= 0 && acc == cid;
            const uint8_t comb = uint8_t(baseComb + (sameId ? 0 : 1));
            if (f.simple) {
                TapeInstr in = out[f.start];
                in.comb = comb;
                in.k = k;
                in.op = primOpcode(opcodePrim(in.op), opcodeVariant(in.op), joinOf(comb));
                out[w++] = in;
            } else {
                checkSlot(depth);
                out[w++] = pushInstr(depth);
                w = moveCode(f, w);
                out[w++] = popInstr(depth, comb, k);
            }
            if (!sameId) acc = -1;
            // (as the tape's CUnion, CInter and CSub: min, max, and max(r, -v), opSubtraction)
            r = n.kind == NodeKind::Union ? min(r, v) : (n.kind == NodeKind::Intersection ? max(r, v) : max(r, -v));
        }
        out.resize(w);
        kids.resize(base);
        lastFold.start = at;
        lastFold.end = w;
        lastFold.range = {r.lo, r.hi};
    }

    // Moves a kept non-simple child's code (between its push and pop rooms) to w.
    std::size_t moveCode(const FoldChild& f, std::size_t w) {
        const std::size_t from = f.start + 1, to = f.end - 1;
        if (w != from) std::copy(out.begin() + std::ptrdiff_t(from), out.begin() + std::ptrdiff_t(to), out.begin() + std::ptrdiff_t(w));
        return w + (to - from);
    }

    static int joinOf(uint8_t comb) {
        return comb == CSet + 1 ? JSet : (comb == CUnion ? JUnion : (comb == CUnion + 1 ? JUnionId : JOther));
    }

    // Records a fold's decision (compilePrunedTapesTraced), before its code is closed up.
    void traceFold(int fold, const TreeNode& n, const Xf& xf, int depth, int pdepth, const FoldChild* K, std::size_t count) {
        PruneFold f;
        f.node = int(&n - g.nodes.data());
        f.kind = n.kind;
        f.lo = boxLo;
        f.hi = boxHi;
        f.outer = n.kind == NodeKind::Union ? unionBound : std::numeric_limits<float>::infinity();
        f.enclosing = f.outer < std::numeric_limits<float>::infinity() ? enclosingFold : -1;
        TapeInstr end;
        end.op = OpEnd;
        // by position in n.children: the candidates examined, the others not
        std::vector<const FoldChild*> at(n.children.size(), nullptr);
        for (std::size_t c = 0; c < count; ++c) at[std::size_t(K[c].pos)] = &K[c];
        for (std::size_t c = 0; c < n.children.size(); ++c) {
            PruneFold::Child ch;
            ch.node = n.children[c];
            ch.examined = at[c] != nullptr;
            ch.kept = false;
            ch.range = TapeRange{0, 0};
            ch.upper = std::numeric_limits<float>::infinity();
            if (const FoldChild* k = at[c]) {
                ch.kept = k->keep;
                ch.range = k->range;
                ch.upper = k->upper;
                if (k->simple) {
                    Compiler one(g, constId);
                    one.into(ch.node, xf, CSet + 1, 0, c == 0 ? depth : depth + 1, pdepth);
                    ch.code = std::move(one.out);
                } else {  // between its push and pop rooms
                    ch.code.assign(out.begin() + std::ptrdiff_t(k->start + 1), out.begin() + std::ptrdiff_t(k->end - 1));
                }
                if (!ch.code.empty()) ch.code.push_back(end);
                Compiler full(g, constId);
                full.into(ch.node, xf, CSet + 1, 0, c == 0 ? depth : depth + 1, pdepth);
                ch.fullCode = std::move(full.out);
                ch.fullCode.push_back(end);
            }
            f.children.push_back(std::move(ch));
        }
        (*trace)[std::size_t(fold)] = std::move(f);
    }

    // Maps the point once for a subtree that cannot take the map into its primitives.
    void materialise(int i, const Xf& xf, int depth, int pdepth) {
        checkSlot(pdepth);
        emitOp(OpPointSave, uint8_t(pdepth));
        TapeInstr in;
        in.t[0] = xf.c.x, in.t[1] = xf.c.y, in.t[2] = xf.c.z;
        if (xf.translateOnly()) {
            in.op = OpPointTranslate;
        } else {
            in.op = OpPointAffine;
            in.m = xf.inverseLinear();
        }
        emit(in);
        const Float3 lo = boxLo, hi = boxHi;
        if (prune) tapePointBox(in, boxLo, boxHi);
        value(i, Xf{}, depth, pdepth + 1);  // (value() has set unionBound afresh: not a union in these units)
        boxLo = lo, boxHi = hi;
        if (xf.S != 1.0f) emitOp(OpScaleD, 0, xf.S);
        emitOp(OpPointRestore, uint8_t(pdepth));
    }

    // Drops point restores nothing reads after (and their saves).
    void dropDeadRestores() {
        std::vector<bool> dead(out.size(), false);
        bool live = false;  // some later instruction reads P
        for (std::size_t j = out.size(); j-- > 0;) {
            const uint8_t op = out[j].op;
            if (op <= OpPrimLast || op == OpPointSave || op == OpPointTranslate || op == OpPointAffine ||
                op == OpPointMirror || op == OpPointRep || op == OpPointRepLimited) {
                live = true;
            } else if (op == OpPointRestore) {
                if (!live) dead[j] = true;
                live = false;
            }
        }
        // A dead restore's save goes too: saves and restores nest like brackets.
        std::vector<std::size_t> open;
        for (std::size_t j = 0; j < out.size(); ++j) {
            if (out[j].op == OpPointSave) {
                open.push_back(j);
            } else if (out[j].op == OpPointRestore) {
                if (dead[j]) dead[open.back()] = true;
                open.pop_back();
            }
        }
        std::size_t w = 0;
        for (std::size_t j = 0; j < out.size(); ++j)
            if (!dead[j]) out[w++] = out[j];
        out.resize(w);
    }
};

}  // namespace

namespace {
// Ends the compiled program and makes its distance-only twin (unless null):
// the same program without the ids.
// (tape null: the code stays in c.out.)
void finish(Compiler& c, std::vector<TapeInstr>* tape, std::vector<TapeInstr>* distTape) {
    c.dropDeadRestores();
    TapeInstr end;
    end.op = OpEnd;
    c.out.push_back(end);
    if (tape) tape->assign(c.out.begin(), c.out.end());
    if (distTape) *distTape = distanceOnly(c.out);
}
}  // namespace

std::vector<TapeInstr> distanceOnly(const std::vector<TapeInstr>& tape) {
    std::vector<TapeInstr> distTape = tape;
    for (TapeInstr& in : distTape) {
        in.comb = uint8_t(in.comb & ~1u);
        in.id = 0;
        if (in.op <= OpPrimLast && opcodeJoin(in.op) == JUnionId)
            in.op = primOpcode(opcodePrim(in.op), opcodeVariant(in.op), JUnion);
    }
    return distTape;
}

void compileTape(SceneProgram& prog) {
    const std::size_t n = prog.nodes.size();
    prog.parent.assign(n, -1);
    prog.subtreeStart.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        int32_t start = int32_t(i);
        for (int c : prog.nodes[i].children) {
            if (std::size_t(c) >= i) throw std::logic_error("compileTape: a node before its child");
            prog.parent[std::size_t(c)] = int32_t(i);
            start = std::min(start, prog.subtreeStart[std::size_t(c)]);
        }
        prog.subtreeStart[i] = start;
    }
    prog.constIds.assign(n, -2);
    Compiler c(prog, prog.constIds);
    for (std::size_t i = 0; i < n; ++i) c.idOf(int(i));  // all known: pruned compiles only read them
    c.value(prog.root, Xf{}, 0, 0);
    finish(c, &prog.tape, &prog.distTape);
    prog.jit = std::make_shared<TapeJitCache>();  // (a new tape: none of the old code)
}

namespace {
// Roundings along the longest chain of a subtree's float operations, for the
// gate's margin; -1 when the subtree may not be a part: not 1-Lipschitz (the
// ellipsoid's formula; a repetition whose child crosses its cell).
int errorDepth(const SceneProgram& g, int i) {
    const TreeNode& n = g.nodes[std::size_t(i)];
    switch (n.kind) {
        case NodeKind::Ellipsoid:
        case NodeKind::Repeat:
        case NodeKind::RepeatLimited: return -1;
        case NodeKind::Sphere:
        case NodeKind::Plane:
        case NodeKind::Torus:
        case NodeKind::Capsule:
        case NodeKind::Cylinder: return 24;
        case NodeKind::Box:
        case NodeKind::RoundBox: return 32;
        case NodeKind::BoxFrame:
        case NodeKind::Cone:
        case NodeKind::Octahedron: return 48;
        default: break;
    }
    int worst = 0;
    for (int c : n.children) {
        const int e = errorDepth(g, c);
        if (e < 0) return -1;
        worst = std::max(worst, e);
    }
    switch (n.kind) {
        case NodeKind::SmoothUnion:
        case NodeKind::SmoothIntersection:
        case NodeKind::SmoothSubtraction: return worst + 16;
        case NodeKind::Rotate: return worst + 8;
        default: return worst + 4;
    }
}
}  // namespace

constexpr std::size_t kMinPartInstructions = 3;

void compileTapeParts(SceneProgram& prog) {
    prog.segments.clear();
    if (prog.nodes.empty()) return;
    const TreeNode& root = prog.nodes[std::size_t(prog.root)];
    if (root.kind != NodeKind::Union || root.children.size() < 2) return;
    std::vector<TapeSegment> segs(root.children.size());
    int parts = 0;
    for (std::size_t k = 0; k < root.children.size(); ++k) {
        const int c = root.children[k];
        Compiler comp(prog, prog.constIds);
        comp.value(c, Xf{}, 0, 0);
        finish(comp, &segs[k].map, &segs[k].dist);
        if (k == 0 || parts == kTapeParts) continue;  // the first is always evaluated, as in the compiled scenes
        // A part costs a call of its own and the gate's test: under three
        // instructions that is more than evaluating it (docs/bounds.md).
        if (segs[k].map.size() < kMinPartInstructions + 1) continue;
        // The part's float error must stay below the gate's 2^-14 (1 + |p|_1)
        // (PartGate::kErr): about depth * 2^-24 of the values' size, at most
        // |p|_1 plus the part's farthest corner S, so depth * max(1, S) <= 2^9.
        const int depth = errorDepth(prog, c);
        if (depth < 0) continue;
        const SceneBounds b = nodeBounds(prog, c);
        if (!b.finite()) continue;
        const double S = std::max(std::fabs(double(b.lo.x)), std::fabs(double(b.hi.x))) +
                         std::max(std::fabs(double(b.lo.y)), std::fabs(double(b.hi.y))) +
                         std::max(std::fabs(double(b.lo.z)), std::fabs(double(b.hi.z)));
        if (double(depth) * std::max(1.0, S) > 512.0) continue;
        segs[k].part = parts++;
    }
    if (parts) prog.segments = std::move(segs);
}

namespace {
#include "tape/bound_floor.inc"

// A unit's floor, gathered over its subtree (bound_tree.hpp): the balls'
// box, the pivots c of the maps m (p - c) its code applies (the margin
// grows with their distance), the slack and the count of operations. walk()
// is false where no floor holds (a plane, a mirror, a repetition).
struct FloorWalk {
    Compiler& c;
    static constexpr float kInf = std::numeric_limits<float>::infinity();
    BoundFloor f;
    float pivotLo[3] = {kInf, kInf, kInf}, pivotHi[3] = {-kInf, -kInf, -kInf};
    void take(float* lo, float* hi, const float* p, float r) {
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::fmin(lo[a], p[a] - r);
            hi[a] = std::fmax(hi[a], p[a] + r);
        }
    }
    bool walk(int i, const Xf& xf) {
        const TreeNode& n = c.node(i);
        const float centre[3] = {xf.c.x, xf.c.y, xf.c.z};
        if (isPrimitive(n.kind)) {
            if (n.kind == NodeKind::Plane) return false;
            c.emitPrim(n, xf, CSet + 1, 0);
            const TapeInstr in = c.out.back();
            c.out.pop_back();
            const int prim = opcodePrim(in.op);
            const PrimBall b = primBall(prim, in.a);
            float r = b.radius * xf.S;
            float at[3] = {centre[0], centre[1], centre[2]};
            if (prim == TCapsule) {  // a ball on the segment's middle (a scatter's capsules sit far from their origin)
                const Float3 mid{in.a[0] + 0.5f * in.a[3], in.a[1] + 0.5f * in.a[4], in.a[2] + 0.5f * in.a[5]};
                const Float3 o = xf.R * mid;
                at[0] += xf.S * o.x, at[1] += xf.S * o.y, at[2] += xf.S * o.z;
                r = (0.5f * std::sqrt(in.a[6]) + in.a[7]) * xf.S;
            }
            if (!(r < std::numeric_limits<float>::infinity())) return false;
            if (!xf.identity()) take(pivotLo, pivotHi, centre, 0.0f);  // the instruction works on p - c
            // The ball's box, rounded outward by more than its floats' error.
            const float big = std::fmax(std::fabs(at[0]), std::fmax(std::fabs(at[1]), std::fabs(at[2])));
            take(f.lo, f.hi, at, r * (1.0f + 0x1p-18f) + 0x1p-18f * big);
            f.factor = std::fmin(f.factor, b.factor);
            f.amp = std::fmax(f.amp, 1.0f / b.factor);
            return true;
        }
        f.ops += 1.0f;
        switch (n.kind) {
            case NodeKind::Mirror:
            case NodeKind::Repeat:
            case NodeKind::RepeatLimited: return false;
            case NodeKind::Translate:
            case NodeKind::Rotate:
            case NodeKind::Scale: return walk(n.children[0], compose(xf, n));
            case NodeKind::Round: f.slack += std::fmax(0.0f, n.f[0] * xf.S); return walk(n.children[0], xf);
            case NodeKind::Onion: f.slack += std::fabs(n.f[0] * xf.S); return walk(n.children[0], xf);
            case NodeKind::SmoothUnion:
            case NodeKind::SmoothIntersection:
            case NodeKind::SmoothSubtraction: f.slack += 0.25f * std::fabs(n.f[0] * xf.S); break;
            default: break;
        }
        if (!xf.translateOnly()) take(pivotLo, pivotHi, centre, 0.0f);  // the code maps the point there: m (p - c)
        for (int k : n.children)
            if (!walk(k, xf)) return false;
        return true;
    }
};

struct TreeBuild {
    const SceneProgram& g;
    BoundTree& t;
    std::vector<BoundTree::Unit> found;

    static BoundFloor empty() {
        constexpr float inf = std::numeric_limits<float>::infinity();
        return BoundFloor{{inf, inf, inf}, {-inf, -inf, -inf}, 1.0f, 0.0f, 1.0f, 0.0f, 1.0f};
    }
    // The units: the children of sharp unions reached through translations
    // only (the full tape folds those into one chain of mins), each with its
    // own distance tape.
    void units(int i, const Xf& xf) {
        const TreeNode& n = g.nodes[std::size_t(i)];
        if (n.kind == NodeKind::Translate) return units(n.children[0], compose(xf, n));
        if (n.kind == NodeKind::Union && xf.translateOnly()) {
            for (int k : n.children) units(k, xf);
            return;
        }
        Compiler c(g, const_cast<std::vector<int32_t>&>(g.constIds));  // read only: every id is known
        c.value(i, xf, 0, 0);
        std::vector<TapeInstr> dist;
        finish(c, nullptr, &dist);
        const uint32_t at = uint32_t(t.code.size());
        t.code.insert(t.code.end(), dist.begin(), dist.end());
        FloorWalk w{c, empty()};  // (its primitives' instructions are emitted and taken back)
        if (!w.walk(i, xf)) {
            t.always.push_back(at);
            t.alwaysLength += dist.size() - 1;
            return;
        }
        double diag2 = 0.0;
        for (int a = 0; a < 3; ++a) {
            const double d = double(std::fmax(w.f.hi[a], w.pivotHi[a])) - double(std::fmin(w.f.lo[a], w.pivotLo[a]));
            diag2 += d * d;
        }
        w.f.slack += boundTreeSlackShift;
        w.f.size = float(std::sqrt(diag2)) + std::fabs(w.f.slack);
        found.push_back({w.f, at});
    }
    static void unite(BoundFloor& a, const BoundFloor& b) {
        for (int k = 0; k < 3; ++k) a.lo[k] = std::fmin(a.lo[k], b.lo[k]), a.hi[k] = std::fmax(a.hi[k], b.hi[k]);
        a.factor = std::fmin(a.factor, b.factor);
        a.slack = std::fmax(a.slack, b.slack);
        a.amp = std::fmax(a.amp, b.amp);
        a.size = std::fmax(a.size, b.size);
        a.ops = std::fmax(a.ops, b.ops);
    }
    // Nodes over found[first, first + count): split at the median of the
    // boxes' centres along the longest side, down to leaves of kLeaf.
    static constexpr int kLeaf = 4;
    int node(int first, int count) {
        const int at = int(t.nodes.size());
        t.nodes.push_back({});
        BoundFloor f = empty();
        float clo[3] = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                        std::numeric_limits<float>::infinity()};
        float chi[3] = {-clo[0], -clo[1], -clo[2]};
        for (int u = first; u < first + count; ++u) {
            unite(f, found[std::size_t(u)].f);
            for (int k = 0; k < 3; ++k) {
                const float m = 0.5f * (found[std::size_t(u)].f.lo[k] + found[std::size_t(u)].f.hi[k]);
                clo[k] = std::fmin(clo[k], m), chi[k] = std::fmax(chi[k], m);
            }
        }
        t.nodes[std::size_t(at)].f = f;
        if (count <= kLeaf) {
            t.nodes[std::size_t(at)].first = first;
            t.nodes[std::size_t(at)].count = count;
            return at;
        }
        int axis = 0;
        for (int k = 1; k < 3; ++k)
            if (chi[k] - clo[k] > chi[axis] - clo[axis]) axis = k;
        const int half = count / 2;
        auto centre = [axis](const BoundTree::Unit& u) { return u.f.lo[axis] + u.f.hi[axis]; };
        std::nth_element(found.begin() + first, found.begin() + first + half, found.begin() + first + count,
                         [&](const BoundTree::Unit& a, const BoundTree::Unit& b) {
                             return centre(a) < centre(b) || (centre(a) == centre(b) && a.code < b.code);
                         });
        t.nodes[std::size_t(at)].count = -1;
        t.nodes[std::size_t(at)].first = node(first, half);
        const int second = node(first + half, count - half);
        t.nodes[std::size_t(at)].second = second;
        return at;
    }
};
}  // namespace

float boundTreeSlackShift = 0.0f;

BoundTree buildBoundTree(const SceneProgram& prog) {
    if (prog.constIds.size() != prog.nodes.size()) throw std::logic_error("buildBoundTree: compileTape first");
    BoundTree t;
    if (prog.nodes.empty()) return t;
    // The units' code is at most the full tape's and an end each: reserved
    // once (a large scene's doubling copies would peak at three times it).
    t.code.reserve(prog.distTape.size() + prog.nodes.size());
    TreeBuild b{prog, t, {}};
    b.found.reserve(prog.primitives);  // (a unit holds one primitive or more)
    b.units(prog.root, Xf{});
    if (!b.found.empty()) {
        t.nodes.reserve(2 * b.found.size() / TreeBuild::kLeaf + 2);
        b.node(0, int(b.found.size()));
    }
    t.units = std::move(b.found);
    return t;
}

namespace {
// Compiles into `tape` (null: leaves the code in the thread's buffer, which it returns).
const std::vector<TapeInstr>& compilePruned(const SceneProgram& prog, const Float3& lo, const Float3& hi,
                                            std::vector<TapeInstr>* tape, std::vector<TapeInstr>* distTape,
                                            const std::vector<int32_t>* parentKept, std::vector<int32_t>* kept,
                                            std::vector<PruneFold>* trace) {
    if (prog.constIds.size() != prog.nodes.size()) throw std::logic_error("compilePrunedTapes: compileTape first");
    Compiler c(prog, const_cast<std::vector<int32_t>&>(prog.constIds));  // read only: every id is known
    c.trace = trace;
    c.prune = true;
    c.boxLo = lo;
    c.boxHi = hi;
    c.parentKept = parentKept;
    c.kept = kept;
    if (kept) kept->clear();
    thread_local RangeMemo memo;
    memo.start(prog.nodes.size());
    c.simpleRanges = &memo;
    // The thread's buffers: their capacity stays from one compile to the next.
    thread_local CompileScratch scratch;
    scratch.kids.clear();
    scratch.out.clear();
    c.scratch = &scratch;
    thread_local InstrCache instrs;
    if (prog.serial) {  // (a program not from a load has no serial to know it by)
        instrs.start(prog);
        c.instrs = &instrs;
    }
    c.out.swap(scratch.out);
    struct GiveBack {  // (also when the compile throws)
        Compiler& c;
        ~GiveBack() { c.out.swap(c.scratch->out); }
    } giveBack{c};
    c.value(prog.root, Xf{}, 0, 0);
    finish(c, tape, distTape);
    if (kept) {  // the next compile's candidates search it: ascending
        std::sort(kept->begin(), kept->end());
        kept->erase(std::unique(kept->begin(), kept->end()), kept->end());
    }
    return scratch.out;  // (c.out, swapped back by giveBack as this returns)
}
}  // namespace

void compilePrunedTapes(const SceneProgram& prog, const Float3& lo, const Float3& hi, std::vector<TapeInstr>& tape,
                        std::vector<TapeInstr>& distTape, const std::vector<int32_t>* parentKept,
                        std::vector<int32_t>* kept) {
    compilePruned(prog, lo, hi, &tape, &distTape, parentKept, kept, nullptr);
}

const std::vector<TapeInstr>& compileCellTape(const SceneProgram& prog, const Float3& lo, const Float3& hi,
                                              const std::vector<int32_t>* parentKept, std::vector<int32_t>& kept) {
    return compilePruned(prog, lo, hi, nullptr, nullptr, parentKept, &kept, nullptr);
}

void compilePrunedTapesTraced(const SceneProgram& prog, const Float3& lo, const Float3& hi, std::vector<TapeInstr>& tape,
                              std::vector<TapeInstr>& distTape, std::vector<PruneFold>& trace) {
    trace.clear();
    compilePruned(prog, lo, hi, &tape, &distTape, nullptr, nullptr, &trace);
}

}  // namespace sdfmarch::detail
