#pragma once
// apps/snell/commands.hpp — the sub-command table of the snell executable.
//
// Adding a sub-command: write cmd_<name>.cpp with `int <name>_main(Args)`, declare it here, add
// one row to the table in main.cpp and the source to CMakeLists.txt, and document it in
// docs/CLI.md. A sub-command receives the arguments after its name and handles its own --help.
#include <span>
#include <string_view>

namespace snell::cli {

using Args = std::span<const std::string_view>;

/// Exit statuses shared by every sub-command (docs/CLI.md).
inline constexpr int exit_ok = 0;         ///< everything was read and answered
inline constexpr int exit_bad_input = 1;  ///< some input was rejected (or output failed)
inline constexpr int exit_usage = 2;      ///< unknown sub-command or option

struct Command {
  std::string_view name;
  std::string_view summary;  ///< one line for `snell --help`
  int (*run)(Args args);
};

int refract_main(Args args);
int demo_main(Args args);
int materials_main(Args args);
int trace_main(Args args);
int view_main(Args args);
int intersect_main(Args args);
int lens_main(Args args);
int design_main(Args args);
int bench_main(Args args);

}  // namespace snell::cli
