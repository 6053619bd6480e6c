#pragma once
// bench/triangle_methods.hpp — the two textbook ray–triangle tests, in float and in double, as
// engines of the intersect_baselines.hpp contract (for the atlas's §2, bench/atlas/
// atlas_intersection.cpp):
//
//   Möller–Trumbore: T. Möller, B. Trumbore, "Fast, minimum storage ray-triangle intersection",
//     Journal of Graphics Tools 2(1):21–28, 1997. The non-culling branch as published: reject
//     |det| < EPSILON = 1e-6, then u in [0, 1], v >= 0, u + v <= 1 (closed: a ray through a
//     shared edge can hit both faces, or — after rounding — neither).
//   Watertight: S. Woop, C. Benthin, I. Wald, "Watertight Ray/Triangle Intersection", Journal of
//     Computer Graphics Techniques 2(1):65–82, 2013. Shear and scale so that the ray is the +z
//     axis (kz = the largest |d| component, kx/ky swapped when d[kz] < 0 to keep the winding),
//     then the 2-D edge functions U, V, W; a hit when none has the opposite sign to the others
//     (no backface culling), T/det in (0, inf). In float, U, V, W are recomputed in double when any
//     is exactly 0, as the paper does; in double there is no wider type to fall back to. Shared
//     edges get bit-identical edge functions (negated) in both faces, so no ray leaks through
//     an edge — but a ray exactly on an edge (U = 0) is accepted by both faces: a duplicate.
//
// Both are run inside the same small BVH (median split on the longest centroid axis, leaves of up
// to 4 faces, nearer child first) built over the mesh's vertices rounded to the method's type: its boxes hold those
// triangles exactly and the slab test in double is widened by 2γ3 (Ize 2013), so traversal only
// prunes faces the ray misses exactly; which faces are hit is the test's decision. The ray is
// rounded to the method's type too (float: as a float renderer would hold it); the whole test
// (v − o included) runs in that type.
#include "intersect_baselines.hpp"

#include <memory>

namespace snell::bench {

std::unique_ptr<Engine> make_moller_trumbore_engine(bool float32);
std::unique_ptr<Engine> make_watertight_engine(bool float32);

}  // namespace snell::bench
