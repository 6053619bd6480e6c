// snell intersect — rays against a mesh file, one JSON line per ray (docs/CLI.md, "snell intersect").
//
// In:  {"o": [x, y, z], "d": [x, y, z]}  with optional "t_min", "t_max" (numbers or hex-float
//      strings)
// Out: {"face": i, "t": .., "t_error": .., "p": [..], "entering": bool}   the first hit, or
//      null                                                             no hit in (t_min, t_max]
//      [{...}, {...}]                                                   --all: every crossing, in
//                                                                       exact order of t ([] if none)
//      {"line": N, "error": "..."}                                      in place of a bad line
// The mesh is read once (snell::read_mesh) and one snell::Bvh is built; every line is one
// certified first_hit (answered in batches through first_hits) or all_crossings query on it.
#include "commands.hpp"
#include "jsonl.hpp"

#include <cstdio>
#include <string>
#include <string_view>

#if SNELL_CLI_HAVE_GEOMETRY
#include <snell/core/bvh.hpp>
#include <snell/geometry/mesh_io.hpp>

#include <cmath>
#include <iostream>
#include <optional>
#include <utility>
#include <vector>
#endif

namespace snell::cli {
namespace {

constexpr std::string_view usage =
    "usage: snell intersect MESH [--all] [--decimal] < rays.jsonl > hits.jsonl\n\n"
    "Reads the mesh MESH (.ply, .obj, .stl or .off), builds a BVH over it, then reads one JSON\n"
    "object per line on standard input,\n"
    "  {\"o\": [x, y, z], \"d\": [x, y, z]}     optional: \"t_min\": v (default 0), \"t_max\": v (default inf)\n"
    "(each number a JSON number or a hex-float string such as \"0x1.8p+1\"; other keys are ignored)\n"
    "and writes one JSON line per input line: the first crossing of o + t d, t in (t_min, t_max],\n"
    "  {\"face\": i, \"t\": .., \"t_error\": .., \"p\": [x, y, z], \"entering\": true|false}\n"
    "or null if there is none. A line that cannot be read, or a bad ray (zero direction, t_min >\n"
    "t_max), is answered {\"line\": N, \"error\": \"...\"}.\n\n"
    "options:\n"
    "  --all       write every crossing, in order of t, as a JSON array of the same objects ([] if none)\n"
    "  --decimal   write floats as %.17g JSON numbers instead of exact hex-float strings\n"
    "  --help      this text\n\n"
    "exit status: 0 all lines answered, 1 some lines rejected, 2 bad option or unreadable mesh\n";

int usage_error(const char* what, std::string_view arg) {
  std::fprintf(stderr, "snell intersect: %s '%.*s'\n%.*s", what, static_cast<int>(arg.size()),
               arg.data(), static_cast<int>(usage.size()), usage.data());
  return exit_usage;
}

#if SNELL_CLI_HAVE_GEOMETRY

enum Field : std::size_t { f_o, f_d, f_t_min, f_t_max };

// One hit as a JSON object, without a line end (it is also an array element under --all).
void append_hit(std::string& out, const Hit& h, NumberFormat format) {
  char buf[16];
  const int n = std::snprintf(buf, sizeof buf, "%u", static_cast<unsigned>(h.face));
  out += "{\"face\": ";
  out.append(buf, static_cast<std::size_t>(n));
  out += ", \"t\": ";
  append_json_number(out, h.t, format);
  out += ", \"t_error\": ";
  append_json_number(out, h.t_error, format);
  out += ", \"p\": [";
  append_json_number(out, h.point.x, format);
  out += ", ";
  append_json_number(out, h.point.y, format);
  out += ", ";
  append_json_number(out, h.point.z, format);
  out += "], \"entering\": ";
  out += h.entering ? "true}" : "false}";
}

// A crossing exists but its t (or bound, or point) is beyond the double range: a direction so short
// for the distance that t = distance / |d| overflows. JSON has no infinity, so it is an error.
void check_finite(const Hit& h) {
  if (std::isfinite(h.t) && std::isfinite(h.t_error) && std::isfinite(h.point.x) &&
      std::isfinite(h.point.y) && std::isfinite(h.point.z))
    return;
  throw InvalidInput("the crossing with face " + std::to_string(h.face) +
                     " has a t beyond the double range (d is too short for the distance; scale it up)");
}

#endif

}  // namespace

int intersect_main(Args args) {
  bool all = false;
  NumberFormat format = NumberFormat::hex;
  std::string_view mesh_path;
  bool have_mesh = false;
  for (std::string_view a : args) {
    if (a == "--all") {
      all = true;
    } else if (a == "--decimal") {
      format = NumberFormat::decimal;
    } else if (a == "--help" || a == "-h") {
      std::fwrite(usage.data(), 1, usage.size(), stdout);
      return exit_ok;
    } else if (a.size() > 1 && a[0] == '-') {
      return usage_error("unknown option", a);
    } else if (have_mesh) {
      return usage_error("one mesh only; unexpected argument", a);
    } else {
      mesh_path = a;
      have_mesh = true;
    }
  }
  if (!have_mesh) {
    std::fprintf(stderr, "snell intersect: no mesh file given\n%.*s", static_cast<int>(usage.size()),
                 usage.data());
    return exit_usage;
  }

#if !SNELL_CLI_HAVE_GEOMETRY
  (void)all;
  (void)format;
  std::fprintf(stderr,
               "snell intersect: this snell was built without snell::geometry "
               "(SNELL_BUILD_GEOMETRY=OFF), so it cannot read meshes\n");
  return exit_usage;
#else
  // The mesh: a file that cannot be read, or a mesh the BVH refuses, ends the command (status 2)
  // before any ray is read. read_mesh's messages start with the path; Bvh's do not.
  const std::string path(mesh_path);
  std::optional<Bvh> bvh;
  try {
    TriangleMesh mesh = read_mesh(path);
    try {
      bvh.emplace(std::move(mesh));
    } catch (const InvalidInput& e) {
      std::fprintf(stderr, "snell intersect: %s: %s\n", path.c_str(), e.what());
      return exit_usage;
    }
  } catch (const InvalidInput& e) {
    std::fprintf(stderr, "snell intersect: %s\n", e.what());
    return exit_usage;
  }

  std::ios::sync_with_stdio(false);
  std::cin.tie(nullptr);
  RecordParser parser({{"o", FieldKind::vec3},
                       {"d", FieldKind::vec3},
                       {"t_min", FieldKind::scalar, false},
                       {"t_max", FieldKind::scalar, false}});
  BufferedOutput out(stdout);
  std::string line;
  long long line_no = 0;
  BatchReport report("snell intersect");

  // First hits are answered kBatch lines at a time through Bvh::first_hits (the same answers as
  // first_hit ray by ray, about twice as fast on meshes larger than the caches); each line keeps
  // its place in the output. A batch holding a bad ray is answered ray by ray instead, so that
  // the bad one gets first_hit's own message.
  constexpr std::size_t kBatch = 512;
  struct Pending {
    long long line_no;
    std::string error;  ///< the line's error message, or empty: rays[ray] is its ray
    std::size_t ray;
  };
  std::vector<Pending> pending;
  std::vector<Ray> rays;
  std::vector<std::optional<Hit>> found;
  const auto answer_pending = [&] {
    found.assign(rays.size(), std::nullopt);
    try {
      bvh->first_hits(rays, found);
    } catch (const InvalidInput&) {
      for (Pending& p : pending) {
        if (!p.error.empty()) continue;
        try {
          found[p.ray] = bvh->first_hit(rays[p.ray]);
        } catch (const InvalidInput& e) {
          p.error = e.what();
        }
      }
    }
    for (const Pending& p : pending) {
      if (!p.error.empty()) {
        report.reject(out, p.line_no, p.error);
      } else if (const std::optional<Hit>& hit = found[p.ray]; !hit) {
        out.buffer() += "null\n";
      } else {
        try {
          check_finite(*hit);  // before anything is appended
          append_hit(out.buffer(), *hit, format);
          out.buffer() += '\n';
        } catch (const InvalidInput& e) {
          report.reject(out, p.line_no, e.what());
        }
      }
      out.commit();
    }
    pending.clear();
    rays.clear();
  };

  std::vector<Hit> hits;
  while (std::getline(std::cin, line)) {
    ++line_no;
    if (is_blank(line)) continue;
    try {
      parser.parse(line);
      Ray ray{parser.vec3(f_o), parser.vec3(f_d)};
      if (parser.has(f_t_min)) ray.t_min = parser.scalar(f_t_min);
      if (parser.has(f_t_max)) ray.t_max = parser.scalar(f_t_max);
      if (!all) {
        pending.push_back({line_no, {}, rays.size()});
        rays.push_back(ray);
        if (pending.size() == kBatch) answer_pending();
        continue;
      }
      hits = bvh->all_crossings(ray);  // throws before anything is appended
      for (const Hit& h : hits) check_finite(h);
      std::string& buf = out.buffer();
      buf += '[';
      for (std::size_t i = 0; i < hits.size(); ++i) {
        if (i) buf += ", ";
        append_hit(buf, hits[i], format);
      }
      buf += "]\n";
    } catch (const InvalidInput& e) {
      if (!all) {  // in its place among the pending lines
        pending.push_back({line_no, e.what(), 0});
        if (pending.size() == kBatch) answer_pending();
        continue;
      }
      report.reject(out, line_no, e.what());
    }
    out.commit();
  }
  answer_pending();
  return report.finish(out, line_no, std::cin.bad()) ? exit_ok : exit_bad_input;
#endif
}

}  // namespace snell::cli
