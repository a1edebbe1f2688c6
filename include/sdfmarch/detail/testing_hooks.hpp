#pragma once
// Hooks for the tests of the proofs (tests/test_proofs.cpp): a probe that
// sees every bound a skip decides with, and deliberately unsound variants of
// each rule, so that the tests can show they catch one. All are as shipped by
// default; off, each costs one load and a branch that is never taken, in code
// that runs once per interval evaluation (never per sample). Not for use
// outside the tests: an unsound variant renders wrong images.
#include "sdfmarch/types.hpp"

namespace sdfmarch::detail::testing {

// The shadow exit's table (shadow_exit.hpp): `probe`, when set, is called
// (from any render thread) with every box whose field bound the table takes
// and that bound, as the entry uses it. boundScale != 1 makes the bound
// unsound: a positive bound is multiplied by it, a negative one divided.
struct ShadowExitHooks {
    void (*probe)(void* user, const Float3& lo, const Float3& hi, float bound) = nullptr;
    void* user = nullptr;
    float boundScale = 1.0f;
};
extern ShadowExitHooks shadowExit;

// The skipped-parts gate (packet_kernel.hpp, PartGate): the distance `far`
// that a part's reach is lowered by before the test is multiplied by this
// once per march loop and per hit; < 1 is unsound.
extern float partGateFarScale;

// The tape compiler's pruning (tape_compiler.cpp): > 0 drops a child whose
// bound is within this much of deciding the fold (unsound).
extern float pruneMargin;

// The scalar oracle's tree walk (oracle_tree_walk.cpp): true gives a tie of
// a sharp union to the later child (the rule is the earlier).
extern bool oracleTieToLater;

// Regrouping by place for scenes that pick their code by region
// (stream_packets.hpp): the hit queue in Morton order and long primary
// rays parked and marched on regrouped. false keeps ray order. Sound either
// way (no bit changes); the tests show that.
extern bool sortHitsByPlace;

}  // namespace sdfmarch::detail::testing
