#include "io/run_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace sandflow::io {

namespace {

std::string read_holder(int fd) {
  char buf[512];
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return "";
  std::string s(buf, static_cast<std::size_t>(n));
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// A process `pid` of this host that is a running sandflow: not a later process given the same
// pid, nor a killed one its parent has not yet reaped (a zombie holds no lock).
bool is_live_sandflow(long pid) {
  if (pid <= 0) return false;
  // /proc/PID/stat: "PID (COMMAND) STATE ...".
  std::ifstream in(fmt::format("/proc/{}/stat", pid));
  std::string stat;
  std::getline(in, stat);
  const auto open = stat.find('('), close = stat.rfind(')');
  if (open == std::string::npos || close == std::string::npos || close + 2 >= stat.size())
    return false;
  const std::string command = stat.substr(open + 1, close - open - 1);
  const char state = stat[close + 2];
  return command.rfind("sandflow", 0) == 0 && state != 'Z' && state != 'X';
}

}  // namespace

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown-host";
  return buf;
}

RunLock::RunLock(const std::filesystem::path& dir) {
  const auto file = file_of(dir);
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(fmt::format("cannot open the lock file {}: {}", file.string(),
                                 std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const std::string holder = read_holder(fd_);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw InputError(fmt::format(
          "run directory {} is in use by another sandflow ({}); wait for it to end, or stop it",
          dir.string(), holder.empty() ? "holder not yet recorded" : "host pid: " + holder));
    throw InputError(fmt::format("cannot lock {}: {}", file.string(), std::strerror(err)));
  }
  const std::string holder = read_holder(fd_);
  const std::string me = fmt::format("{} {}", host_name(), ::getpid());
  if (!holder.empty()) {
    std::istringstream in(holder);
    std::string host;
    long pid = 0;
    in >> host >> pid;
    // The lock was free, so its holder is gone; unless it is alive here, which means the file
    // system does not pass flock between processes: then two writers cannot be told apart.
    if (host == host_name() && pid != ::getpid() && is_live_sandflow(pid)) {
      ::close(fd_);
      fd_ = -1;
      throw InputError(fmt::format(
          "run directory {} is in use by sandflow pid {} on this host, although its lock is "
          "free (a file system without flock?); wait for it to end, or stop it",
          dir.string(), pid));
    }
    note_ = fmt::format("took over the stale lock {} of pid {} on host {} (no longer running)",
                        file.string(), pid, host);
  }
  const std::string text = me + "\n";
  if (::ftruncate(fd_, 0) != 0 ||
      ::pwrite(fd_, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw InputError(fmt::format("cannot write the lock file {}: {}", file.string(),
                                 std::strerror(err)));
  }
}

RunLock::RunLock(RunLock&& other) noexcept : fd_(other.fd_), note_(std::move(other.note_)) {
  other.fd_ = -1;
}

RunLock::~RunLock() {
  if (fd_ < 0) return;
  // Cleared first, unlocked by close: a clean end leaves no holder behind. Should clearing
  // fail, the next writer only notes a stale holder.
  const int cleared = ::ftruncate(fd_, 0);
  static_cast<void>(cleared);
  ::close(fd_);
}

}  // namespace sandflow::io
