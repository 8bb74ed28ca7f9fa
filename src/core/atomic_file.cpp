#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace sandflow {

namespace {
std::filesystem::path temporary_name(const std::filesystem::path& final_path) {
  // Appended piece by piece: "." + std::string trips a false -Wrestrict in g++ 12.
  std::string name = ".";
  name += final_path.filename().string();
  name += ".tmp.";
  name += std::to_string(::getpid());
  return final_path.parent_path() / name;
}

void fsync_path(const std::filesystem::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}
}  // namespace

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  // Plain POSIX calls, so that a failure (a full disk, a quota) is reported with its reason.
  AtomicPath ap(path);
  const auto fail = [&](const char* what) {
    return RunError(fmt::format("cannot {} {}: {}", what, ap.tmp().string(), std::strerror(errno)));
  };
  const int fd = ::open(ap.tmp().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw fail("create");
  for (std::size_t done = 0; done < content.size();) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const RunError e = fail("write");
      ::close(fd);
      throw e;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const RunError e = fail("write");
    ::close(fd);
    throw e;
  }
  if (::close(fd) != 0) throw fail("write");
  ap.commit();
}

AtomicPath::AtomicPath(std::filesystem::path final_path)
    : final_(std::move(final_path)), tmp_(temporary_name(final_)) {}

AtomicPath::~AtomicPath() {
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void AtomicPath::commit() {
  fsync_path(tmp_);
  std::error_code ec;
  std::filesystem::rename(tmp_, final_, ec);
  if (ec) throw RunError("cannot rename " + tmp_.string() + " to " + final_.string() + ": " +
                         ec.message());
  committed_ = true;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot open {}: {}", path.string(), std::strerror(errno)));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace sandflow
