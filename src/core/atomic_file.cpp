#include "core/atomic_file.hpp"

#include <fcntl.h>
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
  AtomicPath ap(path);
  {
    std::ofstream out(ap.tmp(), std::ios::binary | std::ios::trunc);
    if (!out) throw RunError("cannot write " + ap.tmp().string() + ": " + std::strerror(errno));
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    if (!out) throw RunError("write failed: " + ap.tmp().string());
  }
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
  if (!in) throw InputError("cannot open " + path.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace sandflow
