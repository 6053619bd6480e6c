// libFuzzer target: snell's own .lens reader (read_snell_lens_file), and the writer on what it read.
#include "fuzz_support.hpp"

#include <snell/geometry/snell_lens_file.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  snell::fuzz::with_temp_file(data, size, ".lens", [](const std::string& path) {
    const snell::SnellLens lens = snell::read_snell_lens(path);
    (void)snell::format_snell_lens(lens);
    (void)snell::read_snell_lens_file(path);
  });
  return 0;
}
