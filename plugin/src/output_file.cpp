#include "costate/output_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace costate {

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  auto fail = [&](const std::string& what) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw OutputError("cannot write " + path + ": " + what + ": " + reason);
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create " + tmp);
  size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0 && errno == EINTR) continue;  // a signal (SIGINT) while writing: go on, the file is still wanted
    if (n <= 0) {
      const int saved = errno;
      ::close(fd);
      errno = saved;
      fail("writing " + tmp);
    }
    written += static_cast<size_t>(n);
  }
  // A full disk can surface only at fsync or close (delayed allocation).
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const int saved = errno;
    ::close(fd);
    errno = saved;
    fail("flushing " + tmp);
  }
  if (::close(fd) != 0) fail("closing " + tmp);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("renaming " + tmp);
}

}  // namespace costate
