// snell lens FILE [--json] [--aim] [--spot PNG] [--layout PNG] [--write-lens OUT]: a lens prescription, its paraxial and
// real-ray figures, and pictures of it (docs/CLI.md).
#include "commands.hpp"

#include <snell/core/error.hpp>
#include <snell/core/lens_analysis.hpp>
#include <snell/core/sequential.hpp>
#if SNELL_CLI_HAVE_GEOMETRY
#include "lens_read.hpp"  // read_lens: .lens, .zmx or neutral JSON
#include <snell/geometry/lens_file.hpp>
#include <snell/geometry/snell_lens_file.hpp>
#include <snell/geometry/zmx_file.hpp>
#endif
#if SNELL_CLI_HAVE_GEOMETRY && SNELL_CLI_HAVE_VIZ
#include "lens_pictures.hpp"
#endif

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace snell::cli {
namespace {

constexpr std::string_view usage =
    "usage: snell lens FILE [--json] [--aim] [--spot PNG] [--layout PNG] [--write-lens OUT]\n\n"
    "Reads a lens prescription (snell's own .lens format when FILE ends in .lens, a Zemax .zmx\n"
    "sequential file when it ends in .zmx, else the neutral JSON form of ../shared/data/lenses:\n"
    "docs/LENS_FILES.md) and prints it with its paraxial figures (EFL, BFL, FFL, principal\n"
    "planes, Petzval sum, pupils, paraxial image of the object) and, for every field (angle or\n"
    "object height), the spot figures of a hexapolar pupil of 20 rings (1,261 rays) on the\n"
    "paraxial image plane at the primary wavelength and, when the file has several, at all\n"
    "wavelengths pooled by weight; the best focus and the RMS wavefront error. --json prints\n"
    "every figure as JSON (numbers with 17 significant digits).\n\n"
    "  --aim         ray aiming: pupil coordinates map onto the real stop, not the paraxial\n"
    "                entrance pupil\n"
    "  --spot PNG    spot diagrams, one panel per field, about the chief ray (no X server needed)\n"
    "  --layout PNG  the lens as solids with a fan of rays per field, traced by the\n"
    "                non-sequential tracer, in the y-z plane (needs an X server: xvfb-run -a)\n"
    "  --write-lens OUT  also write the prescription in snell's .lens format (every wavelength\n"
    "                and weight a .zmx or .lens gives; reads back bit for bit)\n\n"
    "exit status: 0 done, 1 a picture or the .lens could not be made or written, 2 bad option or\n"
    "unreadable lens file\n";

constexpr int kRings = 20;

}  // namespace

int lens_main(Args args) {
  bool json = false, have_path = false, aim = false;
  std::string path, spot_png, layout_png, write_lens;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    if (a == "--json") {
      json = true;
    } else if (a == "--aim") {
      aim = true;
    } else if (a == "--spot" || a == "--layout" || a == "--write-lens") {
      if (i + 1 >= args.size()) {
        std::fprintf(stderr, "snell lens: %.*s needs a file name\n%.*s", static_cast<int>(a.size()), a.data(),
                     static_cast<int>(usage.size()), usage.data());
        return exit_usage;
      }
      (a == "--spot" ? spot_png : a == "--layout" ? layout_png : write_lens) = std::string(args[++i]);
    } else if (a == "--help" || a == "-h") {
      std::fwrite(usage.data(), 1, usage.size(), stdout);
      return exit_ok;
    } else if ((a.size() > 1 && a[0] == '-') || have_path) {
      std::fprintf(stderr, "snell lens: unexpected argument '%.*s'\n%.*s", static_cast<int>(a.size()),
                   a.data(), static_cast<int>(usage.size()), usage.data());
      return exit_usage;
    } else {
      path = a, have_path = true;
    }
  }
  if (!have_path) {
    std::fprintf(stderr, "snell lens: no lens file given\n%.*s", static_cast<int>(usage.size()), usage.data());
    return exit_usage;
  }
#if !SNELL_CLI_HAVE_GEOMETRY
  (void)json;
  std::fprintf(stderr, "snell lens: this snell was built without snell::geometry, which reads lens files\n");
  return exit_usage;
#else
#if !SNELL_CLI_HAVE_VIZ
  if (!spot_png.empty() || !layout_png.empty()) {
    std::fprintf(stderr, "snell lens: this snell was built without snell::viz, which draws --spot and --layout\n");
    return exit_bad_input;
  }
#else
  if (!layout_png.empty() && !layout_rendering_available()) {
    std::fprintf(stderr, "snell lens: --layout %s: rendering needs an X server and DISPLAY is not set "
                 "(run under xvfb-run -a); --spot needs none\n", layout_png.c_str());
    return exit_bad_input;
  }
#endif
  SnellLens read;
  try {
    read = read_lens(path);
  } catch (const InvalidInput& e) {
    std::fprintf(stderr, "snell lens: %s\n", e.what());
    return exit_usage;
  }
  if (!write_lens.empty()) {
    try {
      write_snell_lens(read, write_lens);
    } catch (const InvalidInput& e) {  // unwritable path, or a medium the format has no formula for
      std::fprintf(stderr, "snell lens: --write-lens: %s\n", e.what());
      return exit_bad_input;
    }
  }
  const LensFile& file = read.file;
  const double wl = file.wavelength_um;
  // The wavelengths, primary first (the JSON form has one): the polychromatic figures pool them.
  std::vector<WeightedWavelength> waves = read.wavelengths;
  if (waves.empty()) waves = {{wl, 1.0}};
  std::rotate(waves.begin(), waves.begin() + (read.wavelengths.empty() ? 0 : read.primary_wavelength - 1),
              waves.begin() + (read.wavelengths.empty() ? 1 : read.primary_wavelength));
  try {
    BeamOptions beam_options;
    beam_options.stop_surface = file.stop_surface;
    beam_options.aim = aim;
    const ParaxialSystem sys = paraxial_system(file.lens, wl, file.stop_surface, file.entrance_pupil_diameter);
    if (sys.afocal) throw InvalidInput("the lens is afocal (no finite focus): snell lens needs an image");
    const ParaxialFigures& p = sys.figures;
    const PupilFigures& pu = sys.pupils;
    const ConjugateFigures& conj = sys.conjugates;
    const std::vector<PupilPoint> pupil = with_unit_weights(hexapolar(kRings));
    const bool finite_object = std::isfinite(file.lens.object_distance);
    std::vector<SpotFigures> spot_figures;
    std::vector<Beam> primary_beams;
    nlohmann::json out;  // --json: every figure, numbers round-trip exactly (17 digits); inf is null
    if (json) {
      nlohmann::json wl_json = nlohmann::json::array();
      for (const WeightedWavelength& w : waves) wl_json.push_back({{"um", w.um}, {"weight", w.weight}});
      out = {{"name", file.name}, {"wavelength_um", wl}, {"wavelengths", wl_json},
             {"efl_mm", p.efl}, {"bfl_mm", p.bfl},
             {"z_image_mm", p.z_image}, {"fields", nlohmann::json::array()},
             {"ffl_mm", p.ffl}, {"z_front_focus_mm", p.z_front_focus},
             {"z_front_principal_mm", p.z_front_principal}, {"z_rear_principal_mm", p.z_rear_principal},
             {"petzval_sum_per_mm", p.petzval_sum}, {"stop_surface", file.stop_surface},
             {"object_distance_mm", finite_object ? nlohmann::json(file.lens.object_distance) : nlohmann::json()},
             {"z_paraxial_image_mm", conj.z_image}, {"magnification", conj.magnification},
             {"ray_aiming", aim},
             {"entrance_pupil", {{"z_mm", pu.z_entrance}, {"diameter_mm", pu.entrance_diameter}}},
             {"exit_pupil", {{"z_mm", pu.z_exit}, {"diameter_mm", pu.exit_diameter}}},
             {"stop_semi_diameter_mm", pu.stop_semi_diameter}};
    } else {
      std::printf("%s at %.4f nm, entrance pupil %.4g mm, stop at surface %d, object %s%s\n\n", file.name.c_str(),
                  wl * 1000, file.entrance_pupil_diameter, file.stop_surface,
                  finite_object ? (std::to_string(file.lens.object_distance) + " mm before surface 1").c_str()
                                : "at infinity",
                  aim ? ", rays aimed at the stop" : "");
      std::printf("  surf      radius mm     conic   thickness mm  medium after          n    semi-diam\n");
      for (std::size_t i = 0; i < file.lens.surfaces.size(); ++i) {
        const SequentialSurface& s = file.lens.surfaces[i];
        std::printf("  %4zu  %13.6g  %8.4g  %13.6g  %-16s %9.6f  %9.4g\n", i + 1,
                    s.curvature == 0 ? INFINITY : 1 / s.curvature, s.conic, s.thickness,
                    s.mirror ? "mirror" : s.medium_after.name().c_str(), s.medium_after.index(wl),
                    s.semi_diameter);
      }
      std::printf("\n  EFL %.12g mm   BFL %.12g mm   paraxial focus at z = %.12g mm\n", p.efl, p.bfl, p.z_image);
      if (finite_object)
        std::printf("  paraxial image of the object at z = %.12g mm, magnification %.12g\n", conj.z_image,
                    conj.magnification);
      std::printf("  FFL %.12g mm   principal planes at z = %.12g mm (front), %.12g mm (rear)   "
                  "Petzval sum %.6g /mm\n", p.ffl, p.z_front_principal, p.z_rear_principal, p.petzval_sum);
      std::printf("  entrance pupil at z = %.12g mm, diameter %.12g mm   exit pupil at z = %.12g mm, "
                  "diameter %.12g mm\n\n", pu.z_entrance, pu.entrance_diameter, pu.z_exit, pu.exit_diameter);
      std::printf("  spots on the paraxial image plane, hexapolar %d rings (%zu rays), mm, at the primary "
                  "wavelength%s:\n", kRings, pupil.size(), waves.size() > 1 ? " and (poly) all wavelengths pooled" : "");
      std::printf("  %-11s rays   centroid y     chief y     RMS (centroid)  max (centroid)  RMS (chief)   max (chief)\n",
                  "field");
    }
    struct FieldExtra {
      BestFocus focus;
      std::optional<WavefrontFigures> wavefront;
      std::string wavefront_error;
    };
    std::vector<FieldExtra> extras;
    const auto field_text = [](const Field& f) {
      char buf[40];
      std::snprintf(buf, sizeof buf, f.kind == Field::Kind::angle ? "%g deg" : "%g mm", f.value);
      return std::string(buf);
    };
    for (const Field& field : file.fields) {
      std::vector<Beam> beams;
      for (const WeightedWavelength& w : waves) {
        BeamOptions o = beam_options;
        o.weight = w.weight;
        beams.emplace_back(file.lens, w.um, field, file.entrance_pupil_diameter, o);
      }
      const SpotFigures s = spot(file.lens, beams.front(), pupil, conj.z_image);
      std::optional<SpotFigures> poly;
      if (beams.size() > 1) poly = spot(file.lens, beams, pupil, conj.z_image);
      FieldExtra x;
      x.focus = best_focus(file.lens, beams.front(), pupil);  // spot()'s rays
      try {
        x.wavefront = wavefront_error(file.lens, beams.front(), pupil);
      } catch (const InvalidInput& e) {  // a telecentric pupil, a lost chief ray: no figure
        x.wavefront_error = e.what();
      }
      spot_figures.push_back(s);
      primary_beams.push_back(beams.front());
      if (json) {
        nlohmann::json f = {{field.kind == Field::Kind::angle ? "angle_deg" : "object_height_mm", field.value},
                            {"sampling", "hexapolar_" + std::to_string(kRings) + "_rings"},
                            {"rays", s.rays},
                            {"centroid_y_mm", s.centroid_y},
                            {"chief_y_mm", s.chief_y},
                            {"rms_radius_centroid_mm", s.rms_centroid},
                            {"max_radius_centroid_mm", s.max_centroid},
                            {"rms_radius_chief_mm", s.rms_chief},
                            {"max_radius_chief_mm", s.max_chief},
                            {"best_focus_z_mm", x.focus.z},
                            {"best_focus_shift_mm", x.focus.z - conj.z_image},
                            {"best_focus_rms_radius_mm", x.focus.rms}};
        if (poly)
          f["polychromatic"] = {{"rays", poly->rays},
                                {"centroid_y_mm", poly->centroid_y},
                                {"rms_radius_centroid_mm", poly->rms_centroid},
                                {"max_radius_centroid_mm", poly->max_centroid},
                                {"rms_radius_chief_mm", poly->rms_chief},
                                {"max_radius_chief_mm", poly->max_chief}};
        if (x.wavefront) {
          f["wavefront_rms_waves"] = x.wavefront->rms_waves;
          f["wavefront_peak_to_valley_waves"] = x.wavefront->peak_to_valley_waves;
        } else {
          f["wavefront_rms_waves"] = nullptr;
          f["wavefront_peak_to_valley_waves"] = nullptr;
          f["wavefront_error"] = x.wavefront_error;
        }
        out["fields"].push_back(std::move(f));
      } else {
        std::printf("  %-10s  %5d  %12.8f  %12.8f  %14.10f  %14.10f  %12.10f  %12.10f\n", field_text(field).c_str(),
                    s.rays, s.centroid_y, s.chief_y, s.rms_centroid, s.max_centroid, s.rms_chief, s.max_chief);
        if (poly)
          std::printf("  %-10s  %5d  %12.8f  %12.8f  %14.10f  %14.10f  %12.10f  %12.10f\n", "  (poly)",
                      poly->rays, poly->centroid_y, poly->chief_y, poly->rms_centroid, poly->max_centroid,
                      poly->rms_chief, poly->max_chief);
      }
      extras.push_back(std::move(x));
    }
    if (json) {
      std::cout << out.dump() << '\n';
    } else {
      std::printf("\n  best focus (least RMS about the centroid, same rays) and wavefront error against the "
                  "reference sphere\n  (primary wavelength, paraxial image plane, piston removed):\n");
      std::printf("  %-11s best focus z mm   shift mm      RMS there mm    RMS wavefront waves  P-V waves\n", "field");
      for (std::size_t k = 0; k < extras.size(); ++k) {
        const FieldExtra& x = extras[k];
        std::printf("  %-10s  %16.10f  %12.8f  %14.10f", field_text(file.fields[k]).c_str(), x.focus.z,
                    x.focus.z - conj.z_image, x.focus.rms);
        if (x.wavefront) std::printf("  %19.6f  %9.6f\n", x.wavefront->rms_waves, x.wavefront->peak_to_valley_waves);
        else std::printf("  %19s  %9s   (%s)\n", "-", "-", x.wavefront_error.c_str());
      }
    }
#if SNELL_CLI_HAVE_VIZ
    if (!spot_png.empty() || !layout_png.empty()) {
      const std::string error = write_lens_pictures(file, primary_beams, pupil, spot_figures, spot_png, layout_png);
      if (!error.empty()) {
        std::fprintf(stderr, "snell lens: %s: %s\n", path.c_str(), error.c_str());
        return exit_bad_input;
      }
    }
#endif
  } catch (const InvalidInput& e) {
    std::fprintf(stderr, "snell lens: %s: %s\n", path.c_str(), e.what());
    return exit_usage;
  }
  return exit_ok;
#endif
}

}  // namespace snell::cli
