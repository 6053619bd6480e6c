// The Zemax .zmx reader (zmx_file.hpp). data/singlet_nbk7_f100.zmx is the shared singlet
// (../shared/data/lenses/singlet_nbk7_f100.json) written by hand as Zemax would write it; it must
// give the same SequentialLens as the neutral reader and the reference figures of
// singlet_nbk7_f100.reference.json to the tolerances of lens_file_test.cpp. Errors are checked on
// copies of it with one line changed, so that the line each message names is known. The writer
// (write_zmx) is checked by round trips that must be bit for bit.
#include <snell/core/error.hpp>
#include <snell/core/sequential.hpp>
#include <snell/geometry/lens_file.hpp>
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

std::string data(const std::string& name) { return std::string(SNELL_ZMX_TEST_DATA) + "/" + name; }

using snell_test::lenses_dir;

void expect_same_lens(const snell::SequentialLens& a, const snell::SequentialLens& b) {
  ASSERT_EQ(a.surfaces.size(), b.surfaces.size());
  for (double wl : {0.4, snell::lambda_d_um, 1.0})
    EXPECT_EQ(a.object_medium.index(wl), b.object_medium.index(wl));
  for (std::size_t i = 0; i < a.surfaces.size(); ++i) {
    const snell::SequentialSurface &s = a.surfaces[i], &t = b.surfaces[i];
    // 9.765625e-3 (the .zmx) and 1/102.4 (the JSON's radius) are the same double.
    EXPECT_EQ(s.curvature, t.curvature) << "surface " << i + 1;
    EXPECT_EQ(s.conic, t.conic) << "surface " << i + 1;
    EXPECT_EQ(s.thickness, t.thickness) << "surface " << i + 1;
    EXPECT_EQ(s.semi_diameter, t.semi_diameter) << "surface " << i + 1;
    EXPECT_EQ(s.medium_after.name(), t.medium_after.name()) << "surface " << i + 1;
    // The catalogue's N-BK7 has the JSON's Sellmeier coefficients: the same index, bit for bit.
    for (double wl : {0.4, snell::lambda_d_um, 1.0})
      EXPECT_EQ(s.medium_after.index(wl), t.medium_after.index(wl)) << "surface " << i + 1 << " at " << wl;
  }
}


TEST(ZmxFile, SingletIsTheNeutralSinglet) {
  const snell::LensFile z = snell::read_zmx_lens(data("singlet_nbk7_f100.zmx"));
  const snell::LensFile j = snell::read_neutral_lens(lenses_dir() + "singlet_nbk7_f100.json");
  EXPECT_EQ(z.name, j.name);
  // The .zmx says 5.875618E-1 µm, the JSON 587.5618 nm, divided by 1000: one rounding apart.
  EXPECT_NEAR(z.wavelength_um, j.wavelength_um, 1.2e-16);
  EXPECT_EQ(z.entrance_pupil_diameter, j.entrance_pupil_diameter);
  EXPECT_EQ(z.fields, j.fields);
  EXPECT_EQ(z.stop_surface, j.stop_surface);
  expect_same_lens(z.lens, j.lens);
}

TEST(ZmxFile, SingletFiguresMatchTheReference) {
  snell_test::expect_singlet_reference_figures(snell::read_zmx_lens(data("singlet_nbk7_f100.zmx")));
}

TEST(ZmxFile, WavelengthsFieldsAndMetadata) {
  const snell::ZmxLens z = snell::read_zmx(data("singlet_nbk7_f100.zmx"));
  // FTYP 0 0 2 1: two fields of the twelve YFLN values, one of the three WAVM lines.
  ASSERT_EQ(z.wavelengths.size(), 1u);
  EXPECT_EQ(z.wavelengths[0].um, 0.5875618);
  EXPECT_EQ(z.wavelengths[0].weight, 1.0);
  EXPECT_EQ(z.primary_wavelength, 1);
  EXPECT_FALSE(z.f_number);
  for (const snell::SequentialSurface& s : z.file.lens.surfaces) EXPECT_TRUE(s.aspheric.empty());
}

TEST(ZmxFile, Utf16CopyReadsTheSame) {
  const snell::LensFile a = snell::read_zmx_lens(data("singlet_nbk7_f100.zmx"));
  const snell::LensFile b = snell::read_zmx_lens(data("singlet_nbk7_f100_utf16.zmx"));
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.wavelength_um, b.wavelength_um);
  EXPECT_EQ(a.entrance_pupil_diameter, b.entrance_pupil_diameter);
  EXPECT_EQ(a.fields, b.fields);
  EXPECT_EQ(a.stop_surface, b.stop_surface);
  expect_same_lens(a.lens, b.lens);
  snell_test::expect_singlet_reference_figures(b);
}

std::string singlet_text();

TEST(ZmxFile, Utf16BigEndianAndWithoutBomReadTheSame) {
  const snell::LensFile a = snell::read_zmx_lens(data("singlet_nbk7_f100.zmx"));
  const std::string text = singlet_text();
  for (const bool big_endian : {true, false}) {
    std::string bytes = big_endian ? std::string("\xFE\xFF") : std::string();  // LE: no BOM
    for (const char c : text) {
      if (big_endian) bytes += '\0';
      bytes += c;
      if (!big_endian) bytes += '\0';
    }
    const std::string path = ::testing::TempDir() + (big_endian ? "be.zmx" : "le_no_bom.zmx");
    std::ofstream(path, std::ios::binary) << bytes;
    const snell::LensFile b = snell::read_zmx_lens(path);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.fields, b.fields);
    expect_same_lens(a.lens, b.lens);
  }
}

// ---- copies of the singlet with one line changed --------------------------------------------------

std::string singlet_text() {
  std::ifstream in(data("singlet_nbk7_f100.zmx"));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The singlet with the first line starting (after indentation) with `from` replaced by `to` (or
// removed when `to` is empty); *line gets its 1-based number.
std::string variant(const std::string& name, const std::string& from, const std::string& to, int* line = nullptr) {
  std::istringstream in(singlet_text());
  std::ostringstream out;
  std::string l;
  int n = 0;
  bool done = false;
  while (std::getline(in, l)) {
    ++n;
    const auto first = l.find_first_not_of(' ');
    if (!done && first != std::string::npos && l.compare(first, from.size(), from) == 0) {
      done = true;
      if (line) *line = n;
      if (!to.empty()) out << l.substr(0, first) << to << '\n';
      continue;
    }
    out << l << '\n';
  }
  EXPECT_TRUE(done) << "no line starts with " << from;
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << out.str();
  return path;
}

std::string message(const std::string& path) {
  try {
    snell::read_zmx_lens(path);
  } catch (const snell::InvalidInput& e) {
    return e.what();
  }
  return "no exception";
}

#define EXPECT_CONTAINS(haystack, needle) EXPECT_NE((haystack).find(needle), std::string::npos) << (haystack)

TEST(ZmxFile, FnumGivesTheEntrancePupilFromTheParaxialEfl) {
  const snell::LensFile j = snell::read_neutral_lens(lenses_dir() + "singlet_nbk7_f100.json");
  const double efl = snell::paraxial(j.lens, j.wavelength_um).efl;
  std::ostringstream fnum;
  fnum.precision(17);
  fnum << "FNUM " << efl / 10 << " 0";
  const snell::ZmxLens z = snell::read_zmx(variant("fnum.zmx", "ENPD", fnum.str()));
  ASSERT_TRUE(z.f_number);
  // EPD = EFL / (EFL / 10): two roundings from 10.
  EXPECT_NEAR(z.file.entrance_pupil_diameter, 10.0, 4 * 10.0 * 1.1e-16);
  snell_test::expect_singlet_reference_figures(z.file);
}

TEST(ZmxFile, ModelGlassReproducesNdAndVd) {
  const snell::Medium g = snell::model_glass(1.6, 40);
  // n_d: A + B/λ_d² with A = n_d − B/λ_d², a few roundings; V_d: a ratio of differences of
  // indices ~1.6 that differ by 0.015, so ~1e-16 / 0.015 relative.
  EXPECT_NEAR(g.index_d(), 1.6, 4.5e-16);
  EXPECT_NEAR(g.abbe_number(), 40.0, 40.0 * 1e-13);
  EXPECT_EQ(g.valid_range().min_um, 0.36);
  EXPECT_EQ(g.valid_range().max_um, 1.0);
  const snell::Medium flat = snell::model_glass(1.5, 0);  // V_d = 0: no dispersion
  EXPECT_TRUE(flat.is_constant());
  EXPECT_EQ(flat.index(0.4), 1.5);
  EXPECT_THROW(snell::model_glass(0.5, 40), snell::InvalidInput);
  EXPECT_THROW(snell::model_glass(1.5, -1), snell::InvalidInput);
  // In a file, the same glass.
  const snell::LensFile f =
      snell::read_zmx_lens(variant("model.zmx", "GLAS", "GLAS ___BLANK 1 0 1.5168 64.17 0 0 0 0 0 0"));
  EXPECT_NEAR(f.lens.surfaces[0].medium_after.index_d(), 1.5168, 4.5e-16);
  EXPECT_NEAR(f.lens.surfaces[0].medium_after.abbe_number(), 64.17, 64.17 * 1e-13);
}

TEST(ZmxFile, OlderStyleAsphereInModelGlassWithFnum) {
  const std::string path = data("asphere_model_glass_fnum.zmx");
  const snell::ZmxLens z = snell::read_zmx(path);
  EXPECT_EQ(z.file.name, "asphere in model glass, F/4");
  ASSERT_EQ(z.wavelengths.size(), 3u);
  EXPECT_EQ(z.wavelengths[1].um, 0.5875618);
  EXPECT_EQ(z.wavelengths[1].weight, 2.0);
  EXPECT_EQ(z.primary_wavelength, 2);
  EXPECT_EQ(z.file.wavelength_um, 0.5875618);
  EXPECT_EQ(z.file.fields, (std::vector<snell::Field>{snell::Field::angle(0), snell::Field::angle(3.5)}));
  EXPECT_EQ(z.file.stop_surface, 1);
  ASSERT_EQ(z.file.lens.surfaces.size(), 2u);
  const snell::SequentialSurface& s = z.file.lens.surfaces[0];
  EXPECT_EQ(s.curvature, 0.02);
  EXPECT_EQ(s.conic, -0.5);
  EXPECT_EQ(s.thickness, 5.0);
  EXPECT_EQ(s.semi_diameter, 0.0);  // DIAM … 0: automatic, limits nothing
  EXPECT_EQ(z.file.lens.surfaces[1].semi_diameter, 10.0);  // DIAM 10 1: fixed
  EXPECT_NEAR(s.medium_after.index_d(), 1.6, 4.5e-16);
  EXPECT_EQ(z.file.lens.surfaces[1].medium_after.name(), "AIR");
  // PARM 2 and 3 are A4 and A6 (PARM 1, the r² term, is 0 in the file).
  EXPECT_EQ(s.aspheric, (std::vector<double>{-1.5e-6, 2.5e-10}));
  EXPECT_TRUE(z.file.lens.surfaces[1].aspheric.empty());
  ASSERT_TRUE(z.f_number);
  EXPECT_EQ(*z.f_number, 4.0);
  const double efl = snell::paraxial(z.file.lens, z.file.wavelength_um).efl;
  EXPECT_NEAR(z.file.entrance_pupil_diameter, efl / 4, 1e-15 * efl);
  // The asphere is traced: a marginal ray meets surface 1 where its sag has the aspheric terms.
  const double h = 0.9 * z.file.entrance_pupil_diameter / 2;
  const snell::RealRay ray =
      snell::trace_real_ray(z.file.lens, z.file.wavelength_um, {0, h, -1}, {0, 0, 1}, 100);
  EXPECT_EQ(ray.fate, snell::RayFate::arrived);
  const snell::SequentialLens conic_only = [&] {
    snell::SequentialLens l = z.file.lens;
    l.surfaces[0].aspheric.clear();
    return l;
  }();
  const snell::RealRay plain = snell::trace_real_ray(conic_only, z.file.wavelength_um, {0, h, -1}, {0, 0, 1}, 100);
  EXPECT_GT(std::abs(ray.point.y - plain.point.y), 1e-6);  // the aspheric terms bend it
}

TEST(ZmxFile, ErrorsNameTheFileAndLine) {
  int line = 0;
  std::string p = variant("unknown.zmx", "PICB", "XYZ 1 2", &line);
  EXPECT_CONTAINS(message(p), p + ":" + std::to_string(line) + ": unknown keyword 'XYZ'");
  p = variant("number.zmx", "CURV 9.765625E-3", "CURV 9.7x5E-3 0 0 0 0 \"\"", &line);
  EXPECT_CONTAINS(message(p), p + ":" + std::to_string(line) + ": CURV: '9.7x5E-3' is not a finite number");
  p = variant("missing.zmx", "SURF 2", "SURF 3", &line);
  EXPECT_CONTAINS(message(p), p + ":" + std::to_string(line) + ": SURF 3 follows SURF 1: expected SURF 2");
  p = variant("inches.zmx", "UNIT", "UNIT IN X W X CM MR CPMM", &line);
  EXPECT_CONTAINS(message(p), p + ":" + std::to_string(line) + ": UNIT IN: only lens units MM are read");
  p = variant("glass.zmx", "GLAS", "GLAS UNOBTAINIUM 0 0 1.5 60", &line);
  EXPECT_CONTAINS(message(p), p + ":" + std::to_string(line) + ": GLAS: unknown glass 'UNOBTAINIUM'");
  p = variant("type.zmx", "TYPE STANDARD", "TYPE TOROIDAL", &line);
  EXPECT_CONTAINS(message(p), p + ":" + std::to_string(line) + ": surface type 'TOROIDAL' is not read");
  p = variant("heights.zmx", "FTYP", "FTYP 1 0 2 3 0 0 0", &line);
  EXPECT_CONTAINS(message(p), p + ":" + std::to_string(line) + ": FTYP 1 (object heights) with the object at infinity");
  p = variant("paraxial_height.zmx", "FTYP", "FTYP 2 0 2 3 0 0 0", &line);
  EXPECT_CONTAINS(message(p), p + ":" + std::to_string(line) + ": FTYP 2: only field types 0 (angle in degrees) and 1");
  p = variant("xfield.zmx", "XFLN", "XFLN 0 1 0", &line);
  EXPECT_CONTAINS(message(p), p + ":" + std::to_string(line) + ": XFLN: field 2 has x angle 1");
  // GLAS MIRROR is read now (mirror_lens_file_test.cpp has its errors): surface 1 becomes a mirror
  // in air, the medium before it, with the air gap 3.6 towards −z.
  p = variant("mirror.zmx", "GLAS", "GLAS MIRROR 0 0", &line);
  EXPECT_EQ(message(p), "no exception");
  EXPECT_TRUE(snell::read_zmx_lens(p).lens.surfaces[0].mirror);
  p = variant("mode.zmx", "MODE", "MODE NSC", &line);
  EXPECT_CONTAINS(message(p), p + ":" + std::to_string(line) + ": MODE NSC");
  p = variant("nodisz.zmx", "DISZ 3.6", "");
  EXPECT_CONTAINS(message(p), p + ":43: SURF 1 has no DISZ");
  p = variant("parm.zmx", "SLAB 3", "PARM 2 1e-6", &line);
  EXPECT_CONTAINS(message(p), p + ":" + std::to_string(line) + ": PARM 2 = 1e-06: a STANDARD surface");
  p = variant("noaperture.zmx", "ENPD", "");
  EXPECT_CONTAINS(message(p), p + ": no aperture");
  p = variant("nowave.zmx", "FTYP", "FTYP 0 0 2 4 0 0 0");
  EXPECT_CONTAINS(message(p), p + ": FTYP says 4 wavelengths but 3 are given");
  EXPECT_CONTAINS(message("/nonexistent/lens.zmx"), "/nonexistent/lens.zmx: cannot read");
}

}  // namespace

namespace {

TEST(ZmxFile, AFiniteObjectWithObjectHeights) {
  // DISZ on SURF 0 is the object distance, FTYP 1 makes the YFLN values object heights (mm): the
  // singlet at 500 mm with heights 0 and 5 mm.
  std::string text = singlet_text();
  const auto swap = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  swap("DISZ INFINITY", "DISZ 500");
  swap("FTYP 0 0 2", "FTYP 1 0 2");
  const std::string path = ::testing::TempDir() + "finite_object.zmx";
  std::ofstream(path) << text;
  const snell::LensFile f = snell::read_zmx_lens(path);
  EXPECT_EQ(f.lens.object_distance, 500);
  EXPECT_EQ(f.fields, (std::vector<snell::Field>{snell::Field::object_height(0), snell::Field::object_height(5)}));
}

}  // namespace

// ---- write_zmx: read_zmx(write_zmx(x)) == x, bit for bit ---------------------------------------

namespace {

std::string temp(const std::string& name) { return ::testing::TempDir() + "snell_zmx_" + name; }

// Every number of every surface bit for bit, the media's names and indices, and the system data.
void expect_same_zmx(const snell::ZmxLens& a, const snell::ZmxLens& b) {
  EXPECT_EQ(a.file.name, b.file.name);
  EXPECT_EQ(a.file.wavelength_um, b.file.wavelength_um);
  EXPECT_EQ(a.file.entrance_pupil_diameter, b.file.entrance_pupil_diameter);
  EXPECT_EQ(a.file.fields, b.file.fields);
  EXPECT_EQ(a.file.stop_surface, b.file.stop_surface);
  EXPECT_EQ(a.file.lens.object_distance, b.file.lens.object_distance);
  EXPECT_EQ(a.f_number, b.f_number);
  EXPECT_EQ(a.primary_wavelength, b.primary_wavelength);
  ASSERT_EQ(a.wavelengths.size(), b.wavelengths.size());
  for (std::size_t i = 0; i < a.wavelengths.size(); ++i) {
    EXPECT_EQ(a.wavelengths[i].um, b.wavelengths[i].um);
    EXPECT_EQ(a.wavelengths[i].weight, b.wavelengths[i].weight);
  }
  expect_same_lens(a.file.lens, b.file.lens);
  for (std::size_t i = 0; i < a.file.lens.surfaces.size(); ++i) {
    EXPECT_EQ(a.file.lens.surfaces[i].aspheric, b.file.lens.surfaces[i].aspheric) << "surface " << i + 1;
    EXPECT_EQ(a.file.lens.surfaces[i].medium_after.model_name(),
              std::string(b.file.lens.surfaces[i].medium_after.model_name())) << "surface " << i + 1;
  }
}

snell::ZmxLens round_trip(const snell::ZmxLens& z, const std::string& name) {
  const std::string path = temp(name);
  snell::write_zmx(z, path);
  return snell::read_zmx(path);
}

}  // namespace

TEST(ZmxWrite, SingletRoundTripsBitForBit) {
  const snell::ZmxLens z = snell::read_zmx(data("singlet_nbk7_f100.zmx"));
  const snell::ZmxLens back = round_trip(z, "singlet.zmx");
  expect_same_zmx(z, back);
  // Written again, the text is the same: the writer is a fixed point of the reader.
  EXPECT_EQ(snell::format_zmx(back), snell::format_zmx(z));
  // No temporary file is left beside it.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(temp("singlet.zmx")).parent_path()))
    files += e.path().filename().string().rfind("snell_zmx_singlet.zmx.tmp", 0) == 0;
  EXPECT_EQ(files, 0);
}

TEST(ZmxWrite, AsphereInModelGlassWithFnumRoundTripsBitForBit) {
  const snell::ZmxLens z = snell::read_zmx(data("asphere_model_glass_fnum.zmx"));
  ASSERT_FALSE(z.file.lens.surfaces.front().aspheric.empty() && z.file.lens.surfaces.back().aspheric.empty());
  const snell::ZmxLens back = round_trip(z, "asphere.zmx");
  expect_same_zmx(z, back);
  EXPECT_NE(snell::format_zmx(z).find("EVENASPH"), std::string::npos);
  EXPECT_NE(snell::format_zmx(z).find("FNUM"), std::string::npos);
}

// A curvature that no short decimal gives (1/R for an awkward R, and a design's output) survives;
// a constant index and a finite object with object heights too.
TEST(ZmxWrite, AwkwardCurvatureConstantIndexAndFiniteObject) {
  snell::ZmxLens z = snell::read_zmx(data("singlet_nbk7_f100.zmx"));
  z.file.lens.surfaces[0].curvature = 1 / 97.123456789012345;
  z.file.lens.surfaces[1].curvature = -0.0098765432109876543;
  z.file.lens.surfaces[1].conic = -2.2500000000000004;
  z.file.lens.surfaces[0].medium_after = snell::Medium::constant(1.5, "model n_d 1.5 V_d 0");
  z.file.lens.object_distance = 300;
  z.file.fields = {snell::Field::object_height(0), snell::Field::object_height(12.5)};
  expect_same_zmx(z, round_trip(z, "awkward.zmx"));
}

// The Cooke triplet of bench/data: N-SF5 is the catalogue's and is written by name; N-LAK9 is
// not in snell's catalogue, so the writer refuses it, naming it (a .zmx names glasses, it holds
// no formula). With N-LAK9 as the model glass of its n_d and V_d, the rest round trips bit for bit.
TEST(ZmxWrite, CookeTripletRefusesAGlassItCannotNameAndRoundTripsWithAModelGlass) {
  snell::ZmxLens z;
  z.file = snell::read_neutral_lens(std::string(SNELL_BENCH_DATA) + "/cooke_triplet.json");
  try {
    snell::format_zmx(z);
    ADD_FAILURE() << "N-LAK9 (not in the catalogue) was written";
  } catch (const snell::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("surface 1: medium 'N-LAK9'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot be named in a .zmx"), std::string::npos) << e.what();
  }
  for (snell::SequentialSurface& s : z.file.lens.surfaces)
    if (s.medium_after.name() == "N-LAK9") s.medium_after = snell::model_glass(1.691, 54.71);
  const std::string text = snell::format_zmx(z);
  EXPECT_NE(text.find("GLAS N-SF5 "), std::string::npos);
  EXPECT_NE(text.find("GLAS ___BLANK 1 0 1.691 54.71 "), std::string::npos);
  snell::ZmxLens back = round_trip(z, "cooke.zmx");
  // The JSON has one wavelength; the .zmx says it as WAVM 1 with weight 1.
  ASSERT_EQ(back.wavelengths.size(), 1u);
  EXPECT_EQ(back.wavelengths[0].um, z.file.wavelength_um);
  back.wavelengths.clear();
  expect_same_zmx(z, back);
}

TEST(ZmxWrite, UnwritablePathIsNamed) {
  const snell::ZmxLens z = snell::read_zmx(data("singlet_nbk7_f100.zmx"));
  try {
    snell::write_zmx(z, temp("no_such_dir/x.zmx"));
    ADD_FAILURE() << "wrote into a directory that does not exist";
  } catch (const snell::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_dir/x.zmx: cannot write"), std::string::npos) << e.what();
  }
}

namespace {

// Field weights: FWGN (OpticStudio) or FWGT (older Zemax), one per field slot; those of the fields
// in use are LensFile::field_weights, and write_zmx writes them back (as FWGN) when one is not 1.
TEST(ZmxFile, FieldWeightsAreReadAndWrittenBack) {
  EXPECT_EQ(snell::read_zmx_lens(data("singlet_nbk7_f100.zmx")).field_weights, (std::vector<double>{1, 1}));
  for (const std::string key : {"FWGN", "FWGT"}) {
    const std::string p = variant("weights_" + key + ".zmx", "FWGN", key + " 1 0.25 7 1 1 1 1 1 1 1 1 1");
    const snell::ZmxLens z = snell::read_zmx(p);
    EXPECT_EQ(z.file.field_weights, (std::vector<double>{1, 0.25})) << key;
    const std::string again = ::testing::TempDir() + "weights_again.zmx";
    snell::write_zmx(z, again);
    EXPECT_CONTAINS(snell::format_zmx(z), std::string("\nFWGN 1 0.25\n"));
    EXPECT_EQ(snell::read_zmx_lens(again).field_weights, z.file.field_weights);
  }
  // Weights of 1 are not written (the file reads the same without them).
  EXPECT_EQ(snell::format_zmx(snell::read_zmx(data("singlet_nbk7_f100.zmx"))).find("FWG"), std::string::npos);
}

TEST(ZmxFile, BadFieldWeightsNameTheFileAndLine) {
  int line = 0;
  std::string p = variant("fwgn_negative.zmx", "FWGN", "FWGN 1 -2 1 1 1 1 1 1 1 1 1 1", &line);
  EXPECT_CONTAINS(message(p), p + ":" + std::to_string(line) + ": FWGN: field 2 has weight -2: a weight is a finite number >= 0");
  p = variant("fwgn_nan.zmx", "FWGN", "FWGN 1 nan", &line);
  EXPECT_CONTAINS(message(p), p + ":" + std::to_string(line) + ": FWGN: 'nan' is not a finite number");
  p = variant("fwgt_short.zmx", "FWGN", "FWGT 1", &line);
  EXPECT_CONTAINS(message(p), p + ":" + std::to_string(line) + ": FWGT gives 1 weights for 2 fields");
  // The writers refuse what the readers refuse.
  snell::ZmxLens z = snell::read_zmx(data("singlet_nbk7_f100.zmx"));
  z.file.field_weights = {1, std::nan("")};
  EXPECT_THROW(snell::format_zmx(z), snell::InvalidInput);
  z.file.field_weights = {1};
  EXPECT_THROW(snell::format_zmx(z), snell::InvalidInput);
}

}  // namespace
