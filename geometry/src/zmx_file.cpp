// The Zemax .zmx reader and writer (zmx_file.hpp; the subset is documented in docs/LENS_FILES.md).
//
// One pass over the lines: file-level keywords fill the system data, surface keywords (after a
// `SURF n`) fill that surface; every keyword is either read, checked and skipped (metadata that
// cannot change the geometry or the indices), or refused with its line. A second step checks what
// only the whole file shows (the surface sequence, the aperture, wavelengths, fields) and builds
// the LensFile.
#include "detail/atomic_file.hpp"
#include "detail/lens_edges.hpp"
#include "detail/lens_writing.hpp"
#include <snell/core/error.hpp>
#include <snell/core/sequential.hpp>
#include <snell/geometry/zmx_file.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string_view>

#include <sys/stat.h>
#include <unistd.h>

namespace snell {
namespace {

// ---- text: bytes to UTF-8 lines ---------------------------------------------------------------

void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// UTF-16 code units (little or big endian) to UTF-8; an unpaired surrogate becomes U+FFFD, and an
// odd trailing byte is dropped (neither can occur in a keyword or a number, only in free text).
std::string utf16_to_utf8(std::string_view bytes, bool little_endian) {
  std::string out;
  out.reserve(bytes.size() / 2);
  auto unit = [&](std::size_t i) -> std::uint32_t {
    const auto lo = static_cast<unsigned char>(bytes[i + (little_endian ? 0 : 1)]);
    const auto hi = static_cast<unsigned char>(bytes[i + (little_endian ? 1 : 0)]);
    return static_cast<std::uint32_t>(hi) << 8 | lo;
  };
  for (std::size_t i = 0; i + 1 < bytes.size(); i += 2) {
    std::uint32_t u = unit(i);
    if (u >= 0xD800 && u < 0xDC00 && i + 3 < bytes.size()) {
      const std::uint32_t v = unit(i + 2);
      if (v >= 0xDC00 && v < 0xE000) {
        append_utf8(out, 0x10000 + ((u - 0xD800) << 10) + (v - 0xDC00));
        i += 2;
        continue;
      }
    }
    if (u >= 0xD800 && u < 0xE000) u = 0xFFFD;
    append_utf8(out, u);
  }
  return out;
}

std::string decode(const std::string& bytes) {
  auto starts = [&](std::string_view bom) { return std::string_view(bytes).substr(0, bom.size()) == bom; };
  if (starts("\xFF\xFE")) return utf16_to_utf8(std::string_view(bytes).substr(2), true);
  if (starts("\xFE\xFF")) return utf16_to_utf8(std::string_view(bytes).substr(2), false);
  if (starts("\xEF\xBB\xBF")) return bytes.substr(3);
  // UTF-16LE without a BOM: every keyword starts with an ASCII letter followed by a zero byte.
  if (bytes.size() >= 2 && bytes[0] != 0 && bytes[1] == 0) return utf16_to_utf8(bytes, true);
  return bytes;
}

// ---- one line -----------------------------------------------------------------------------------

struct Line {
  int number = 0;
  std::string text;                 // trimmed
  std::vector<std::string> tokens;  // whitespace-separated; tokens[0] is the keyword
};

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const Line& l, const std::string& what) const {
    throw InvalidInput(path_ + ":" + std::to_string(l.number) + ": " + what);
  }
  [[noreturn]] void fail(const std::string& what) const { throw InvalidInput(path_ + ": " + what); }
  [[noreturn]] void fail_at(int line, const std::string& what) const {
    throw InvalidInput(path_ + ":" + std::to_string(line) + ": " + what);
  }

  const std::string& token(const Line& l, std::size_t i) const {
    if (i >= l.tokens.size())
      fail(l, l.tokens[0] + ": missing value " + std::to_string(i) + " (line has " +
                  std::to_string(l.tokens.size() - 1) + ")");
    return l.tokens[i];
  }

  double number(const Line& l, std::size_t i) const {
    std::string_view s = token(l, i);
    if (s.size() > 1 && s[0] == '+') s.remove_prefix(1);  // from_chars does not take a '+'
    double x = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(x))
      fail(l, l.tokens[0] + ": '" + l.tokens[i] + "' is not a finite number");
    return x;
  }

  int integer(const Line& l, std::size_t i) const {
    const std::string& s = token(l, i);
    int x = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (ec != std::errc() || end != s.data() + s.size())
      fail(l, l.tokens[0] + ": '" + s + "' is not an integer");
    return x;
  }

  // Every value from index `from` on must be the number 0 (a flag or parameter snell would need
  // to act on otherwise).
  void require_zero(const Line& l, std::size_t from, std::size_t to, const std::string& why) const {
    for (std::size_t i = from; i < std::min(to, l.tokens.size()); ++i)
      if (number(l, i) != 0) fail(l, l.tokens[0] + " value " + std::to_string(i) + " = " + l.tokens[i] + ": " + why);
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::vector<Line> split_lines(const std::string& text) {
  std::vector<Line> lines;
  std::istringstream in(text);
  std::string raw;
  int number = 0;
  while (std::getline(in, raw)) {
    ++number;
    const auto first = raw.find_first_not_of(" \t\r\f\v");
    if (first == std::string::npos) continue;
    const auto last = raw.find_last_not_of(" \t\r\f\v");
    Line l;
    l.number = number;
    l.text = raw.substr(first, last - first + 1);
    std::istringstream words(l.text);
    l.tokens.assign(std::istream_iterator<std::string>(words), std::istream_iterator<std::string>());
    lines.push_back(std::move(l));
  }
  return lines;
}

// ---- keywords -----------------------------------------------------------------------------------

// Skipped wherever they appear: metadata, drawing, tolerancing, optimisation, non-sequential and
// physical-optics settings, none of which changes a surface, an index, the aperture, a wavelength
// or a field. docs/LENS_FILES.md lists them with what each is.
const std::set<std::string, std::less<>> kSkipped = {
    // file level
    "VERS", "NOTE", "PFIL", "EFFL", "COFN", "GCAT", "GFAC", "PICB", "ROPD", "RAIM", "PUSH", "SDMA",
    "POLS", "GLRS", "GSTD", "NSCD", "BLNK", "TOL", "TOLE", "MOFF",
    "LANG",
    // surface level
    "COMM", "HIDE", "MIRR", "SLAB", "POPS", "COAT", "MEMA", "TCE"};

// Surface keywords that are read.
const std::set<std::string, std::less<>> kSurfaceKeywords = {"TYPE", "CURV", "CONI", "PARM", "DISZ",
                                                             "GLAS", "DIAM", "STOP"};

struct Surface {
  int line = 0;  // of SURF n
  std::string type = "STANDARD";
  double curvature = 0, conic = 0;
  std::optional<double> thickness;  // nullopt: INFINITY (or no DISZ: thickness_line == 0)
  int thickness_line = 0;
  std::optional<Medium> medium;     // nullopt: air (no GLAS)
  bool mirror = false;              // GLAS MIRROR
  double semi_diameter = 0;
  std::vector<std::pair<int, double>> parm;  // (n, value)
  std::vector<int> parm_lines;
  bool stop = false;
  int stop_line = 0;
};

const Medium& air() {
  static const Medium a = Medium::constant(1.0, "AIR");
  return a;
}

// The shortest text that reads back as x.
std::string format_number(double x) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  return ec == std::errc() ? std::string(buf, end) : std::string("?");
}

}  // namespace

Medium model_glass(double n_d, double v_d, std::string name) {
  if (!std::isfinite(n_d) || n_d < 1 || !std::isfinite(v_d) || v_d < 0)
    throw InvalidInput("model_glass: n_d = " + format_number(n_d) + ", V_d = " + format_number(v_d) +
                       ": needs n_d >= 1 and V_d >= 0, both finite");
  if (name.empty()) name = "model n_d " + format_number(n_d) + " V_d " + format_number(v_d);
  if (v_d == 0) return Medium::constant(n_d, name);
  const double span = 1 / (lambda_F_um * lambda_F_um) - 1 / (lambda_C_um * lambda_C_um);
  const double B = (n_d - 1) / (v_d * span);
  const double A = n_d - B / (lambda_d_um * lambda_d_um);
  return Medium::cauchy(name, {A, B}, {0.36, 1.0},
                        "model glass: two-term Cauchy A + B/λ² fitted to n_d and V_d at the d, F, C lines");
}

namespace {

ZmxLens read(const std::string& path) {
  const Reader r(path);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) r.fail("cannot read: file does not exist or is not readable");
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::vector<Line> lines = split_lines(decode(bytes));

  ZmxLens z;
  std::vector<Surface> surfaces;
  std::optional<double> enpd, fnum;
  int enpd_line = 0, fnum_line = 0;
  std::vector<std::pair<int, WeightedWavelength>> wavm;  // (n, wavelength)
  std::vector<double> wavl, wwgt;
  int pwav = 1, pwav_line = 0;
  std::vector<double> yfln, xfln, fwgt;
  int fwgt_line = 0;
  std::string fwgt_key;
  int xfln_line = 0;
  std::optional<int> n_fields, n_waves;
  int field_type = 0, field_type_line = 0;  // FTYP: 0 angles, 1 object heights

  for (const Line& l : lines) {
    const std::string& key = l.tokens[0];
    const bool in_surface = !surfaces.empty();
    if (key == "SURF") {
      const int n = r.integer(l, 1);
      const int want = static_cast<int>(surfaces.size());
      if (n != want)
        r.fail(l, "SURF " + std::to_string(n) + (want == 0 ? std::string(" comes first")
                                                           : " follows SURF " + std::to_string(want - 1)) +
                      ": expected SURF " + std::to_string(want) + " (surface " + std::to_string(want) +
                      " is missing or out of order)");
      Surface s;
      s.line = l.number;
      surfaces.push_back(s);
    } else if (kSurfaceKeywords.count(key)) {
      if (!in_surface) r.fail(l, key + " before the first SURF");
      Surface& s = surfaces.back();
      if (key == "TYPE") {
        s.type = r.token(l, 1);
        if (s.type != "STANDARD" && s.type != "EVENASPH")
          r.fail(l, "surface type '" + s.type + "' is not read (only STANDARD and EVENASPH)");
      } else if (key == "CURV") {
        s.curvature = r.number(l, 1);  // the solved value; a solve type after it changes nothing
      } else if (key == "CONI") {
        s.conic = r.number(l, 1);
      } else if (key == "PARM") {
        s.parm.emplace_back(r.integer(l, 1), r.number(l, 2));
        s.parm_lines.push_back(l.number);
      } else if (key == "DISZ") {
        s.thickness_line = l.number;
        if (r.token(l, 1) == "INFINITY") s.thickness.reset();
        else s.thickness = r.number(l, 1);
      } else if (key == "GLAS") {
        const std::string& name = r.token(l, 1);
        if (name == "___BLANK") {
          const double n_d = r.number(l, 4), v_d = r.number(l, 5);  // GLAS ___BLANK 1 0 n_d V_d …
          try {
            s.medium = model_glass(n_d, v_d);
          } catch (const InvalidInput& e) {
            r.fail(l, std::string("GLAS ___BLANK: ") + e.what());
          }
        } else if (name == "MIRROR") {
          s.mirror = true;  // the medium after it is the one before it (set below)
        } else if (name == "AIR") {
          s.medium = air();
        } else {
          try {
            s.medium = material(name);
          } catch (const InvalidInput& e) {
            r.fail(l, "GLAS: unknown glass '" + name + "' (not in snell's catalogue, docs/MATERIALS.md): " + e.what());
          }
        }
      } else if (key == "DIAM") {
        // DIAM value flag …: flag 0 is Zemax's automatic semi-diameter (fitted to the beam, it limits
        // nothing), anything else a fixed one, which snell vignettes at.
        const double sd = r.number(l, 1);
        const bool automatic = l.tokens.size() > 2 && r.number(l, 2) == 0;
        if (sd < 0) r.fail(l, "DIAM: semi-diameter " + l.tokens[1] + " is negative");
        s.semi_diameter = automatic ? 0.0 : sd;
      } else if (key == "STOP") {
        s.stop = true;
        s.stop_line = l.number;
      }
    } else if (kSkipped.count(key)) {
      continue;
    } else if (key == "MODE") {
      if (r.token(l, 1) != "SEQ") r.fail(l, "MODE " + l.tokens[1] + ": only sequential (MODE SEQ) files are read");
    } else if (key == "NAME") {
      z.file.name = l.text.size() > 4 ? l.text.substr(l.text.find_first_not_of(" \t", 4)) : "";
    } else if (key == "UNIT") {
      if (r.token(l, 1) != "MM") r.fail(l, "UNIT " + l.tokens[1] + ": only lens units MM are read");
    } else if (key == "ENPD") {
      enpd = r.number(l, 1), enpd_line = l.number;
      if (*enpd <= 0) r.fail(l, "ENPD: entrance-pupil diameter " + l.tokens[1] + " is not positive");
    } else if (key == "FNUM") {
      fnum = r.number(l, 1), fnum_line = l.number;
      if (*fnum <= 0) r.fail(l, "FNUM: f-number " + l.tokens[1] + " is not positive");
    } else if (key == "ENVD") {
      // ENVD temperature_C pressure_atm …: indices are read as catalogue values relative to air at
      // 20 °C and 1 atm, so only that environment is accepted.
      if (r.number(l, 1) != 20 || r.number(l, 2) != 1)
        r.fail(l, "ENVD: only 20 °C and 1 atm are read (glass indices are not adjusted for temperature or pressure)");
    } else if (key == "FTYP") {
      // FTYP type normalisation n_fields n_wavelengths …
      field_type = r.integer(l, 1);
      if (field_type != 0 && field_type != 1)
        r.fail(l, "FTYP " + l.tokens[1] + ": only field types 0 (angle in degrees) and 1 (object height) are read");
      field_type_line = l.number;
      if (l.tokens.size() > 3) n_fields = r.integer(l, 3);
      if (l.tokens.size() > 4) n_waves = r.integer(l, 4);
    } else if (key == "WAVM") {
      const int n = r.integer(l, 1);
      wavm.emplace_back(n, WeightedWavelength{r.number(l, 2), l.tokens.size() > 3 ? r.number(l, 3) : 1.0});
      if (wavm.back().second.um <= 0) r.fail(l, "WAVM: wavelength " + l.tokens[2] + " is not positive");
    } else if (key == "WAVL" || key == "WWGT") {
      auto& v = key == "WAVL" ? wavl : wwgt;
      v.clear();
      for (std::size_t i = 1; i < l.tokens.size(); ++i) v.push_back(r.number(l, i));
      if (key == "WAVL")
        for (std::size_t i = 0; i < v.size(); ++i)
          if (v[i] <= 0) r.fail(l, "WAVL: wavelength " + l.tokens[i + 1] + " is not positive");
    } else if (key == "PWAV") {
      pwav = r.integer(l, 1), pwav_line = l.number;
    } else if (key == "YFLN" || key == "XFLN") {
      auto& v = key == "YFLN" ? yfln : xfln;
      v.clear();
      for (std::size_t i = 1; i < l.tokens.size(); ++i) v.push_back(r.number(l, i));
      if (key == "XFLN") xfln_line = l.number;
    } else if (key == "FWGT" || key == "FWGN") {
      // FWGN (OpticStudio) or FWGT (older Zemax) w1 w2 …: the field weights, one per field slot
      // (12 written whatever is in use); the last such line holds.
      fwgt.clear();
      for (std::size_t i = 1; i < l.tokens.size(); ++i) fwgt.push_back(r.number(l, i));
      fwgt_line = l.number, fwgt_key = key;
    } else if (key == "MNUM") {
      if (r.integer(l, 1) > 1) r.fail(l, "MNUM " + l.tokens[1] + ": multiple configurations are not read");
    } else if (key == "VDXN" || key == "VDYN" || key == "VCXN" || key == "VCYN" || key == "VANN" ||
               key == "ZVDX" || key == "ZVDY" || key == "ZVCX" || key == "ZVCY" || key == "ZVAN") {
      r.require_zero(l, 1, l.tokens.size(), "vignetting factors are not read (snell fills the whole pupil)");
    } else {
      r.fail(l, "unknown keyword '" + key + "'");
    }
  }

  // ---- the surface sequence: SURF 0 the object, SURF 1 … N−1 the lens, SURF N the image ----------
  if (surfaces.size() < 3) {
    const std::string what = "needs SURF 0 (object), at least one lens surface and the image surface; found " +
                             std::to_string(surfaces.size()) + " SURF block(s)";
    if (lines.empty()) r.fail("the file is empty: " + what);
    r.fail_at(lines.back().number, "the file ends here: " + what);  // a cut file: where it stops
  }
  const Surface& object = surfaces.front();
  if (object.thickness_line == 0)
    r.fail_at(object.line, "SURF 0 (the object) has no DISZ: write DISZ INFINITY");
  if (object.thickness) z.file.lens.object_distance = *object.thickness;  // else INFINITY
  if (object.stop) r.fail_at(object.stop_line, "STOP on the object surface");
  if (surfaces.back().stop) r.fail_at(surfaces.back().stop_line, "STOP on the image surface");
  if (surfaces.back().curvature != 0)
    r.fail_at(surfaces.back().line, "the image surface (SURF " + std::to_string(surfaces.size() - 1) +
                                        ") is curved: only a plane image is read");
  if (object.medium) z.file.lens.object_medium = *object.medium;

  z.file.stop_surface = 0;
  // Walking the surfaces: the medium the light is in (GLAS MIRROR reflects back into it), whether it
  // is a glass, and the light's direction along z (Zemax's convention: towards −z after an odd
  // number of mirrors, with negative thicknesses).
  Medium current = z.file.lens.object_medium;
  bool in_glass = false;
  double direction = 1;
  std::vector<bool> glass_after;  // per lens surface: a glass fills the gap after it
  for (std::size_t i = 1; i + 1 < surfaces.size(); ++i) {
    const Surface& s = surfaces[i];
    if (s.thickness_line == 0) r.fail_at(s.line, "SURF " + std::to_string(i) + " has no DISZ (thickness)");
    if (!s.thickness) r.fail_at(s.thickness_line, "DISZ INFINITY on SURF " + std::to_string(i) + ": only the object may be at infinity");
    SequentialSurface out;
    out.curvature = s.curvature;
    out.conic = s.conic;
    out.thickness = *s.thickness;
    if (s.mirror) {
      out.mirror = true;
      out.medium_after = current;
      direction = -direction;
    } else {
      out.medium_after = s.medium ? *s.medium : air();
      in_glass = s.medium && s.medium->name() != air().name();
      current = out.medium_after;
    }
    if (in_glass && !(direction * out.thickness > 0))
      r.fail_at(s.thickness_line, "DISZ " + format_number(out.thickness) + " on SURF " + std::to_string(i) +
                                      " inside glass '" + current.name() + "' is " +
                                      (direction > 0 ? "not positive (a glass between two surfaces needs a positive thickness)"
                                                     : "not negative (after an odd number of mirrors the light travels "
                                                       "towards −z: a glass between two surfaces needs a negative thickness)"));
    out.semi_diameter = s.semi_diameter;
    // EVENASPH: PARM 2 … 8 are the coefficients of r⁴ … r¹⁶ (SequentialSurface::aspheric,
    // A4 … A16); PARM 1, an r² term, duplicates the curvature and is refused unless 0.
    for (std::size_t k = 0; k < s.parm.size(); ++k) {
      const auto [n, value] = s.parm[k];
      if (s.type == "EVENASPH" && n >= 2 && n <= 8) {
        if (out.aspheric.size() < static_cast<std::size_t>(n - 1)) out.aspheric.resize(static_cast<std::size_t>(n - 1), 0.0);
        out.aspheric[static_cast<std::size_t>(n - 2)] = value;
      } else if (s.type == "EVENASPH" && n == 1 && value != 0) {
        r.fail_at(s.parm_lines[k], "PARM 1 = " + format_number(value) +
                                       ": an r² aspheric term is not read (fold it into CURV)");
      } else if (value != 0) {
        r.fail_at(s.parm_lines[k], "PARM " + std::to_string(n) + " = " + format_number(value) + ": a " + s.type +
                                       " surface has no such parameter (EVENASPH reads PARM 1 … 8)");
      }
    }
    while (!out.aspheric.empty() && out.aspheric.back() == 0) out.aspheric.pop_back();
    if (s.stop) {
      if (z.file.stop_surface != 0) r.fail_at(s.stop_line, "a second STOP (the first is on SURF " + std::to_string(z.file.stop_surface) + ")");
      z.file.stop_surface = static_cast<int>(i);
    }
    z.file.lens.surfaces.push_back(out);
    glass_after.push_back(in_glass);
  }
  // Surfaces crossing inside a glass: said at the glass's DISZ (lens surface k is SURF k + 1).
  for (std::size_t k = 0; k < z.file.lens.surfaces.size(); ++k) {
    const Surface& s = surfaces[k + 1];
    if (!glass_after[k]) continue;
    if (const std::string crossing = detail::edge_crossing(z.file.lens, k); !crossing.empty())
      r.fail_at(s.thickness_line, "SURF " + std::to_string(k + 1) + ": " + crossing);
  }
  if (z.file.stop_surface == 0) z.file.stop_surface = 1;  // Zemax's default for a new lens
  if (z.file.name.empty()) {
    const auto slash = path.find_last_of('/');
    std::string stem = path.substr(slash == std::string::npos ? 0 : slash + 1);
    z.file.name = stem.substr(0, stem.rfind('.'));
  }

  // ---- wavelengths ----------------------------------------------------------------------------------
  if (!wavm.empty()) {
    std::sort(wavm.begin(), wavm.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t i = 0; i < wavm.size(); ++i)
      if (wavm[i].first != static_cast<int>(i) + 1)
        r.fail("WAVM " + std::to_string(wavm[i].first) + ": wavelengths must be numbered 1, 2, … without gaps");
    for (const auto& [n, w] : wavm) z.wavelengths.push_back(w);
  } else {
    for (std::size_t i = 0; i < wavl.size(); ++i)
      z.wavelengths.push_back({wavl[i], i < wwgt.size() ? wwgt[i] : 1.0});
  }
  if (n_waves) {
    if (*n_waves < 1 || *n_waves > static_cast<int>(z.wavelengths.size()))
      r.fail("FTYP says " + std::to_string(*n_waves) + " wavelengths but " + std::to_string(z.wavelengths.size()) +
             " are given (WAVM or WAVL)");
    z.wavelengths.resize(static_cast<std::size_t>(*n_waves));
  }
  if (z.wavelengths.empty()) r.fail("no wavelength (WAVM or WAVL)");
  if (pwav < 1 || pwav > static_cast<int>(z.wavelengths.size()))
    r.fail_at(pwav_line, "PWAV " + std::to_string(pwav) + " is not one of the " +
                             std::to_string(z.wavelengths.size()) + " wavelengths");
  z.primary_wavelength = pwav;
  z.file.wavelength_um = z.wavelengths[static_cast<std::size_t>(pwav - 1)].um;

  // ---- fields ---------------------------------------------------------------------------------------
  std::size_t fields = yfln.size();
  if (n_fields) {
    if (*n_fields < 1 || *n_fields > static_cast<int>(yfln.size()))
      r.fail("FTYP says " + std::to_string(*n_fields) + " fields but YFLN gives " + std::to_string(yfln.size()));
    fields = static_cast<std::size_t>(*n_fields);
  }
  if (fields == 0) r.fail("no field (YFLN)");
  for (std::size_t i = 0; i < std::min(fields, xfln.size()); ++i)
    if (xfln[i] != 0)
      r.fail_at(xfln_line, "XFLN: field " + std::to_string(i + 1) + " has x angle " + format_number(xfln[i]) +
                               ": only fields in the y–z plane are read");
  if (field_type == 1 && !object.thickness)
    r.fail_at(field_type_line, "FTYP 1 (object heights) with the object at infinity (DISZ INFINITY on SURF 0)");
  for (std::size_t i = 0; i < fields; ++i)
    z.file.fields.push_back(field_type == 1 ? Field::object_height(yfln[i]) : Field::angle(yfln[i]));
  z.file.field_weights.assign(fields, 1.0);
  if (fwgt_line != 0) {
    if (fwgt.size() < fields)
      r.fail_at(fwgt_line, fwgt_key + " gives " + std::to_string(fwgt.size()) + " weights for " + std::to_string(fields) + " fields");
    for (std::size_t i = 0; i < fields; ++i)
      if (fwgt[i] < 0)
        r.fail_at(fwgt_line, fwgt_key + ": field " + std::to_string(i + 1) + " has weight " + format_number(fwgt[i]) +
                                 ": a weight is a finite number >= 0");
    z.file.field_weights.assign(fwgt.begin(), fwgt.begin() + static_cast<std::ptrdiff_t>(fields));
  }

  // ---- aperture -------------------------------------------------------------------------------------
  if (enpd && fnum)
    r.fail_at(fnum_line, "both ENPD (line " + std::to_string(enpd_line) + ") and FNUM: give one aperture");
  if (enpd) {
    z.file.entrance_pupil_diameter = *enpd;
  } else if (fnum) {
    // Image-space F/# = paraxial EFL (infinite conjugate) / entrance-pupil diameter.
    try {
      const ParaxialFigures p = paraxial(z.file.lens, z.file.wavelength_um);
      z.file.entrance_pupil_diameter = std::fabs(p.efl) / *fnum;
      z.f_number = *fnum;
    } catch (const InvalidInput& e) {
      r.fail_at(fnum_line, std::string("FNUM needs the paraxial EFL: ") + e.what());
    }
  } else {
    r.fail("no aperture: needs ENPD (entrance-pupil diameter) or FNUM (image-space f-number)");
  }
  return z;
}

// ---- writing ------------------------------------------------------------------------------------

// Seventeen significant digits: every double reads back bit for bit.
std::string number17(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// The same dispersion formula, so the same index bit for bit wherever both are defined. The valid
// range is not compared for a catalogue glass: a .zmx names the glass and the reader gives the
// catalogue's range (the neutral JSON, which has no range field, assumes 0.3-2.5 µm).
bool same_formula(const Medium& a, const Medium& b, bool compare_range = true) {
  return std::strcmp(a.model_name(), b.model_name()) == 0 && a.coefficients() == b.coefficients() &&
         a.sellmeier_c_um2() == b.sellmeier_c_um2() && a.powers() == b.powers() &&
         a.constant_index() == b.constant_index() &&
         (!compare_range || (a.valid_range().min_um == b.valid_range().min_um &&
                             a.valid_range().max_um == b.valid_range().max_um));
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_air(const Medium& m) {
  const std::string low = lower(m.name());
  return m.is_constant() && m.constant_index() == 1 && (low == "air" || low == "vacuum");
}

// The GLAS line for m ("" for air), or a throw naming `where`.
std::string glas_line(const Medium& m, const std::string& who, const std::string& where) {
  if (is_air(m)) return "";
  const std::string& name = m.name();
  // A model glass (model_glass()'s name and formula) or a constant index: ___BLANK n_d V_d.
  double n_d = 0, v_d = 0;
  char tail = 0;
  if (m.is_constant())
    return "GLAS ___BLANK 1 0 " + format_number(m.constant_index()) + " 0 0 0 0 0 0";
  if (std::strcmp(m.model_name(), "cauchy") == 0 &&
      std::sscanf(name.c_str(), "model n_d %lf V_d %lf%c", &n_d, &v_d, &tail) == 2) {
    try {
      if (same_formula(model_glass(n_d, v_d), m))
        return "GLAS ___BLANK 1 0 " + format_number(n_d) + " " + format_number(v_d) + " 0 0 0 0 0 0";
    } catch (const InvalidInput&) {
    }
  }
  bool catalogue = false;
  if (!name.empty() && name.find_first_of(" \t") == std::string::npos && lower(name) != "___blank" &&
      lower(name) != "mirror" && lower(name) != "air") {
    try {
      const Medium c = material(name);
      catalogue = c.name() == name && same_formula(c, m, false);
    } catch (const InvalidInput&) {
    }
  }
  if (!catalogue)
    throw InvalidInput(who + where + ": medium '" + name + "' (" + m.model_name() +
                       ") cannot be named in a .zmx: it is not snell's catalogue glass of that name "
                       "(docs/MATERIALS.md), a model glass or a constant index (write a .lens instead)");
  return "GLAS " + name + " 0 0 0 0 0 0 0 0 0 0";
}


}  // namespace

std::string format_zmx(const ZmxLens& z) {
  const LensFile& f = z.file;
  const std::string who = "write_zmx: " + f.name + ": ";
  const auto [wavelengths, primary] =
      detail::check_writable(f, z.wavelengths, z.primary_wavelength, who, "FTYP gives one kind");
  const bool heights = f.fields.front().kind == Field::Kind::object_height;
  if (heights && !std::isfinite(f.lens.object_distance))
    throw InvalidInput(who + "object heights with the object at infinity");
  auto finite = [&](double x, const std::string& what) {
    if (!std::isfinite(x)) throw InvalidInput(who + what + " is not finite");
    return format_number(x);
  };

  std::string out = "VERS 190513 80 123457\nMODE SEQ\n";
  std::string name = f.name;
  for (char& ch : name)
    if (ch == '\n' || ch == '\r') ch = ' ';
  const auto first = name.find_first_not_of(" \t");
  if (first != std::string::npos) out += "NAME " + name.substr(first) + "\n";
  out += "NOTE 0 Written by snell (write_zmx)\n";
  out += "UNIT MM X W X CM MR CPMM\n";
  if (z.f_number) out += "FNUM " + finite(*z.f_number, "f-number") + " 0\n";
  else out += "ENPD " + finite(f.entrance_pupil_diameter, "entrance-pupil diameter") + "\n";
  out += "FTYP " + std::string(heights ? "1" : "0") + " 0 " + std::to_string(f.fields.size()) + " " +
         std::to_string(wavelengths.size()) + " 0 0 0\n";
  std::string xfln = "XFLN", yfln = "YFLN";
  for (const Field& field : f.fields) {
    xfln += " 0";
    yfln += " " + finite(field.value, heights ? "object height" : "field angle");
  }
  out += xfln + "\n" + yfln + "\n";
  if (std::any_of(f.field_weights.begin(), f.field_weights.end(), [](double w) { return w != 1; })) {
    std::string fwgt = "FWGN";  // OpticStudio's spelling, as the VERS above
    for (const double w : f.field_weights) fwgt += " " + finite(w, "field weight");
    out += fwgt + "\n";
  }
  for (std::size_t i = 0; i < wavelengths.size(); ++i)
    out += "WAVM " + std::to_string(i + 1) + " " + finite(wavelengths[i].um, "wavelength") + " " +
           finite(wavelengths[i].weight, "wavelength weight") + "\n";
  out += "PWAV " + std::to_string(primary) + "\n";

  // SURF 0, the object.
  out += "SURF 0\n  TYPE STANDARD\n  CURV 0.0\n";
  out += "  DISZ " + (std::isinf(f.lens.object_distance) ? std::string("INFINITY")
                                                        : finite(f.lens.object_distance, "object distance")) + "\n";
  const std::string object_glas = glas_line(f.lens.object_medium, who, "the object medium");
  if (!object_glas.empty()) out += "  " + object_glas + "\n";
  out += "  DIAM 0 0 0 0 1 \"\"\n";
  std::string glas_before = object_glas;  // the medium the light is in: a mirror returns into it
  for (std::size_t i = 0; i < f.lens.surfaces.size(); ++i) {
    const SequentialSurface& s = f.lens.surfaces[i];
    const std::string where = "surface " + std::to_string(i + 1);
    if (s.aspheric.size() > 7) throw InvalidInput(who + where + ": more than 7 aspheric coefficients (PARM 2 … 8)");
    if (!std::isfinite(s.curvature)) throw InvalidInput(who + where + " curvature is not finite");
    out += "SURF " + std::to_string(i + 1) + "\n";
    if (static_cast<int>(i) + 1 == f.stop_surface) out += "  STOP\n";
    out += std::string("  TYPE ") + (s.aspheric.empty() ? "STANDARD" : "EVENASPH") + "\n";
    out += "  CURV " + number17(s.curvature) + "\n";
    out += "  CONI " + finite(s.conic, where + " conic") + "\n";
    if (!s.aspheric.empty()) {
      out += "  PARM 1 0\n";
      for (std::size_t k = 0; k < s.aspheric.size(); ++k)
        out += "  PARM " + std::to_string(k + 2) + " " + finite(s.aspheric[k], where + " aspheric coefficient") + "\n";
    }
    out += "  DISZ " + finite(s.thickness, where + " thickness") + "\n";
    const std::string glas = glas_line(s.medium_after, who, where);
    if (s.mirror) {
      // GLAS MIRROR reads back as the medium before the mirror: only that medium can be written.
      if (glas != glas_before)
        throw InvalidInput(who + where + " is a mirror whose medium_after '" + s.medium_after.name() +
                           "' is not the medium before it: the reflected light returns into the medium it came in");
      out += "  GLAS MIRROR 0 0 0 0 0 0 0 0 0 0\n";
    } else {
      if (!glas.empty()) out += "  " + glas + "\n";
      glas_before = glas;
    }
    const std::string sd = finite(s.semi_diameter, where + " semi-diameter");
    out += s.semi_diameter > 0 ? "  DIAM " + sd + " 1 0 0 1 \"\"\n" : "  DIAM 0 0 0 0 1 \"\"\n";
  }
  out += "SURF " + std::to_string(f.lens.surfaces.size() + 1) + "\n  TYPE STANDARD\n  CURV 0.0\n  DISZ 0\n"
         "  DIAM 0 0 0 0 1 \"\"\n";
  return out;
}

void write_zmx(const ZmxLens& lens, const std::string& path) { detail::write_text_atomically(format_zmx(lens), path); }

void write_zmx(const LensFile& file, const std::string& path) {
  ZmxLens z;
  z.file = file;
  write_zmx(z, path);
}

ZmxLens read_zmx(const std::string& path) { return read(path); }

LensFile read_zmx_lens(const std::string& path) { return read(path).file; }

}  // namespace snell
