#pragma once
// geometry/src/detail/lens_writing.hpp — private to snell::geometry: what write_snell_lens and
// write_zmx both check before they write a prescription.
#include <snell/geometry/lens_file.hpp>
#include <snell/geometry/zmx_file.hpp>  // WeightedWavelength

#include <string>
#include <vector>

namespace snell::detail {

struct WrittenWavelengths {
  std::vector<WeightedWavelength> list;  ///< what the file will hold, in order
  int primary = 1;                       ///< 1-based index of file.wavelength_um in list
};

/// Throws InvalidInput("<who>…") for a lens with no surface, no field, fields that mix angles and
/// object heights (`one_kind` says why the format cannot: "a .lens 'fields' line holds one kind"),
/// a stop that is not a surface, or a primary wavelength that is not file.wavelength_um. An empty
/// `wavelengths` means file.wavelength_um alone, weight 1.
WrittenWavelengths check_writable(const LensFile& file, const std::vector<WeightedWavelength>& wavelengths,
                                  int primary, const std::string& who, const std::string& one_kind);

}  // namespace snell::detail
