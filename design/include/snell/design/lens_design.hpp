#pragma once
// snell/design/lens_design.hpp — bend and aspherise lens surfaces until the rays meet.
//
// optimize_lens(problem, options) varies chosen curvatures, conic constants, even-aspheric
// coefficients and thicknesses of a sequential lens (every other parameter frozen, each variable
// optionally bounded) to minimise the transverse ray error on a fixed image plane — one residual
// pair per ray of a Gaussian-quadrature pupil (Forbes 1988, gaussian_quadrature() in
// sequential.hpp) per field per wavelength, each ray's error from its field's chief ray at the
// primary wavelength scaled by √(quadrature weight × field weight × wavelength weight), so that
// ½|r|² is half the weighted mean square (polychromatic) spot radius — plus any operands (LensOperand: EFL,
// BFL and Seidel S_I targets, centre and edge thickness hinges, paraxial_residual.hpp; the RMS
// wavefront error, wavefront_residual.hpp). Ceres'
// Levenberg–Marquardt solves it, with the Jacobian by automatic differentiation through the
// real-ray trace (TransverseRayResidual, core/real_ray.hpp) and the paraxial trace: exact
// derivatives, no finite differences.
//
// The API mirrors Ceres' own: LensDesignOptions (validated by IsValid()) says how to solve,
// LensDesignSummary says what happened (termination type, iterations, time, initial and final
// merit, BriefReport()). Non-convergence and a start whose rays miss or totally internally
// reflect are outcomes, reported in the summary, not exceptions. A step that makes a ray miss or
// TIR is rejected by Ceres (the cost function returns false) and the trust region shrinks.
// Bounds are Ceres' (projected steps) plus an active set: variables that settle on a bound with
// the gradient pushing outwards are held there and the others solved again, because projection
// alone stalls when a bound cuts correlated variables (docs/DESIGN.md).
//
//   snell::LensDesignProblem problem;
//   problem.lens = lens;                                  // conics or even aspheres
//   problem.variables = {{1, snell::LensParameter::curvature}, {1, snell::LensParameter::conic}};
//   problem.merit = {.epd = 20, .z_image = 100};
//   const snell::LensDesign design = snell::optimize_lens(problem);
//   if (design.summary.IsSolutionUsable()) use(design.lens);
//   std::cout << design.summary.BriefReport() << '\n';
//
// Bad input throws snell::InvalidInput naming the field: a variable on a surface that does not
// exist, an aspheric order that is not 4, 6, …, 16, the thickness of the last surface, twice the
// same variable, bounds that are NaN or not an interval (lower ≥ upper), a start outside its
// bounds, a surface with more than 7 aspheric coefficients, an operand with a non-finite target or
// a non-positive weight, an EFL target of 0, a wavefront target that is not 0, a hinge on a surface with no gap after it or an edge
// hinge without a positive height, merit.weight = 0 with no operands, a merit field or wavelength
// weight that is negative or not finite (merit.fields[i].weight, merit.wavelengths[i].weight), a
// wavelength that is not positive and finite, a field Beam cannot launch (merit.fields[i]: an
// angle not in (−90°, 90°), an object height with the object at infinity), no field in
// merit.fields, every field × wavelength weight 0, a stop that is not a surface, options for
// which IsValid() is false.
#include <snell/core/beam.hpp>
#include <snell/core/sequential.hpp>
#include <snell/design/paraxial_residual.hpp>
#include <snell/design/transverse_ray_residual.hpp>
#include <snell/design/wavefront_residual.hpp>

#include <functional>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

namespace snell {

/// One design variable: a parameter of one surface, optionally bounded (everything not listed is
/// frozen). A thickness is the gap after `surface` to the next vertex, so the last surface's is
/// not a variable (the merit's image plane is z_image, fixed). An aspheric coefficient is A_order
/// of r^order, order = 4, 6, …, 16; a surface with fewer coefficients is padded with zeros.
///   {2, LensParameter::thickness, 1, 10}       // gap after surface 2, in [1, 10] mm
///   {.surface = 3, .parameter = LensParameter::aspheric, .order = 6}  // A6 of surface 3
struct LensVariable {
  int surface = 1;  ///< 1-based surface number
  LensParameter parameter = LensParameter::curvature;
  double lower = -std::numeric_limits<double>::infinity();  ///< bounds; ±inf = unbounded
  double upper = std::numeric_limits<double>::infinity();
  int order = 0;  ///< aspheric only: the power of r, 4, 6, …, 16
};
std::ostream& operator<<(std::ostream& os, LensParameter p);
std::ostream& operator<<(std::ostream& os, const LensVariable& v);

/// One field of the merit and its weight (≥ 0): a field angle, or an object height when the
/// lens's object_distance is finite (core/beam.hpp's Field).
struct MeritField {
  Field field;
  double weight = 1;
};

/// One wavelength of the merit and its weight (≥ 0); the glass indices are Medium::index there.
struct MeritWavelength {
  double wavelength_um = 0.5875618;
  double weight = 1;
};

/// The transverse-ray merit. Each field's rays at each wavelength are launched as core's Beam
/// launches them (beam.hpp): from the lens's object (at infinity: a collimated beam; at
/// object_distance: a point of the object plane) through the pupil points (Px, Py) of the paraxial
/// entrance pupil of surface `stop_surface` (diameter epd), or, with `aim`, of the real stop. The
/// launch points and directions are computed ONCE, in double, on the start lens, and stay fixed
/// while the variables move (an entrance pupil that moves with the variables is not followed).
/// Every ray lands on the fixed plane z = z_image and is measured from its own field's chief ray
/// (pupil centre) at the primary wavelength `wavelength_um`, the reference of a polychromatic spot
/// about the chief ray, scaled by √(quadrature weight × field weight × wavelength weight): the
/// ray part of the cost is weight² × ½ Σ_fields Σ_wavelengths w_f w_λ × (mean square spot radius
/// about that field's primary chief ray).
///
/// The default is one field (on axis) at one wavelength (wavelength_um), weights 1:
///   merit.fields = {{snell::Field::angle(0)}, {snell::Field::angle(5), 0.5}};
///   merit.wavelengths = {{0.5875618}, {0.4861327}, {0.6562725}};               // d, F, C
struct TransverseMerit {
  /// The primary wavelength: every chief ray (the reference of the spot) and the paraxial operands
  /// are traced at it; the merit's only wavelength when `wavelengths` is empty.
  double wavelength_um = 0.5875618;  ///< d line
  double epd = 0;                    ///< entrance pupil diameter, mm
  double z_image = 0;                ///< the image plane, mm from surface 1's vertex
  int rings = 4;  ///< Gaussian quadrature: exact for r^(2k) up to k = 2 rings − 1
  int arms = 6;
  /// Multiplies every ray residual (the ray part of the cost is weight² × ½ the mean square spot
  /// radius); 0 = no ray merit, no rays traced (a purely paraxial merit: operands only).
  double weight = 1;
  /// At least one; an angle a is the direction (0, sin a, cos a) (y–z plane), as in beam.hpp.
  std::vector<MeritField> fields{{Field::angle(0), 1}};
  std::vector<MeritWavelength> wavelengths;  ///< empty: {wavelength_um, 1}
  int stop_surface = 1;  ///< the aperture stop (1-based); it fixes the entrance pupil
  bool aim = false;      ///< real-ray aiming at the stop (BeamOptions::aim), on the start lens
};

/// A paraxial operand (paraxial_residual.hpp), from the y–nu trace at merit.wavelength_um: the EFL
/// (mm), residual weight · target · (1 − target/EFL) ≈ weight · (EFL − target), smooth through
/// the afocal; the BFL (mm, last vertex to the paraxial focus), residual weight · (BFL − target);
/// or Seidel's S_I (mm) for the marginal ray of height merit.epd / 2 from an object at
/// infinity (stop at surface 1), residual weight · (S_I − target).
///   {LensQuantity::efl, 100, 1e3}   // EFL = 100 mm, as a stiff target
///   {LensQuantity::bfl, 95, 1e3}    // BFL = 95 mm
///   {LensQuantity::seidel_spherical}  // minimise S_I² (target 0)
/// Or a thickness hinge on the gap after `surface` (1-based, not the last): its centre thickness,
/// or its edge thickness t + sag_next(height) − sag(height) at `height` (mm, > 0), kept at least
/// (…_min) or at most (…_max) `target` mm: residual weight · max(0, violation), zero while the
/// limit holds, so a stiff weight makes it a soft constraint that costs nothing when inactive.
///   {LensQuantity::edge_thickness_min, 2, 1e3, 1, 12.5}  // ≥ 2 mm at h = 12.5 after surface 1
/// Or the RMS wavefront error (target 0): one WavefrontResidual per field × wavelength of the
/// merit (the merit's pupil rays, launched once on the start lens as the ray merit's; the image
/// plane merit.z_image; the stop merit.stop_surface), residual weight · √(quadrature weight ×
/// field weight × wavelength weight) · (OPD − piston) in mm, so its cost is weight² × ½ Σ w_f w_λ
/// RMS²_wavefront (mm²). With merit.weight = 0 it is a pure wavefront merit.
///   {LensQuantity::wavefront_rms, 0, 1}
struct LensOperand {
  LensQuantity quantity = LensQuantity::efl;
  double target = 0;
  double weight = 1;
  int surface = 0;    ///< thickness hinges only: the gap after this surface (1-based)
  double height = 0;  ///< edge thickness only: where, mm from the axis
};
std::ostream& operator<<(std::ostream& os, LensQuantity q);

struct LensDesignProblem {
  SequentialLens lens;                   ///< the start: conics or even aspheres
  std::vector<LensVariable> variables;   ///< everything else is frozen
  TransverseMerit merit;
  std::vector<LensOperand> operands;     ///< added to the ray merit (or alone, merit.weight = 0)
};

/// One iteration of the solve, as Ceres' IterationSummary reports it (the fields a progress line
/// needs), passed to LensDesignOptions::iteration_callback after each Levenberg–Marquardt step.
struct LensDesignIteration {
  int iteration = 0;            ///< 1, 2, … over every active-set round (LensDesignSummary's count)
  int active_set_round = 1;     ///< the Ceres solve this step belongs to
  double cost = 0;              ///< ½|r|² at the current point (after the step if it was taken)
  /// ½|r|² at the point the step tried (Ceres' IterationSummary::cost), taken or not; the largest
  /// double when it could not be evaluated (a ray missed, TIR)
  double trial_cost = 0;
  double cost_change = 0;       ///< the decrease of the cost the step made (Ceres' cost_change)
  double step_norm = 0;         ///< |Δx| of the step tried (in the variables' units)
  bool step_is_successful = false;
  double trust_region_radius = 0;
  double elapsed_seconds = 0;   ///< since optimize_lens started solving (every round)
};

struct LensDesignOptions {
  /// Ceres' stopping rules (ceres::Solver::Options), tighter than Ceres' defaults (1e-6, 1e-10,
  /// 1e-8), which would stop ~1e-5 away from a zero-residual optimum. A zero-residual problem
  /// (the oracles) ends on parameter_tolerance: its cost keeps falling by O(1) factors down to the
  /// rounding floor. A problem with a non-zero optimum (an active bound, a real lens) ends on
  /// function_tolerance, once the cost stops falling by more than its own rounding (~1e-16
  /// relative); 1e-14 is two orders above that, so it is reached, and far below any real progress.
  int max_num_iterations = 50;
  double function_tolerance = 1e-14;
  double gradient_tolerance = 1e-30;
  double parameter_tolerance = 1e-15;

  /// Called after every iteration (Ceres' IterationCallback, without its iteration 0, the
  /// start's evaluation), so it is called LensDesignSummary::iterations times. Return false to
  /// stop: the solve ends at once with termination user_stopped and the lens at the current point
  /// (the best so far: Levenberg–Marquardt only takes steps that lower the cost). Empty: none.
  /// It runs on the solving thread; it may print, and it may read a flag a signal handler sets.
  std::function<bool(const LensDesignIteration&)> iteration_callback;

  /// true if every field is usable; otherwise false, with *error (if given) naming the field.
  bool IsValid(std::string* error = nullptr) const;
};
std::ostream& operator<<(std::ostream& os, const LensDesignOptions& o);

enum class LensDesignTermination {
  convergence,     ///< a stopping tolerance was met
  no_convergence,  ///< max_num_iterations reached first
  failure,         ///< the solver could not proceed (e.g. the start's rays miss or TIR)
  user_stopped,    ///< LensDesignOptions::iteration_callback returned false
};
std::ostream& operator<<(std::ostream& os, LensDesignTermination t);

struct LensDesignSummary {
  LensDesignTermination termination = LensDesignTermination::failure;
  std::string message;        ///< why the solver stopped, in words
  int iterations = 0;         ///< Ceres' iterations (successful and unsuccessful steps, not
                              ///< its iteration 0, the start's evaluation), over every round
  int rays = 0;               ///< residual pairs: pupil rays × fields × wavelengths of non-zero
                              ///< weight (0 when merit.weight = 0)
  int active_set_rounds = 0;  ///< Ceres solves (more than 1 when a bound became active)
  double initial_cost = 0;    ///< ½|r|² at the start, rays and operands (0 when the start
                              ///< cannot be traced)
  double final_cost = 0;      ///< ½|r|² at the answer
  double initial_rms = 0;     ///< weighted RMS spot radius about the chief rays, mm, over every
                              ///< field and wavelength: √(2 ray cost / Σ w_f w_λ) / merit.weight
                              ///< (0 when merit.weight = 0)
  double final_rms = 0;
  double total_time_in_seconds = 0;

  /// Only convergence: a user_stopped lens is the best point so far, usable as a start, not an
  /// answer.
  bool IsSolutionUsable() const { return termination == LensDesignTermination::convergence; }
  /// One line: "lens design: CONVERGENCE after 9 iterations, RMS spot 1.2e-01 -> 3.4e-15 mm ...".
  std::string BriefReport() const;
};
std::ostream& operator<<(std::ostream& os, const LensDesignSummary& s);

struct LensDesign {
  SequentialLens lens;  ///< the optimised lens (the start when the start cannot be traced)
  LensDesignSummary summary;
};

/// The ray residuals of problem's merit as optimize_lens builds them, field by field (in the
/// order of merit.fields), wavelength by wavelength, pupil point by pupil point
/// (gaussian_quadrature(rings, arms) order); their parameter block is the variables' values, in
/// order. For checks and for a Ceres problem of one's own. Throws as optimize_lens for bad input;
/// empty when merit.weight = 0, or when ray aiming cannot find a pupil ray on the start lens.
std::vector<TransverseRayResidual> merit_ray_residuals(const LensDesignProblem& problem);

/// The wavefront residuals an operand {LensQuantity::wavefront_rms, 0, 1} adds to problem's merit,
/// one WavefrontResidual per field × wavelength of non-zero weight (field by field, wavelength by
/// wavelength, as merit_ray_residuals), whatever problem.operands and merit.weight hold. Throws as
/// optimize_lens for bad input; empty when ray aiming cannot find a pupil ray on the start lens.
std::vector<WavefrontResidual> merit_wavefront_residuals(const LensDesignProblem& problem);

/// See the header comment.
LensDesign optimize_lens(const LensDesignProblem& problem, const LensDesignOptions& options = {});

}  // namespace snell
