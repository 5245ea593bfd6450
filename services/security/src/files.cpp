#include "files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "maglev/security/security_error.hpp"

namespace maglev::security {

std::string read_file(const std::filesystem::path& file) {
  std::error_code error;
  const auto status = std::filesystem::status(file, error);
  if (!std::filesystem::exists(status)) throw SecurityError(file, "missing");
  if (std::filesystem::is_directory(status))
    throw SecurityError(file, "is a directory, not a file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SecurityError(file, std::string("cannot read: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw SecurityError(file, std::string("cannot read: ") + std::strerror(errno));
  return text.str();
}

void write_file(const std::filesystem::path& file, const std::string& content, mode_t mode) {
  const std::filesystem::path temporary = file.string() + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, mode);
  if (fd < 0) throw SecurityError(temporary, std::string("cannot create: ") + std::strerror(errno));
  // open() honours the umask; the mode asked for is the mode wanted (a key must stay 0600).
  bool ok = ::fchmod(fd, mode) == 0;
  std::size_t written = 0;
  while (ok && written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) written += static_cast<std::size_t>(n);
  }
  ok = ok && ::fsync(fd) == 0;
  const int saved = errno;
  ok = ::close(fd) == 0 && ok;
  if (!ok || std::rename(temporary.c_str(), file.c_str()) != 0) {
    const std::string reason = std::strerror(ok ? errno : saved);
    std::filesystem::remove(temporary);
    throw SecurityError(file, "cannot write: " + reason);
  }
}

}  // namespace maglev::security
