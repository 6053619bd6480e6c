// snell — command-line front end of the snell library: `snell <command> [options]`.
#include "commands.hpp"

#include <cstdio>
#include <exception>
#include <string_view>
#include <vector>

#ifndef SNELL_VERSION
#error "SNELL_VERSION must be defined by the build (PROJECT_VERSION)"
#endif

namespace snell::cli {
namespace {

constexpr Command commands[] = {
    {"refract", "refract rays read as JSON lines on stdin, one JSON line out per line in", refract_main},
    {"intersect", "trace rays read as JSON lines on stdin against a mesh file, one JSON line out per ray", intersect_main},
    {"lens", "a lens prescription with its paraxial figures and per-field spot figures", lens_main},
    {"design", "optimise a lens (curvatures, conics, aspheres, thicknesses) for its spot, write .lens/.zmx", design_main},
    {"demo", "trace the built-in scenes into ./snell-out/ (PNG pictures, VTM/VTP for ParaView)", demo_main},
    {"trace", "trace a scene file (or a built-in scene): summary, PNG, VTP, VTM", trace_main},
    {"view", "trace a scene and show it in an interactive window", view_main},
    {"bench", "measurements of snell itself: 'snell bench atlas' writes the speed-accuracy atlas", bench_main},
    {"materials", "print critical and Brewster angles and a fan of rays for water, glass, diamond", materials_main},
};

void print_help(std::FILE* f) {
  std::fprintf(f,
               "usage: snell <command> [options]\n"
               "       snell --help | help [<command>] | --version\n\n"
               "commands:\n");
  for (const Command& c : commands)
    std::fprintf(f, "  %-10.*s %.*s\n", static_cast<int>(c.name.size()), c.name.data(),
                 static_cast<int>(c.summary.size()), c.summary.data());
  std::fprintf(f, "\n'snell <command> --help' describes a command; docs/CLI.md has the formats.\n");
}

const Command* find(std::string_view name) {
  for (const Command& c : commands)
    if (c.name == name) return &c;
  return nullptr;
}

int unknown(std::string_view name) {
  std::fprintf(stderr, "snell: unknown command '%.*s' (see 'snell --help')\n",
               static_cast<int>(name.size()), name.data());
  return exit_usage;
}

}  // namespace
}  // namespace snell::cli

int main(int argc, char** argv) {
  using namespace snell::cli;
  const std::vector<std::string_view> args(argv + (argc > 0 ? 1 : 0), argv + argc);
  if (args.empty()) {
    print_help(stderr);
    return exit_usage;
  }
  const std::string_view first = args[0];
  if (first == "--help" || first == "-h") {
    print_help(stdout);
    return exit_ok;
  }
  if (first == "--version") {
    std::printf("snell %s\n", SNELL_VERSION);
    return exit_ok;
  }
  if (first == "help") {
    if (args.size() == 1) {
      print_help(stdout);
      return exit_ok;
    }
    const Command* c = find(args[1]);
    if (!c) return unknown(args[1]);
    static constexpr std::string_view help_flag[] = {"--help"};
    return c->run(Args(help_flag));
  }
  const Command* c = find(first);
  if (!c) return unknown(first);
  try {
    return c->run(Args(args).subspan(1));
  } catch (const std::exception& e) {  // a bug or resource exhaustion, not bad input
    std::fprintf(stderr, "snell %.*s: %s\n", static_cast<int>(first.size()), first.data(), e.what());
    return exit_bad_input;
  }
}
