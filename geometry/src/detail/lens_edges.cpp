// The edge check shared by the lens readers and lens_solids (lens_edges.hpp).
#include "lens_edges.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace snell::detail {

std::string edge_crossing(const SequentialLens& lens, std::size_t i) {
  if (i + 1 >= lens.surfaces.size()) return {};
  const SequentialSurface& front = lens.surfaces[i];
  const SequentialSurface& back = lens.surfaces[i + 1];
  const double h = std::max(front.semi_diameter, back.semi_diameter);
  // The gap's physical length: the thicknesses are negative while the light travels towards −z
  // (after an odd number of mirrors up to surface i, sequential.hpp).
  double sign = 1;
  for (std::size_t j = 0; j <= i; ++j)
    if (lens.surfaces[j].mirror) sign = -sign;
  if (!(sign * front.thickness > 0) || !(h > 0)) return {};
  const double edge = sign * (front.thickness + sag(back, h) - sag(front, h));
  if (!std::isfinite(edge) || edge > 0) return {};
  std::ostringstream os;
  os.precision(6);
  os << "surfaces " << i + 1 << " and " << i + 2 << " cross: the edge thickness at height " << h
     << " mm (the semi-diameter) is " << edge << " mm";
  return os.str();
}

}  // namespace snell::detail
