// Atomic text files for the lens writers (atomic_file.hpp).
#include "atomic_file.hpp"

#include <snell/core/error.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sys/stat.h>
#include <unistd.h>

namespace snell::detail {

void write_text_atomically(const std::string& text, const std::string& path) {
  auto fail = [&](const std::string& what) { throw InvalidInput(path + ": cannot write: " + what); };
  std::string tmp = path + ".tmp-XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) fail(std::strerror(errno));
  ::fchmod(fd, 0644);  // mkstemp creates 0600; a lens file is an ordinary document
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string e = std::strerror(errno);
      ::close(fd), std::remove(tmp.c_str());
      fail(e);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string e = std::strerror(errno);
    std::remove(tmp.c_str());
    fail(e);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string e = std::strerror(errno);
    std::remove(tmp.c_str());
    fail(e);
  }
}

}  // namespace snell::detail
