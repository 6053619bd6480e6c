#pragma once
// The shared singlet's reference figures (needs ../shared/data/lenses/singlet_nbk7_f100.json and
// singlet_nbk7_f100.reference.json, from two independent lens programs that agree to 1e-12
// relative, paraxial to 1e-15), for every test of a lens reader that must reproduce them.
#include <snell/core/lens_analysis.hpp>
#include <snell/core/sequential.hpp>
#include <snell/geometry/lens_file.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace snell_test {

inline std::string lenses_dir() {
  const char* dir = std::getenv("SNELL_SHARED_DATA");
  return std::string(dir ? dir : SNELL_SHARED_DATA) + "/lenses/";
}

inline nlohmann::json singlet_reference() {
  const std::string path = lenses_dir() + "singlet_nbk7_f100.reference.json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("needs " + path);
  return nlohmann::json::parse(in);
}

// Relative tolerances of issue 5: paraxial figures 1e-12 (the references agree to 1e-15;
// snell's y–nu trace rounds a dozen times, ~1e-15), spot radii 1e-9 (1,261 real rays, each
// traced to ~1e-15 mm, against radii of ~0.01 mm).
inline constexpr double kParaxial = 1e-12, kSpot = 1e-9;

/// EFL, BFL and the paraxial image of f against the reference.
inline void expect_singlet_paraxial(const snell::LensFile& f) {
  const auto ref = singlet_reference();
  const snell::ParaxialFigures p = snell::paraxial(f.lens, f.wavelength_um);
  const double efl = ref.at("efl_mm"), bfl = ref.at("bfl_mm"), z = ref.at("z_paraxial_image_mm");
  EXPECT_NEAR(p.efl, efl, kParaxial * efl);
  EXPECT_NEAR(p.bfl, bfl, kParaxial * bfl);
  EXPECT_NEAR(p.z_image, z, kParaxial * z);
}

/// The hexapolar 20-ring spot figures of every field of f (0° and 5°) against the reference.
inline void expect_singlet_spots(const snell::LensFile& f) {
  const auto ref = singlet_reference();
  const snell::ParaxialFigures p = snell::paraxial(f.lens, f.wavelength_um);
  const auto pupil = snell::with_unit_weights(snell::hexapolar(20));
  for (const snell::Field& f_field : f.fields) {
    ASSERT_EQ(f_field.kind, snell::Field::Kind::angle);
    const double field = f_field.value;
    const auto& r = ref.at("spots").at(field == 0 ? "0.0" : "5.0").at("hexapolar_20_rings");
    const snell::Beam beam(f.lens, f.wavelength_um, f_field, f.entrance_pupil_diameter,
                           {.stop_surface = f.stop_surface});
    const snell::SpotFigures s = snell::spot(f.lens, beam, pupil, p.z_image);
    EXPECT_EQ(s.rays, r.at("n_rays").get<int>());
    for (const auto& [name, got] : {std::pair{"rms_radius_centroid_mm", s.rms_centroid},
                                    {"max_radius_centroid_mm", s.max_centroid},
                                    {"rms_radius_chief_mm", s.rms_chief},
                                    {"max_radius_chief_mm", s.max_chief}}) {
      const double want = r.at(name).get<double>();
      EXPECT_NEAR(got, want, kSpot * want) << "field " << field << ": " << name;
    }
    const double cy = r.at("centroid_y_mm"), chy = r.at("chief_y_mm");
    EXPECT_NEAR(s.centroid_y, cy, kSpot * std::max(1.0, std::fabs(cy))) << field;
    EXPECT_NEAR(s.chief_y, chy, kSpot * std::max(1.0, std::fabs(chy))) << field;
  }
}

/// Everything a reader of the singlet must reproduce: the glass index at the d line (the
/// Sellmeier sum rounds about ten times: within 2 ulps, 4.5e-16), both fields, the paraxial and
/// the spot figures.
inline void expect_singlet_reference_figures(const snell::LensFile& f) {
  EXPECT_NEAR(f.lens.surfaces[0].medium_after.index(f.wavelength_um),
              singlet_reference().at("n_N-BK7").get<double>(), 4.5e-16);
  ASSERT_EQ(f.fields.size(), 2u);
  expect_singlet_paraxial(f);
  expect_singlet_spots(f);
}

}  // namespace snell_test
