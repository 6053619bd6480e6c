// snell's own .lens format (snell_lens_file.hpp). data/singlet_nbk7_f100.lens is the shared singlet
// (../shared/data/lenses/singlet_nbk7_f100.json) typed by hand; it must give the JSON's surfaces
// and the reference figures of singlet_nbk7_f100.reference.json to the tolerances of
// lens_file_test.cpp. The writer is checked by round trips that must be bit for bit: the Cooke
// triplet of bench/data (Sellmeier glasses not in the catalogue), the .zmx singlet and the .zmx
// asphere in a model glass. Errors are checked on copies of a small file with one line changed,
// so that the line each message names is known.
#include <snell/core/sequential.hpp>
#include <snell/geometry/lens_file.hpp>
#include <snell/geometry/snell_lens_file.hpp>
#include <snell/geometry/zmx_file.hpp>

#include "../support/singlet_reference.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

std::string data(const std::string& name) { return std::string(SNELL_LENS_TEST_DATA) + "/" + name; }

using snell_test::lenses_dir;

// Bit for bit: every number of every surface, the media's names and their indices across the
// visible (0.4–0.7 µm: inside every medium's range, the model glass's 0.36–1.0 µm included).
void expect_same_lens(const snell::SequentialLens& a, const snell::SequentialLens& b) {
  EXPECT_EQ(a.object_medium.name(), b.object_medium.name());
  for (double wl : {0.4, snell::lambda_d_um, 0.7}) EXPECT_EQ(a.object_medium.index(wl), b.object_medium.index(wl));
  ASSERT_EQ(a.surfaces.size(), b.surfaces.size());
  for (std::size_t i = 0; i < a.surfaces.size(); ++i) {
    const snell::SequentialSurface &s = a.surfaces[i], &t = b.surfaces[i];
    EXPECT_EQ(s.curvature, t.curvature) << "surface " << i + 1;
    EXPECT_EQ(s.conic, t.conic) << "surface " << i + 1;
    EXPECT_EQ(s.thickness, t.thickness) << "surface " << i + 1;
    EXPECT_EQ(s.semi_diameter, t.semi_diameter) << "surface " << i + 1;
    EXPECT_EQ(s.aspheric, t.aspheric) << "surface " << i + 1;
    EXPECT_EQ(s.medium_after.model_name(), std::string(t.medium_after.model_name())) << "surface " << i + 1;
    for (double wl : {0.4, snell::lambda_d_um, 0.7})
      EXPECT_EQ(s.medium_after.index(wl), t.medium_after.index(wl)) << "surface " << i + 1 << " at " << wl;
  }
}

void expect_same_file(const snell::LensFile& a, const snell::LensFile& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.wavelength_um, b.wavelength_um);
  EXPECT_EQ(a.entrance_pupil_diameter, b.entrance_pupil_diameter);
  EXPECT_EQ(a.fields, b.fields);
  EXPECT_EQ(a.stop_surface, b.stop_surface);
  expect_same_lens(a.lens, b.lens);
}


std::string temp(const std::string& name) { return ::testing::TempDir() + "snell_lens_" + name; }

snell::SnellLens round_trip(const snell::SnellLens& z, const std::string& name) {
  const std::string path = temp(name);
  snell::write_snell_lens(z, path);
  return snell::read_snell_lens(path);
}

TEST(SnellLensFile, SingletIsTheNeutralSinglet) {
  const snell::SnellLens z = snell::read_snell_lens(data("singlet_nbk7_f100.lens"));
  const snell::LensFile j = snell::read_neutral_lens(lenses_dir() + "singlet_nbk7_f100.json");
  EXPECT_EQ(z.file.name, j.name);
  // `d` is lambda_d_um, 0.5875618; the JSON's 587.5618 nm divided by 1000 is one rounding away.
  EXPECT_NEAR(z.file.wavelength_um, j.wavelength_um, 1.2e-16);
  EXPECT_EQ(z.file.entrance_pupil_diameter, j.entrance_pupil_diameter);
  EXPECT_EQ(z.file.fields, j.fields);
  EXPECT_EQ(z.file.stop_surface, j.stop_surface);
  ASSERT_EQ(z.wavelengths.size(), 1u);
  EXPECT_EQ(z.wavelengths[0].um, snell::lambda_d_um);
  EXPECT_EQ(z.wavelengths[0].weight, 1.0);
  EXPECT_FALSE(z.f_number);
  // The catalogue's N-BK7 has the JSON's Sellmeier coefficients, and 1/102.4 is 1/102.4.
  ASSERT_EQ(z.file.lens.surfaces.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(z.file.lens.surfaces[i].curvature, j.lens.surfaces[i].curvature);
    EXPECT_EQ(z.file.lens.surfaces[i].thickness, j.lens.surfaces[i].thickness);
    EXPECT_EQ(z.file.lens.surfaces[i].semi_diameter, j.lens.surfaces[i].semi_diameter);
    EXPECT_EQ(z.file.lens.surfaces[i].medium_after.name(), j.lens.surfaces[i].medium_after.name());
    EXPECT_EQ(z.file.lens.surfaces[i].medium_after.index(0.5), j.lens.surfaces[i].medium_after.index(0.5));
  }
}

TEST(SnellLensFile, SingletFiguresMatchTheReference) {
  snell_test::expect_singlet_reference_figures(snell::read_snell_lens_file(data("singlet_nbk7_f100.lens")));
}

TEST(SnellLensFile, CookeTripletRoundTripsBitForBit) {
  const snell::LensFile j = snell::read_neutral_lens(std::string(SNELL_BENCH_DATA) + "/cooke_triplet.json");
  const std::string path = temp("cooke.lens");
  snell::write_snell_lens(j, path);
  const snell::SnellLens back = snell::read_snell_lens(path);
  expect_same_file(j, back.file);
  for (const auto& s : back.file.lens.surfaces) EXPECT_EQ(s.medium_after.valid_range().max_um == 2.5, s.medium_after.name() != "AIR");
  // Written again, the text is the same: the writer is a fixed point of the reader.
  EXPECT_EQ(snell::format_snell_lens(back), snell::format_snell_lens(snell::SnellLens{j, {}, 1, {}}));
  // No temporary file is left beside it.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(path).parent_path()))
    files += e.path().filename().string().rfind("snell_lens_cooke.lens.tmp", 0) == 0;
  EXPECT_EQ(files, 0);
}

// The example of docs/LENS_FILES.md, typed by hand: the JSON's triplet (its wavelength is the JSON's
// 587.5618 nm / 1000, one rounding from `d`; N-SF5 by catalogue name, N-LAK9 as a glass line).
TEST(SnellLensFile, HandTypedCookeTripletIsTheJsonTriplet) {
  const snell::SnellLens z = snell::read_snell_lens(data("cooke_triplet.lens"));
  const snell::LensFile j = snell::read_neutral_lens(std::string(SNELL_BENCH_DATA) + "/cooke_triplet.json");
  ASSERT_EQ(z.wavelengths.size(), 3u);
  EXPECT_EQ(z.primary_wavelength, 2);
  EXPECT_NEAR(z.file.wavelength_um, j.wavelength_um, 1.2e-16);
  EXPECT_EQ(z.file.entrance_pupil_diameter, j.entrance_pupil_diameter);
  EXPECT_EQ(z.file.fields, j.fields);
  EXPECT_EQ(z.file.stop_surface, j.stop_surface);
  ASSERT_EQ(z.file.lens.surfaces.size(), j.lens.surfaces.size());
  for (std::size_t i = 0; i < j.lens.surfaces.size(); ++i) {
    const snell::SequentialSurface &s = z.file.lens.surfaces[i], &t = j.lens.surfaces[i];
    EXPECT_EQ(s.curvature, t.curvature) << "surface " << i + 1;
    EXPECT_EQ(s.thickness, t.thickness) << "surface " << i + 1;
    EXPECT_EQ(s.semi_diameter, t.semi_diameter) << "surface " << i + 1;
    EXPECT_EQ(s.medium_after.name(), t.medium_after.name()) << "surface " << i + 1;
    for (double wl : {0.4, snell::lambda_d_um, 0.7})
      EXPECT_EQ(s.medium_after.index(wl), t.medium_after.index(wl)) << "surface " << i + 1 << " at " << wl;
  }
  const snell::ParaxialFigures a = snell::paraxial(z.file.lens, j.wavelength_um), b = snell::paraxial(j.lens, j.wavelength_um);
  EXPECT_EQ(a.efl, b.efl);
  EXPECT_EQ(a.bfl, b.bfl);
}

TEST(SnellLensFile, ZmxSingletConvertsAndReadsBack) {
  const snell::ZmxLens zmx = snell::read_zmx(std::string(SNELL_LENS_TEST_DATA) + "/singlet_nbk7_f100.zmx");
  const snell::SnellLens back = round_trip({zmx.file, zmx.wavelengths, zmx.primary_wavelength, zmx.f_number}, "zmx.lens");
  expect_same_file(zmx.file, back.file);
  ASSERT_EQ(back.wavelengths.size(), 1u);
  EXPECT_EQ(back.wavelengths[0].um, zmx.wavelengths[0].um);
  snell_test::expect_singlet_reference_figures(back.file);
}

TEST(SnellLensFile, AsphereInModelGlassWithFnumRoundTrips) {
  const snell::ZmxLens zmx = snell::read_zmx(std::string(SNELL_LENS_TEST_DATA) + "/asphere_model_glass_fnum.zmx");
  const snell::SnellLens z{zmx.file, zmx.wavelengths, zmx.primary_wavelength, zmx.f_number};
  const std::string text = snell::format_snell_lens(z);
  EXPECT_NE(text.find(" model 1.6 40\n"), std::string::npos) << text;  // n_d, V_d, not Cauchy terms
  EXPECT_NE(text.find("aperture    fnum 4\n"), std::string::npos) << text;
  const snell::SnellLens back = round_trip(z, "asphere.lens");
  expect_same_lens(zmx.file.lens, back.file.lens);
  EXPECT_EQ(back.file.entrance_pupil_diameter, zmx.file.entrance_pupil_diameter);  // EFL / F, recomputed
  EXPECT_EQ(back.f_number, zmx.f_number);
  ASSERT_EQ(back.wavelengths.size(), zmx.wavelengths.size());
  for (std::size_t i = 0; i < back.wavelengths.size(); ++i) {
    EXPECT_EQ(back.wavelengths[i].um, zmx.wavelengths[i].um);
    EXPECT_EQ(back.wavelengths[i].weight, zmx.wavelengths[i].weight);
  }
  EXPECT_EQ(back.primary_wavelength, zmx.primary_wavelength);
}

std::string write_text(const std::string& name, const std::string& text) {
  const std::string path = temp(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(SnellLensFile, GrammarByExample) {
  const std::string path = write_text("grammar.lens",
                                      "# every kind of column\n"
                                      "snell-lens 1\n"
                                      "name   a test lens   # the comment is not the name\n"
                                      "wavelengths 0.5:0.5  d*:2  C\n"
                                      "aperture fnum 5\n"
                                      "fields 0 -3.5\n"
                                      "glass flint model 1.62 36.4\n"
                                      "glass crown constant 1.5\n"
                                      "glass fancy sellmeier 1 0.01  range 0.4 0.8\n"
                                      "object infinity n=1.0\n"
                                      "  inf      2   n=1.62   5\n"
                                      "  c=0.02   3   flint    6  -1  1e-6 0 2e-10\n"
                                      "stop 0     1   crown\n"
                                      "  -50      4   fancy    0   0\n"
                                      "  -1e2     40  AIR\n"
                                      "image\n"
                                      "# trailing comment\n");
  const snell::SnellLens z = snell::read_snell_lens(path);
  EXPECT_EQ(z.file.name, "a test lens");
  ASSERT_EQ(z.wavelengths.size(), 3u);
  EXPECT_EQ(z.wavelengths[0].um, 0.5);
  EXPECT_EQ(z.wavelengths[0].weight, 0.5);
  EXPECT_EQ(z.wavelengths[1].um, snell::lambda_d_um);
  EXPECT_EQ(z.wavelengths[1].weight, 2);
  EXPECT_EQ(z.wavelengths[2].um, snell::lambda_C_um);
  EXPECT_EQ(z.primary_wavelength, 2);
  EXPECT_EQ(z.file.wavelength_um, snell::lambda_d_um);
  EXPECT_EQ(z.f_number, 5.0);
  EXPECT_EQ(z.file.fields, (std::vector<snell::Field>{snell::Field::angle(0), snell::Field::angle(-3.5)}));
  EXPECT_EQ(z.file.stop_surface, 3);
  EXPECT_EQ(z.file.lens.object_medium.index(0.5), 1.0);
  const auto& s = z.file.lens.surfaces;
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(s[0].curvature, 0);
  EXPECT_EQ(s[0].medium_after.index(0.5), 1.62);
  EXPECT_EQ(s[0].semi_diameter, 5);
  EXPECT_EQ(s[1].curvature, 0.02);
  EXPECT_EQ(s[1].conic, -1);
  EXPECT_EQ(s[1].aspheric, (std::vector<double>{1e-6, 0, 2e-10}));
  EXPECT_EQ(s[1].medium_after.index(snell::lambda_d_um), snell::model_glass(1.62, 36.4).index(snell::lambda_d_um));
  EXPECT_EQ(s[2].curvature, 0);
  EXPECT_EQ(s[2].semi_diameter, 0);
  EXPECT_EQ(s[3].curvature, 1 / -50.0);
  EXPECT_EQ(s[3].medium_after.index(0.5), std::sqrt(1 + 0.25 / (0.25 - 0.01)));
  EXPECT_THROW(s[3].medium_after.index(0.9), snell::InvalidInput);  // its range is 0.4–0.8 µm
  EXPECT_EQ(s[4].curvature, 1 / -100.0);
  EXPECT_EQ(s[4].medium_after.name(), "AIR");
  EXPECT_EQ(z.file.entrance_pupil_diameter, std::fabs(snell::paraxial(z.file.lens, snell::lambda_d_um).efl) / 5);
  // Every form written back reads back the same.
  const snell::SnellLens back = round_trip(z, "grammar_back.lens");
  expect_same_file(z.file, back.file);
  EXPECT_EQ(snell::format_snell_lens(back), snell::format_snell_lens(z));
}

TEST(SnellLensFile, RadiusWithoutAnExactReciprocalIsWrittenAsCurvature) {
  snell::SnellLens z = snell::read_snell_lens(data("singlet_nbk7_f100.lens"));
  // Curvatures whose reciprocal's reciprocal may differ; whichever form is written, it is exact.
  // Unlimited semi-diameters: the steeper of these would cross the back surface inside the glass
  // at the file's 12.7 mm, which the reader refuses.
  for (auto& s : z.file.lens.surfaces) s.semi_diameter = 0;
  for (double c : {0.1, 1.0 / 3, 0.0421709, 7.0e-4, -0.013, 1e-300}) {
    z.file.lens.surfaces[0].curvature = c;
    const snell::SnellLens back = round_trip(z, "curvature.lens");
    EXPECT_EQ(back.file.lens.surfaces[0].curvature, c);
  }
}

// A glass line named like a catalogue glass shadows it; the writer keeps both apart.
TEST(SnellLensFile, ShadowedCatalogueNameRoundTrips) {
  snell::SnellLens z = snell::read_snell_lens(data("singlet_nbk7_f100.lens"));
  z.file.lens.surfaces.push_back(z.file.lens.surfaces[0]);  // catalogue N-BK7
  z.file.lens.surfaces.push_back(z.file.lens.surfaces[1]);
  z.file.lens.surfaces[0].medium_after =
      snell::Medium::sellmeier("N-BK7", {1.0, 0.2}, {0.006, 0.02}, {0.3, 2.5}, "not SCHOTT's");
  const std::string text = snell::format_snell_lens(z);
  const snell::SnellLens back = round_trip(z, "shadow.lens");
  expect_same_lens(z.file.lens, back.file.lens);
  EXPECT_NE(back.file.lens.surfaces[0].medium_after.index(0.5), back.file.lens.surfaces[2].medium_after.index(0.5)) << text;
}

std::string message(const std::string& path) {
  try {
    snell::read_snell_lens(path);
  } catch (const snell::InvalidInput& e) {
    return e.what();
  }
  return "(no error)";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

// The singlet with the line starting with `prefix` replaced by `replacement` (removed when empty);
// *line is that line's number.
std::string variant(const std::string& name, const std::string& prefix, const std::string& replacement, int* line = nullptr) {
  const std::string base =
      "snell-lens 1\n"                      // 1
      "name singlet\n"                      // 2
      "units mm\n"                          // 3
      "wavelengths d\n"                     // 4
      "aperture epd 10\n"                   // 5
      "fields 0 5\n"                        // 6
      "object infinity\n"                   // 7
      "stop 102.4 3.6 N-BK7 12.7\n"         // 8
      "     -102.4 98.8 air 12.7\n"         // 9
      "image\n";                            // 10
  std::istringstream in(base);
  std::string out, l;
  int n = 0;
  bool found = false;
  while (std::getline(in, l)) {
    ++n;
    if (!found && l.rfind(prefix, 0) == 0) {
      found = true;
      if (line) *line = n;
      if (!replacement.empty()) out += replacement + "\n";
    } else {
      out += l + "\n";
    }
  }
  if (!found) throw std::runtime_error("variant: no line starts with " + prefix);
  return write_text(name, out);
}

TEST(SnellLensFile, ErrorsNameTheFileAndLine) {
  int line = 0;
  auto at = [&](const std::string& p) { return p + ":" + std::to_string(line) + ": "; };
  std::string p = variant("unknown.lens", "units", "colour blue", &line);
  EXPECT_CONTAINS(message(p), at(p) + "unknown keyword 'colour'");
  p = variant("number.lens", "stop", "stop 10x2.4 3.6 N-BK7 12.7", &line);
  EXPECT_CONTAINS(message(p), at(p) + "surface 1 radius: '10x2.4' is not a finite number");
  p = variant("nan.lens", "fields", "fields 0 nan", &line);
  EXPECT_CONTAINS(message(p), at(p) + "fields: 'nan' is not a finite number");
  p = variant("material.lens", "stop", "stop 102.4 3.6 UNOBTAINIUM 12.7", &line);
  EXPECT_CONTAINS(message(p), at(p) + "unknown material 'UNOBTAINIUM'");
  p = variant("noaperture.lens", "aperture", "");
  EXPECT_CONTAINS(message(p), p + ": no aperture");
  p = variant("negative.lens", "     -102.4", "     -102.4 98.8 air -12.7", &line);
  EXPECT_CONTAINS(message(p), at(p) + "surface 2: semi-diameter -12.7 is negative");
  p = variant("twostops.lens", "     -102.4", "stop -102.4 98.8 air 12.7", &line);
  EXPECT_CONTAINS(message(p), at(p) + "a second stop (the first is surface 1, line 8)");
  p = variant("few.lens", "     -102.4", "     -102.4 98.8", &line);
  EXPECT_CONTAINS(message(p), at(p) + "surface 2: 2 column(s)");
  p = variant("many.lens", "     -102.4", "     -102.4 98.8 air 12.7 0 1 2 3 4 5 6 7 8", &line);
  EXPECT_CONTAINS(message(p), at(p) + "surface 2: 13 column(s)");
  p = variant("header.lens", "snell-lens", "snell-lens 2", &line);
  EXPECT_CONTAINS(message(p), at(p) + "snell-lens: only version 1");
  p = variant("noheader.lens", "snell-lens", "");
  EXPECT_CONTAINS(message(p), p + ":1: expected the header 'snell-lens 1' first");
  p = variant("units.lens", "units", "units in", &line);
  EXPECT_CONTAINS(message(p), at(p) + "units: only 'units mm'");
  p = variant("twice.lens", "units", "fields 1", &line);
  EXPECT_CONTAINS(message(p), p + ":6: 'fields' given twice (first on line 3)");
  p = variant("primary.lens", "wavelengths", "wavelengths F d C", &line);
  EXPECT_CONTAINS(message(p), at(p) + "wavelengths: several wavelengths and none marked primary");
  p = variant("twoprimaries.lens", "wavelengths", "wavelengths F* d C*", &line);
  EXPECT_CONTAINS(message(p), at(p) + "wavelengths: two primaries");
  p = variant("wavelength.lens", "wavelengths", "wavelengths q", &line);
  EXPECT_CONTAINS(message(p), at(p) + "wavelengths: 'q' is not a wavelength");
  p = variant("nowave.lens", "wavelengths", "");
  EXPECT_CONTAINS(message(p), p + ": no 'wavelengths' line");
  p = variant("aperture.lens", "aperture", "aperture na 0.1", &line);
  EXPECT_CONTAINS(message(p), at(p) + "aperture: write 'aperture epd D'");
  p = variant("object.lens", "object", "object far", &line);
  EXPECT_CONTAINS(message(p), at(p) + "object distance: 'far' is not");
  p = variant("heights.lens", "fields", "fields height 0 2", &line);
  EXPECT_CONTAINS(message(p), at(p) + "fields height: an object at infinity has field angles, not heights");
  p = variant("noimage.lens", "image", "");
  EXPECT_CONTAINS(message(p), p + ":9: the file ends inside the surface table: no 'image' line");
  p = variant("keyword_in_table.lens", "     -102.4", "fields 3", &line);
  EXPECT_CONTAINS(message(p), at(p) + "surface 2: 2 column(s)");
  EXPECT_CONTAINS(message(p), "is 'fields' a keyword?");
  p = variant("after.lens", "image", "image\nfields 3", &line);
  EXPECT_CONTAINS(message(p), p + ":11: 'fields' after 'image' (line 10)");
  p = variant("glass.lens", "object", "glass g model 0.5 30\nobject infinity", &line);
  EXPECT_CONTAINS(message(p), at(p) + "glass g: model_glass: n_d = 0.5");
  p = variant("sellmeier.lens", "object", "glass g sellmeier 1 2 3\nobject infinity", &line);
  EXPECT_CONTAINS(message(p), at(p) + "glass g sellmeier: needs B1");
  EXPECT_CONTAINS(message("/nonexistent/lens.lens"), "/nonexistent/lens.lens: cannot read");
}

TEST(SnellLensFile, WriteFailsOnAnUnwritablePathAndForCiddorAir) {
  const snell::SnellLens z = snell::read_snell_lens(data("singlet_nbk7_f100.lens"));
  try {
    snell::write_snell_lens(z, "/nonexistent/dir/out.lens");
    ADD_FAILURE() << "no error";
  } catch (const snell::InvalidInput& e) {
    EXPECT_CONTAINS(e.what(), "/nonexistent/dir/out.lens: cannot write");
  }
  snell::SnellLens air = z;
  air.file.lens.surfaces[1].medium_after = snell::Medium::air();
  EXPECT_THROW(snell::format_snell_lens(air), snell::InvalidInput);
}

}  // namespace

namespace {

TEST(SnellLensFile, AFiniteObjectWithHeightsReadsAndWritesBack) {
  // 'object 250' puts the object plane 250 mm before surface 1; 'fields height …' are object
  // heights in mm. Written back, both read the same, bit for bit.
  const std::string path = variant("finite.lens", "object", "object 250");
  std::string text;
  {
    std::ifstream in(path);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  text.replace(text.find("fields 0 5"), 10, "fields height 0 2.5");
  std::ofstream(path) << text;
  const snell::SnellLens a = snell::read_snell_lens(path);
  EXPECT_EQ(a.file.lens.object_distance, 250);
  EXPECT_EQ(a.file.fields, (std::vector<snell::Field>{snell::Field::object_height(0), snell::Field::object_height(2.5)}));
  const std::string again = ::testing::TempDir() + "finite_again.lens";
  snell::write_snell_lens(a, again);
  const snell::SnellLens b = snell::read_snell_lens(again);
  EXPECT_EQ(b.file.lens.object_distance, 250);
  EXPECT_EQ(b.file.fields, a.file.fields);
}

}  // namespace

namespace {

// Field weights as the wavelengths' are written: VALUE:WEIGHT (default 1), read into
// LensFile::field_weights and written back (only when not 1), bit for bit.
TEST(SnellLensFile, FieldWeightsAreReadAndWrittenBack) {
  EXPECT_EQ(snell::read_snell_lens(variant("w1.lens", "fields", "fields 0 5")).file.field_weights,
            (std::vector<double>{1, 1}));
  const snell::SnellLens a = snell::read_snell_lens(variant("w.lens", "fields", "fields 0:0.3 5:2.5"));
  EXPECT_EQ(a.file.fields, (std::vector<snell::Field>{snell::Field::angle(0), snell::Field::angle(5)}));
  EXPECT_EQ(a.file.field_weights, (std::vector<double>{0.3, 2.5}));
  EXPECT_CONTAINS(snell::format_snell_lens(a), "fields      0:0.3 5:2.5\n");
  EXPECT_EQ(round_trip(a, "w_again.lens").file.field_weights, a.file.field_weights);
}

TEST(SnellLensFile, BadFieldWeightsNameTheFileAndLine) {
  int line = 0;
  auto at = [&](const std::string& p) { return p + ":" + std::to_string(line) + ": "; };
  std::string p = variant("wneg.lens", "fields", "fields 0 5:-1", &line);
  EXPECT_CONTAINS(message(p), at(p) + "fields: weight '-1' of '5:-1' is not a finite number >= 0");
  p = variant("wnan.lens", "fields", "fields 0:nan 5", &line);
  EXPECT_CONTAINS(message(p), at(p) + "fields: weight 'nan' of '0:nan' is not a finite number >= 0");
  p = variant("wvalue.lens", "fields", "fields 0 x:1", &line);
  EXPECT_CONTAINS(message(p), at(p) + "fields: 'x' is not a finite number");
}

}  // namespace
