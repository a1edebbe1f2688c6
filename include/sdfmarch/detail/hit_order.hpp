#pragma once
// The order the stream's hit queue is shaded in (packet/stream_queues.hpp):
// hits near each other in space become neighbours, so that each packet of
// hits lies in a small region and a scene that picks its code by region
// runs short code for normals, AO and the shadow march.
#include <cstdint>

namespace sdfmarch::detail {

// Fills order[0..n) with 0..n-1 sorted by the Morton code of each point
// (x[i], y[i], z[i]) on a grid of 256 cells a side over the points' box; ties
// (and points that are not finite) keep their index order. scratch holds 3n
// values. Returns false, leaving order as 0..n-1, when the box is empty or
// not finite.
bool placeOrder(int n, const float* x, const float* y, const float* z, uint32_t* order, uint32_t* scratch);

}  // namespace sdfmarch::detail
