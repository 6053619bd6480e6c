// optimize_lens(): curvatures, conic constants, aspheric coefficients and thicknesses by
// Levenberg–Marquardt (Ceres), one residual
// pair per pupil ray, Jacobians by automatic differentiation through trace_conic_ray<ceres::Jet>.
#include <snell/core/error.hpp>
#include <snell/core/real_ray.hpp>
#include <snell/design/lens_design.hpp>
#include <snell/design/transverse_ray_residual.hpp>
#include <snell/design/wavefront_residual.hpp>

#include <ceres/ceres.h>

#include "support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>

namespace snell {
namespace {

using detail::fail;
using detail::number;

LensDesignTermination from_ceres(ceres::TerminationType t) {
  switch (t) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      return LensDesignTermination::convergence;
    case ceres::NO_CONVERGENCE:
      return LensDesignTermination::no_convergence;
    case ceres::FAILURE:
    case ceres::USER_FAILURE:
      break;
  }
  return LensDesignTermination::failure;
}

// Stride of the dynamic Jets: derivatives are computed 4 variables per pass.
constexpr int kJetStride = 4;

std::string to_string_of(const LensVariable& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// 0-based index into the aspheric coefficients of A_order (order 4, 6, …, 16).
std::size_t aspheric_term(int order) { return static_cast<std::size_t>(order / 2 - 2); }

double& slot(SequentialSurface& s, const LensVariable& v) {
  switch (v.parameter) {
    case LensParameter::curvature: return s.curvature;
    case LensParameter::conic: return s.conic;
    case LensParameter::thickness: return s.thickness;
    case LensParameter::aspheric: break;
  }
  const std::size_t term = aspheric_term(v.order);
  if (s.aspheric.size() <= term) s.aspheric.resize(term + 1, 0.0);
  return s.aspheric[term];
}

// The variable's value in the start lens (an aspheric coefficient past the end is 0).
double start_value(const SequentialSurface& s, const LensVariable& v) {
  if (v.parameter == LensParameter::aspheric) {
    const std::size_t term = aspheric_term(v.order);
    return term < s.aspheric.size() ? s.aspheric[term] : 0.0;
  }
  SequentialSurface copy = s;
  return slot(copy, v);
}

bool same_variable(const LensVariable& a, const LensVariable& b) {
  return a.surface == b.surface && a.parameter == b.parameter &&
         (a.parameter != LensParameter::aspheric || a.order == b.order);
}

bool has_wavefront(const LensDesignProblem& problem) {
  return std::any_of(problem.operands.begin(), problem.operands.end(),
                     [](const LensOperand& o) { return o.quantity == LensQuantity::wavefront_rms; });
}

void validate(const LensDesignProblem& problem) {
  const auto bad = [](const std::string& what) { throw InvalidInput("optimize_lens: " + what); };
  const SequentialLens& lens = problem.lens;
  if (lens.surfaces.empty()) bad("the lens has no surfaces");
  const int surfaces = static_cast<int>(lens.surfaces.size());
  for (int i = 0; i < surfaces; ++i)
    if (lens.surfaces[i].aspheric.size() > 7)
      bad("lens.surfaces[" + std::to_string(i) + "] (surface " + std::to_string(i + 1) + ") has " +
          std::to_string(lens.surfaces[i].aspheric.size()) +
          " aspheric coefficients, at most 7 (A4 … A16)");
  if (problem.variables.empty()) bad("no variables");
  for (std::size_t i = 0; i < problem.variables.size(); ++i) {
    const LensVariable& v = problem.variables[i];
    const std::string name = "variables[" + std::to_string(i) + "]";
    if (v.surface < 1 || v.surface > surfaces)
      bad(name + ".surface = " + std::to_string(v.surface) + " is not a surface of the lens (1.." +
          std::to_string(surfaces) + ")");
    if (v.parameter == LensParameter::aspheric && (v.order < 4 || v.order > 16 || v.order % 2 != 0))
      bad(name + ".order = " + std::to_string(v.order) + " on surface " +
          std::to_string(v.surface) + " is not an even-asphere power (4, 6, …, 16)");
    if (v.parameter == LensParameter::thickness && v.surface == surfaces)
      bad(name + ": the thickness of the last surface (" + std::to_string(v.surface) +
          ") is not a variable: the image plane is merit.z_image, fixed");
    for (std::size_t j = 0; j < i; ++j)
      if (same_variable(problem.variables[j], v))
        bad(name + " repeats variables[" + std::to_string(j) + "]");
    if (std::isnan(v.lower) || std::isnan(v.upper) || !(v.lower < v.upper))
      bad(name + " (" + to_string_of(v) + "): bounds [" + number(v.lower) + ", " +
          number(v.upper) + "] are not an interval");
    const double start = start_value(lens.surfaces[v.surface - 1], v);
    if (!(start >= v.lower && start <= v.upper))
      bad(name + " (" + to_string_of(v) + "): the start " + number(start) +
          " is outside its bounds [" + number(v.lower) + ", " + number(v.upper) + "]");
  }
  const TransverseMerit& m = problem.merit;
  if (!(m.epd > 0) || !std::isfinite(m.epd)) bad("merit.epd = " + number(m.epd) + " is not positive");
  if (!std::isfinite(m.z_image)) bad("merit.z_image = " + number(m.z_image) + " is not finite");
  if (!(m.weight >= 0) || !std::isfinite(m.weight))
    bad("merit.weight = " + number(m.weight) + " is not a non-negative finite number");
  for (std::size_t i = 0; i < problem.operands.size(); ++i) {
    const LensOperand& o = problem.operands[i];
    const std::string name = "operands[" + std::to_string(i) + "]";
    if (!std::isfinite(o.target)) bad(name + ".target = " + number(o.target) + " is not finite");
    if (o.quantity == LensQuantity::efl && o.target == 0)
      bad(name + ": an EFL target of 0 (infinite power)");
    const bool hinge = is_thickness_hinge(o.quantity);
    if (o.quantity == LensQuantity::wavefront_rms && o.target != 0)
      bad(name + ".target = " + number(o.target) + ": the wavefront operand's residuals are the "
          "rays' OPDs, whose RMS it minimises; its target is 0");
    const bool edge = o.quantity == LensQuantity::edge_thickness_min ||
                      o.quantity == LensQuantity::edge_thickness_max;
    if (hinge && (o.surface < 1 || o.surface >= surfaces))
      bad(name + ".surface = " + std::to_string(o.surface) + " has no gap after it to the next "
          "surface (1.." + std::to_string(surfaces - 1) + ")");
    if (edge && (!(o.height > 0) || !std::isfinite(o.height)))
      bad(name + ".height = " + number(o.height) + " on surface " + std::to_string(o.surface) +
          " is not positive and finite");
    if (!(o.weight > 0) || !std::isfinite(o.weight))
      bad(name + ".weight = " + number(o.weight) + " is not positive and finite");
  }
  if (m.weight == 0 && problem.operands.empty())
    bad("nothing to minimise: merit.weight = 0 and no operands");
  if (m.rings < 1 || m.arms < 1)
    bad("merit.rings = " + std::to_string(m.rings) + ", merit.arms = " + std::to_string(m.arms) +
        ": both must be at least 1");
  if (!(m.wavelength_um > 0) || !std::isfinite(m.wavelength_um))
    bad("merit.wavelength_um = " + number(m.wavelength_um) + " is not positive and finite");
  if (m.stop_surface < 1 || m.stop_surface > surfaces)
    bad("merit.stop_surface = " + std::to_string(m.stop_surface) + " is not a surface of the lens (1.." +
        std::to_string(surfaces) + ")");
  if (m.fields.empty()) bad("merit.fields is empty: give at least one field (the default is on axis)");
  double field_total = 0, wavelength_total = m.wavelengths.empty() ? 1 : 0;
  for (std::size_t i = 0; i < m.fields.size(); ++i) {
    const MeritField& f = m.fields[i];
    const std::string name = "merit.fields[" + std::to_string(i) + "]";
    if (!(f.weight >= 0) || !std::isfinite(f.weight))
      bad(name + ".weight = " + number(f.weight) + " is not a finite number ≥ 0");
    if (!std::isfinite(f.field.value)) bad(name + ".field.value = " + number(f.field.value) + " is not finite");
    if (f.field.kind == Field::Kind::angle && !(std::fabs(f.field.value) < 90))
      bad(name + ": field angle " + number(f.field.value) + "° is not in (-90, 90)");
    if (f.field.kind == Field::Kind::object_height && std::isinf(lens.object_distance))
      bad(name + ": an object height " + number(f.field.value) +
          " mm, but the object is at infinity (lens.object_distance): use a field angle");
    field_total += f.weight;
  }
  for (std::size_t i = 0; i < m.wavelengths.size(); ++i) {
    const MeritWavelength& w = m.wavelengths[i];
    const std::string name = "merit.wavelengths[" + std::to_string(i) + "]";
    if (!(w.wavelength_um > 0) || !std::isfinite(w.wavelength_um))
      bad(name + ".wavelength_um = " + number(w.wavelength_um) + " is not positive and finite");
    if (!(w.weight >= 0) || !std::isfinite(w.weight))
      bad(name + ".weight = " + number(w.weight) + " is not a finite number ≥ 0");
    wavelength_total += w.weight;
  }
  const bool rays = m.weight > 0 || has_wavefront(problem);
  if (rays && field_total == 0)
    bad("no fields: every merit.fields[i].weight is 0 (merit.weight = 0 turns the rays off)");
  if (rays && wavelength_total == 0)
    bad("no wavelengths: every merit.wavelengths[i].weight is 0 (merit.weight = 0 turns the rays "
        "off)");
}

// The start lens with the aspheric coefficients that are variables padded into existence, the
// variables' slots and their start values.
struct Start {
  SequentialLens lens;
  std::vector<LensVariableSlot> slots;
  std::vector<double> x;
};
Start start_of(const LensDesignProblem& problem) {
  Start st;
  st.lens = problem.lens;
  for (const LensVariable& v : problem.variables) {
    double& value = slot(st.lens.surfaces[v.surface - 1], v);
    st.slots.push_back({static_cast<std::size_t>(v.surface - 1), v.parameter,
                        v.parameter == LensParameter::aspheric ? aspheric_term(v.order) : 0});
    st.x.push_back(value);
  }
  return st;
}

// One field at one wavelength of the merit: its pupil rays (launched on the start lens), their
// weights (quadrature × field × wavelength; the ray merit scales them by merit.weight², the
// wavefront operand by its weight²), and the field's chief ray at the primary wavelength, through
// `chief_surfaces` (empty: the same surfaces, the primary itself); for the wavefront, the paths of
// the rays from the beam's reference wavefront and the beam's own chief ray (at its wavelength).
struct BeamGroup {
  std::vector<ConicSurface<double>> surfaces;
  double n_object = 1;
  std::vector<ConicSurface<double>> chief_surfaces;
  double n_chief = 1;
  TransverseRayResidual::Ray chief;
  std::vector<TransverseRayResidual::Ray> rays;
  std::vector<double> weights;
  std::vector<double> paths;
  WavefrontResidual::Ray own_chief;

  WavefrontResidual wavefront(const std::vector<LensVariableSlot>& slots, int stop_surface,
                              double z_image, double scale) const {
    std::vector<WavefrontResidual::Ray> launched;
    std::vector<double> w;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      launched.push_back({rays[i].origin, rays[i].direction, paths[i]});
      w.push_back(weights[i] * scale);
    }
    return WavefrontResidual(surfaces, n_object, slots, static_cast<std::size_t>(stop_surface - 1),
                             own_chief, std::move(launched), std::move(w), z_image);
  }
};

// The merit's beams on the start lens (see merit_ray_residuals); false when ray aiming cannot
// find a pupil ray. *total_weight = Σ field weight × wavelength weight.
bool merit_beams(const LensDesignProblem& problem, const Start& st, std::vector<BeamGroup>& out,
                 double* total_weight) {
  const TransverseMerit& m = problem.merit;
  out.clear();
  const std::vector<MeritField>& fields = m.fields;
  const std::vector<MeritWavelength> wavelengths =
      m.wavelengths.empty() ? std::vector<MeritWavelength>{{m.wavelength_um, 1}} : m.wavelengths;
  double total = 0;
  for (const MeritField& f : fields)
    for (const MeritWavelength& w : wavelengths) total += f.weight * w.weight;
  if (total_weight) *total_weight = total;
  if (m.weight == 0 && !has_wavefront(problem)) return true;
  const std::vector<PupilPoint> pupil = gaussian_quadrature(m.rings, m.arms);
  const BeamOptions beam_options{.stop_surface = m.stop_surface, .aim = m.aim};
  const std::vector<ConicSurface<double>> primary = conic_surfaces(st.lens, m.wavelength_um);
  const double n_primary = st.lens.object_medium.index(m.wavelength_um);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const auto beam = [&](double wavelength) {
      try {
        return Beam(st.lens, wavelength, fields[i].field, m.epd, beam_options);
      } catch (const InvalidInput& e) {
        throw InvalidInput("optimize_lens: merit.fields[" + std::to_string(i) + "] at " +
                           number(wavelength) + " µm: " + e.what());
      }
    };
    const std::optional<LaunchedRay> chief_ray = beam(m.wavelength_um).ray(0, 0);
    if (!chief_ray) return false;
    for (const MeritWavelength& w : wavelengths) {
      const double weight = fields[i].weight * w.weight;
      if (weight == 0) continue;
      const Beam b = beam(w.wavelength_um);
      const std::optional<LaunchedRay> own_chief = b.ray(0, 0);
      if (!own_chief) return false;
      BeamGroup& g = out.emplace_back();
      g.own_chief = {own_chief->origin, own_chief->direction, own_chief->path};
      const bool is_primary = w.wavelength_um == m.wavelength_um;
      g.surfaces = is_primary ? primary : conic_surfaces(st.lens, w.wavelength_um);
      g.n_object = st.lens.object_medium.index(w.wavelength_um);
      if (!is_primary) g.chief_surfaces = primary, g.n_chief = n_primary;
      g.chief = {chief_ray->origin, chief_ray->direction};
      for (const PupilPoint& pp : pupil) {
        const std::optional<LaunchedRay> r = b.ray(pp.x, pp.y);
        if (!r) return false;
        g.rays.push_back({r->origin, r->direction});
        g.weights.push_back(pp.weight * weight);
        g.paths.push_back(r->path);
      }
    }
  }
  return true;
}

// All of one beam's ray residuals in one functor: the variables applied to the surfaces once and
// the chief ray traced once, instead of once per ray. Per ray the same arithmetic, value and
// derivative, as one TransverseRayResidual (merit_ray_residuals); Ceres sums the block's cost in
// another order than over per-ray blocks, so a run's path can differ at the rounding level.
class BeamResidual {
 public:
  BeamResidual(BeamGroup group, std::vector<LensVariableSlot> slots, double z_image, double scale)
      : g_(std::move(group)), slots_(std::move(slots)), z_image_(z_image) {
    for (const double w : g_.weights) sqrt_weights_.push_back(std::sqrt(w * scale));
  }
  int num_residuals() const { return 2 * static_cast<int>(g_.rays.size()); }

  template <class S>
  bool operator()(const S* const* parameters, S* residual) const {
    std::vector<ConicSurface<S>> s, sc;
    if (!apply_variables<S>(g_.surfaces, slots_, parameters[0], s)) return false;
    const bool own_chief = !g_.chief_surfaces.empty();
    if (own_chief && !apply_variables<S>(g_.chief_surfaces, slots_, parameters[0], sc))
      return false;
    Vec3<S> q;
    if (!point(own_chief ? sc : s, own_chief ? g_.n_chief : g_.n_object, g_.chief, q)) return false;
    for (std::size_t i = 0; i < g_.rays.size(); ++i) {
      Vec3<S> p;
      if (!point(s, g_.n_object, g_.rays[i], p)) return false;
      residual[2 * i] = S(sqrt_weights_[i]) * (p.x - q.x);
      residual[2 * i + 1] = S(sqrt_weights_[i]) * (p.y - q.y);
    }
    return true;
  }

 private:
  template <class S>
  bool point(const std::vector<ConicSurface<S>>& through, double index_before,
             const TransverseRayResidual::Ray& r, Vec3<S>& out) const {
    const auto lift = [](const Vec3d& v) { return Vec3<S>(S(v.x), S(v.y), S(v.z)); };
    const ConicRay<S> traced =
        trace_conic_ray<S>(through, index_before, lift(r.origin), lift(r.direction), z_image_);
    if (traced.fate != RayFate::arrived ||
        !(final_direction_sign(through) * value_of(traced.direction.z) > 0))
      return false;
    out = traced.point;
    return std::isfinite(value_of(out.x)) && std::isfinite(value_of(out.y));
  }

  BeamGroup g_;
  std::vector<LensVariableSlot> slots_;
  double z_image_;
  std::vector<double> sqrt_weights_;
};

// Stops a Ceres solve once the same free variables have sat on their bounds for kStreak successful
// steps: projected Levenberg–Marquardt crawls from there (see optimize_lens), and the active-set
// loop does better by holding them. Needs update_state_every_iteration, so that x is current.
class BoundWatch final : public ceres::IterationCallback {
 public:
  BoundWatch(const std::vector<double>& x, const std::vector<LensVariable>& variables,
             const std::vector<bool>& fixed)
      : x_(x), variables_(variables), fixed_(fixed), last_(x.size(), false) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    if (!it.step_is_successful) return ceres::SOLVER_CONTINUE;
    std::vector<bool> now(x_.size(), false);
    bool any = false;
    for (std::size_t i = 0; i < x_.size(); ++i)
      if (!fixed_[i] && (x_[i] == variables_[i].lower || x_[i] == variables_[i].upper))
        now[i] = any = true;
    if (!any) {
      streak_ = 0;
      return ceres::SOLVER_CONTINUE;
    }
    streak_ = now == last_ ? streak_ + 1 : 1;
    last_ = now;
    return streak_ >= kStreak ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  static constexpr int kStreak = 3;
  const std::vector<double>& x_;
  const std::vector<LensVariable>& variables_;
  const std::vector<bool>& fixed_;
  std::vector<bool> last_;
  int streak_ = 0;
};

// LensDesignOptions::iteration_callback in Ceres' shape: skips Ceres' iteration 0 (the start's
// evaluation, not counted in LensDesignSummary::iterations), numbers the iterations over every
// active-set round, and stops the solve (SOLVER_TERMINATE_SUCCESSFULLY, so that Ceres keeps the
// current point) when the user's callback returns false. Needs update_state_every_iteration.
class UserCallback final : public ceres::IterationCallback {
 public:
  UserCallback(const std::function<bool(const LensDesignIteration&)>& f, int iterations_before,
               double seconds_before, int round)
      : f_(f), iterations_before_(iterations_before), seconds_before_(seconds_before), round_(round) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    // Ceres' it.cost is the cost of the point the step tried (DBL_MAX when it could not be
    // evaluated, a ray lost), whether or not the step was taken; the current point's cost is
    // that of iteration 0 (the round's start) and of each successful step since.
    if (it.iteration == 0 || it.step_is_successful) current_cost_ = it.cost;
    if (it.iteration == 0) return ceres::SOLVER_CONTINUE;
    LensDesignIteration out;
    out.iteration = iterations_before_ + it.iteration;
    out.active_set_round = round_;
    out.cost = current_cost_;
    out.trial_cost = it.cost;
    out.cost_change = it.cost_change;
    out.step_norm = it.step_norm;
    out.step_is_successful = it.step_is_successful;
    out.trust_region_radius = it.trust_region_radius;
    out.elapsed_seconds = seconds_before_ + it.cumulative_time_in_seconds;
    if (f_(out)) return ceres::SOLVER_CONTINUE;
    stopped = true;
    return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }
  bool stopped = false;

 private:
  const std::function<bool(const LensDesignIteration&)>& f_;
  int iterations_before_;
  double seconds_before_;
  int round_;
  double current_cost_ = 0;
};

}  // namespace

std::vector<TransverseRayResidual> merit_ray_residuals(const LensDesignProblem& problem) {
  validate(problem);
  const Start st = start_of(problem);
  std::vector<BeamGroup> beams;
  std::vector<TransverseRayResidual> out;
  if (problem.merit.weight == 0 || !merit_beams(problem, st, beams, nullptr)) return out;
  const double ray_weight = problem.merit.weight * problem.merit.weight;
  for (const BeamGroup& g : beams)
    for (std::size_t i = 0; i < g.rays.size(); ++i) {
      if (g.chief_surfaces.empty())
        out.emplace_back(g.surfaces, g.n_object, st.slots, g.rays[i], g.chief,
                         problem.merit.z_image, g.weights[i] * ray_weight);
      else
        out.emplace_back(g.surfaces, g.n_object, g.chief_surfaces, g.n_chief, st.slots, g.rays[i],
                         g.chief, problem.merit.z_image, g.weights[i] * ray_weight);
    }
  return out;
}

std::vector<WavefrontResidual> merit_wavefront_residuals(const LensDesignProblem& problem) {
  validate(problem);
  LensDesignProblem with = problem;
  if (!has_wavefront(with)) with.operands.push_back({LensQuantity::wavefront_rms, 0, 1});
  const Start st = start_of(with);
  std::vector<BeamGroup> beams;
  std::vector<WavefrontResidual> out;
  if (!merit_beams(with, st, beams, nullptr)) return out;
  for (const BeamGroup& g : beams)
    out.push_back(g.wavefront(st.slots, problem.merit.stop_surface, problem.merit.z_image, 1));
  return out;
}

std::ostream& operator<<(std::ostream& os, LensParameter p) {
  switch (p) {
    case LensParameter::curvature: return os << "curvature";
    case LensParameter::conic: return os << "conic";
    case LensParameter::aspheric: return os << "aspheric";
    case LensParameter::thickness: return os << "thickness";
  }
  return os << "LensParameter(" << static_cast<int>(p) << ')';
}

std::ostream& operator<<(std::ostream& os, LensQuantity q) {
  switch (q) {
    case LensQuantity::efl: return os << "efl";
    case LensQuantity::seidel_spherical: return os << "seidel_spherical";
    case LensQuantity::centre_thickness_min: return os << "centre_thickness_min";
    case LensQuantity::centre_thickness_max: return os << "centre_thickness_max";
    case LensQuantity::edge_thickness_min: return os << "edge_thickness_min";
    case LensQuantity::edge_thickness_max: return os << "edge_thickness_max";
    case LensQuantity::bfl: return os << "bfl";
    case LensQuantity::wavefront_rms: return os << "wavefront_rms";
  }
  return os << "LensQuantity(" << static_cast<int>(q) << ')';
}

std::ostream& operator<<(std::ostream& os, const LensVariable& v) {
  os << "LensVariable{surface=" << v.surface << ", " << v.parameter;
  if (v.parameter == LensParameter::aspheric) os << " A" << v.order;
  return os << ", [" << v.lower << ", " << v.upper << "]}";
}

bool LensDesignOptions::IsValid(std::string* error) const {
  if (max_num_iterations < 1)
    return fail(error, "LensDesignOptions::max_num_iterations = " +
                           std::to_string(max_num_iterations) + " is less than 1");
  const struct { const char* name; double value; } tolerances[] = {
      {"function_tolerance", function_tolerance},
      {"gradient_tolerance", gradient_tolerance},
      {"parameter_tolerance", parameter_tolerance}};
  for (const auto& [name, value] : tolerances)
    if (!(value >= 0) || !std::isfinite(value))
      return fail(error, std::string("LensDesignOptions::") + name + " = " + number(value) +
                             " is not a non-negative finite number");
  return true;
}

std::ostream& operator<<(std::ostream& os, const LensDesignOptions& o) {
  return os << "LensDesignOptions{max_num_iterations=" << o.max_num_iterations
            << ", function_tolerance=" << o.function_tolerance
            << ", gradient_tolerance=" << o.gradient_tolerance
            << ", parameter_tolerance=" << o.parameter_tolerance << '}';
}

std::ostream& operator<<(std::ostream& os, LensDesignTermination t) {
  switch (t) {
    case LensDesignTermination::convergence: return os << "CONVERGENCE";
    case LensDesignTermination::no_convergence: return os << "NO_CONVERGENCE";
    case LensDesignTermination::failure: return os << "FAILURE";
    case LensDesignTermination::user_stopped: return os << "USER_STOPPED";
  }
  return os << "LensDesignTermination(" << static_cast<int>(t) << ')';
}

std::string LensDesignSummary::BriefReport() const {
  char figures[160];
  std::snprintf(figures, sizeof figures, "RMS spot %.6e -> %.6e mm over %d rays, %.3f ms",
                initial_rms, final_rms, rays, 1e3 * total_time_in_seconds);
  std::ostringstream os;
  os << "lens design: " << termination << " after " << iterations << " iterations, " << figures
     << " (" << message << ")";
  return os.str();
}

std::ostream& operator<<(std::ostream& os, const LensDesignSummary& s) {
  return os << s.BriefReport();
}

LensDesign optimize_lens(const LensDesignProblem& problem, const LensDesignOptions& options) {
  validate(problem);
  std::string error;
  if (!options.IsValid(&error)) throw InvalidInput("optimize_lens: " + error);

  const TransverseMerit& m = problem.merit;
  Start st = start_of(problem);
  const SequentialLens& start_lens = st.lens;
  const std::vector<LensVariableSlot>& slots = st.slots;
  std::vector<double>& x = st.x;
  const std::vector<ConicSurface<double>> surfaces = conic_surfaces(start_lens, m.wavelength_um);
  const double n_object = problem.lens.object_medium.index(m.wavelength_um);
  const double h = m.epd / 2;
  const std::vector<LensVariable>& variables = problem.variables;

  std::vector<BeamGroup> merit_rays;
  double total_weight = 1;
  const bool launched = merit_beams(problem, st, merit_rays, &total_weight);
  const std::size_t nv = x.size();
  // One Ceres problem over the variables, with the variables in `fixed` held constant (a
  // SubsetManifold) and the others' bounds given to Ceres.
  // The ray cost is weight² × ½ Σ w_f w_λ (mean square spot radius), so the RMS spot over every
  // field and wavelength (weighted as spot() weights its rays) is √(2 cost / (weight² Σ w_f w_λ)).
  const double ray_weight = m.weight * m.weight * total_weight;
  const auto build = [&](ceres::Problem& target, const std::vector<bool>& fixed,
                         bool rays_only = false) {
    if (m.weight > 0)
      for (const BeamGroup& g : merit_rays) {
        using Cost = ceres::DynamicAutoDiffCostFunction<BeamResidual, kJetStride>;
        auto* residual = new BeamResidual(g, slots, m.z_image, m.weight * m.weight);
        const int n = residual->num_residuals();
        auto* cost = new Cost(residual);
        cost->AddParameterBlock(static_cast<int>(nv));
        cost->SetNumResiduals(n);
        target.AddResidualBlock(cost, nullptr, x.data());
      }
    if (!rays_only)
      for (const LensOperand& o : problem.operands) {
        if (o.quantity == LensQuantity::wavefront_rms) {
          using Cost = ceres::DynamicAutoDiffCostFunction<WavefrontResidual, kJetStride>;
          for (const BeamGroup& g : merit_rays) {
            auto* residual = new WavefrontResidual(
                g.wavefront(slots, m.stop_surface, m.z_image, o.weight * o.weight));
            const int n = residual->num_residuals();
            auto* cost = new Cost(residual);
            cost->AddParameterBlock(static_cast<int>(nv));
            cost->SetNumResiduals(n);
            target.AddResidualBlock(cost, nullptr, x.data());
          }
          continue;
        }
        if (is_thickness_hinge(o.quantity)) {
          const bool edge = o.quantity == LensQuantity::edge_thickness_min ||
                            o.quantity == LensQuantity::edge_thickness_max;
          const bool minimum = o.quantity == LensQuantity::centre_thickness_min ||
                               o.quantity == LensQuantity::edge_thickness_min;
          using Cost = ceres::DynamicAutoDiffCostFunction<ThicknessHingeResidual, kJetStride>;
          auto* cost = new Cost(new ThicknessHingeResidual(
              surfaces, slots, static_cast<std::size_t>(o.surface - 1), edge ? o.height : 0.0,
              minimum, o.target, o.weight));
          cost->AddParameterBlock(static_cast<int>(nv));
          cost->SetNumResiduals(ThicknessHingeResidual::num_residuals);
          target.AddResidualBlock(cost, nullptr, x.data());
          continue;
        }
        using Cost = ceres::DynamicAutoDiffCostFunction<ParaxialOperandResidual, kJetStride>;
        auto* cost = new Cost(new ParaxialOperandResidual(surfaces, n_object, slots, o.quantity,
                                                          o.target, o.weight, h));
        cost->AddParameterBlock(static_cast<int>(nv));
        cost->SetNumResiduals(ParaxialOperandResidual::num_residuals);
        target.AddResidualBlock(cost, nullptr, x.data());
      }
    if (target.NumResidualBlocks() == 0) return;
    std::vector<int> constant;
    for (std::size_t i = 0; i < nv; ++i)
      if (fixed[i]) constant.push_back(static_cast<int>(i));
    if (constant.size() == nv) {
      target.SetParameterBlockConstant(x.data());
    } else if (!constant.empty()) {
      target.SetManifold(x.data(), new ceres::SubsetManifold(static_cast<int>(nv), constant));
    }
    for (std::size_t i = 0; i < nv; ++i) {
      if (fixed[i]) continue;
      const LensVariable& v = variables[i];
      if (std::isfinite(v.lower)) target.SetParameterLowerBound(x.data(), static_cast<int>(i), v.lower);
      if (std::isfinite(v.upper)) target.SetParameterUpperBound(x.data(), static_cast<int>(i), v.upper);
    }
  };

  LensDesign design;
  design.lens = problem.lens;
  LensDesignSummary& s = design.summary;
  s.rays = 0;
  if (m.weight > 0)
    for (const BeamGroup& g : merit_rays) s.rays += static_cast<int>(g.rays.size());
  if (!launched) {
    s.termination = LensDesignTermination::failure;
    s.message = "at the start ray aiming cannot find a pupil ray through the stop";
    s.rays = 0;
    return design;
  }
  // The ray part of the cost at x, as an RMS spot radius (0 without rays).
  const auto ray_rms = [&]() {
    if (m.weight == 0) return 0.0;
    ceres::Problem rays;
    build(rays, std::vector<bool>(nv, false), true);
    double cost = 0;
    if (!rays.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr))
      return std::numeric_limits<double>::quiet_NaN();
    return std::sqrt(2 * std::max(cost, 0.0) / ray_weight);
  };
  {
    ceres::Problem start;
    build(start, std::vector<bool>(nv, false));
    double initial_cost = 0;
    if (!start.Evaluate(ceres::Problem::EvaluateOptions(), &initial_cost, nullptr, nullptr,
                        nullptr)) {
      s.termination = LensDesignTermination::failure;
      s.message =
          "at the start a pupil ray misses a surface, is vignetted or totally internally "
          "reflected, or a paraxial operand is undefined (afocal)";
      return design;
    }
    s.initial_cost = initial_cost;
    s.initial_rms = ray_rms();
  }

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.num_threads = 1;

  // Active set over the bounds. Ceres keeps bounded variables feasible by projecting each
  // Levenberg–Marquardt step, which stalls (and stops on parameter_tolerance short of the optimum)
  // when a bound cuts a pair of correlated variables, as curvature and conic are. So: solve; hold
  // the variables that ended on a bound there (exactly: the projection puts them on it) when the
  // gradient pushes outwards (a Karush–Kuhn–Tucker multiplier of the right sign); solve again for
  // the others; release a held variable whose gradient turns inwards. Without bounds, or with none
  // active, this is one plain solve.
  constexpr int kActiveSetRoundsMax = 8;
  // A round that BoundWatch stopped early and whose hold set did not change is re-run without it.
  std::vector<bool> fixed(nv, false);
  bool watch_bounds = std::any_of(variables.begin(), variables.end(), [](const LensVariable& v) {
    return std::isfinite(v.lower) || std::isfinite(v.upper);
  });
  solver_options.update_state_every_iteration = true;
  ceres::Solver::Summary summary;
  bool user_stopped = false;
  for (int round = 1; round <= kActiveSetRoundsMax; ++round) {
    ceres::Problem ceres_problem;
    build(ceres_problem, fixed);
    BoundWatch watch(x, variables, fixed);
    UserCallback user(options.iteration_callback, s.iterations, s.total_time_in_seconds, round);
    solver_options.callbacks.clear();
    // The user's first: Ceres stops at the first callback that does not continue.
    if (options.iteration_callback) solver_options.callbacks.push_back(&user);
    if (watch_bounds) solver_options.callbacks.push_back(&watch);
    solver_options.max_num_iterations = std::max(1, options.max_num_iterations - s.iterations);
    ceres::Solve(solver_options, &ceres_problem, &summary);
    // Ceres' iterations: its successful and unsuccessful steps less iteration 0 (the start's
    // evaluation, which Ceres counts as a successful step), so that a run of max_num_iterations
    // reports max_num_iterations, as Ceres' own message does.
    s.iterations += std::max(0, summary.num_successful_steps + summary.num_unsuccessful_steps - 1);
    s.total_time_in_seconds += summary.total_time_in_seconds;
    s.active_set_rounds = round;
    if (user.stopped) {
      user_stopped = true;
      break;
    }
    const bool stopped_early = summary.termination_type == ceres::USER_SUCCESS;
    if ((summary.termination_type != ceres::CONVERGENCE && !stopped_early) ||
        s.iterations >= options.max_num_iterations)
      break;
    // The full gradient at the answer, every variable free.
    ceres::Problem full;
    build(full, std::vector<bool>(nv, false));
    double cost = 0;
    std::vector<double> gradient;
    if (!full.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, &gradient, nullptr)) break;
    std::vector<bool> next(nv, false);
    for (std::size_t i = 0; i < nv; ++i) {
      const LensVariable& v = variables[i];
      // On the lower bound a variable stays held while the cost rises inwards (g ≥ 0), on the
      // upper one while it falls outwards (g ≤ 0).
      next[i] = (x[i] == v.lower && gradient[i] >= 0) || (x[i] == v.upper && gradient[i] <= 0);
    }
    if (next == fixed) {
      if (!stopped_early) break;
      watch_bounds = false;  // the bound is not worth holding: finish the solve as it is
      continue;
    }
    fixed = next;
  }

  design.lens = start_lens;
  for (std::size_t i = 0; i < nv; ++i)
    slot(design.lens.surfaces[variables[i].surface - 1], variables[i]) = x[i];
  s.termination = from_ceres(summary.termination_type);
  s.message = summary.message;
  if (summary.termination_type == ceres::USER_SUCCESS) {
    // Only BoundWatch stops a solve early: the active-set loop ran out of rounds or iterations
    // before a solve ended on Ceres' own tolerances.
    s.termination = LensDesignTermination::no_convergence;
    s.message = "stopped on an active bound with the iteration or active-set budget spent";
  }
  if (user_stopped) {
    s.termination = LensDesignTermination::user_stopped;
    s.message = "stopped by the iteration callback after " + std::to_string(s.iterations) +
                " iterations (the lens is the best point so far)";
  }
  s.final_cost = summary.final_cost;
  // The quadrature weights sum to 1, so 2·(ray cost)/(weight² Σ w_f w_λ) is the weighted mean
  // square radius.
  s.final_rms = ray_rms();
  return design;
}

}  // namespace snell
