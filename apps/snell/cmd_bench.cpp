// snell bench — measurements of snell itself. `snell bench atlas [--quick] [--out DIR]` runs the
// speed–accuracy atlas (bench/atlas/atlas.hpp, docs/ATLAS.md), linked in when snell is built with
// the benchmarks and snell::viz (SNELL_CLI_HAVE_ATLAS, set by bench/CMakeLists.txt).
#include "commands.hpp"

#ifndef SNELL_CLI_HAVE_ATLAS
#define SNELL_CLI_HAVE_ATLAS 0
#endif
#if SNELL_CLI_HAVE_ATLAS
#include <atlas.hpp>
#endif

#include <cstdio>

namespace snell::cli {

namespace {
constexpr const char* bench_usage =
    "usage: snell bench atlas [--quick] [--out DIR]\n"
    "  atlas   the speed-accuracy atlas: CSV tables, PNG charts and ATLAS.md in DIR (default\n"
    "          ./atlas-out); see 'snell bench atlas --help' and docs/ATLAS.md\n";
}  // namespace

int bench_main(Args args) {
  if (args.empty()) {
    std::fputs(bench_usage, stderr);
    return exit_usage;
  }
  if (args[0] == "--help" || args[0] == "-h") {
    std::fputs(bench_usage, stdout);
    return exit_ok;
  }
  if (args[0] != "atlas") {
    std::fprintf(stderr, "snell bench: unknown benchmark '%.*s'\n%s", static_cast<int>(args[0].size()),
                 args[0].data(), bench_usage);
    return exit_usage;
  }
#if SNELL_CLI_HAVE_ATLAS
  return snell::atlas::atlas_main(args.subspan(1));
#else
  std::fputs("snell bench atlas: this snell was built without the atlas; configure with "
             "SNELL_BUILD_BENCHMARKS=ON and SNELL_BUILD_VIZ=ON (it needs Google Benchmark's "
             "package for bench/ and VTK for the charts)\n", stderr);
  return exit_usage;
#endif
}

}  // namespace snell::cli
