// snell's own lens format (snell_lens_file.hpp; the grammar is in docs/LENS_FILES.md).
//
// Reading is one pass over the lines in three states: the header (`snell-lens 1`), the system
// lines (any order, each keyword at most once, `glass` any number of times), then, from `object`
// on, the surface table up to `image`, after which only comments may follow. What only the whole
// file shows (a missing aperture, wavelength, field) is checked at the end.
#include "detail/atomic_file.hpp"
#include "detail/lens_edges.hpp"
#include "detail/lens_writing.hpp"
#include <snell/core/error.hpp>
#include <snell/core/sequential.hpp>
#include <snell/geometry/snell_lens_file.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string_view>

#include <sys/stat.h>
#include <unistd.h>

namespace snell {
namespace {

struct Line {
  int number = 0;
  std::string text;                 // comment removed, trimmed
  std::vector<std::string> tokens;  // whitespace-separated
};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\f\v");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r\f\v");
  return s.substr(first, last - first + 1);
}

std::vector<Line> split_lines(const std::string& text) {
  std::vector<Line> lines;
  std::istringstream in(text);
  std::string raw;
  int number = 0;
  while (std::getline(in, raw)) {
    ++number;
    const auto hash = raw.find('#');
    if (hash != std::string::npos) raw.erase(hash);
    Line l;
    l.number = number;
    l.text = trim(raw);
    if (l.text.empty()) continue;
    std::istringstream words(l.text);
    l.tokens.assign(std::istream_iterator<std::string>(words), std::istream_iterator<std::string>());
    lines.push_back(std::move(l));
  }
  return lines;
}

// The shortest text that reads back as x, bit for bit (std::to_chars): messages and files.
std::string short_number(double x) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  return ec == std::errc() ? std::string(buf, end) : std::string("?");
}

std::optional<double> parse_number(std::string_view s) {
  if (s.size() > 1 && s[0] == '+') s.remove_prefix(1);  // from_chars does not take a '+'
  double x = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(x)) return std::nullopt;
  return x;
}

// Fraunhofer line names (µm), the ones optical catalogues use.
const std::map<std::string, double, std::less<>>& line_names() {
  static const std::map<std::string, double, std::less<>> lines = {
      {"i", 0.365015},   {"h", 0.4046561}, {"g", 0.4358343}, {"F'", 0.4799914}, {"F", lambda_F_um},
      {"e", 0.546074},   {"d", lambda_d_um}, {"D", 0.5892938}, {"C'", 0.6438469}, {"C", lambda_C_um},
      {"r", 0.7065188},  {"s", 0.852101},  {"t", 1.01398}};
  return lines;
}

const Medium& air() {
  static const Medium a = Medium::constant(1.0, "AIR");
  return a;
}

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const Line& l, const std::string& what) const { fail_at(l.number, what); }
  [[noreturn]] void fail_at(int line, const std::string& what) const {
    throw InvalidInput(path_ + ":" + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void fail(const std::string& what) const { throw InvalidInput(path_ + ": " + what); }

  double number(const Line& l, const std::string& s, const std::string& what) const {
    const auto x = parse_number(s);
    if (!x) fail(l, what + ": '" + s + "' is not a finite number");
    return *x;
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// ---- media --------------------------------------------------------------------------------------

// `glass NAME MODEL numbers… [range MIN MAX]`
Medium glass_line(const Reader& r, const Line& l) {
  if (l.tokens.size() < 4) r.fail(l, "glass: needs a name, a formula and its numbers (glass NAME model n_d V_d)");
  const std::string& name = l.tokens[1];
  const std::string model = lower(l.tokens[2]);
  std::vector<double> v;
  std::optional<WavelengthRange> range;
  for (std::size_t i = 3; i < l.tokens.size(); ++i) {
    if (lower(l.tokens[i]) == "range") {
      if (i + 3 != l.tokens.size()) r.fail(l, "glass " + name + ": 'range' takes two numbers, MIN MAX µm, at the end");
      range = WavelengthRange{r.number(l, l.tokens[i + 1], "glass " + name + " range"),
                              r.number(l, l.tokens[i + 2], "glass " + name + " range")};
      if (!(range->min_um >= 0 && range->min_um < range->max_um))
        r.fail(l, "glass " + name + ": range " + l.tokens[i + 1] + " " + l.tokens[i + 2] + " is not 0 <= MIN < MAX");
      break;
    }
    v.push_back(r.number(l, l.tokens[i], "glass " + name));
  }
  const WavelengthRange valid = range.value_or(WavelengthRange{0.3, 2.5});  // the catalogues' usual range
  const std::string source = "from " + r.path() + ":" + std::to_string(l.number);
  try {
    if (model == "model") {
      if (v.size() != 2) r.fail(l, "glass " + name + " model: needs n_d V_d (2 numbers), found " + std::to_string(v.size()));
      if (range) r.fail(l, "glass " + name + " model: the range is the model's own (0.36-1.0 µm)");
      return model_glass(v[0], v[1], name);
    }
    if (model == "constant") {
      if (v.size() != 1) r.fail(l, "glass " + name + " constant: needs one index, found " + std::to_string(v.size()) + " numbers");
      if (range) r.fail(l, "glass " + name + " constant: a constant index has no range");
      return Medium::constant(v[0], name);
    }
    if (model == "sellmeier") {
      if (v.empty() || v.size() % 2 != 0)
        r.fail(l, "glass " + name + " sellmeier: needs B1 … Bn C1 … Cn (an even count), found " + std::to_string(v.size()) + " numbers");
      const auto half = static_cast<std::ptrdiff_t>(v.size() / 2);
      return Medium::sellmeier(name, {v.begin(), v.begin() + half}, {v.begin() + half, v.end()}, valid, source);
    }
    if (model == "cauchy") return Medium::cauchy(name, v, valid, source);
    if (model == "polynomial_n2") {
      if (v.empty() || v.size() % 2 != 0)
        r.fail(l, "glass " + name + " polynomial_n2: needs pairs P1 A1 P2 A2 … (power, coefficient), found " + std::to_string(v.size()) + " numbers");
      std::vector<double> a;
      std::vector<int> p;
      for (std::size_t i = 0; i < v.size(); i += 2) {
        if (v[i] != std::trunc(v[i]) || std::fabs(v[i]) > 64) r.fail(l, "glass " + name + " polynomial_n2: power " + short_number(v[i]) + " is not a small integer");
        p.push_back(static_cast<int>(v[i]));
        a.push_back(v[i + 1]);
      }
      return Medium::schott_polynomial(name, a, p, valid, source);
    }
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    if (what.rfind(r.path() + ":", 0) == 0) throw;  // already ours
    r.fail(l, "glass " + name + ": " + what);
  }
  r.fail(l, "glass " + name + ": unknown formula '" + l.tokens[2] + "' (model, constant, sellmeier, cauchy, polynomial_n2)");
}

Medium medium_token(const Reader& r, const Line& l, const std::string& token,
                    const std::map<std::string, Medium>& glasses) {
  const std::string low = lower(token);
  if (low == "air") return air();
  if (low == "vacuum") return Medium();
  if (low.rfind("n=", 0) == 0) {
    const auto n = parse_number(token.substr(2));
    if (!n || *n <= 0) r.fail(l, "medium '" + token + "': n= needs a positive finite index");
    return Medium::constant(*n, token);
  }
  if (const auto g = glasses.find(token); g != glasses.end()) return g->second;
  try {
    return material(token);
  } catch (const InvalidInput& e) {
    r.fail(l, "unknown material '" + token + "' (not air, vacuum, n=…, a glass line above, or in snell's catalogue, docs/MATERIALS.md): " + e.what());
  }
}

// ---- reading ------------------------------------------------------------------------------------

SnellLens read(const std::string& path) {
  const Reader r(path);
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) r.fail("cannot read: file does not exist or is not readable");
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  const std::vector<Line> lines = split_lines(text);
  if (lines.empty()) r.fail("empty: a .lens file starts with the line 'snell-lens 1'");
  {
    const Line& h = lines.front();
    if (h.tokens[0] != "snell-lens") r.fail(h, "expected the header 'snell-lens 1' first, found '" + h.tokens[0] + "'");
    if (h.tokens.size() != 2 || h.tokens[1] != "1")
      r.fail(h, "snell-lens: only version 1 is read (the header is 'snell-lens 1')");
  }

  SnellLens z;
  std::map<std::string, int> seen;  // keyword -> line
  std::map<std::string, Medium> glasses;
  std::optional<double> epd, fnum;
  int aperture_line = 0, stop_line = 0;
  std::vector<int> surface_lines;  // per surface: its line, and whether a glass fills the gap after it
  std::vector<bool> glass_after;
  enum class State { system, table, done } state = State::system;
  int object_line = 0, image_line = 0, fields_line = 0;
  // Walking the table: the medium the light is in (a mirror reflects back into it), whether it is a
  // glass (its gap must have a length in the light's direction) and the light's direction along z.
  Medium table_medium;
  bool table_glass = false;
  std::string table_glass_token;
  double direction = 1;

  for (std::size_t li = 1; li < lines.size(); ++li) {
    const Line& l = lines[li];
    const std::string key = lower(l.tokens[0]);
    if (state == State::done) r.fail(l, "'" + l.tokens[0] + "' after 'image' (line " + std::to_string(image_line) + "): the file ends there");

    if (state == State::table) {
      if (key == "image") {
        if (l.tokens.size() != 1) r.fail(l, "image: takes no values (only a plane image at the paraxial focus)");
        state = State::done, image_line = l.number;
        continue;
      }
      // [stop] RADIUS THICKNESS MEDIUM [SEMI-DIAMETER [CONIC [A4 … A16]]]
      std::size_t c = 0;
      const int surface = static_cast<int>(z.file.lens.surfaces.size()) + 1;
      const std::string where = "surface " + std::to_string(surface);
      if (key == "stop") {
        if (stop_line != 0)
          r.fail(l, "a second stop (the first is surface " + std::to_string(z.file.stop_surface) + ", line " + std::to_string(stop_line) + ")");
        z.file.stop_surface = surface, stop_line = l.number;
        c = 1;
      }
      const std::size_t columns = l.tokens.size() - c;
      if (columns < 3 || columns > 12)
        r.fail(l, where + ": " + std::to_string(columns) + " column(s); a surface line is [stop] radius thickness medium "
                      "[semi-diameter [conic [A4 … A16]]]: 3 to 12 columns" +
                      (columns < 3 && !std::isdigit(static_cast<unsigned char>(l.tokens[0][0])) && l.tokens[0][0] != '-' &&
                               l.tokens[0][0] != '+' && l.tokens[0][0] != '.' && key != "stop" && key != "inf"
                           ? " (or is '" + l.tokens[0] + "' a keyword? only surface lines and 'image' follow 'object')"
                           : ""));
      SequentialSurface s;
      const std::string& radius = l.tokens[c];
      const std::string rlow = lower(radius);
      if (rlow == "inf" || rlow == "infinity" || rlow == "-inf" || rlow == "+inf" || rlow == "-infinity") {
        s.curvature = 0;
      } else if (rlow.rfind("c=", 0) == 0) {
        s.curvature = r.number(l, radius.substr(2), where + " curvature");
      } else {
        const double R = r.number(l, radius, where + " radius");
        s.curvature = R == 0 ? 0.0 : 1 / R;
      }
      s.thickness = r.number(l, l.tokens[c + 1], where + " thickness");
      // MEDIUM `mirror`: a reflecting surface; the light returns into the medium before it (the
      // previous surface's, or the object's), and travels the other way along z from here on.
      if (lower(l.tokens[c + 2]) == "mirror") {
        s.mirror = true;
        s.medium_after = table_medium;
        direction = -direction;
      } else {
        s.medium_after = medium_token(r, l, l.tokens[c + 2], glasses);
        const std::string m = lower(l.tokens[c + 2]);
        table_glass = m != "air" && m != "vacuum", table_glass_token = l.tokens[c + 2];
        table_medium = s.medium_after;
      }
      // A glass gap has a positive length: thickness > 0 while the light travels along +z, < 0
      // after an odd number of mirrors (Zemax's convention).
      if (table_glass && !(direction * s.thickness > 0))
        r.fail(l, where + ": thickness " + l.tokens[c + 1] + " inside '" + table_glass_token + "' is " +
                      (direction > 0 ? "not positive (a glass between two surfaces needs a positive thickness)"
                                     : "not negative (after an odd number of mirrors the light travels towards "
                                       "−z: a glass between two surfaces needs a negative thickness)"));
      if (columns > 3) {
        s.semi_diameter = r.number(l, l.tokens[c + 3], where + " semi-diameter");
        if (s.semi_diameter < 0) r.fail(l, where + ": semi-diameter " + l.tokens[c + 3] + " is negative (0 is unlimited)");
      }
      if (columns > 4) s.conic = r.number(l, l.tokens[c + 4], where + " conic");
      for (std::size_t i = c + 5; i < l.tokens.size(); ++i)
        s.aspheric.push_back(r.number(l, l.tokens[i], where + " A" + std::to_string(2 * (i - c - 5) + 4)));
      z.file.lens.surfaces.push_back(std::move(s));
      surface_lines.push_back(l.number);
      glass_after.push_back(table_glass);  // a mirror's gap is the medium before it
      continue;
    }

    // system lines
    if (key != "glass") {
      if (const auto it = seen.find(key); it != seen.end() && (key == "name" || key == "units" || key == "wavelengths" ||
                                                               key == "aperture" || key == "fields" || key == "object"))
        r.fail(l, "'" + key + "' given twice (first on line " + std::to_string(it->second) + ")");
      seen.emplace(key, l.number);
    }
    if (key == "name") {
      z.file.name = trim(l.text.substr(l.tokens[0].size()));
    } else if (key == "units") {
      if (l.tokens.size() != 2 || lower(l.tokens[1]) != "mm") r.fail(l, "units: only 'units mm' is read");
    } else if (key == "wavelengths") {
      if (l.tokens.size() < 2) r.fail(l, "wavelengths: needs at least one (µm or a line name: F d C …)");
      int primary = 0;
      for (std::size_t i = 1; i < l.tokens.size(); ++i) {
        std::string t = l.tokens[i];
        bool star = false;
        if (!t.empty() && t.back() == '*') star = true, t.pop_back();
        std::string value = t, weight_text;
        if (const auto colon = t.find(':'); colon != std::string::npos) value = t.substr(0, colon), weight_text = t.substr(colon + 1);
        if (!value.empty() && value.back() == '*') {
          if (star) r.fail(l, "wavelengths: '" + l.tokens[i] + "' has two stars");
          star = true, value.pop_back();
        }
        WeightedWavelength w;
        if (const auto named = line_names().find(value); named != line_names().end()) {
          w.um = named->second;
        } else {
          const auto x = parse_number(value);
          if (!x) r.fail(l, "wavelengths: '" + l.tokens[i] + "' is not a wavelength in µm or a line name (i h g F' F e d D C' C r s t)");
          if (*x <= 0) r.fail(l, "wavelengths: " + value + " is not positive");
          w.um = *x;
        }
        if (!weight_text.empty() || t.find(':') != std::string::npos) {
          const auto x = parse_number(weight_text);
          if (!x || *x < 0) r.fail(l, "wavelengths: weight '" + weight_text + "' of '" + l.tokens[i] + "' is not a finite number >= 0");
          w.weight = *x;
        }
        if (star) {
          if (primary != 0) r.fail(l, "wavelengths: two primaries marked with * (wavelengths " + std::to_string(primary) + " and " + std::to_string(i) + ")");
          primary = static_cast<int>(i);
        }
        z.wavelengths.push_back(w);
      }
      if (primary == 0 && z.wavelengths.size() > 1) r.fail(l, "wavelengths: several wavelengths and none marked primary with *");
      z.primary_wavelength = primary == 0 ? 1 : primary;
      z.file.wavelength_um = z.wavelengths[static_cast<std::size_t>(z.primary_wavelength - 1)].um;
    } else if (key == "aperture") {
      if (l.tokens.size() != 3 || (lower(l.tokens[1]) != "epd" && lower(l.tokens[1]) != "fnum"))
        r.fail(l, "aperture: write 'aperture epd D' (entrance-pupil diameter, mm) or 'aperture fnum F'");
      const double v = r.number(l, l.tokens[2], "aperture " + l.tokens[1]);
      if (v <= 0) r.fail(l, "aperture " + l.tokens[1] + ": " + l.tokens[2] + " is not positive");
      (lower(l.tokens[1]) == "epd" ? epd : fnum) = v;
      aperture_line = l.number;
    } else if (key == "fields") {
      // fields A1 A2 …  (angles, degrees)   or   fields height H1 H2 …  (object heights, mm);
      // each VALUE[:WEIGHT], the field's weight (≥ 0, default 1), as on the wavelengths line.
      const bool heights = l.tokens.size() > 1 && lower(l.tokens[1]) == "height";
      const std::size_t first = heights ? 2 : 1;
      if (l.tokens.size() <= first)
        r.fail(l, heights ? "fields height: needs at least one object height (mm)"
                          : "fields: needs at least one field angle (degrees), or 'fields height H …' (mm)");
      for (std::size_t i = first; i < l.tokens.size(); ++i) {
        const std::string& t = l.tokens[i];
        const auto colon = t.find(':');
        const double v = r.number(l, t.substr(0, colon), heights ? "fields height" : "fields");
        double weight = 1;
        if (colon != std::string::npos) {
          const auto x = parse_number(t.substr(colon + 1));
          if (!x || *x < 0)
            r.fail(l, "fields: weight '" + t.substr(colon + 1) + "' of '" + t + "' is not a finite number >= 0");
          weight = *x;
        }
        z.file.fields.push_back(heights ? Field::object_height(v) : Field::angle(v));
        z.file.field_weights.push_back(weight);
      }
      fields_line = l.number;
    } else if (key == "glass") {
      Medium m = glass_line(r, l);
      const std::string& name = l.tokens[1];
      const std::string low = lower(name);
      if (low == "air" || low == "vacuum" || low == "stop" || low == "mirror" || low.rfind("n=", 0) == 0)
        r.fail(l, "glass: '" + name + "' is reserved (air, vacuum, stop, mirror, n=…)");
      if (!glasses.emplace(name, std::move(m)).second) r.fail(l, "glass " + name + " defined twice");
    } else if (key == "object") {
      // object infinity [MEDIUM]   or   object DISTANCE [MEDIUM]  (mm from the object plane to surface 1)
      if (l.tokens.size() < 2)
        r.fail(l, "object: write 'object infinity [MEDIUM]' or 'object DISTANCE [MEDIUM]' (mm before surface 1)");
      if (lower(l.tokens[1]) != "infinity") {
        z.file.lens.object_distance = r.number(l, l.tokens[1], "object distance");
        if (!std::isfinite(z.file.lens.object_distance))
          r.fail(l, "object: distance " + l.tokens[1] + " is not finite (write 'object infinity')");
      }
      if (l.tokens.size() > 3) r.fail(l, "object: 'object DISTANCE|infinity [MEDIUM]' takes at most one medium");
      if (l.tokens.size() == 3) z.file.lens.object_medium = medium_token(r, l, l.tokens[2], glasses);
      table_medium = z.file.lens.object_medium;
      state = State::table, object_line = l.number;
    } else if (key == "image") {
      r.fail(l, "'image' before 'object': the surface table starts with 'object infinity'");
    } else {
      r.fail(l, "unknown keyword '" + l.tokens[0] + "' (snell-lens 1 knows name, units, wavelengths, aperture, fields, glass, "
                "object, then surface lines, image)");
    }
  }

  const int last = lines.back().number;
  if (state == State::system) r.fail("no 'object infinity' line: the surface table is missing");
  if (state == State::table) r.fail_at(last, "the file ends inside the surface table: no 'image' line");
  if (z.file.lens.surfaces.empty()) r.fail_at(image_line, "image: no surface between 'object' (line " + std::to_string(object_line) + ") and 'image'");
  for (std::size_t i = 0; i < z.file.lens.surfaces.size(); ++i)
    if (const std::string crossing = glass_after[i] ? detail::edge_crossing(z.file.lens, i) : std::string();
        !crossing.empty())
      r.fail_at(surface_lines[i], "surface " + std::to_string(i + 1) + ": " + crossing);
  if (z.wavelengths.empty()) r.fail("no 'wavelengths' line");
  if (z.file.fields.empty()) r.fail("no 'fields' line");
  if (std::isinf(z.file.lens.object_distance))
    for (const Field& f : z.file.fields)
      if (f.kind == Field::Kind::object_height)
        r.fail_at(fields_line, "fields height: an object at infinity has field angles, not heights");
  if (z.file.name.empty()) {
    const auto slash = path.find_last_of('/');
    std::string stem = path.substr(slash == std::string::npos ? 0 : slash + 1);
    z.file.name = stem.substr(0, stem.rfind('.'));
  }
  if (epd) {
    z.file.entrance_pupil_diameter = *epd;
  } else if (fnum) {
    // Image-space F/# = paraxial EFL (infinite conjugate) / entrance-pupil diameter, as .zmx FNUM.
    try {
      z.file.entrance_pupil_diameter = std::fabs(paraxial(z.file.lens, z.file.wavelength_um).efl) / *fnum;
      z.f_number = *fnum;
    } catch (const InvalidInput& e) {
      r.fail_at(aperture_line, std::string("aperture fnum needs the paraxial EFL: ") + e.what());
    }
  } else {
    r.fail("no aperture: needs 'aperture epd D' (entrance-pupil diameter, mm) or 'aperture fnum F'");
  }
  return z;
}

// ---- writing ------------------------------------------------------------------------------------

std::string num(double x) { return short_number(x); }

bool same_formula(const Medium& a, const Medium& b) {
  return std::strcmp(a.model_name(), b.model_name()) == 0 && a.coefficients() == b.coefficients() &&
         a.sellmeier_c_um2() == b.sellmeier_c_um2() && a.powers() == b.powers() &&
         a.constant_index() == b.constant_index() && a.valid_range().min_um == b.valid_range().min_um &&
         a.valid_range().max_um == b.valid_range().max_um;
}

// The radius column for curvature c: a radius R with 1/R == c exactly (1/c, or a neighbour), else c=.
std::string radius_text(double c) {
  if (c == 0) return "inf";
  double R = 1 / c;
  if (1 / R == c) return num(R);
  for (int k = 1; k <= 8; ++k) {
    double up = R, down = R;
    for (int j = 0; j < k; ++j) up = std::nextafter(up, INFINITY), down = std::nextafter(down, -INFINITY);
    if (1 / up == c) return num(up);
    if (1 / down == c) return num(down);
  }
  return "c=" + num(c);
}

class Writer {
 public:
  explicit Writer(const std::string& lens_name) : lens_(lens_name) {}

  // The token for m, declaring a glass line when it is neither air, vacuum, n=… nor the catalogue's.
  std::string token(const Medium& m) {
    const std::string low = lower(m.name());
    if (m.is_constant() && m.constant_index() == 1 && (low == "air" || low == "vacuum")) return low;
    if (m.is_constant() && low.rfind("n=", 0) == 0 && m.name().find_first_of(" \t#") == std::string::npos) {
      const auto n = parse_number(m.name().substr(2));
      if (n && *n == m.constant_index()) return m.name();
    }
    try {
      // Not when a glass line of the same name shadows the catalogue's (a different formula).
      if (m.name().find_first_of(" \t#") == std::string::npos && !declared(m.name()) &&
          same_formula(material(m.name()), m)) {
        catalogue_.push_back(m.name());
        return m.name();
      }
    } catch (const InvalidInput&) {  // not in the catalogue: a glass line
    }
    for (const auto& [name, medium] : declared_)
      if (medium.name() == m.name() && same_formula(medium, m)) return name;
    std::string name = m.name().empty() ? "glass" : m.name();
    for (char& ch : name)
      if (std::isspace(static_cast<unsigned char>(ch)) || ch == '#') ch = '_';
    const std::string nlow = lower(name);
    if (nlow == "air" || nlow == "vacuum" || nlow == "stop" || nlow.rfind("n=", 0) == 0) name = "glass_" + name;
    const std::string base = name;
    for (int k = 2; declared(name) || std::find(catalogue_.begin(), catalogue_.end(), name) != catalogue_.end(); ++k)
      name = base + "_" + std::to_string(k);
    std::string line = "glass " + name + " ";
    const std::string model = m.model_name();
    auto list = [](const std::vector<double>& v) {
      std::string s;
      for (double x : v) (s += ' ') += num(x);
      return s;
    };
    const std::string range = "  range " + num(m.valid_range().min_um) + " " + num(m.valid_range().max_um);
    if (model == "constant") {
      line += "constant " + num(m.constant_index());
    } else if (model == "sellmeier") {
      line += "sellmeier" + list(m.coefficients()) + " " + list(m.sellmeier_c_um2()) + range;
    } else if (model == "cauchy") {
      // A model glass (zmx_file.hpp) is written as its n_d and V_d when they give the same formula.
      double n_d = 0, v_d = 0;
      char tail = 0;
      bool is_model = false;
      if (m.coefficients().size() == 2 &&
          std::sscanf(m.name().c_str(), "model n_d %lf V_d %lf%c", &n_d, &v_d, &tail) == 2) {
        try {
          is_model = same_formula(model_glass(n_d, v_d), m);
        } catch (const InvalidInput&) {
        }
      }
      line += is_model ? "model " + num(n_d) + " " + num(v_d) : "cauchy" + list(m.coefficients()) + range;
    } else if (model == "schott_polynomial") {
      line += "polynomial_n2";
      for (std::size_t i = 0; i < m.coefficients().size(); ++i)
        (line += ' ') += std::to_string(m.powers()[i]) + " " + num(m.coefficients()[i]);
      line += range;
    } else {
      throw InvalidInput("write_snell_lens: " + lens_ + ": medium '" + m.name() + "' (" + model +
                         ") has no formula in the .lens format");
    }
    glass_lines_ += line + "\n";
    declared_.emplace_back(name, m);
    return name;
  }

  const std::string& glass_lines() const { return glass_lines_; }

 private:
  bool declared(const std::string& name) const {
    return std::any_of(declared_.begin(), declared_.end(), [&](const auto& d) { return d.first == name; });
  }

  std::string lens_;
  std::vector<std::pair<std::string, Medium>> declared_;  // (token, medium) of the glass lines
  std::vector<std::string> catalogue_;                    // catalogue names written as tokens
  std::string glass_lines_;
};

}  // namespace

SnellLens read_snell_lens(const std::string& path) { return read(path); }

LensFile read_snell_lens_file(const std::string& path) { return read(path).file; }

std::string format_snell_lens(const SnellLens& z) {
  const LensFile& f = z.file;
  const std::string who = "write_snell_lens: " + f.name + ": ";
  const auto [wavelengths, primary] =
      detail::check_writable(f, z.wavelengths, z.primary_wavelength, who, "a .lens 'fields' line holds one kind");

  Writer w(f.name);
  std::string table;
  auto finite = [&](double x, const std::string& what) {
    if (!std::isfinite(x)) throw InvalidInput(who + what + " is not finite");
    return num(x);
  };
  const Medium* before = &f.lens.object_medium;
  for (std::size_t i = 0; i < f.lens.surfaces.size(); ++i) {
    const SequentialSurface& s = f.lens.surfaces[i];
    const std::string where = "surface " + std::to_string(i + 1);
    char buf[256];
    // A mirror is written `mirror`, which reads back as the medium before it: only a medium of the
    // same formula (the same index at every wavelength) can be written so.
    if (s.mirror && !same_formula(s.medium_after, *before))
      throw InvalidInput(who + where + " is a mirror whose medium_after '" + s.medium_after.name() +
                         "' is not the medium before it ('" + before->name() +
                         "'): the reflected light returns into the medium it came in");
    const std::string medium = s.mirror ? std::string("mirror") : w.token(s.medium_after);
    before = &s.medium_after;
    if (!std::isfinite(s.curvature)) throw InvalidInput(who + where + " curvature is not finite");
    const std::string radius = radius_text(s.curvature);
    std::snprintf(buf, sizeof buf, "%-5s %-24s %-24s %-10s %-24s %s",
                  static_cast<int>(i) + 1 == f.stop_surface ? "stop" : "",
                  radius.c_str(),
                  finite(s.thickness, where + " thickness").c_str(), medium.c_str(),
                  finite(s.semi_diameter, where + " semi-diameter").c_str(), finite(s.conic, where + " conic").c_str());
    std::string line = buf;
    for (double a : s.aspheric) (line += ' ') += finite(a, where + " aspheric coefficient");
    table += line;
    while (!table.empty() && table.back() == ' ') table.pop_back();
    table += "\n";
  }
  const bool vacuum = f.lens.object_medium.is_constant() && f.lens.object_medium.constant_index() == 1 &&
                      f.lens.object_medium.name() == Medium().name();
  const std::string object = vacuum ? "" : " " + w.token(f.lens.object_medium);

  std::string out = "# snell's lens format (docs/LENS_FILES.md), written by write_snell_lens\nsnell-lens 1\n";
  std::string name = f.name;
  for (char& ch : name)
    if (ch == '#' || ch == '\n' || ch == '\r') ch = ' ';
  if (!trim(name).empty()) out += "name        " + trim(name) + "\n";
  out += "units       mm\nwavelengths";
  for (std::size_t i = 0; i < wavelengths.size(); ++i) {
    (out += ' ') += finite(wavelengths[i].um, "wavelength");
    if (wavelengths.size() > 1 && static_cast<int>(i) + 1 == primary) out += "*";
    if (wavelengths[i].weight != 1) out += ":" + finite(wavelengths[i].weight, "wavelength weight");
  }
  out += "\n";
  if (z.f_number) out += "aperture    fnum " + finite(*z.f_number, "f-number") + "\n";
  else out += "aperture    epd " + finite(f.entrance_pupil_diameter, "entrance-pupil diameter") + "\n";
  const bool heights = f.fields.front().kind == Field::Kind::object_height;
  out += heights ? "fields      height" : "fields     ";
  for (std::size_t i = 0; i < f.fields.size(); ++i) {
    (out += ' ') += finite(f.fields[i].value, heights ? "object height" : "field angle");
    if (!f.field_weights.empty() && f.field_weights[i] != 1) out += ":" + finite(f.field_weights[i], "field weight");
  }
  out += "\n" + w.glass_lines();
  out += "object      " + (std::isinf(f.lens.object_distance) ? std::string("infinity")
                                                              : finite(f.lens.object_distance, "object distance")) +
         object + "\n";
  out += "#     radius                   thickness                medium     semi-diameter            conic  A4 A6 …\n";
  out += table + "image\n";
  return out;
}

void write_snell_lens(const SnellLens& lens, const std::string& path) {
  const std::string text = format_snell_lens(lens);
  detail::write_text_atomically(text, path);
}

void write_snell_lens(const LensFile& file, const std::string& path) {
  SnellLens z;
  z.file = file;
  write_snell_lens(z, path);
}

}  // namespace snell
