#pragma once
// snell/geometry/zmx_file.hpp — Zemax .zmx sequential lens files, read into the same LensFile as
// the neutral JSON reader (lens_file.hpp), so the paraxial trace, real rays and `snell lens` work on
// either unchanged.
//
// The subset read, keyword by keyword, and the keywords skipped as harmless metadata are listed in
// docs/LENS_FILES.md. In short: STANDARD and EVENASPH surfaces (TYPE, CURV, CONI, PARM, DISZ, GLAS,
// DIAM, STOP), the object at infinity (DISZ INFINITY on SURF 0) or at a finite distance (its DISZ),
// ENPD or FNUM (converted with the paraxial EFL at the primary wavelength), WAVL/WWGT or WAVM with
// PWAV, YFLN/XFLN fields with FTYP 0 (angles) or 1 (object heights), UNIT MM. Glasses by snell's catalogue name (snell::material) or as a model glass
// `GLAS ___BLANK 1 0 n_d V_d …` (a two-term Cauchy fitted to n_d and V_d, model_glass() below);
// `GLAS MIRROR` a mirror (SequentialSurface::mirror, Zemax's convention: the medium after it is the
// one before it, and the thicknesses after an odd number of mirrors are negative).
// Files may be ASCII/UTF-8 (with or without a BOM) or UTF-16 (LE or BE, with a BOM, as Zemax
// writes them; LE without a BOM is recognised too). Anything else — an unknown keyword, a number
// that does not parse, a missing surface, a unit other than MM, an unknown glass — throws
// snell::InvalidInput as "FILE:LINE: what", or "FILE: what" for what no one line says.
//
// Conventions: those of sequential.hpp. Zemax's SURF 0 is the object, its last SURF the image;
// LensFile surface i (1-based) is Zemax's SURF i, so the stop number is the same in both. A
// positive field angle a gives the beam direction (0, sin a, cos a), as in Zemax.
//
// write_zmx() writes the same subset back (format_zmx() below), atomically.
#include <snell/core/medium.hpp>
#include <snell/geometry/lens_file.hpp>

#include <optional>
#include <string>
#include <vector>

namespace snell {

struct WeightedWavelength {
  double um = 0;      ///< µm (Zemax's wavelength unit, whatever the lens unit)
  double weight = 1;
};

/// Everything read from a .zmx file: the LensFile, and what LensFile has no field for yet.
struct ZmxLens {
  /// wavelength_um is the primary wavelength; entrance_pupil_diameter is ENPD, or EFL/FNUM.
  LensFile file;
  std::vector<WeightedWavelength> wavelengths;  ///< in file order (WAVM n, or WAVL/WWGT)
  int primary_wavelength = 1;                   ///< 1-based index into wavelengths (PWAV)
  std::optional<double> f_number;               ///< the FNUM value, when the aperture was given so
};

/// Reads a .zmx file, aspheric coefficients and all wavelengths included.
ZmxLens read_zmx(const std::string& path);

/// read_zmx(path).file.
LensFile read_zmx_lens(const std::string& path);

/// The .zmx text of `lens`, the subset read_zmx() reads, so that read_zmx() gives the same lens
/// back: curvatures with 17 significant digits (bit for bit), other numbers as the shortest text
/// that reads back exactly. STANDARD surfaces, or EVENASPH (PARM 2 … 8 = A4 … A16) when a
/// surface has aspheric terms; CONI, DISZ, DIAM (a fixed semi-diameter, or 0 with Zemax's
/// automatic flag for an unlimited one), STOP; SURF 0's DISZ INFINITY or the object distance; ENPD,
/// or FNUM when f_number is set; WAVM/PWAV (an empty `wavelengths` writes file.wavelength_um alone,
/// weight 1); YFLN with FTYP 0 (angles) or 1 (object heights); UNIT MM; NAME. Media: none for
/// air (a constant index 1 named air, AIR or vacuum), GLAS NAME for a glass of snell's catalogue
/// with the catalogue's formula and coefficients (its valid range may differ: it reads back as the
/// catalogue's), GLAS ___BLANK 1 0 n_d V_d for a model glass (model_glass()) and
/// for a constant index n (V_d 0: it reads back as constant n, named "model n_d n V_d 0").
/// Throws snell::InvalidInput naming file.name and the surface for anything else — a glass the
/// catalogue has not got, or has with another formula (a .zmx names glasses, it holds no
/// formula) — and for no surface, no field, fields mixing angles and heights, a stop that is not
/// a surface, a primary wavelength that is not file.wavelength_um, non-finite numbers.
std::string format_zmx(const ZmxLens& lens);

/// Writes format_zmx(lens) to `path` atomically (a temporary file beside it, then rename), as
/// write_snell_lens() does. Throws snell::InvalidInput "PATH: cannot write: …" when it cannot.
void write_zmx(const ZmxLens& lens, const std::string& path);

/// The same for a LensFile alone: its one wavelength, its entrance-pupil diameter.
void write_zmx(const LensFile& file, const std::string& path);

/// The model glass of `GLAS ___BLANK 1 0 n_d V_d`: the two-term Cauchy n(λ) = A + B/λ² with
/// B = (n_d − 1) / (V_d (1/λ_F² − 1/λ_C²)) and A = n_d − B/λ_d², so n(λ_d) = n_d and
/// (n_d − 1)/(n_F − n_C) = V_d up to rounding. Valid 0.36–1.0 µm: a two-term Cauchy describes
/// normal dispersion in the visible and near infrared only. V_d = 0 (Zemax's "no dispersion")
/// gives a constant index n_d. Throws InvalidInput unless n_d ≥ 1 and V_d ≥ 0, both finite.
Medium model_glass(double n_d, double v_d, std::string name = "");

}  // namespace snell
