#pragma once
// snell/core/lens_analysis.hpp — the analyses of issue 5 §4 on a SequentialLens: spot figures
// (one wavelength or several with weights), through-focus RMS spot and best focus, transverse ray
// fans, chromatic focal shift, and the optical path difference (OPD) with the RMS wavefront error
// against the reference sphere.
//
// Every analysis launches its rays through a Beam (beam.hpp): one field and one wavelength, an
// object at infinity or at a finite distance, the paraxial entrance pupil of the beam's stop, with
// or without ray aiming. The conventions are sequential.hpp's: light along +z, surface 1's vertex
// at z = 0, millimetres, wavelengths in µm. Polychromatic figures take several beams of one field
// (one per wavelength, weighted by Beam::weight() times the pupil weights); the first is the
// primary, whose chief ray and paraxial image are the references.
//
// Straight lines after the last surface. Every ray that arrives leaves the last surface as a line in
// a homogeneous medium, so its intercept with a plane z is affine in z. The RMS spot radius about
// the centroid is then RMS²(z) = P + 2Q s + R s² (s = z − z_ref) exactly, and best_focus() solves it
// in closed form rather than searching (docs/LENSES.md, "Analyses").
//
// Outcomes, not errors: rays that are vignetted, miss a surface, are totally internally reflected
// or cannot be aimed are left out of the means; a fan point that does not arrive is NaN with
// `arrived = false`. Bad arguments (no beams, fewer than 2 fan points, steps < 1, a telecentric
// exit pupil where the reference sphere needs a finite one) throw snell::InvalidInput.
#include <snell/core/beam.hpp>
#include <snell/core/sequential.hpp>
#include <snell/core/vec3.hpp>

#include <iosfwd>
#include <optional>
#include <span>
#include <vector>

namespace snell {

// ---------------------------------------------------------------------------------------------
// Spot figures

/// Spot figures on a plane, about the centroid and about the chief ray (the primary beam's ray
/// through the pupil centre). The centroid and RMS radii are weighted means over the rays that
/// arrived (weight: pupil weight × beam weight); the maxima are over the rays with weight > 0.
struct SpotFigures {
  int rays = 0;        ///< rays that arrived
  double centroid_x = 0, centroid_y = 0;
  double chief_x = 0, chief_y = 0;  ///< NaN when the chief ray does not arrive
  double rms_centroid = 0, max_centroid = 0;
  double rms_chief = 0, max_chief = 0;  ///< NaN when the chief ray does not arrive
};
std::ostream& operator<<(std::ostream& os, const SpotFigures& s);

/// Every beam's rays through the pupil points, onto the plane z = z_plane, in one batched trace per
/// beam (trace_real_rays; bit for bit what trace_real_ray gives). Beams of one field at several
/// wavelengths give the polychromatic spot. Throws InvalidInput for no beams.
SpotFigures spot(const SequentialLens& lens, std::span<const Beam> beams,
                 const std::vector<PupilPoint>& pupil, double z_plane);
inline SpotFigures spot(const SequentialLens& lens, const Beam& beam,
                        const std::vector<PupilPoint>& pupil, double z_plane) {
  return spot(lens, std::span<const Beam>(&beam, 1), pupil, z_plane);
}

// ---------------------------------------------------------------------------------------------
// Through focus and best focus

/// The RMS spot radius about the weighted centroid on one plane.
struct FocusSample {
  double z = 0;    ///< the plane
  double rms = 0;  ///< RMS radius about the centroid (mm), weighted as spot() weights
  int rays = 0;    ///< rays that arrived (the same on every plane)
};
std::ostream& operator<<(std::ostream& os, const FocusSample& s);

/// RMS spot radius about the centroid on `steps` + 1 equally spaced planes z_from … z_to (both
/// included; steps ≥ 1). The rays are traced once (to the first plane) and carried along their
/// final straight lines, so every plane sees the same rays. Equal to spot(…).rms_centroid on each
/// plane to rounding.
std::vector<FocusSample> through_focus(const SequentialLens& lens, std::span<const Beam> beams,
                                       const std::vector<PupilPoint>& pupil, double z_from,
                                       double z_to, int steps);
inline std::vector<FocusSample> through_focus(const SequentialLens& lens, const Beam& beam,
                                              const std::vector<PupilPoint>& pupil, double z_from,
                                              double z_to, int steps) {
  return through_focus(lens, std::span<const Beam>(&beam, 1), pupil, z_from, z_to, steps);
}

/// The plane of least RMS spot radius about the centroid, in closed form: with the rays' intercepts
/// x_i + s a_i, y_i + s b_i on the plane z_ref + s (a, b the direction's slopes dx/dz, dy/dz) and
/// δ their deviations from the weighted means, RMS²(s) = Σw |δp + s δa|² / Σw is a quadratic in s,
/// least at s* = −Σw δp·δa / Σw |δa|². The RMS is then re-evaluated at s* as a sum of squares (no
/// cancellation). Exact for straight rays, i.e. always after the last surface; z_ref is the
/// primary beam's paraxial image. When every ray is parallel (Σw |δa|² = 0, e.g. an afocal beam)
/// the RMS does not depend on z: `z` is the paraxial image and `converged` false. With no arriving
/// ray, rays = 0.
struct BestFocus {
  double z = 0;               ///< the plane of least RMS
  double rms = 0;             ///< the RMS there (mm)
  int rays = 0;
  double curvature = 0;       ///< Σw |δa|² / Σw: RMS²(z* + h) = rms² + curvature · h²
  bool converged = true;      ///< false when the RMS does not depend on z
};
std::ostream& operator<<(std::ostream& os, const BestFocus& b);
BestFocus best_focus(const SequentialLens& lens, std::span<const Beam> beams,
                     const std::vector<PupilPoint>& pupil);
inline BestFocus best_focus(const SequentialLens& lens, const Beam& beam,
                            const std::vector<PupilPoint>& pupil) {
  return best_focus(lens, std::span<const Beam>(&beam, 1), pupil);
}

// ---------------------------------------------------------------------------------------------
// Transverse ray fans

/// One ray of a fan: its intercept on the plane relative to the chief ray's (mm).
struct FanPoint {
  double pupil = 0;        ///< Py (tangential fan) or Px (sagittal fan), in [−1, 1]
  double ex = 0, ey = 0;   ///< x − x_chief, y − y_chief; NaN when the ray did not arrive
  bool arrived = true;
};
std::ostream& operator<<(std::ostream& os, const FanPoint& p);

struct TransverseRayFan {
  std::vector<FanPoint> tangential;  ///< pupil (0, Py): the error that matters is ey
  std::vector<FanPoint> sagittal;    ///< pupil (Px, 0): the error that matters is ex
  Vec3d chief;                       ///< the chief ray's (pupil centre's) intercept
  bool chief_arrived = true;         ///< false: every error is NaN
};

/// Tangential and sagittal fans of n_points ≥ 2 rays each, at the pupil coordinates
/// p_i = (2i − (n − 1))/(n − 1), i = 0..n−1 (exactly antisymmetric: p_{n−1−i} = −p_i; odd n
/// includes 0), onto the plane z = z_plane.
TransverseRayFan transverse_ray_fan(const SequentialLens& lens, const Beam& beam, double z_plane,
                                    int n_points);

// ---------------------------------------------------------------------------------------------
// Chromatic focal shift

struct ChromaticFocus {
  double wavelength_um = 0;
  double z_image = 0;  ///< the paraxial focus at this wavelength (paraxial().z_image)
  double shift = 0;    ///< z_image − z_image(primary); 0 for the primary itself
};
std::ostream& operator<<(std::ostream& os, const ChromaticFocus& c);
/// The paraxial focus at each wavelength relative to the primary, wavelengths[0]. Throws
/// InvalidInput for an empty list (and as paraxial() does).
std::vector<ChromaticFocus> chromatic_focal_shift(const SequentialLens& lens,
                                                  const std::vector<double>& wavelengths_um);

// ---------------------------------------------------------------------------------------------
// Optical path difference and wavefront error

/// Where the wavefront is measured.
struct WavefrontOptions {
  std::optional<double> z_image;  ///< image plane; default the beam's paraxial image
  bool remove_tilt = false;      ///< also remove the weighted least-squares tilt a Px + b Py
};

struct OpdSample {
  PupilPoint pupil;
  double opd_waves = 0;  ///< OPL(ray) − OPL(chief), in waves, before piston/tilt removal; NaN if lost
  bool arrived = true;
};

/// The wavefront against the reference sphere. The reference sphere is centred on the chief
/// ray's intercept I with the image plane and passes through the chief ray's intercept E with the
/// beam's paraxial exit-pupil plane: radius |E − I| (the paraxial distance from exit pupil to
/// image, for the chief ray). Each ray's optical path runs from the beam's reference wavefront
/// (the plane through the origin normal to a collimated beam, or the object point:
/// LaunchedRay::path) along its real path — n·t per segment, t signed, so virtual segments count
/// negatively — to its intersection with the sphere on E's side. OPD = OPL(ray) − OPL(chief) (so a
/// ray that arrives "late" is positive; this is minus Welford's W, which measures from the
/// reference sphere to the wavefront). RMS and peak-to-valley are weighted, over the rays that
/// arrived, after removing the weighted mean (piston) and, with remove_tilt, the weighted
/// least-squares tilt. Throws InvalidInput for a telecentric exit pupil (no finite reference
/// sphere) and when the chief ray does not arrive.
struct WavefrontFigures {
  std::vector<OpdSample> samples;
  int rays = 0;                  ///< rays that arrived
  double rms_waves = 0;          ///< after piston (and tilt) removal
  double peak_to_valley_waves = 0;
  double piston_waves = 0;       ///< removed: weighted mean OPD
  double tilt_x_waves = 0, tilt_y_waves = 0;  ///< removed (remove_tilt): OPD ≈ … + tx Px + ty Py
  Vec3d reference_centre;        ///< I
  double reference_radius = 0;   ///< |E − I| (mm)
};
std::ostream& operator<<(std::ostream& os, const WavefrontFigures& w);
WavefrontFigures wavefront_error(const SequentialLens& lens, const Beam& beam,
                                 const std::vector<PupilPoint>& pupil,
                                 const WavefrontOptions& options = {});

}  // namespace snell
