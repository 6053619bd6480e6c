#pragma once
// geometry/src/detail/lens_edges.hpp — private to snell::geometry: the edge check that the three
// lens readers and lens_solids share, so that surfaces crossing inside a glass are refused where
// the file says so (its line or element) and not first when the lens becomes a solid.
#include <snell/core/sequential.hpp>

#include <cstddef>
#include <string>

namespace snell::detail {

/// Surfaces i and i + 1 (0-based) around a glass of thickness t cross before their edge when the
/// edge thickness t + sag_{i+1}(h) − sag_i(h) at h, the larger semi-diameter of the two, is not
/// positive (both negated in a gap the light crosses towards −z, after an odd number of mirrors).
/// Returns what is wrong ("surfaces 1 and 2 cross: the edge thickness at height 12.7 mm
/// (the semi-diameter) is -8.09951 mm"), or an empty string when they do not cross, when neither
/// surface has a semi-diameter (0: unlimited), when t is not positive (the readers refuse that on
/// its own) or when a sag is undefined at h (a conic that does not reach that height: the tracer
/// reports it as a missed surface). Whether the gap is a glass is the caller's to say.
std::string edge_crossing(const SequentialLens& lens, std::size_t i);

}  // namespace snell::detail
