#include <snell/core/error.hpp>
#include <snell/geometry/lens_file.hpp>

#include "detail/lens_edges.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace snell {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InvalidInput(path + ": " + what);
}

const nlohmann::json& field(const nlohmann::json& j, const char* key, const std::string& path,
                            const std::string& where) {
  if (!j.is_object() || !j.contains(key)) fail(path, where + ": missing field '" + key + "'");
  return j.at(key);
}

double number(const nlohmann::json& j, const char* key, const std::string& path,
              const std::string& where) {
  const nlohmann::json& v = field(j, key, path, where);
  if (!v.is_number()) fail(path, where + "." + key + " is not a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(path, where + "." + key + " is not finite");
  return x;
}

std::vector<double> numbers(const nlohmann::json& j, const char* key, const std::string& path,
                            const std::string& where) {
  const nlohmann::json& v = field(j, key, path, where);
  if (!v.is_array()) fail(path, where + "." + key + " is not an array");
  std::vector<double> out;
  for (const auto& x : v) {
    if (!x.is_number()) fail(path, where + "." + key + " holds a non-number");
    out.push_back(x.get<double>());
  }
  return out;
}

Medium glass(const std::string& name, const nlohmann::json& g, const std::string& path) {
  const std::string where = "glasses." + name;
  const nlohmann::json& formula = field(g, "formula", path, where);
  // The file gives no validity range; the catalogues' usual one is assumed.
  const WavelengthRange range{0.3, 2.5};
  const std::string source = "from " + path;
  try {
    if (formula == "sellmeier")
      return Medium::sellmeier(name, numbers(g, "B", path, where), numbers(g, "C_um2", path, where),
                               range, source);
    if (formula == "polynomial_n2") {
      std::vector<int> powers;
      for (double p : numbers(g, "powers", path, where)) powers.push_back(static_cast<int>(p));
      return Medium::schott_polynomial(name, numbers(g, "A", path, where), powers, range, source);
    }
  } catch (const InvalidInput& e) {
    fail(path, where + ": " + e.what());
  }
  fail(path, where + ".formula '" + formula.dump() + "' is not sellmeier or polynomial_n2");
}

}  // namespace

LensFile read_neutral_lens(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, "cannot read: file does not exist or is not readable");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number too large for a double (found by fuzz_lens_json).
    fail(path, std::string("not valid JSON: ") + e.what());
  }
  LensFile file;
  if (j.contains("name") && j.at("name").is_string()) file.name = j.at("name").get<std::string>();
  const nlohmann::json& units = field(j, "units", path, "lens");
  if (units != "mm") fail(path, "units " + units.dump() + ": only \"mm\" is read");
  // The object: {"at_infinity": true}, or (snell's extension) {"distance_mm": d}, the object plane
  // d before surface 1's vertex.
  const nlohmann::json& object = field(j, "object", path, "lens");
  const bool at_infinity = object.is_object() && object.contains("at_infinity") && object.at("at_infinity") == true;
  if (at_infinity == (object.is_object() && object.contains("distance_mm")))
    fail(path, "object: give either \"at_infinity\": true or \"distance_mm\" (the object plane's "
               "distance before surface 1)");
  if (!at_infinity) {
    file.lens.object_distance = number(object, "distance_mm", path, "object");
    if (!std::isfinite(file.lens.object_distance))
      fail(path, "object.distance_mm is not finite (use \"at_infinity\": true)");
  }
  file.wavelength_um = number(j, "wavelength_nm", path, "lens") / 1000;
  const nlohmann::json& aperture = field(j, "aperture", path, "lens");
  if (field(aperture, "type", path, "aperture") != "entrance_pupil_diameter")
    fail(path, "aperture.type: only entrance_pupil_diameter is read so far");
  file.entrance_pupil_diameter = number(aperture, "value_mm", path, "aperture");
  // Fields: {"y_deg": [...]} (angles), or (snell's extension) {"y_mm": [...]}, object heights.
  const nlohmann::json& fields = field(j, "fields", path, "lens");
  if (!fields.is_object() || fields.contains("y_deg") == fields.contains("y_mm"))
    fail(path, "fields: give either \"y_deg\" (angles) or \"y_mm\" (object heights)");
  const bool heights = fields.contains("y_mm");
  if (fields.contains("type") && fields.at("type") != (heights ? "object_height_mm" : "angle_deg"))
    fail(path, "fields.type " + fields.at("type").dump() + " does not match " +
                   (heights ? "y_mm (\"object_height_mm\")" : "y_deg (\"angle_deg\")"));
  if (heights && at_infinity) fail(path, "fields.y_mm: an object at infinity has field angles (y_deg), not heights");
  for (double v : numbers(fields, heights ? "y_mm" : "y_deg", path, "fields"))
    file.fields.push_back(heights ? Field::object_height(v) : Field::angle(v));
  if (file.fields.empty()) fail(path, "fields: no field");
  // Field weights (snell's extension): "weights": [w1, …], one per field, each finite and ≥ 0.
  file.field_weights.assign(file.fields.size(), 1.0);
  if (fields.contains("weights")) {
    const std::vector<double> w = numbers(fields, "weights", path, "fields");
    if (w.size() != file.fields.size())
      fail(path, "fields.weights: " + std::to_string(w.size()) + " weights for " +
                     std::to_string(file.fields.size()) + " fields");
    for (std::size_t i = 0; i < w.size(); ++i)
      if (!(w[i] >= 0) || !std::isfinite(w[i]))
        fail(path, "fields.weights[" + std::to_string(i) + "] = " + fields.at("weights").at(i).dump() +
                       " is not a finite number >= 0");
    file.field_weights = w;
  }
  file.stop_surface = static_cast<int>(number(j, "stop_surface", path, "lens"));

  std::map<std::string, Medium> media{{"AIR", Medium::constant(1.0, "AIR")}};
  if (j.contains("glasses"))
    for (const auto& [name, g] : j.at("glasses").items()) media.emplace(name, glass(name, g, path));
  const nlohmann::json& surfaces = field(j, "surfaces", path, "lens");
  if (!surfaces.is_array() || surfaces.empty()) fail(path, "surfaces: not a non-empty array");
  std::string current = "AIR";  // the medium the light is in (a mirror reflects back into it)
  double direction = 1;          // along z: −1 after an odd number of mirrors
  std::vector<bool> glass_after;  // per surface: a glass (not AIR) fills the gap after it
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const std::string where = "surfaces[" + std::to_string(i) + "] (surface " + std::to_string(i + 1) + ")";
    const nlohmann::json& s = surfaces[i];
    if (!s.is_object()) fail(path, where + " is not an object");
    // A misspelt key would silently change the lens: every key of a surface must be known.
    for (const auto& [key, value] : s.items()) {
      static const char* const known[] = {"radius_mm", "conic", "thickness_mm", "semi_diameter_mm",
                                          "medium_after", "aspheric", "mirror"};
      if (std::find(std::begin(known), std::end(known), key) == std::end(known))
        fail(path, where + ": unknown field '" + key +
                       "' (known: radius_mm, conic, thickness_mm, semi_diameter_mm, medium_after, aspheric, mirror)");
    }
    SequentialSurface surface;
    const nlohmann::json& radius = field(s, "radius_mm", path, where);
    if (!radius.is_null()) {
      const double R = number(s, "radius_mm", path, where);
      surface.curvature = R == 0 ? 0.0 : 1 / R;
    }
    if (s.contains("conic")) surface.conic = number(s, "conic", path, where);
    surface.thickness = number(s, "thickness_mm", path, where);
    if (s.contains("semi_diameter_mm")) surface.semi_diameter = number(s, "semi_diameter_mm", path, where);
    if (s.contains("aspheric")) {
      // snell's extension of the neutral form: A4, A6, … A16 (mm^(1−2j)), added to the conic sag.
      surface.aspheric = numbers(s, "aspheric", path, where);
      if (surface.aspheric.size() > 7)
        fail(path, where + ".aspheric has " + std::to_string(surface.aspheric.size()) +
                       " coefficients; at most 7 (A4 … A16)");
      for (double a : surface.aspheric)
        if (!std::isfinite(a)) fail(path, where + ".aspheric holds a non-finite number");
    }
    // snell's extension: "mirror": true, a reflecting surface. The light returns into the medium
    // before it (AIR before surface 1), so medium_after may be left out, or must name that medium;
    // from here on it travels the other way along z (thicknesses negative after an odd number).
    if (s.contains("mirror")) {
      if (!s.at("mirror").is_boolean()) fail(path, where + ".mirror is not true or false");
      surface.mirror = s.at("mirror").get<bool>();
    }
    if (surface.mirror) {
      if (s.contains("medium_after") && s.at("medium_after") != current)
        fail(path, where + ".medium_after " + s.at("medium_after").dump() + " of a mirror is not the medium before it (\"" +
                       current + "\"): the reflected light returns into the medium it came in");
      surface.medium_after = media.at(current);
      direction = -direction;
    } else {
      const nlohmann::json& medium = field(s, "medium_after", path, where);
      const auto found = medium.is_string() ? media.find(medium.get<std::string>()) : media.end();
      if (found == media.end()) fail(path, where + ".medium_after " + medium.dump() + " is not AIR or a listed glass");
      surface.medium_after = found->second;
      current = found->first;
    }
    if (current != "AIR" && !(direction * surface.thickness > 0))
      fail(path, where + ".thickness_mm " + s.at("thickness_mm").dump() + " inside \"" + current + "\" is " +
                     (direction > 0 ? "not positive (a glass between two surfaces needs a positive thickness)"
                                    : "not negative (after an odd number of mirrors the light travels towards −z: "
                                      "a glass between two surfaces needs a negative thickness)"));
    file.lens.surfaces.push_back(surface);
    glass_after.push_back(current != "AIR");
  }
  for (std::size_t i = 0; i < file.lens.surfaces.size(); ++i)
    if (const std::string crossing = glass_after[i] ? detail::edge_crossing(file.lens, i) : std::string();
        !crossing.empty())
      fail(path, "surfaces[" + std::to_string(i) + "] (surface " + std::to_string(i + 1) + "): " + crossing);
  if (file.stop_surface < 1 || file.stop_surface > static_cast<int>(surfaces.size()))
    fail(path, "stop_surface " + std::to_string(file.stop_surface) + " is not a surface number");
  return file;
}

std::vector<SceneObject> lens_solids(const LensFile& file) {
  const SequentialLens& lens = file.lens;
  const double wl = file.wavelength_um, n_ambient = lens.object_medium.index(wl);
  auto refuse = [&](std::size_t i, const std::string& why) {
    throw InvalidInput(file.name + ": surface " + std::to_string(i + 1) + ": " + why);
  };
  std::vector<SceneObject> out;
  double z = 0;
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i) {
    const SequentialSurface& s = lens.surfaces[i];
    if (s.mirror)
      refuse(i, "a mirror does not make a solid (lens_solids makes refracting singlets only; the "
                "non-sequential scene has no mirror material)");
    if (s.medium_after.index(wl) != n_ambient) {
      if (i + 1 >= lens.surfaces.size())
        refuse(i, "a glass after the last surface does not make a solid");
      const SequentialSurface& b = lens.surfaces[i + 1];
      if (b.medium_after.index(wl) != n_ambient)
        refuse(i, "only singlets in air become solids (no cemented groups)");
      for (const SequentialSurface* t : {&s, &b})
        for (double a : t->aspheric)
          if (a != 0) refuse(t == &s ? i : i + 1, "aspheric terms do not make a LensShape solid");
      LensShape shape;
      shape.front = {s.curvature, s.conic};
      shape.back = {b.curvature, b.conic};
      shape.thickness = s.thickness;
      shape.semi_diameter = std::max(s.semi_diameter, b.semi_diameter);
      // Surfaces that cross before the edge (the readers refuse these too, a LensFile built in
      // code may still hold them). AnalyticSolid also samples the radii inside.
      if (const std::string crossing = detail::edge_crossing(lens, i); !crossing.empty()) refuse(i, crossing);
      RigidTransform at;
      at.translation = {0, 0, z};
      const std::string name = "element " + std::to_string(out.size() + 1);
      try {
        out.push_back({name, s.medium_after, 0, AnalyticSolid(shape, at)});
      } catch (const InvalidInput& e) {
        refuse(i, name + ": " + e.what());
      }
    }
    z += s.thickness;
  }
  return out;
}

}  // namespace snell
