#pragma once
// geometry/src/detail/atomic_file.hpp — private to snell::geometry: writing a text file so that a
// reader never sees half of it and a failed write leaves the old file as it was.
#include <string>

namespace snell::detail {

/// Writes `text` to a temporary file beside `path` (mode 0644), fsyncs it and renames it over
/// `path`. Throws snell::InvalidInput "PATH: cannot write: <strerror>" and removes the temporary
/// file when any step fails.
void write_text_atomically(const std::string& text, const std::string& path);

}  // namespace snell::detail
