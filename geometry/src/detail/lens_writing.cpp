// The checks shared by the lens writers (lens_writing.hpp).
#include "lens_writing.hpp"

#include <snell/core/error.hpp>

#include <cmath>

namespace snell::detail {

WrittenWavelengths check_writable(const LensFile& f, const std::vector<WeightedWavelength>& wavelengths,
                                  int primary, const std::string& who, const std::string& one_kind) {
  if (f.lens.surfaces.empty()) throw InvalidInput(who + "no surface");
  if (f.fields.empty()) throw InvalidInput(who + "no field");
  for (const Field& field : f.fields)
    if (field.kind != f.fields.front().kind)
      throw InvalidInput(who + "fields mix angles and object heights (" + one_kind + ")");
  if (!f.field_weights.empty() && f.field_weights.size() != f.fields.size())
    throw InvalidInput(who + std::to_string(f.field_weights.size()) + " field weights for " +
                       std::to_string(f.fields.size()) + " fields");
  for (std::size_t i = 0; i < f.field_weights.size(); ++i)
    if (!(f.field_weights[i] >= 0) || !std::isfinite(f.field_weights[i]))
      throw InvalidInput(who + "field " + std::to_string(i + 1) + "'s weight is not a finite number ≥ 0");
  if (f.stop_surface < 1 || f.stop_surface > static_cast<int>(f.lens.surfaces.size()))
    throw InvalidInput(who + "stop surface " + std::to_string(f.stop_surface) + " is not a surface number");
  WrittenWavelengths w{wavelengths, primary};
  if (w.list.empty()) w.list = {{f.wavelength_um, 1.0}}, w.primary = 1;
  if (w.primary < 1 || w.primary > static_cast<int>(w.list.size()) ||
      w.list[static_cast<std::size_t>(w.primary - 1)].um != f.wavelength_um)
    throw InvalidInput(who + "the primary wavelength is not file.wavelength_um");
  return w;
}

}  // namespace snell::detail
