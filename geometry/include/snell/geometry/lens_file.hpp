#pragma once
// snell/geometry/lens_file.hpp — lens prescriptions in the neutral JSON form of
// ../shared/data/lenses/ (its `conventions` block defines every field; sequential.hpp follows them).
//
// Read: units "mm"; glasses by formula "sellmeier" (n² = 1 + Σ B λ²/(λ² − C), C in µm²) or
// "polynomial_n2" (n² = Σ A λ^p); "AIR" is n = 1 exactly; surfaces with radius_mm (0 or null:
// flat), conic, thickness_mm, medium_after, semi_diameter_mm, and (snell's extension) aspheric:
// [A4, A6, … A16], at most 7, added to the conic sag (SequentialSurface::aspheric), and (snell's
// extension) "mirror": true, a reflecting surface whose medium_after may be left out (it is the
// medium before it; if given it must name that medium; thicknesses after an odd number of mirrors
// are negative, a glass's then < 0); wavelength_nm,
// the entrance-pupil diameter, field angles ("y_deg") or (snell's extension) object heights
// ("y_mm"), (snell's extension) field weights ("weights", one per field, ≥ 0), the stop surface, an object at infinity or (snell's extension) at "distance_mm". A surface key
// that is not one of these is an error (a misspelling must not change the lens); anything else that
// is wrong or missing throws snell::InvalidInput naming the file and the field.
//
// lens_solids() turns a prescription into what the non-sequential tracer traces (core/scene.hpp):
// each glass between two surfaces becomes one analytic LensShape solid (core/solid.hpp).
#include <snell/core/beam.hpp>
#include <snell/core/scene.hpp>
#include <snell/core/sequential.hpp>

#include <string>
#include <vector>

namespace snell {

struct LensFile {
  std::string name;
  SequentialLens lens;
  double wavelength_um = 0;
  double entrance_pupil_diameter = 0;  ///< mm
  /// Angles for an object at infinity (lens.object_distance); angles or heights for a finite one.
  std::vector<Field> fields;
  /// The fields' weights (for optimisation: snell design's merit), one per field, each finite and
  /// ≥ 0; empty: every field weighs 1. The readers fill it from the file (1 where none is given).
  std::vector<double> field_weights;
  int stop_surface = 1;
};

LensFile read_neutral_lens(const std::string& path);

/// The lens's elements as solids for a Scene whose ambient is file.lens.object_medium: every
/// surface i after which the medium differs from the object medium (at file.wavelength_um), with
/// surface i + 1 behind it, becomes a LensShape (front: surface i's curvature and conic, back:
/// surface i + 1's; thickness: surface i's; semi-diameter: the larger of the two, so a
/// semi-diameter of 0, unlimited in sequential.hpp, must not be both), placed with its front
/// vertex at surface i's z, filled with surface i's medium_after and named "element 1", "element
/// 2", … in order. Only singlets in air: throws snell::InvalidInput naming file.name and the
/// surface for a cemented group (two glasses in a row), a glass after the last surface, aspheric
/// terms (LensShape is a conic), a mirror, or a shape AnalyticSolid refuses (its message).
std::vector<SceneObject> lens_solids(const LensFile& file);

}  // namespace snell
