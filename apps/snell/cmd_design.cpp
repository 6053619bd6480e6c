// snell design LENS --vary S:PARAM[:LO:HI] ... [options]: optimise a lens prescription with
// snell::design's optimize_lens and write the result (docs/CLI.md, "snell design").
#include "commands.hpp"

#include <snell/core/error.hpp>
#include <snell/core/lens_analysis.hpp>
#include <snell/core/real_ray.hpp>
#include <snell/core/sequential.hpp>
#if SNELL_CLI_HAVE_GEOMETRY
#include "lens_read.hpp"
#include <snell/geometry/lens_file.hpp>
#include <snell/geometry/snell_lens_file.hpp>
#include <snell/geometry/zmx_file.hpp>
#endif
#if SNELL_CLI_HAVE_DESIGN
#include <snell/design/lens_design.hpp>
#include <snell/design/paraxial_residual.hpp>
#endif
#if SNELL_CLI_HAVE_GEOMETRY && SNELL_CLI_HAVE_VIZ
#include "lens_pictures.hpp"
#endif

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <iterator>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace snell::cli {
namespace {

constexpr std::string_view usage =
    "usage: snell design LENS --vary S:PARAM[:LO:HI] [--vary ...] [options]\n"
    "       snell design --design FILE.json [LENS] [options]\n\n"
    "Optimises a lens (.lens, .zmx or neutral JSON, as snell lens reads) with snell::design's\n"
    "optimize_lens (Ceres Levenberg-Marquardt, exact derivatives through the real-ray trace) and\n"
    "prints the variables and figures before and after. Default merit: the polychromatic RMS spot\n"
    "radius over the file's weighted fields and wavelengths (each about its field's chief ray at the\n"
    "primary), launched from the file's object through the paraxial entrance pupil of its stop, on\n"
    "the fixed image plane at the paraxial focus of the start lens (Gaussian-quadrature pupil).\n"
    "Progress: one line per iteration on standard error (a progress bar on a terminal). Ctrl-C\n"
    "stops the solve and reports (and with --out writes) the best lens so far, exit status 130.\n\n"
    "variables (at least one):\n"
    "  --vary S:PARAM[:LO:HI]  S the surface number (1-based); PARAM radius, curvature, conic,\n"
    "                thickness (the gap after S; not the last surface's), a4, a6, ..., a16;\n"
    "                optional bounds, either may be empty: 2:conic:-3:0, 3:thickness:1:, 1:a4::0\n"
    "                (radius bounds: both finite, of one sign)\n"
    "merit and operands:\n"
    "  --image-z Z         the image plane at z = Z mm from surface 1 (default: paraxial focus)\n"
    "  --field DEG         the merit's one field, an angle (default: every field of the file)\n"
    "  --primary-wavelength  the merit at the primary wavelength only (default: every wavelength\n"
    "                      of the file, with its weight)\n"
    "  --aim               real-ray aiming at the stop (on the start lens)\n"
    "  --rings N --arms N  the Gaussian-quadrature pupil (default 4 rings, 6 arms)\n"
    "  --ray-weight W      weight of the ray merit (default 1; 0 = operands only, no rays)\n"
    "  --efl F[:W]         EFL target F mm, weight W (default 1)\n"
    "  --bfl B[:W]         BFL target B mm (last vertex to the paraxial focus), weight W (default 1)\n"
    "  --seidel-spherical[=W]  minimise Seidel's S_I (weight W, default 1)\n"
    "  --wavefront[=W]     minimise the RMS wavefront error (OPD about the chief ray, reference\n"
    "                      sphere on the image plane, piston removed; weight W, default 1) over the\n"
    "                      merit's fields and wavelengths; with --ray-weight 0 the only merit\n"
    "  --min-centre S:T[:W], --max-centre S:T[:W]\n"
    "                      the centre thickness after surface S at least / at most T mm (hinge,\n"
    "                      weight W, default 1000)\n"
    "  --min-edge S:T@H[:W], --max-edge S:T@H[:W]\n"
    "                      the same for the edge thickness at height H mm\n"
    "  --max-iterations N  Ceres' limit (default 50)\n"
    "  --design FILE   a JSON design file: {\"lens\": ..., \"vary\": [...], ...}, keys the options'\n"
    "                  names with _ for -, paths relative to FILE; the command line adds to it\n"
    "output:\n"
    "  --out PREFIX    write the optimised lens to PREFIX.lens (exact) and PREFIX.zmx\n"
    "  --spot PNG      spot diagrams before and after (PNG with -before / -after before .png)\n"
    "  --layout PNG    layouts before and after (needs an X server: xvfb-run -a)\n"
    "  --json          the report as one JSON object (17-digit numbers)\n\n"
    "exit status: 0 converged, 1 no convergence, solver failure or a file that could not be\n"
    "written, 2 bad arguments or unreadable lens, 130 interrupted (Ctrl-C)\n";

int usage_error(const std::string& what) {
  std::fprintf(stderr, "snell design: %s\n(see 'snell design --help')\n", what.c_str());
  return exit_usage;
}

std::optional<double> parse_double(std::string_view s) {
  if (s.size() > 1 && s[0] == '+') s.remove_prefix(1);
  if (s == "inf") return std::numeric_limits<double>::infinity();
  if (s == "-inf") return -std::numeric_limits<double>::infinity();
  double x = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
  return x;
}

std::optional<int> parse_int(std::string_view s) {
  int x = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
  return x;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  for (;;) {
    const auto at = s.find(sep);
    out.push_back(s.substr(0, at));
    if (at == std::string_view::npos) return out;
    s.remove_prefix(at + 1);
  }
}

// The shortest text that reads back as x (17 digits when it needs them); "inf" for a flat radius.
std::string shortest(double x) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  return ec == std::errc() ? std::string(buf, end) : std::string("?");
}

// "spot.png" -> "spot-before.png"; no extension: "spot" -> "spot-before.png".
[[maybe_unused]] std::string with_suffix(const std::string& png, const std::string& suffix) {  // (viz only)
  const auto dot = png.find_last_of("./");
  if (dot != std::string::npos && png[dot] == '.') return png.substr(0, dot) + "-" + suffix + png.substr(dot);
  return png + "-" + suffix + ".png";
}

// A design file (docs/CLI.md, "Design files"): a JSON object whose keys are the long options with
// '_' for '-' and whose values are what the option takes (a string or a number; an array for
// the options that may repeat; true for a flag), plus "lens". It is expanded into the argument
// list it stands for, paths made relative to the file's directory; "" on success, else what is
// wrong (naming the file and the key).
std::string expand_design_file(const std::string& file, std::vector<std::string>& out) {
  nlohmann::json j;
  {
    std::ifstream in(file);
    if (!in) return file + ": cannot read: file does not exist or is not readable";
    try {
      j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      return file + ": not JSON: " + e.what();
    }
  }
  if (!j.is_object()) return file + ": a design file is one JSON object";
  const auto slash = file.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : file.substr(0, slash + 1);
  const auto relative = [&](const std::string& p) { return p.empty() || p[0] == '/' ? p : dir + p; };
  const auto text = [](const nlohmann::json& v, std::string& into) {
    if (v.is_string()) into = v.get<std::string>();
    else if (v.is_number_integer()) into = std::to_string(v.get<long long>());
    else if (v.is_number()) into = shortest(v.get<double>());
    else return false;
    return true;
  };
  static const char* const single[] = {"image_z", "field", "rings", "arms", "ray_weight", "efl", "bfl", "max_iterations"};
  static const char* const repeated[] = {"vary", "min_centre", "max_centre", "min_edge", "max_edge"};
  static const char* const paths[] = {"out", "spot", "layout"};
  for (const auto& [key, v] : j.items()) {
    std::string option = "--" + key;
    for (char& c : option) c = c == '_' ? '-' : c;
    const auto bad = [&](const std::string& what) { return file + ": \"" + key + "\": " + what; };
    std::string t;
    if (key == "lens") {
      if (!v.is_string()) return bad("expected the lens file's path (a string)");
      out.insert(out.begin(), relative(v.get<std::string>()));
    } else if (std::find(std::begin(paths), std::end(paths), key) != std::end(paths)) {
      if (!v.is_string()) return bad("expected a path (a string)");
      out.push_back(option), out.push_back(relative(v.get<std::string>()));
    } else if (std::find(std::begin(single), std::end(single), key) != std::end(single)) {
      if (!text(v, t)) return bad("expected a number or a string");
      out.push_back(option), out.push_back(t);
    } else if (std::find(std::begin(repeated), std::end(repeated), key) != std::end(repeated)) {
      const nlohmann::json list = v.is_array() ? v : nlohmann::json::array({v});
      for (const nlohmann::json& x : list) {
        if (!text(x, t)) return bad("expected a string (or an array of strings) in the syntax of " + option);
        out.push_back(option), out.push_back(t);
      }
    } else if (key == "seidel_spherical" || key == "wavefront") {
      if (v.is_boolean()) {
        if (v.get<bool>()) out.push_back(option);
      } else if (v.is_number()) {
        out.push_back(option + "=" + shortest(v.get<double>()));
      } else {
        return bad("expected true, false or a weight");
      }
    } else if (key == "json" || key == "primary_wavelength" || key == "aim") {
      if (!v.is_boolean()) return bad("expected true or false");
      if (v.get<bool>()) out.push_back(option);
    } else {
      return bad("unknown key (lens, vary, image_z, field, rings, arms, ray_weight, efl, bfl, seidel_spherical, wavefront, "
                 "min_centre, max_centre, min_edge, max_edge, max_iterations, primary_wavelength, aim, out, spot, "
                 "layout, json)");
    }
  }
  if (!j.contains("lens")) return file + ": no \"lens\"";
  return "";
}

#if SNELL_CLI_HAVE_GEOMETRY && SNELL_CLI_HAVE_DESIGN

// One --vary, as typed, and what it means.
struct VarySpec {
  std::string text;
  LensVariable variable;
  bool radius = false;  // reported (and bounded) as a radius, varied as the curvature
};

// The value a variable has in `lens` (a radius as 1/c; inf for a flat surface).
double value_of(const SequentialLens& lens, const VarySpec& v) {
  const SequentialSurface& s = lens.surfaces[static_cast<std::size_t>(v.variable.surface - 1)];
  switch (v.variable.parameter) {
    case LensParameter::curvature:
      return v.radius ? (s.curvature == 0 ? std::numeric_limits<double>::infinity() : 1 / s.curvature) : s.curvature;
    case LensParameter::conic: return s.conic;
    case LensParameter::thickness: return s.thickness;
    case LensParameter::aspheric: {
      const auto k = static_cast<std::size_t>((v.variable.order - 4) / 2);
      return k < s.aspheric.size() ? s.aspheric[k] : 0.0;
    }
  }
  return 0;
}

// Parses S:PARAM[:LO:HI] against a lens of n surfaces; "" on success, else what is wrong.
std::string parse_vary(std::string_view text, int n, VarySpec& out) {
  out.text = std::string(text);
  const std::vector<std::string_view> parts = split(text, ':');
  if (parts.size() != 2 && parts.size() != 4) return "expected S:PARAM or S:PARAM:LO:HI";
  const std::optional<int> s = parse_int(parts[0]);
  if (!s) return "surface '" + std::string(parts[0]) + "' is not an integer";
  if (*s < 1 || *s > n)
    return "surface " + std::to_string(*s) + " is not one of the lens's surfaces 1 to " + std::to_string(n);
  out.variable.surface = *s;
  const std::string_view p = parts[1];
  if (p == "radius" || p == "curvature") {
    out.variable.parameter = LensParameter::curvature;
    out.radius = p == "radius";
  } else if (p == "conic") {
    out.variable.parameter = LensParameter::conic;
  } else if (p == "thickness") {
    if (*s == n)
      return "the thickness of the last surface (" + std::to_string(n) +
             ") is the image distance, which the merit fixes (--image-z); not a variable";
    out.variable.parameter = LensParameter::thickness;
  } else if (p.size() >= 2 && (p[0] == 'a' || p[0] == 'A') && parse_int(p.substr(1)) &&
             *parse_int(p.substr(1)) >= 4 && *parse_int(p.substr(1)) <= 16 && *parse_int(p.substr(1)) % 2 == 0) {
    out.variable.parameter = LensParameter::aspheric;
    out.variable.order = *parse_int(p.substr(1));
  } else {
    return "unknown parameter '" + std::string(p) + "' (radius, curvature, conic, thickness, a4, a6, ..., a16)";
  }
  if (parts.size() == 4) {
    double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
    if (!parts[2].empty()) {
      const auto x = parse_double(parts[2]);
      if (!x || std::isnan(*x)) return "lower bound '" + std::string(parts[2]) + "' is not a number";
      lo = *x;
    }
    if (!parts[3].empty()) {
      const auto x = parse_double(parts[3]);
      if (!x || std::isnan(*x)) return "upper bound '" + std::string(parts[3]) + "' is not a number";
      hi = *x;
    }
    if (!(lo < hi)) return "bounds " + std::string(parts[2]) + ":" + std::string(parts[3]) + " are not an interval (lower < upper)";
    if (out.radius && (parts[2].empty() || parts[3].empty() || !std::isfinite(lo) || !std::isfinite(hi) ||
                       lo * hi <= 0))
      return "radius bounds must both be finite and of one sign (a radius interval through 0 or infinity is not "
             "one curvature interval; bound the curvature instead)";
    if (out.radius) lo = 1 / lo, hi = 1 / hi, std::swap(lo, hi);  // R in [lo, hi], one sign: c in [1/hi, 1/lo]
    out.variable.lower = lo, out.variable.upper = hi;
  }
  return "";
}

// S:T[@H][:W] of a hinge; "" on success.
std::string parse_hinge(std::string_view text, bool edge, int n, LensOperand& op) {
  const std::vector<std::string_view> parts = split(text, ':');
  if (parts.size() != 2 && parts.size() != 3) return edge ? "expected S:T@H or S:T@H:W" : "expected S:T or S:T:W";
  const auto s = parse_int(parts[0]);
  if (!s) return "surface '" + std::string(parts[0]) + "' is not an integer";
  if (*s < 1 || *s >= n)
    return "surface " + std::to_string(*s) + ": a thickness hinge needs a gap after it (surfaces 1 to " +
           std::to_string(n - 1) + ")";
  op.surface = *s;
  std::string_view t = parts[1];
  if (edge) {
    const auto at = t.find('@');
    if (at == std::string_view::npos) return "expected S:T@H (the edge height H, mm)";
    const auto h = parse_double(t.substr(at + 1));
    if (!h || !std::isfinite(*h) || *h <= 0) return "height '" + std::string(t.substr(at + 1)) + "' is not a positive number";
    op.height = *h;
    t = t.substr(0, at);
  }
  const auto target = parse_double(t);
  if (!target || !std::isfinite(*target)) return "thickness '" + std::string(t) + "' is not a finite number";
  op.target = *target;
  op.weight = 1e3;
  if (parts.size() == 3) {
    const auto w = parse_double(parts[2]);
    if (!w || !std::isfinite(*w) || *w <= 0) return "weight '" + std::string(parts[2]) + "' is not a positive number";
    op.weight = *w;
  }
  return "";
}

std::string quantity_name(LensQuantity q) {
  std::ostringstream os;
  os << q;
  return os.str();
}

std::string termination_name(LensDesignTermination t) {
  switch (t) {
    case LensDesignTermination::convergence: return "convergence";
    case LensDesignTermination::no_convergence: return "no_convergence";
    case LensDesignTermination::failure: return "failure";
    case LensDesignTermination::user_stopped: return "interrupted";  // the CLI stops only on Ctrl-C
  }
  return "?";
}

// The quantity an operand measures in `lens` (for the report): the EFL, the BFL, S_I of the
// marginal ray of height epd / 2, or the gap (paraxial_residual.hpp's own functions, in double);
// for the wavefront operand the RMS wavefront error (mm) over the merit's fields and wavelengths,
// √(Σ w_f w_λ RMS² / Σ w_f w_λ), from merit_wavefront_residuals on `lens`.
std::optional<double> operand_value(const SequentialLens& lens, const LensOperand& op, double wl, double epd,
                                    const LensDesignProblem& problem) {
  try {
    const std::vector<ConicSurface<double>> s = conic_surfaces(lens, wl);
    const double n_object = lens.object_medium.index(wl);
    switch (op.quantity) {
      case LensQuantity::efl: {
        const double phi = paraxial_power(s, n_object);
        return phi == 0 ? std::optional<double>() : 1 / phi;
      }
      case LensQuantity::bfl: {
        const double b = paraxial_bfl(s, n_object);
        return std::isfinite(b) ? std::optional<double>(b) : std::nullopt;
      }
      case LensQuantity::seidel_spherical: return seidel_spherical(s, n_object, epd / 2);
      case LensQuantity::wavefront_rms: {
        LensDesignProblem at = problem;
        at.lens = lens;
        double sum = 0, total = 0;
        for (const MeritField& f : at.merit.fields)
          for (const MeritWavelength& w : at.merit.wavelengths) total += f.weight * w.weight;
        const std::vector<double> x = [&] {
          std::vector<double> v;
          for (const LensVariable& var : at.variables) {
            const SequentialSurface& sf = lens.surfaces[static_cast<std::size_t>(var.surface - 1)];
            switch (var.parameter) {
              case LensParameter::curvature: v.push_back(sf.curvature); break;
              case LensParameter::conic: v.push_back(sf.conic); break;
              case LensParameter::thickness: v.push_back(sf.thickness); break;
              case LensParameter::aspheric: {
                const auto k = static_cast<std::size_t>((var.order - 4) / 2);
                v.push_back(k < sf.aspheric.size() ? sf.aspheric[k] : 0.0);
                break;
              }
            }
          }
          return v;
        }();
        const std::vector<WavefrontResidual> residuals = merit_wavefront_residuals(at);
        if (residuals.empty() || !(total > 0)) return std::nullopt;
        for (const WavefrontResidual& r : residuals) {
          std::vector<double> res(static_cast<std::size_t>(r.num_residuals()));
          const double* parameters[] = {x.data()};
          if (!r(parameters, res.data())) return std::nullopt;
          for (const double v : res) sum += v * v;
        }
        return std::sqrt(sum / total);
      }
      case LensQuantity::centre_thickness_min:
      case LensQuantity::centre_thickness_max:
      case LensQuantity::edge_thickness_min:
      case LensQuantity::edge_thickness_max: {
        double gap = 0;
        if (!gap_at_height(s, static_cast<std::size_t>(op.surface - 1), op.height, gap)) return std::nullopt;
        return gap;
      }
    }
  } catch (const InvalidInput&) {
  }
  return std::nullopt;
}

#endif

// Ctrl-C during the solve: the handler only sets the flag (and restores the default action, so
// that a second Ctrl-C kills); the iteration callback sees it and stops the solve, and the best
// lens so far is reported and written.
[[maybe_unused]] constexpr int exit_interrupted = 130;  // 128 + SIGINT, the shell's status for a Ctrl-C'd command
[[maybe_unused]] volatile std::sig_atomic_t interrupted = 0;
[[maybe_unused]] void on_sigint(int) {
  interrupted = 1;
  std::signal(SIGINT, SIG_DFL);
}

// A progress bar of `width` characters for done / total.
[[maybe_unused]] std::string progress_bar(int done, int total, int width) {
  const int filled = total > 0 ? std::clamp(done * width / total, 0, width) : 0;
  return std::string(static_cast<std::size_t>(filled), '#') + std::string(static_cast<std::size_t>(width - filled), '.');
}

}  // namespace

int design_main(Args command_line) {
  // --design FILE stands for the arguments it holds; the command line's come after them (a
  // single-valued option given in both: the command line's wins; --vary and hinges add up).
  std::vector<std::string> expanded;
  for (std::size_t i = 0; i < command_line.size(); ++i) {
    if (command_line[i] != "--design") continue;
    if (i + 1 >= command_line.size()) return usage_error("--design needs a file name");
    if (!expanded.empty()) return usage_error("--design given twice");
    const std::string error = expand_design_file(std::string(command_line[i + 1]), expanded);
    if (!error.empty()) return usage_error("--design " + error);
    if (expanded.empty()) expanded.push_back("");  // (cannot happen: "lens" is required)
  }
  std::vector<std::string_view> views;
  for (const std::string& e : expanded) views.push_back(e);
  for (std::size_t i = 0; i < command_line.size(); ++i) {
    if (command_line[i] == "--design") {
      ++i;
      continue;
    }
    views.push_back(command_line[i]);
  }
  const Args args(views);
  const bool design_lens = !expanded.empty();  // args[0] is the design file's lens
  bool path_replaceable = false;
  std::string path, out_prefix, spot_png, layout_png;
  std::vector<std::string> vary_texts;
  bool json = false;
  std::optional<double> image_z, efl, bfl;
  double efl_weight = 1, bfl_weight = 1, ray_weight = 1;
  std::optional<double> field_deg;  // --field: the merit's one field (default: the file's fields)
  bool primary_only = false, aim = false;
  std::optional<double> seidel_weight, wavefront_weight;
  int rings = 4, arms = 6, max_iterations = 50;
  struct HingeText {
    std::string option, text;
  };
  std::vector<HingeText> hinges;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    const auto value = [&](std::string& into) -> bool {
      if (i + 1 >= args.size()) return false;
      into = std::string(args[++i]);
      return true;
    };
    std::string v;
    const auto need = [&](std::string_view what) {
      return usage_error(std::string(a) + " needs " + std::string(what));
    };
    if (a == "--help" || a == "-h") {
      std::fwrite(usage.data(), 1, usage.size(), stdout);
      return exit_ok;
    } else if (a == "--json") {
      json = true;
    } else if (a == "--primary-wavelength") {
      primary_only = true;
    } else if (a == "--aim") {
      aim = true;
    } else if (a == "--vary") {
      if (!value(v)) return need("S:PARAM[:LO:HI]");
      vary_texts.push_back(v);
    } else if (a == "--out" || a == "--spot" || a == "--layout") {
      if (!value(v)) return need("a file name");
      (a == "--out" ? out_prefix : a == "--spot" ? spot_png : layout_png) = v;
    } else if (a == "--image-z" || a == "--field" || a == "--ray-weight") {
      if (!value(v)) return need("a number");
      const auto x = parse_double(v);
      if (!x || !std::isfinite(*x) || (a == "--ray-weight" && *x < 0))
        return usage_error(std::string(a) + " " + v + ": not a " + (a == "--ray-weight" ? "non-negative " : "") +
                           "finite number");
      (a == "--image-z" ? image_z.emplace() : a == "--field" ? field_deg.emplace() : ray_weight) = *x;
    } else if (a == "--rings" || a == "--arms" || a == "--max-iterations") {
      if (!value(v)) return need("a positive integer");
      const auto n = parse_int(v);
      if (!n || *n < 1) return usage_error(std::string(a) + " " + v + ": not a positive integer");
      (a == "--rings" ? rings : a == "--arms" ? arms : max_iterations) = *n;
    } else if (a == "--efl") {
      if (!value(v)) return need("F[:W]");
      const auto parts = split(v, ':');
      const auto f = parse_double(parts[0]);
      const auto w = parts.size() == 2 ? parse_double(parts[1]) : std::optional<double>(1.0);
      if (parts.size() > 2 || !f || !std::isfinite(*f) || *f == 0 || !w || !std::isfinite(*w) || *w <= 0)
        return usage_error("--efl " + v + ": expected F[:W], F a non-zero EFL in mm, W a positive weight");
      efl = *f, efl_weight = *w;
    } else if (a == "--bfl") {
      if (!value(v)) return need("B[:W]");
      const auto parts = split(v, ':');
      const auto b = parse_double(parts[0]);
      const auto w = parts.size() == 2 ? parse_double(parts[1]) : std::optional<double>(1.0);
      if (parts.size() > 2 || !b || !std::isfinite(*b) || !w || !std::isfinite(*w) || *w <= 0)
        return usage_error("--bfl " + v + ": expected B[:W], B a finite BFL in mm, W a positive weight");
      bfl = *b, bfl_weight = *w;
    } else if (a == "--wavefront" || a.substr(0, 12) == "--wavefront=") {
      wavefront_weight = 1.0;
      if (a.size() > 11) {
        const auto w = parse_double(a.substr(12));
        if (!w || !std::isfinite(*w) || *w <= 0) return usage_error(std::string(a) + ": the weight is not a positive number");
        wavefront_weight = *w;
      }
    } else if (a == "--seidel-spherical" || a.substr(0, 19) == "--seidel-spherical=") {
      seidel_weight = 1.0;
      if (a.size() > 18) {
        const auto w = parse_double(a.substr(19));
        if (!w || !std::isfinite(*w) || *w <= 0)
          return usage_error(std::string(a) + ": the weight is not a positive number");
        seidel_weight = *w;
      }
    } else if (a == "--min-centre" || a == "--max-centre" || a == "--min-edge" || a == "--max-edge") {
      if (!value(v)) return need(a.find("edge") != std::string_view::npos ? "S:T@H[:W]" : "S:T[:W]");
      hinges.push_back({std::string(a), v});
    } else if ((a.size() > 1 && a[0] == '-') || (!path.empty() && !path_replaceable)) {
      return usage_error("unexpected argument '" + std::string(a) + "'");
    } else {
      path = std::string(a);  // a LENS on the command line replaces the design file's (args[0])
      path_replaceable = design_lens && i == 0;
    }
  }
  if (path.empty()) return usage_error("no lens file given");
  if (vary_texts.empty()) return usage_error("no variable: give at least one --vary S:PARAM");
#if !SNELL_CLI_HAVE_GEOMETRY || !SNELL_CLI_HAVE_DESIGN
  (void)json, (void)rings, (void)arms, (void)max_iterations, (void)field_deg, (void)primary_only, (void)aim, (void)ray_weight, (void)efl_weight, (void)bfl_weight;
  std::fprintf(stderr, "snell design: this snell was built without snell::geometry or snell::design\n");
  return exit_usage;
#else
#if !SNELL_CLI_HAVE_VIZ
  if (!spot_png.empty() || !layout_png.empty()) {
    std::fprintf(stderr, "snell design: this snell was built without snell::viz, which draws --spot and --layout\n");
    return exit_bad_input;
  }
#else
  if (!layout_png.empty() && !layout_rendering_available()) {
    std::fprintf(stderr, "snell design: --layout %s: rendering needs an X server and DISPLAY is not set "
                 "(run under xvfb-run -a); --spot needs none\n", layout_png.c_str());
    return exit_bad_input;
  }
#endif
  SnellLens read;
  try {
    read = read_lens(path);
  } catch (const InvalidInput& e) {
    std::fprintf(stderr, "snell design: %s\n", e.what());
    return exit_usage;
  }
  const LensFile& file = read.file;
  const int n = static_cast<int>(file.lens.surfaces.size());

  std::vector<VarySpec> specs;
  for (const std::string& t : vary_texts) {
    VarySpec spec;
    const std::string error = parse_vary(t, n, spec);
    if (!error.empty()) return usage_error("--vary " + t + ": " + error);
    for (const VarySpec& s : specs)
      if (s.variable.surface == spec.variable.surface && s.variable.parameter == spec.variable.parameter &&
          s.variable.order == spec.variable.order)
        return usage_error("--vary " + t + ": the same variable as --vary " + s.text);
    specs.push_back(spec);
  }

  LensDesignProblem problem;
  problem.lens = file.lens;
  for (const VarySpec& s : specs) problem.variables.push_back(s.variable);
  const double wl = file.wavelength_um;
  problem.merit.wavelength_um = wl;
  problem.merit.epd = file.entrance_pupil_diameter;
  // The merit's fields: --field's one angle, or every field of the file with the file's weight
  // (LensFile::field_weights; 1 where it gives none), or on axis when the file has none. Its
  // wavelengths: the file's with their weights (the primary among them is the chief rays'
  // reference), or the primary alone.
  if (field_deg) {
    problem.merit.fields = {{Field::angle(*field_deg), 1}};
  } else if (!file.fields.empty()) {
    problem.merit.fields.clear();  // the default is one on-axis field
    for (std::size_t i = 0; i < file.fields.size(); ++i)
      problem.merit.fields.push_back({file.fields[i], i < file.field_weights.size() ? file.field_weights[i] : 1.0});
  } else {
    problem.merit.fields = {{std::isfinite(file.lens.object_distance) ? Field::object_height(0) : Field::angle(0), 1}};
  }
  if (!primary_only)
    for (const WeightedWavelength& w : read.wavelengths) problem.merit.wavelengths.push_back({w.um, w.weight});
  if (problem.merit.wavelengths.empty()) problem.merit.wavelengths = {{wl, 1}};
  problem.merit.stop_surface = file.stop_surface;
  problem.merit.aim = aim;
  problem.merit.rings = rings;
  problem.merit.arms = arms;
  problem.merit.weight = ray_weight;
  std::optional<double> efl_before;
  try {
    efl_before = paraxial(file.lens, wl).efl;
  } catch (const InvalidInput&) {
  }
  if (image_z) {
    problem.merit.z_image = *image_z;
  } else {
    try {
      const ParaxialFigures p = paraxial(file.lens, wl);
      if (!std::isfinite(p.z_image)) throw InvalidInput("the start lens is afocal");
      problem.merit.z_image = p.z_image;
    } catch (const InvalidInput& e) {
      return usage_error(path + ": no paraxial focus for the default image plane (" + e.what() + "): give --image-z");
    }
  }
  if (efl) problem.operands.push_back({LensQuantity::efl, *efl, efl_weight});
  if (bfl) problem.operands.push_back({LensQuantity::bfl, *bfl, bfl_weight});
  if (seidel_weight) problem.operands.push_back({LensQuantity::seidel_spherical, 0, *seidel_weight});
  if (wavefront_weight) problem.operands.push_back({LensQuantity::wavefront_rms, 0, *wavefront_weight});
  for (const HingeText& h : hinges) {
    LensOperand op;
    const bool edge = h.option.find("edge") != std::string::npos;
    const bool min = h.option.find("min") != std::string::npos;
    op.quantity = edge ? (min ? LensQuantity::edge_thickness_min : LensQuantity::edge_thickness_max)
                       : (min ? LensQuantity::centre_thickness_min : LensQuantity::centre_thickness_max);
    const std::string error = parse_hinge(h.text, edge, n, op);
    if (!error.empty()) return usage_error(h.option + " " + h.text + ": " + error);
    problem.operands.push_back(op);
  }
  LensDesignOptions options;
  options.max_num_iterations = max_iterations;
  // Progress on standard error: a line before, one per iteration (on a terminal one updating line
  // with a progress bar), the summary after. SNELL_DESIGN_TEST_SIGINT_AFTER=N (a testing aid)
  // raises SIGINT from the callback after iteration N, so that a test takes the Ctrl-C path.
  const bool tty = isatty(STDERR_FILENO) != 0;
  int sigint_after = 0;
  if (const char* e = std::getenv("SNELL_DESIGN_TEST_SIGINT_AFTER")) sigint_after = parse_int(e).value_or(0);
  bool bar_open = false;
  options.iteration_callback = [&](const LensDesignIteration& it) {
    const char* rejected = it.step_is_successful ? "" : " (rejected)";
    if (tty) {
      std::fprintf(stderr, "\r  [%s] %3d/%d  merit %.6e  step %.3e  %.2f s%s\033[K",
                   progress_bar(it.iteration, max_iterations, 30).c_str(), it.iteration, max_iterations, it.cost,
                   it.step_norm, it.elapsed_seconds, rejected);
      bar_open = true;
    } else {
      std::fprintf(stderr, "snell design: iteration %d: merit %.6e, step %.3e, %.3f s%s\n", it.iteration, it.cost,
                   it.step_norm, it.elapsed_seconds, rejected);
    }
    std::fflush(stderr);
    if (sigint_after > 0 && it.iteration == sigint_after) std::raise(SIGINT);
    return interrupted == 0;
  };
  std::fprintf(stderr, "snell design: %s: %zu variable(s), merit %s, image plane z = %.12g mm: optimising\n",
               path.c_str(), specs.size(), ray_weight > 0 ? "RMS spot radius" : "operands only",
               problem.merit.z_image);
  LensDesign design;
  interrupted = 0;
  const auto previous_handler = std::signal(SIGINT, on_sigint);
  try {
    design = optimize_lens(problem, options);
  } catch (const InvalidInput& e) {  // what the library refuses (a start outside its bounds, …)
    std::signal(SIGINT, previous_handler);
    if (bar_open) std::fputc('\n', stderr);
    return usage_error(e.what());
  }
  std::signal(SIGINT, previous_handler);
  if (bar_open) std::fputc('\n', stderr);
  const LensDesignSummary& sum = design.summary;
  const bool was_interrupted = sum.termination == LensDesignTermination::user_stopped && interrupted != 0;
  if (was_interrupted) std::fprintf(stderr, "snell design: interrupted: the best lens so far is reported%s\n",
                                    out_prefix.empty() ? "" : " and written");
  std::fprintf(stderr, "snell design: %s\n", sum.BriefReport().c_str());

  std::optional<double> efl_after;
  try {
    efl_after = paraxial(design.lens, wl).efl;
  } catch (const InvalidInput&) {
  }
  int status = sum.IsSolutionUsable() ? exit_ok : exit_bad_input;
  if (was_interrupted) status = exit_interrupted;

  // The optimised prescription: the file's, with the new surfaces. The aperture is written as the
  // EPD the merit used (an f-number would move with the new EFL).
  // The last surface's thickness (the distance to the image surface, where a .zmx puts the image)
  // is the distance to the design's image plane, which thickness variables may have moved.
  SnellLens after = read;
  after.file.lens = design.lens;
  after.f_number.reset();
  if (sum.termination != LensDesignTermination::failure) {
    double z_last = 0;
    for (std::size_t i = 0; i + 1 < design.lens.surfaces.size(); ++i) z_last += design.lens.surfaces[i].thickness;
    after.file.lens.surfaces.back().thickness = problem.merit.z_image - z_last;
  }
  std::string lens_out, zmx_out;
  std::vector<std::string> write_errors;
  if (!out_prefix.empty()) {
    if (sum.termination == LensDesignTermination::failure) {
      write_errors.push_back("--out " + out_prefix + ": not written: the solver failed (" + sum.message + ")");
    } else {
      try {
        write_snell_lens(after, out_prefix + ".lens");
        lens_out = out_prefix + ".lens";
      } catch (const InvalidInput& e) {
        write_errors.push_back("--out " + out_prefix + ".lens: " + e.what());
      }
      try {
        ZmxLens z;
        z.file = after.file, z.wavelengths = after.wavelengths, z.primary_wavelength = after.primary_wavelength;
        write_zmx(z, out_prefix + ".zmx");
        zmx_out = out_prefix + ".zmx";
      } catch (const InvalidInput& e) {
        write_errors.push_back("--out " + out_prefix + ".zmx: " + e.what());
      }
    }
  }

  // The file's fields at the primary wavelength, before and after, on the design's fixed image
  // plane: the spot figures of snell lens (hexapolar, 20 rings) for the report and the pictures.
  struct Spots {
    std::vector<Beam> beams;
    std::vector<SpotFigures> figures;
    std::string error;  // why there are none
  };
  const std::vector<PupilPoint> pupil = with_unit_weights(hexapolar(20));
  Spots spots[2];
  for (int k = 0; k < 2; ++k) {
    const SequentialLens& lens = k == 0 ? file.lens : design.lens;
    try {
      BeamOptions o;
      o.stop_surface = file.stop_surface;
      for (const Field& field : file.fields) {
        spots[k].beams.emplace_back(lens, wl, field, file.entrance_pupil_diameter, o);
        spots[k].figures.push_back(spot(lens, spots[k].beams.back(), pupil, problem.merit.z_image));
      }
    } catch (const InvalidInput& e) {  // a lost chief ray, a beam that misses
      spots[k] = Spots{{}, {}, e.what()};
    }
  }
#if SNELL_CLI_HAVE_VIZ
  if (!spot_png.empty() || !layout_png.empty()) {
    for (int k = 0; k < 2; ++k) {
      LensFile f = file;
      if (k == 1) f.lens = design.lens;
      const std::string which = k == 0 ? "before" : "after";
      if (!spots[k].error.empty()) {
        write_errors.push_back(which + " pictures: " + spots[k].error);
        continue;
      }
      const std::string error = write_lens_pictures(f, spots[k].beams, pupil, spots[k].figures,
                                                    spot_png.empty() ? "" : with_suffix(spot_png, which),
                                                    layout_png.empty() ? "" : with_suffix(layout_png, which));
      if (!error.empty()) write_errors.push_back(which + " pictures: " + error);
    }
  }
#endif
  const auto field_text = [](const Field& f) {
    char buf[48];
    std::snprintf(buf, sizeof buf, f.kind == Field::Kind::angle ? "%g deg" : "%g mm", f.value);
    return std::string(buf);
  };
  for (const std::string& e : write_errors) std::fprintf(stderr, "snell design: %s\n", e.c_str());
  if (!write_errors.empty() && !was_interrupted) status = exit_bad_input;

  const auto param_name = [](const VarySpec& s) {
    switch (s.variable.parameter) {
      case LensParameter::curvature: return std::string(s.radius ? "radius" : "curvature");
      case LensParameter::conic: return std::string("conic");
      case LensParameter::thickness: return std::string("thickness");
      case LensParameter::aspheric: {
        char b[8];  // not "a" + to_string(): GCC 12 warns -Wrestrict on it (a false positive)
        std::snprintf(b, sizeof b, "a%d", s.variable.order);
        return std::string(b);
      }
    }
    return std::string("?");
  };
  if (json) {
    const auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
    const auto opt = [](const std::optional<double>& x) { return x ? nlohmann::json(*x) : nlohmann::json(); };
    nlohmann::json vars = nlohmann::json::array();
    for (const VarySpec& s : specs) {
      double lo = s.variable.lower, hi = s.variable.upper;
      if (s.radius && std::isfinite(lo)) lo = 1 / lo, hi = 1 / hi, std::swap(lo, hi);
      vars.push_back({{"vary", s.text}, {"surface", s.variable.surface}, {"parameter", param_name(s)},
                      {"before", num(value_of(file.lens, s))}, {"after", num(value_of(design.lens, s))},
                      {"lower", num(lo)}, {"upper", num(hi)}});
    }
    nlohmann::json ops = nlohmann::json::array();
    for (const LensOperand& op : problem.operands) {
      nlohmann::json o = {{"quantity", quantity_name(op.quantity)}, {"target", op.target}, {"weight", op.weight},
                          {"before", opt(operand_value(file.lens, op, wl, problem.merit.epd, problem))},
                          {"after", opt(operand_value(design.lens, op, wl, problem.merit.epd, problem))}};
      if (op.surface) o["surface"] = op.surface;
      if (op.height > 0) o["height_mm"] = op.height;
      ops.push_back(std::move(o));
    }
    nlohmann::json fields = nlohmann::json::array();
    for (std::size_t i = 0; i < file.fields.size(); ++i) {
      const Field& f = file.fields[i];
      nlohmann::json o = {{f.kind == Field::Kind::angle ? "angle_deg" : "object_height_mm", f.value}};
      for (int k = 0; k < 2; ++k) {
        const std::string which = k == 0 ? "before" : "after";
        if (spots[k].error.empty()) {
          o["rms_radius_chief_mm_" + which] = spots[k].figures[i].rms_chief;
          o["rms_radius_centroid_mm_" + which] = spots[k].figures[i].rms_centroid;
          o["rays_" + which] = spots[k].figures[i].rays;
        } else {
          o["rms_radius_chief_mm_" + which] = nullptr;
          o["error_" + which] = spots[k].error;
        }
      }
      fields.push_back(std::move(o));
    }
    nlohmann::json merit_fields = nlohmann::json::array(), merit_wavelengths = nlohmann::json::array();
    for (const MeritField& f : problem.merit.fields)
      merit_fields.push_back({{f.field.kind == Field::Kind::angle ? "angle_deg" : "object_height_mm", f.field.value},
                              {"weight", f.weight}});
    for (const MeritWavelength& w : problem.merit.wavelengths)
      merit_wavelengths.push_back({{"um", w.wavelength_um}, {"weight", w.weight}, {"primary", w.wavelength_um == wl}});
    nlohmann::json surfaces = nlohmann::json::array();
    for (const SequentialSurface& s : after.file.lens.surfaces)  // as written by --out
      surfaces.push_back({{"curvature_per_mm", s.curvature},
                          {"radius_mm", s.curvature == 0 ? nlohmann::json() : nlohmann::json(1 / s.curvature)},
                          {"conic", s.conic}, {"aspheric", s.aspheric}, {"thickness_mm", s.thickness},
                          {"medium_after", s.medium_after.name()}, {"mirror", s.mirror},
                          {"semi_diameter_mm", s.semi_diameter}});
    nlohmann::json out = {
        {"lens", path}, {"name", file.name}, {"variables", vars}, {"operands", ops},
        {"merit", {{"kind", ray_weight > 0 ? "rms_spot_radius" : "operands_only"}, {"wavelength_um", wl},
                   {"epd_mm", problem.merit.epd}, {"z_image_mm", problem.merit.z_image},
                   {"fields", merit_fields}, {"wavelengths", merit_wavelengths},
                   {"stop_surface", problem.merit.stop_surface}, {"ray_aiming", aim},
                   {"rings", rings}, {"arms", arms}, {"weight", ray_weight}}},
        {"interrupted", was_interrupted},
        {"rays", sum.rays},
        {"initial_cost", sum.initial_cost}, {"final_cost", sum.final_cost},
        {"initial_rms_mm", sum.initial_rms}, {"final_rms_mm", sum.final_rms},
        {"efl_before_mm", opt(efl_before)}, {"efl_after_mm", opt(efl_after)},
        {"termination", termination_name(sum.termination)}, {"message", sum.message},
        {"iterations", sum.iterations}, {"active_set_rounds", sum.active_set_rounds},
        {"time_s", sum.total_time_in_seconds}, {"surfaces", surfaces}, {"fields", fields},
        {"written", {{"lens", lens_out.empty() ? nlohmann::json() : nlohmann::json(lens_out)},
                     {"zmx", zmx_out.empty() ? nlohmann::json() : nlohmann::json(zmx_out)}}},
        {"exit_status", status}};
    std::cout << out.dump() << '\n';
  } else {
    std::printf("%s: %s, %zu variable(s)\n", path.c_str(), file.name.c_str(), specs.size());
    std::string fields_text, wavelengths_text;
    for (const MeritField& f : problem.merit.fields)
      fields_text += (fields_text.empty() ? "" : ", ") + field_text(f.field);
    for (const MeritWavelength& w : problem.merit.wavelengths) {
      char b[64];
      std::snprintf(b, sizeof b, "%s%.4f nm%s:%g", wavelengths_text.empty() ? "" : ", ", w.wavelength_um * 1000,
                    w.wavelength_um == wl ? "*" : "", w.weight);
      wavelengths_text += b;
    }
    std::printf("  merit: %s, fields %s, wavelengths %s (* primary, :weight), EPD %.6g mm, stop surface %d%s, "
                "image plane z = %.12g mm%s, %d rays (Gaussian quadrature %d rings x %d arms per field and "
                "wavelength)\n",
                ray_weight > 0 ? "RMS spot radius about the chief ray" : "operands only", fields_text.c_str(),
                wavelengths_text.c_str(), problem.merit.epd, problem.merit.stop_surface, aim ? " (ray aiming)" : "",
                problem.merit.z_image, image_z ? "" : " (paraxial focus of the start)", sum.rays, rings, arms);
    std::printf("\n  %-30s %24s   %24s\n", "variable", "before", "after");
    for (const VarySpec& s : specs) {
      std::string label = std::to_string(s.variable.surface) + ":" + param_name(s);
      if (std::isfinite(s.variable.lower) || std::isfinite(s.variable.upper)) {
        double lo = s.variable.lower, hi = s.variable.upper;
        if (s.radius) lo = 1 / lo, hi = 1 / hi, std::swap(lo, hi);
        char b[64];
        std::snprintf(b, sizeof b, " [%g, %g]", lo, hi);
        label += b;
      }
      std::printf("  %-30s %24s   %24s\n", label.c_str(), shortest(value_of(file.lens, s)).c_str(),
                  shortest(value_of(design.lens, s)).c_str());
    }
    std::printf("\n  %-30s %24s   %24s\n", "", "before", "after");
    std::printf("  %-30s %24.6e   %24.6e\n", "merit (1/2 |r|^2)", sum.initial_cost, sum.final_cost);
    std::printf("  %-30s %24.6e   %24.6e\n", "RMS spot radius mm", sum.initial_rms, sum.final_rms);
    std::printf("  %-30s %24.12g   %24.12g\n", "EFL mm", efl_before ? *efl_before : NAN, efl_after ? *efl_after : NAN);
    for (const LensOperand& op : problem.operands) {
      const auto b = operand_value(file.lens, op, wl, problem.merit.epd, problem);
      const auto af = operand_value(design.lens, op, wl, problem.merit.epd, problem);
      std::string label = quantity_name(op.quantity);
      if (op.surface) label += " " + std::to_string(op.surface);
      char t[64];
      std::snprintf(t, sizeof t, " (target %g)", op.target);
      label += t;
      if (b) std::printf("  %-30s %24.12g   %24.12g\n", label.c_str(), *b, af ? *af : NAN);
      else std::printf("  %-30s %24s   %24s\n", label.c_str(), "-", "-");
    }
    std::printf("\n  spots of the file's fields on the image plane, hexapolar 20 rings (%zu rays), primary wavelength, "
                "RMS radius mm:\n  %-12s %14s %14s   %14s %14s\n", pupil.size(), "field", "chief before", "chief after",
                "centroid before", "centroid after");
    for (std::size_t i = 0; i < file.fields.size(); ++i) {
      std::printf("  %-12s", field_text(file.fields[i]).c_str());
      for (int k = 0; k < 2; ++k)
        if (spots[k].error.empty()) std::printf(" %14.6e", spots[k].figures[i].rms_chief);
        else std::printf(" %14s", "-");
      std::printf("  ");
      for (int k = 0; k < 2; ++k)
        if (spots[k].error.empty()) std::printf(" %14.6e", spots[k].figures[i].rms_centroid);
        else std::printf(" %14s", "-");
      std::printf("\n");
    }
    for (int k = 0; k < 2; ++k)
      if (!spots[k].error.empty()) std::printf("  (%s: %s)\n", k == 0 ? "before" : "after", spots[k].error.c_str());
    std::printf("\n  %s after %d iterations (%d active-set round(s)), %.3g ms: %s\n",
                termination_name(sum.termination).c_str(), sum.iterations, sum.active_set_rounds,
                sum.total_time_in_seconds * 1e3, sum.message.c_str());
    if (!lens_out.empty()) std::printf("  wrote %s\n", lens_out.c_str());
    if (!zmx_out.empty()) std::printf("  wrote %s\n", zmx_out.c_str());
  }
  return status;
#endif
}

}  // namespace snell::cli
