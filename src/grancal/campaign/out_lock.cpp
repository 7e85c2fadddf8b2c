#include "grancal/campaign/out_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "grancal/core/error.hpp"
#include "grancal/core/log.hpp"

namespace grancal::campaign {

OutLock OutLock::acquire(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "campaign.lock";
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(fmt::format("cannot open '{}': {}", file.string(), std::strerror(errno)));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    if (err != EWOULDBLOCK) throw Error(fmt::format("cannot lock '{}': {}", file.string(), std::strerror(err)));
    std::string holder;
    std::ifstream in(file);
    std::getline(in, holder);
    throw Error(fmt::format("'{}' is in use by another grancal calibrate ({}); wait for it to finish or stop it, then "
                            "continue with --resume",
                            dir.string(), holder.empty() ? "its pid is not recorded yet" : holder));
  }
  // the holder, for the message above; the lock is the flock, so without the text only that
  // message loses the pid
  const std::time_t now = std::time(nullptr);
  char when[32] = "";
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
  const std::string text = fmt::format("pid {}, started {}\n", ::getpid(), when);
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size()))
    log::debug("could not record the pid in '{}': {}", file.string(), std::strerror(errno));
  return OutLock(fd);
}

OutLock::OutLock(OutLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

OutLock& OutLock::operator=(OutLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

OutLock::~OutLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the flock
}

}  // namespace grancal::campaign
