#pragma once
// bench/atlas/atlas.hpp — the speed–accuracy atlas (issue 7): `snell bench atlas [--quick]
// [--out DIR]` runs every section, each of which writes its CSV tables and PNG charts into
// DIR/atlas/ and returns a Markdown fragment; the driver (atlas_main.cpp) joins the fragments
// into DIR/ATLAS.md (committed as docs/ATLAS.md, with the headline charts in docs/atlas/).
//
// Adding a section: write atlas_<name>.cpp with `AtlasSection <name>_section(const AtlasContext&)`,
// declare it below and add one row to the table in atlas_main.cpp (and the source to
// bench/CMakeLists.txt).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace snell::atlas {

struct AtlasContext {
  bool quick = false;               ///< the CI run: fewer and shorter timing runs
  std::filesystem::path out;        ///< DIR; files go into DIR/atlas/
  std::filesystem::path files;      ///< DIR/atlas
  bool png = true;                  ///< an X server is reachable: write PNG charts
};

struct AtlasSection {
  std::string title;                ///< "§1 Refraction kernels"
  std::string markdown;             ///< the fragment, from its "## " heading on; links relative to DIR
  std::vector<std::string> files;   ///< written, relative to DIR ("atlas/refraction_kernels.csv")
  std::vector<std::string> failed_checks;  ///< empty when every self-check of the section passed
};

AtlasSection refraction_section(const AtlasContext& ctx);   // §1 and §4 for refraction kernels
AtlasSection intersection_section(const AtlasContext& ctx); // §2 and §4 for ray–triangle methods
AtlasSection meshes_section(const AtlasContext& ctx);       // §3 how much mesh a scene needs

/// The whole atlas: `[--quick] [--out DIR] [--help]`. Returns 0 when every check passed, 1 when a
/// check failed or a file could not be written, 2 on a usage error.
int atlas_main(std::span<const std::string_view> args);

// ---- helpers shared by the sections ----

/// Best-of-`runs` timing: calls `batch()` (which processes `items` items) repeatedly in runs of at
/// least `min_seconds`, and returns the best items per second over the runs.
template <class F>
double best_throughput(F&& batch, std::size_t items, int runs, double min_seconds) {
  using clock = std::chrono::steady_clock;
  batch();  // warm-up: caches, page faults, lazy initialisation
  double best = 0;
  for (int r = 0; r < runs; ++r) {
    std::size_t done = 0;
    const auto start = clock::now();
    double elapsed = 0;
    do {
      batch();
      done += items;
      elapsed = std::chrono::duration<double>(clock::now() - start).count();
    } while (elapsed < min_seconds);
    best = std::max(best, double(done) / elapsed);
  }
  return best;
}

/// "31.5 M", "4.72 M", "812 k": refractions per second for tables.
std::string format_rate(double per_second);
/// A number in the shortest of %.3g style that reads well in a table ("0", "1", "2.3e+08").
std::string format_g(double x, int digits = 3);
/// One Markdown table row: "| a | b |\n".
std::string md_row(const std::vector<std::string>& cells);
/// Writes a whole text file (a CSV table); throws std::runtime_error naming it when it cannot.
void write_text(const std::filesystem::path& p, const std::string& text);

}  // namespace snell::atlas
