#pragma once
// snell/core/sequential.hpp — a rotationally symmetric lens as a sequence of surfaces, traced
// paraxially (y–nu) and with real rays (closed-form conic intersection, certified refraction).
//
// Conventions (those of ../shared/data/lenses/'s neutral form): light travels along +z; surface 1's
// vertex is at z = 0; a surface's curvature c = 1/R is positive when its centre of curvature lies at
// larger z; its sag is z(r) = c r² / (1 + sqrt(1 - (1 + k) c² r²)) with conic constant k;
// thickness is the axial distance to the next vertex (for the last surface, to the nominal image
// plane). Units: millimetres; wavelengths in micrometres.
//
// Mirrors (SequentialSurface::mirror) follow Zemax's convention: after a mirror the light travels
// towards −z, and every thickness after it is negative (the next vertex lies at smaller z) until a
// second mirror turns the light back to +z. Curvatures keep their global meaning (c > 0: centre at
// larger z), so a concave mirror facing light that arrives along +z has c < 0. The reflected light
// returns into the medium it came in: a mirror's medium_after must have the index of the medium
// before it (the traces throw snell::InvalidInput otherwise; the readers set it so). The paraxial
// trace then uses signed indices, n′ = −n after a mirror (the usual unified treatment: n′u′ = n u −
// y c (n′ − n) and y += t u′ hold unchanged), so a mirror's power is φ = −2 n c and a concave mirror
// (c < 0) in air has EFL = 1/φ = −R/2 > 0; the real traces reflect by snell::reflect and keep the
// physical (positive) indices, so optical paths are Σ n·t with n > 0.
//
// Even aspheres add Σ A_{2j} r^{2j} (j = 2..8: r⁴ … r¹⁶) to the conic sag; their real-ray
// intersection is Newton's method from the conic's closed-form root, stopped by a certified test
// (intersect_surface below, docs/LENSES.md). The paraxial trace gives EFL, BFL, FFL, focal and
// principal planes, the Petzval sum and, given the stop, the pupils and the paraxial image of the
// object. Pupils are sampled hexapolar, on a square grid, or by Gaussian quadrature (Forbes 1988),
// with weights. How the rays of a field enter the lens (collimated or from an object point, with
// or without ray aiming) is beam.hpp's; the analyses (spot, focus, fans, OPD) are lens_analysis.hpp's.
#include <snell/core/medium.hpp>
#include <snell/core/vec3.hpp>

#include <iosfwd>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <vector>

namespace snell {

struct SequentialSurface {
  double curvature = 0;      ///< 1/R in 1/mm; 0 is flat
  double conic = 0;          ///< k: 0 sphere, -1 paraboloid
  double thickness = 0;      ///< mm to the next vertex
  Medium medium_after;       ///< fills the gap after the surface
  double semi_diameter = 0;  ///< mm; 0 = unlimited
  /// Even-asphere coefficients A4, A6, …, A16 (mm^(1-2j)) of r⁴, r⁶, …, r¹⁶, added to the conic
  /// sag; empty is the plain conic. At most 7 terms (more throw snell::InvalidInput when traced).
  std::vector<double> aspheric;
  /// A reflecting surface (Zemax's `GLAS MIRROR`): rays reflect (snell::reflect) instead of
  /// refracting, and travel back along −z if they came along +z (and the other way). Its
  /// medium_after is the medium the light came in (its index must equal the one before the
  /// surface at every wavelength traced); the thicknesses after it are negative (header comment).
  bool mirror = false;
};

/// The sag z(r) of a surface relative to its vertex (conic plus aspheric terms); NaN where the
/// conic's square root is undefined ((1 + k) c² r² > 1).
double sag(const SequentialSurface& s, double r);

/// Where the line p + t·d (p relative to the surface's vertex, d need not be unit) meets the
/// surface. A conic is solved in closed form (iterations = 0). With aspheric terms, Newton's method
/// on f(t) = z(t) − sag(ρ(t)), ρ = x² + y², starts from the conic's root (or the vertex plane's
/// when the conic is missed), with f' = d_z − sag'(ρ)·2(x d_x + y d_y) analytic. It stops when
/// |f(t)| ≤ e_f(t), the rounding bound of the computed f:
///   e_f = γ32 · (|p_z| + |t d_z| + |s_c| + ρ|s_c'| + Σ_j (j + 1)|A_2j| ρ^j),  γn = n u / (1 − n u),
/// (s_c the conic sag: every term of f and the sensitivity of each to the rounding of ρ), i.e. when
/// f's sign is no longer certain, so the root lies within about e_f/|f'| of t; or when the step is
/// below 2u|t| (t stopped moving). It fails (nullopt) after 50 iterations, when (1 + k) c² ρ ≥ 1
/// at an iterate (the sag's square root undefined, or its slope infinite), or when f' = 0.
struct SurfaceIntersection {
  double t = 0;
  Vec3d point;       ///< relative to the vertex
  Vec3d normal;      ///< not unit, either orientation: ∝ ∇(z − sag)
  int iterations = 0;  ///< Newton steps taken (0 for a conic)
};
std::optional<SurfaceIntersection> intersect_surface(const SequentialSurface& s, const Vec3d& p,
                                                     const Vec3d& d);
/// The same, on the surface's shape alone (curvature, conic constant, A4 … A16): what the
/// SequentialSurface overload calls, and the Jet trace's intersect_aspheric (real_ray.hpp), which
/// thus needs no SequentialSurface (no allocation) per ray per surface. More than 7 aspheric
/// coefficients throw snell::InvalidInput, as for the overload.
std::optional<SurfaceIntersection> intersect_surface(double curvature, double conic,
                                                     std::span<const double> aspheric,
                                                     const Vec3d& p, const Vec3d& d);
std::ostream& operator<<(std::ostream& os, const SurfaceIntersection& h);

struct SequentialLens {
  Medium object_medium;  ///< the medium before surface 1 (vacuum, n = 1, by default)
  std::vector<SequentialSurface> surfaces;
  /// From the object plane to surface 1's vertex (mm; the object plane is z = −object_distance,
  /// negative for a virtual object behind surface 1); infinity for an object at infinity.
  double object_distance = std::numeric_limits<double>::infinity();
};

/// Paraxial figures at one wavelength, by a y–nu trace of a ray parallel to the axis (y = 1,
/// nu = 0) and one through surface 1's vertex (y = 0, nu = 1): together the system's matrix
/// [y', n'u'] = [[A, B], [C, D]] [y, nu] from surface 1 to the last surface, power φ = −C. n and
/// n' are the object and final media's indices. All z are from surface 1's vertex.
struct ParaxialFigures {
  double efl = 0;      ///< effective focal length 1/φ (the rear focal length in air)
  double bfl = 0;      ///< last surface vertex to the paraxial focus (n' A / φ)
  double z_image = 0;  ///< z of the paraxial (rear) focus
  double ffl = 0;      ///< front focal distance: front focus to surface 1's vertex (n D / φ),
                       ///< positive when the front focus lies before it
  double z_front_focus = 0;      ///< = −ffl
  double z_front_principal = 0;  ///< front principal plane: z_front_focus + n/φ
  double z_rear_principal = 0;   ///< rear principal plane: z_image − n'/φ
  double petzval_sum = 0;        ///< Σ φ_i / (n_i n_i'), φ_i = c_i (n_i' − n_i), in 1/mm
};
/// With mirrors the indices are signed (n′ = −n after a mirror, see the header comment): n′ is then
/// −1 for a lens in air with one mirror, bfl is signed along z (negative when the focus lies
/// before the last vertex, at smaller z), and a single concave mirror has efl = −R/2 > 0, ffl =
/// efl, both principal planes on its vertex, and Petzval sum φ/(n n′) = −φ/n².
/// Throws snell::InvalidInput for an empty lens or an afocal one (no finite focus), and for a mirror
/// whose medium_after differs in index from the medium before it.
ParaxialFigures paraxial(const SequentialLens& lens, double wavelength_um);
std::ostream& operator<<(std::ostream& os, const ParaxialFigures& f);

/// The pupils: the stop (on the vertex plane of surface `stop_surface`, 1-based) imaged into
/// object space through the surfaces before it (entrance pupil) and into image space through the
/// surfaces from it on (exit pupil), found by tracing the paraxial chief ray (through the stop's
/// centre) and marginal ray (axial object at infinity, height epd/2 in object space). A pupil at
/// infinity (telecentric) has z = ±inf and diameter inf.
struct PupilFigures {
  double z_entrance = 0, entrance_diameter = 0;  ///< the entrance diameter is the given EPD
  double z_exit = 0, exit_diameter = 0;
  double stop_semi_diameter = 0;  ///< the marginal ray's height at the stop
};
/// The object plane and its paraxial image: with the ray (y, nu) = (d, n) at surface 1 from the
/// axial object point at distance d (u = 1), [y', n'u'] = [A d + B n, C d + D n] at the last
/// surface, so the image lies l' = −n' y' / (n'u') behind it, magnified m = n u / (n' u').
/// An object at infinity images to the rear focus with m = 0.
struct ConjugateFigures {
  double z_object = 0;       ///< −object_distance (−inf at infinity)
  double z_image = 0;        ///< the paraxial image (±inf when the object is in the front focal plane)
  double magnification = 0;  ///< lateral, image height / object height
};
struct ParaxialSystem {
  ParaxialFigures figures;  ///< afocal: efl, bfl, z_image and ffl infinite, principal planes NaN
  PupilFigures pupils;
  ConjugateFigures conjugates;
  bool afocal = false;  ///< no finite focus (a flat plate, a telescope): paraxial() would throw
};
/// Throws snell::InvalidInput for an empty lens, a stop that is not a surface number, an
/// EPD that is not positive and finite, or an object distance that is NaN. The marginal ray runs
/// from the axial object point (or at infinity, parallel to the axis) through the entrance
/// pupil's rim; the stop's paraxial semi-diameter is the same for either.
ParaxialSystem paraxial_system(const SequentialLens& lens, double wavelength_um, int stop_surface,
                               double epd);
std::ostream& operator<<(std::ostream& os, const PupilFigures& p);

/// Where a real ray ends, or why it does not.
enum class RayFate { arrived, missed_surface, vignetted, total_internal_reflection };

struct RealRay {
  RayFate fate = RayFate::arrived;
  int surface = 0;  ///< 1-based surface where it stopped (fate != arrived)
  Vec3d point;      ///< on the plane z = z_plane when arrived
  Vec3d direction;  ///< unit, after the last surface
  Vec3d last_surface_point;  ///< where it met the last surface (absolute z), when arrived
  double optical_path = 0;   ///< Σ n·t from the origin to the last surface (t signed), when arrived
};

/// +1 when light leaves the last surface along +z, −1 after an odd number of mirrors.
int final_direction_sign(const SequentialLens& lens);

namespace detail {
/// Throws snell::InvalidInput naming the surface (1-based) unless n_after == n_before: a mirror's
/// medium_after must be the medium the light came in. Shared by every trace.
void check_mirror_medium(int surface, double n_before, double n_after);
}  // namespace detail

/// Traces origin + t·direction through every surface (intersect_surface: closed form for conics,
/// certified Newton for aspheres; the certified refraction kernel; snell::reflect at a mirror), then
/// to the plane z = z_plane. Segments are lines, not rays: a surface may be met at t < 0 (a virtual
/// segment, as when the beam starts on an entrance pupil behind surface 1). Of a conic's two roots
/// the one on the sheet through the vertex is taken whichever way the ray travels, so rays going
/// towards −z after a mirror meet the next surface as rays along +z do. Throws InvalidInput for a
/// mirror whose medium_after differs in index from the medium before it.
RealRay trace_real_ray(const SequentialLens& lens, double wavelength_um, const Vec3d& origin,
                       const Vec3d& direction, double z_plane);

/// trace_real_ray for many rays at once, bit for bit the same results (out[i] for origins[i],
/// directions[i]), several times faster: the rays go surface by surface in blocks, and each
/// block is refracted by the batch kernel (refraction.hpp), which vectorises across rays. The
/// indices are evaluated once per surface. origins and directions must have the same size
/// (InvalidInput otherwise); out is resized to it. Single-threaded: parallelise over blocks of
/// rays outside (the result does not depend on how the rays are split).
void trace_real_rays(const SequentialLens& lens, double wavelength_um, std::span<const Vec3d> origins,
                     std::span<const Vec3d> directions, double z_plane, std::vector<RealRay>& out);

/// Hexapolar pupil sampling: the centre, then rings k = 1..rings of radius k/rings with 6k points
/// at azimuth 2πj/(6k) from the x axis: 1 + 3 rings (rings + 1) points of the unit disc.
std::vector<std::pair<double, double>> hexapolar(int rings);

/// A pupil sample (Px, Py) in the unit disc with a quadrature weight; spot() averages with the
/// weights (their scale does not matter). Hexapolar and square-grid points have weight 1.
struct PupilPoint {
  double x = 0, y = 0;
  double weight = 1;
};
std::ostream& operator<<(std::ostream& os, const PupilPoint& p);
/// The hexapolar points with weight 1.
std::vector<PupilPoint> with_unit_weights(const std::vector<std::pair<double, double>>& points);

/// The centres ((2i + 1 − n)/n, (2j + 1 − n)/n), i, j = 0..n−1, of an n×n grid of cells on
/// [−1, 1]² that lie in the closed unit disc, weight 1 (each stands for an equal cell): about
/// π n²/4 points; odd n includes the centre. Throws InvalidInput for n < 1.
std::vector<PupilPoint> square_grid(int n);

/// Gaussian quadrature of the unit disc (G. W. Forbes, "Optical system assessment for design:
/// numerical ray tracing in the Gaussian pupil", JOSA A 5, 1943 (1988)): ring radii r_i = √ρ_i,
/// ρ_i the Gauss–Legendre nodes of [0, 1] in ρ = r², and `arms` equally spaced azimuths
/// 2πj/arms from the x axis; weight w_i / arms (w_i the Gauss–Legendre weights of [0, 1], so the
/// weights sum to 1 and Σ w f is the mean of f over the disc). Exact for r^(2k) with k ≤ 2 rings − 1
/// and, times cos(mθ) or sin(mθ), for 0 < |m| < arms. Throws InvalidInput for rings < 1 or arms < 1.
std::vector<PupilPoint> gaussian_quadrature(int rings, int arms);

}  // namespace snell
