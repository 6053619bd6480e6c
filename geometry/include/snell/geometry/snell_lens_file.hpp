#pragma once
// snell/geometry/snell_lens_file.hpp — snell's own lens format (`.lens`): a plain-text table, one
// surface per line, for prescriptions typed by hand. It reads into the same LensFile as the neutral
// JSON (lens_file.hpp) and Zemax (zmx_file.hpp) readers, so everything after it is unchanged.
//
//   # Cooke triplet (comments run from # to the end of a line)
//   snell-lens 1
//   name        Cooke triplet f/4
//   units       mm
//   wavelengths F  d*  C              µm or line names; * marks the primary; 0.5876:2 weights
//   aperture    epd 12.5              or: fnum 4
//   fields      0 14.14 20            degrees, y–z plane
//   glass       LAK9 model 1.691 54.71
//   object      infinity
//   #     radius    thickness  medium  semi-diam  conic  A4 A6 …
//         23.713    4.831      LAK9    10.009
//         7331.288  5.86       air     8.9482
//   stop  -24.456   0.975      N-SF5   5
//         …
//   image
//
// A mirror is the MEDIUM `mirror` (the light returns into the medium before it; after an odd
// number of mirrors it travels towards −z and the thicknesses are negative, as in Zemax).
// The grammar, every keyword and every message are in docs/LENS_FILES.md ("snell's lens format").
// Every error throws snell::InvalidInput as "FILE:LINE: what" ("FILE: what" for what no one line
// says, e.g. a missing aperture).
//
// write_snell_lens() writes the format back: numbers with 17 significant digits and radii chosen
// so that 1/R is the surface's curvature bit for bit (or `c=` when no radius does), every medium
// by catalogue name when it is the catalogue's, else as a `glass` line with its formula — so that
// reading the file back gives the same surfaces, bit for bit. The file is written to a temporary
// file in the same directory and renamed over `path`, so a reader never sees half a file.
#include <snell/geometry/lens_file.hpp>
#include <snell/geometry/zmx_file.hpp>  // WeightedWavelength

#include <optional>
#include <string>
#include <vector>

namespace snell {

/// Everything a .lens file holds: the LensFile and what it has no field for.
struct SnellLens {
  /// wavelength_um is the primary wavelength; entrance_pupil_diameter the `epd`, or EFL / fnum.
  LensFile file;
  std::vector<WeightedWavelength> wavelengths;  ///< in file order
  int primary_wavelength = 1;                   ///< 1-based index into wavelengths (the one marked *)
  std::optional<double> f_number;               ///< the `aperture fnum` value, when given so
};

/// Reads a .lens file. Throws snell::InvalidInput "FILE:LINE: what".
SnellLens read_snell_lens(const std::string& path);

/// read_snell_lens(path).file.
LensFile read_snell_lens_file(const std::string& path);

/// The .lens text of `lens`. An empty `wavelengths` writes file.wavelength_um alone, weight 1;
/// otherwise wavelengths[primary_wavelength - 1] must be file.wavelength_um. With f_number the
/// aperture is written as `fnum`, else as `epd`. Throws snell::InvalidInput (naming
/// file.name) for what the format cannot hold: no surface, no field, a stop that is not a
/// surface, a medium it has no formula for (Ciddor's air), non-finite numbers.
std::string format_snell_lens(const SnellLens& lens);

/// Writes format_snell_lens(lens) to `path` atomically (a temporary file beside it, then rename).
/// Throws snell::InvalidInput "PATH: cannot write: …" when the file cannot be written.
void write_snell_lens(const SnellLens& lens, const std::string& path);

/// The same for a LensFile alone: its one wavelength, its entrance-pupil diameter.
void write_snell_lens(const LensFile& file, const std::string& path);

}  // namespace snell
