#include "interfaces/file/write_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

namespace hil::file {

namespace {
[[noreturn]] void Fail(const std::filesystem::path& p, int err) {
  throw WriteError("cannot write '" + p.string() + "': " + std::generic_category().message(err));
}
}  // namespace

void WriteFileAtomically(const std::filesystem::path& path, std::string_view text) {
  const std::string tmp = path.string() + ".partial";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) Fail(path, errno);
  const auto give_up = [&](int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    Fail(path, err);
  };
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) give_up(n < 0 ? errno : EIO);
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL) give_up(errno);  // EINVAL: a file that cannot be synced (a pipe)
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    Fail(path, err);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    Fail(path, err);
  }
}

}  // namespace hil::file
