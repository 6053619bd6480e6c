// bench/atlas/atlas_main.cpp — the driver of the speed–accuracy atlas (atlas.hpp).
#include "atlas.hpp"

#include <snell/viz/png.hpp>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace snell::atlas {
namespace {

struct SectionEntry {
  std::string_view name;
  AtlasSection (*run)(const AtlasContext&);
};

// One row per section, in the order of issue 7.
constexpr SectionEntry sections[] = {
    {"refraction", refraction_section},
    {"intersection", intersection_section},
    {"meshes", meshes_section},
};

constexpr const char* usage =
    "usage: snell bench atlas [--quick] [--out DIR]\n"
    "  The speed-accuracy atlas (issue 7): CSV tables and PNG charts in DIR/atlas/, and\n"
    "  DIR/ATLAS.md with the tables (committed as docs/ATLAS.md). DIR defaults to ./atlas-out.\n"
    "  --quick   the CI run (fewer, shorter timing runs; under two minutes)\n"
    "  PNG charts need an X server (run under `xvfb-run -a`); without one they are skipped.\n"
    "  Exit status: 0 all checks passed, 1 a check failed or a file could not be written,\n"
    "  2 usage error.\n";

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  return "unknown CPU";
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
  return buf;
}

}  // namespace

std::string format_rate(double r) {
  char buf[32];
  if (r >= 1e9) std::snprintf(buf, sizeof buf, "%.3g G", r / 1e9);
  else if (r >= 1e6) std::snprintf(buf, sizeof buf, "%.3g M", r / 1e6);
  else if (r >= 1e3) std::snprintf(buf, sizeof buf, "%.3g k", r / 1e3);
  else std::snprintf(buf, sizeof buf, "%.3g", r);
  return buf;
}

std::string format_g(double x, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

std::string md_row(const std::vector<std::string>& cells) {
  std::string s = "|";
  for (const auto& c : cells) s += " " + c + " |";
  return s + "\n";
}

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

int atlas_main(std::span<const std::string_view> args) {
  AtlasContext ctx;
  ctx.out = "atlas-out";
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      std::fputs(usage, stdout);
      return 0;
    } else if (args[i] == "--quick") {
      ctx.quick = true;
    } else if (args[i] == "--out") {
      if (i + 1 == args.size()) {
        std::fprintf(stderr, "snell bench atlas: --out needs a directory\n%s", usage);
        return 2;
      }
      ctx.out = std::string(args[++i]);
    } else {
      std::fprintf(stderr, "snell bench atlas: unknown option '%.*s'\n%s",
                   static_cast<int>(args[i].size()), args[i].data(), usage);
      return 2;
    }
  }
  ctx.files = ctx.out / "atlas";
  std::error_code ec;
  std::filesystem::create_directories(ctx.files, ec);
  if (ec) {
    std::fprintf(stderr, "snell bench atlas: cannot create %s: %s\n", ctx.files.c_str(),
                 ec.message().c_str());
    return 1;
  }
  ctx.png = offscreen_rendering_available();
  if (!ctx.png)
    std::fprintf(stderr, "snell bench atlas: no X server reachable: PNG charts are skipped "
                         "(run under `xvfb-run -a`)\n");

  const auto start = std::chrono::steady_clock::now();
  std::vector<AtlasSection> done;
  int status = 0;
  for (const SectionEntry& s : sections) {
    std::printf("== atlas section '%.*s'\n", static_cast<int>(s.name.size()), s.name.data());
    std::fflush(stdout);
    const auto t0 = std::chrono::steady_clock::now();
    try {
      done.push_back(s.run(ctx));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "snell bench atlas: section '%.*s' failed: %s\n",
                   static_cast<int>(s.name.size()), s.name.data(), e.what());
      status = 1;
      continue;
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    AtlasSection& sec = done.back();
    const std::filesystem::path fragment = ctx.files / (std::string(s.name) + ".md");
    std::ofstream(fragment) << sec.markdown;
    sec.files.push_back("atlas/" + std::string(s.name) + ".md");
    for (const std::string& f : sec.files) std::printf("  wrote %s\n", (ctx.out / f).c_str());
    for (const std::string& c : sec.failed_checks) {
      std::printf("  CHECK FAILED: %s\n", c.c_str());
      status = 1;
    }
    if (sec.failed_checks.empty()) std::printf("  checks: all passed\n");
    std::printf("  section '%.*s': %.1f s\n", static_cast<int>(s.name.size()), s.name.data(), secs);
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::ostringstream md;
  md << "# The speed–accuracy atlas\n\n"
     << "<!-- Generated: do not edit. Regenerate with\n"
     << "       xvfb-run -a build/apps/snell/snell bench atlas --out atlas-out\n"
     << "     then copy atlas-out/ATLAS.md to docs/ATLAS.md and the headline charts\n"
     << "     atlas-out/atlas/*.png to docs/atlas/. -->\n\n"
     << "Generated by `xvfb-run -a build/apps/snell/snell bench atlas" << (ctx.quick ? " --quick" : "")
     << "` (" << (ctx.quick ? "the quick CI run: few, short timing runs" : "the full run")
     << ") on " << utc_now() << ", " << cpu_model() << ", a shared 2-core machine (throughput "
     << "moves by about ±10 % between runs; the ratios, measured in the same run, move less). "
     << "The whole run took " << format_g(total, 3) << " s. The CSV files named below are "
     << "written next to the charts (`atlas-out/atlas/`); they are not committed.\n\n";
  for (const AtlasSection& s : done) md << s.markdown << "\n";
  const std::filesystem::path atlas_md = ctx.out / "ATLAS.md";
  std::ofstream out(atlas_md);
  out << md.str();
  out.close();
  if (!out) {
    std::fprintf(stderr, "snell bench atlas: cannot write %s\n", atlas_md.c_str());
    status = 1;
  } else {
    std::printf("wrote %s\n", atlas_md.c_str());
  }
  std::printf("atlas: %.1f s, %s\n", total, status == 0 ? "all checks passed" : "FAILED");
  return status;
}

}  // namespace snell::atlas
