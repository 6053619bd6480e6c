// Mirrors in the three lens forms (docs/LENS_FILES.md): the .lens MEDIUM `mirror`, Zemax's
// `GLAS MIRROR` and the neutral JSON's "mirror": true (snell's extension). data/cassegrain_f10.*
// is one Cassegrain telescope in each form: they must read as the same surfaces, with the paraxial
// figures of the closed form (f = f1 · m = 200 · 5 = 1000 mm, image 100 mm behind the primary),
// and the writers must round-trip mirrors bit for bit. A Mangin mirror (a mirror inside glass)
// checks that the medium after a mirror is the one before it and that a glass gap after a mirror
// has a negative thickness. Errors name the file and line (or field).
#include <snell/core/error.hpp>
#include <snell/core/sequential.hpp>
#include <snell/geometry/lens_file.hpp>
#include <snell/geometry/snell_lens_file.hpp>
#include <snell/geometry/zmx_file.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

namespace {

std::string data(const std::string& name) { return std::string(SNELL_MIRROR_TEST_DATA) + "/" + name; }
std::string temp(const std::string& name) { return ::testing::TempDir() + "snell_mirror_" + name; }

std::string write_text(const std::string& name, const std::string& text) {
  const std::string path = temp(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string message(const std::function<void()>& read) {
  try {
    read();
  } catch (const snell::InvalidInput& e) {
    return e.what();
  }
  return "(no InvalidInput)";
}

// Every number of every surface bit for bit, the mirror flags, and the media's indices.
void expect_same_surfaces(const snell::SequentialLens& a, const snell::SequentialLens& b) {
  ASSERT_EQ(a.surfaces.size(), b.surfaces.size());
  for (double wl : {0.4, snell::lambda_d_um, 0.7}) EXPECT_EQ(a.object_medium.index(wl), b.object_medium.index(wl));
  for (std::size_t i = 0; i < a.surfaces.size(); ++i) {
    const snell::SequentialSurface &s = a.surfaces[i], &t = b.surfaces[i];
    EXPECT_EQ(s.mirror, t.mirror) << "surface " << i + 1;
    EXPECT_EQ(s.curvature, t.curvature) << "surface " << i + 1;
    EXPECT_EQ(s.conic, t.conic) << "surface " << i + 1;
    EXPECT_EQ(s.thickness, t.thickness) << "surface " << i + 1;
    EXPECT_EQ(s.semi_diameter, t.semi_diameter) << "surface " << i + 1;
    EXPECT_EQ(s.aspheric, t.aspheric) << "surface " << i + 1;
    for (double wl : {0.4, snell::lambda_d_um, 0.7})
      EXPECT_EQ(s.medium_after.index(wl), t.medium_after.index(wl)) << "surface " << i + 1 << " at " << wl;
  }
}

TEST(MirrorLensFiles, CassegrainReadsTheSameInEveryForm) {
  const snell::LensFile lens = snell::read_snell_lens_file(data("cassegrain_f10.lens"));
  const snell::LensFile zmx = snell::read_zmx_lens(data("cassegrain_f10.zmx"));
  const snell::LensFile json = snell::read_neutral_lens(data("cassegrain_f10.json"));
  ASSERT_EQ(lens.lens.surfaces.size(), 2u);
  EXPECT_TRUE(lens.lens.surfaces[0].mirror && lens.lens.surfaces[1].mirror);
  EXPECT_EQ(lens.lens.surfaces[0].thickness, -150);
  EXPECT_EQ(lens.lens.surfaces[0].curvature, -1 / 400.0);
  expect_same_surfaces(lens.lens, zmx.lens);
  expect_same_surfaces(lens.lens, json.lens);
  EXPECT_EQ(lens.entrance_pupil_diameter, 100);
  EXPECT_EQ(zmx.entrance_pupil_diameter, 100);
  EXPECT_EQ(json.entrance_pupil_diameter, 100);
  EXPECT_EQ(lens.stop_surface, 1);
  // The closed form: f = f1 m = 1000 mm; the image at z = −150 + 250 = +100.
  for (const snell::LensFile* f : {&lens, &zmx, &json}) {
    const snell::ParaxialFigures p = snell::paraxial(f->lens, f->wavelength_um);
    EXPECT_NEAR(p.efl, 1000, 1e-9) << p;
    EXPECT_NEAR(p.z_image, 100, 1e-9) << p;
  }
}

TEST(MirrorLensFiles, CassegrainRoundTripsBitForBit) {
  const snell::SnellLens lens = snell::read_snell_lens(data("cassegrain_f10.lens"));
  const std::string lens_path = temp("cassegrain.lens");
  snell::write_snell_lens(lens, lens_path);
  EXPECT_NE(snell::format_snell_lens(lens).find("mirror"), std::string::npos);
  expect_same_surfaces(lens.file.lens, snell::read_snell_lens_file(lens_path).lens);

  const snell::ZmxLens zmx = snell::read_zmx(data("cassegrain_f10.zmx"));
  const std::string zmx_path = temp("cassegrain.zmx");
  snell::write_zmx(zmx, zmx_path);
  EXPECT_NE(snell::format_zmx(zmx).find("GLAS MIRROR"), std::string::npos);
  const snell::ZmxLens back = snell::read_zmx(zmx_path);
  expect_same_surfaces(zmx.file.lens, back.file.lens);
  EXPECT_EQ(snell::format_zmx(back), snell::format_zmx(zmx));  // a fixed point
  // Across the forms: the .lens written as a .zmx and read back.
  snell::write_zmx(lens.file, zmx_path);
  expect_same_surfaces(lens.file.lens, snell::read_zmx_lens(zmx_path).lens);
}

// A Mangin mirror: N-BK7 meniscus silvered on its back. The light crosses the glass twice, the
// second time towards −z: thickness −5 in the glass after the mirror, then −100 in air.
const char* const kMangin =
    "snell-lens 1\nname Mangin\nwavelengths d\naperture epd 40\nfields 0\nobject infinity\n"
    "      -300  5     N-BK7   25\n"
    "      -250  -5    mirror  25\n"
    "      -300  -100  air     25\n"
    "image\n";

TEST(MirrorLensFiles, ManginMirrorReflectsInsideTheGlassAndRoundTrips) {
  const std::string path = write_text("mangin.lens", kMangin);
  const snell::SnellLens z = snell::read_snell_lens(path);
  const auto& s = z.file.lens.surfaces;
  ASSERT_EQ(s.size(), 3u);
  EXPECT_TRUE(s[1].mirror);
  EXPECT_EQ(s[1].medium_after.name(), "N-BK7");  // the medium before the mirror
  EXPECT_EQ(s[1].medium_after.index(0.55), s[0].medium_after.index(0.55));
  EXPECT_EQ(snell::final_direction_sign(z.file.lens), -1);
  // .lens and .zmx round trips.
  const std::string lens_back = temp("mangin_back.lens"), zmx_back = temp("mangin_back.zmx");
  snell::write_snell_lens(z, lens_back);
  expect_same_surfaces(z.file.lens, snell::read_snell_lens_file(lens_back).lens);
  snell::write_zmx(z.file, zmx_back);
  const snell::LensFile from_zmx = snell::read_zmx_lens(zmx_back);
  expect_same_surfaces(z.file.lens, from_zmx.lens);
  EXPECT_EQ(from_zmx.lens.surfaces[1].medium_after.name(), "N-BK7");
  // Its paraxial figures are finite and the same from every form.
  EXPECT_EQ(snell::paraxial(from_zmx.lens, 0.55).efl, snell::paraxial(z.file.lens, 0.55).efl);
}

TEST(MirrorLensFiles, ErrorsNameTheFileAndLine) {
  // A glass gap after a mirror must have a negative thickness (the light travels towards −z).
  std::string text = kMangin;
  text.replace(text.find("-250  -5"), 8, "-250  5 ");
  std::string p = write_text("mangin_positive.lens", text);
  EXPECT_NE(message([&] { (void)snell::read_snell_lens(p); })
                .find(p + ":8: surface 2: thickness 5 inside 'N-BK7' is not negative"),
            std::string::npos)
      << message([&] { (void)snell::read_snell_lens(p); });
  // Surfaces crossing inside the glass after the mirror: the physical edge thickness there is
  // −(t + sag₃(25) − sag₂(25)) = −(−0.1 − 1.0434 + 1.2531) ≈ −0.11 mm.
  text = kMangin;
  text.replace(text.find("-250  -5"), 8, "-250  -0.1");
  p = write_text("mangin_crossing.lens", text);
  EXPECT_NE(message([&] { (void)snell::read_snell_lens(p); })
                .find(p + ":8: surface 2: surfaces 2 and 3 cross: the edge thickness at height 25 mm"),
            std::string::npos)
      << message([&] { (void)snell::read_snell_lens(p); });
  // `mirror` is reserved as a glass name.
  text = kMangin;
  text.replace(text.find("object"), 0, "glass mirror constant 1.5\n");
  p = write_text("mirror_glass.lens", text);
  EXPECT_NE(message([&] { (void)snell::read_snell_lens(p); }).find(p + ":6: glass: 'mirror' is reserved"),
            std::string::npos)
      << message([&] { (void)snell::read_snell_lens(p); });

  // .zmx: the same glass gap with a positive DISZ after GLAS MIRROR.
  std::string zmx = "VERS 1\nMODE SEQ\nENPD 40\nWAVM 1 0.5875618 1\nYFLN 0\n"
                    "SURF 0\n DISZ INFINITY\n"
                    "SURF 1\n CURV -3.3333333333333335E-3\n DISZ 5\n GLAS N-BK7\n"
                    "SURF 2\n CURV -4.0E-3\n DISZ 5\n GLAS MIRROR\n"
                    "SURF 3\n CURV -3.3333333333333335E-3\n DISZ -100\n"
                    "SURF 4\n DISZ 0\n";
  p = write_text("mangin_positive.zmx", zmx);
  EXPECT_NE(message([&] { (void)snell::read_zmx(p); })
                .find(p + ":14: DISZ 5 on SURF 2 inside glass 'N-BK7' is not negative"),
            std::string::npos)
      << message([&] { (void)snell::read_zmx(p); });

  // JSON: a mirror's medium_after must be the medium before it; "mirror" must be a boolean.
  const std::string json_head =
      R"({"units": "mm", "wavelength_nm": 587.5618, "object": {"at_infinity": true},
          "aperture": {"type": "entrance_pupil_diameter", "value_mm": 20}, "fields": {"y_deg": [0]},
          "stop_surface": 1, "glasses": {"G": {"formula": "sellmeier", "B": [1.0], "C_um2": [0.01]}},
          "surfaces": [)";
  p = write_text("bad_medium.json", json_head +
                                         R"({"radius_mm": -200, "thickness_mm": -100, "mirror": true, "medium_after": "G"}]})");
  EXPECT_NE(message([&] { (void)snell::read_neutral_lens(p); })
                .find(p + ": surfaces[0] (surface 1).medium_after \"G\" of a mirror is not the medium before it (\"AIR\")"),
            std::string::npos)
      << message([&] { (void)snell::read_neutral_lens(p); });
  p = write_text("bad_flag.json", json_head + R"({"radius_mm": -200, "thickness_mm": -100, "mirror": 1}]})");
  EXPECT_NE(message([&] { (void)snell::read_neutral_lens(p); })
                .find(p + ": surfaces[0] (surface 1).mirror is not true or false"),
            std::string::npos)
      << message([&] { (void)snell::read_neutral_lens(p); });
  p = write_text("glass_after.json", json_head +
                                          R"({"radius_mm": 0, "thickness_mm": 5, "medium_after": "G"},
                                             {"radius_mm": -200, "thickness_mm": 5, "mirror": true}]})");
  EXPECT_NE(message([&] { (void)snell::read_neutral_lens(p); })
                .find(p + ": surfaces[1] (surface 2).thickness_mm 5 inside \"G\" is not negative"),
            std::string::npos)
      << message([&] { (void)snell::read_neutral_lens(p); });
}

TEST(MirrorLensFiles, WritersRefuseAMirrorIntoAnotherMedium) {
  // In memory a mirror's medium_after could differ from the medium before it; `mirror` and
  // GLAS MIRROR would read back as the medium before it, so both writers refuse, naming it.
  snell::SnellLens z = snell::read_snell_lens(data("cassegrain_f10.lens"));
  z.file.lens.surfaces[1].medium_after = snell::material("N-BK7");
  EXPECT_NE(message([&] { (void)snell::format_snell_lens(z); }).find("surface 2 is a mirror whose medium_after 'N-BK7'"),
            std::string::npos);
  EXPECT_NE(message([&] { (void)snell::format_zmx(snell::ZmxLens{z.file, {}, 1, {}}); })
                .find("surface 2 is a mirror whose medium_after 'N-BK7'"),
            std::string::npos);
}

TEST(MirrorLensFiles, LensSolidsRefuseAMirror) {
  const snell::LensFile f = snell::read_snell_lens_file(data("cassegrain_f10.lens"));
  EXPECT_NE(message([&] { (void)snell::lens_solids(f); }).find("Cassegrain f/10: surface 1: a mirror does not make a solid"),
            std::string::npos);
}

}  // namespace
