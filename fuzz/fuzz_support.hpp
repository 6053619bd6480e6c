#pragma once
// Shared by snell's libFuzzer targets (docs/RELIABILITY.md).
//
// A target passes when the parser returns or throws snell::InvalidInput (docs/ERRORS.md, tier 3).
// Anything else is a finding: another exception type escapes LLVMFuzzerTestOneInput and aborts,
// ASan/UBSan report memory and undefined-behaviour errors, libFuzzer itself reports hangs
// (-timeout) and huge allocations (-rss_limit_mb, -malloc_limit_mb).
#include <snell/core/error.hpp>

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace snell::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// The file readers take a path: the input goes to a per-process temporary file with the
/// extension that picks the format (".ply", ".zmx", ...), read(path) runs, the file is removed.
template <class Read>
void with_temp_file(const std::uint8_t* data, std::size_t size, std::string_view extension,
                    Read&& read) {
  static const std::string path = (std::filesystem::temp_directory_path() /
                                   ("snell-fuzz-" + std::to_string(::getpid()) + std::string(extension)))
                                      .string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return;
  if (size != 0 && std::fwrite(data, 1, size, f) != size) {
    std::fclose(f);
    return;
  }
  std::fclose(f);
  try {
    read(path);
  } catch (const snell::InvalidInput&) {
    // bad input, reported as such: a pass
  }
  std::remove(path.c_str());
}

}  // namespace snell::fuzz
